// Point-to-plane ICP for a similarity transform (rotation, translation, uniform scale), with
// trimmed correspondences for partial overlap (Chen & Medioni 1992; trimming as in Chetverikov
// et al. 2002). Aligns neighbouring texels (Sec. 4.1).
#pragma once

#include "nrg/mesh/mesh.h"
#include "nrg/texel/similarity.h"

#include <numbers>

namespace nrg {

/// Options of alignSimilarity().
struct SimilarityIcpOptions {
  int maxIterations = 60;
  /// Each iteration keeps this fraction of the correspondences, the closest ones: the overlap
  /// the two shapes are assumed to have at least (dimensionless, in (0, 1]).
  double trimFraction = 0.7;
  /// Pairs whose normals differ by more than this are not correspondences (radians).
  double maxNormalAngle = std::numbers::pi / 3;
  /// Stop when an update moves the source by less than this, relative to its RMS radius.
  double tolerance = 1e-7;
  bool scale = true;  ///< estimate the uniform scale (else a rigid motion)
  /// Trust region of one step: rotation angle (radians) and |log scale change|. ICP is local;
  /// the bound keeps a poor start from overshooting.
  double maxStepRotation = 0.2;
  double maxStepLogScale = 0.1;
  /// The scale may change by at most this factor from `initial` (either way). A one-sided
  /// closest-point energy is also minimized by shrinking the source to a point on the target;
  /// a run that drifts that far throws SolverError rather than return a collapsed transform.
  double maxScaleChange = 3;
  /// Stop when the residual has not fallen by a relative 1e-4 below its best for this many
  /// iterations, and return the best iterate. Trimmed correspondences switch from step to step,
  /// so ICP may circle a minimum rather than settle on it; the best iterate is then its answer.
  int stallIterations = 8;
};

/// The alignment with its diagnostics.
struct SimilarityIcpResult {
  Similarity transform;  ///< maps the source onto the target
  /// RMS point-to-plane distance of the kept correspondences at `transform` (mesh units).
  double residual = 0;
  int pairs = 0;  ///< kept correspondences at `transform`
  int iterations = 0;
  /// The last update was below the tolerance, or the residual stopped improving (stallIterations).
  bool converged = false;
};

/// Aligns the source points (#S×3, with unit normals) to the target points (#T×3, with unit
/// normals), starting from `initial`. Throws InvalidInputError for mismatched or empty inputs or
/// bad options, and SolverError when too few correspondences remain for a well-posed step.
[[nodiscard]] SimilarityIcpResult alignSimilarity(const Positions& source, const Positions& sourceNormals,
                                                  const Positions& target, const Positions& targetNormals,
                                                  const Similarity& initial, const SimilarityIcpOptions& options = {});

}  // namespace nrg
