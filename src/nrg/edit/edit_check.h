// The checks an edited surface must pass before it is written: a valid manifold mesh by the
// foundation's validation, and no self-intersections that the input did not have.
#pragma once

#include "nrg/mesh/mesh.h"
#include "nrg/mesh/validation.h"

#include <cstdint>
#include <string>

namespace nrg {

/// The outcome of checkEditedSurface().
struct EditCheck {
  ValidationReport report;               ///< buildMesh()'s findings on the edited surface
  std::int64_t inputIntersections = 0;   ///< self-intersecting face pairs of the input
  std::int64_t outputIntersections = 0;  ///< and of the edited surface
  /// The report has no error, and the edit added no self-intersection (when the input had some,
  /// the output may have as many, no more).
  bool ok = false;
  std::string message;  ///< why not, for the user; empty when ok
};

/// Checks the edited positions V of `input` (same faces): validation with the faces as they are
/// (no re-orientation), and CGAL's self-intersection test on both.
[[nodiscard]] EditCheck checkEditedSurface(const Mesh& input, const Positions& V, const std::string& name);

/// The same for an edit that changes the connectivity: the edited surface is (V, F).
[[nodiscard]] EditCheck checkEditedSurface(const Mesh& input, const Positions& V, const Faces& F,
                                           const std::string& name);

}  // namespace nrg
