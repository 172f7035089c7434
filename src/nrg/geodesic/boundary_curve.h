// Boundary curves: the shorter way along a boundary loop between two of its vertices
// (the boundary candidate curves of Sec. 3.1(a)(ii)).
#pragma once

#include "nrg/mesh/mesh.h"
#include "nrg/mesh/topology.h"

#include <optional>
#include <vector>

namespace nrg {

/// A curve along the boundary, as consecutive boundary vertices.
struct BoundaryCurve {
  std::vector<int> vertices;  ///< from the first end to the second, along the loop
  double length = 0;          ///< sum of the boundary edge lengths (mesh units)
  int loop = -1;              ///< index into computeBoundaryLoops(mesh)
};

/// Answers boundary-curve queries in O(curve length) after an O(#boundary) precomputation.
class BoundaryCurveFinder {
 public:
  /// Precomputes the boundary loops and their arc lengths. The mesh must outlive the finder.
  explicit BoundaryCurveFinder(const Mesh& mesh);

  /// The loop containing vertex v, or -1 when v is not on the boundary.
  [[nodiscard]] int loopOf(int v) const { return loopOf_[static_cast<std::size_t>(v)]; }

  /// The shorter way along the common boundary loop from a to b (ties go the direction of the
  /// loop), or nothing when a and b are not on one loop or are equal.
  [[nodiscard]] std::optional<BoundaryCurve> find(int a, int b) const;

  /// The boundary loops.
  [[nodiscard]] const std::vector<BoundaryLoop>& loops() const { return loops_; }

 private:
  const Mesh& mesh_;
  std::vector<BoundaryLoop> loops_;
  std::vector<int> loopOf_, position_;    // per vertex
  std::vector<std::vector<double>> arc_;  // per loop: arc length at each position (and the total)
};

/// The shorter way along the boundary between a and b. Throws InvalidInputError when they are not
/// two distinct vertices of one boundary loop.
[[nodiscard]] BoundaryCurve computeBoundaryCurve(const Mesh& mesh, int a, int b);

}  // namespace nrg
