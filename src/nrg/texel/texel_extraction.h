// Texel extraction (Sec. 4.1): the repeated elements of a near-regular structure as submeshes,
// with the similarity transforms that relate them and the base texel they share.
#pragma once

#include "nrg/mesh/mesh.h"
#include "nrg/texel/similarity.h"
#include "nrg/texel/similarity_icp.h"

#include <string>
#include <utility>
#include <vector>

namespace nrg {

/// Options of extractTexels(). Lengths are relative to the spacing: the mean Euclidean distance
/// between the centres of neighbouring texels.
struct TexelOptions {
  /// Texel regions end at this geodesic distance from their centre (relative to the spacing).
  /// A lattice cell's farthest point is at 0.58 (triangles) or 0.71 (squares) of the spacing.
  double regionRadius = 0.75;
  int maxIterations = 5;  ///< refinement rounds (the paper finds the transforms steady after 3–5)
  /// Rounds stop when no transform moves by more than this: the Frobenius norm of the change of
  /// its 3×4 block, translations relative to the spacing (dimensionless).
  double tolerance = 1e-3;
  /// Base-texel trimming: a vertex is planar when it lies within this of the plane fitted to the
  /// base texel's boundary (relative to the spacing). Planar regions reached from the boundary
  /// are trimmed; the rest is the characteristic geometry.
  double planarTolerance = 0.02;
  /// The pairwise and the base-to-surface alignments. Each runs rigid and, unless icp.scale is
  /// off, with the scale, from the same start; see scaleGain.
  SimilarityIcpOptions icp;
  /// The scale is kept only when the similarity alignment's residual is below this fraction of
  /// the rigid one's (and its scale guard did not trip); otherwise the texel is aligned rigidly.
  double scaleGain = 0.8;
  int threads = 0;  ///< worker threads; 0 uses every core
};

/// One texel.
struct Texel {
  int centre = -1;         ///< mesh vertex at the texel's centre (moves during refinement)
  int locationPoint = -1;  ///< index of the location point the texel started from
  std::vector<int> faces;  ///< mesh faces of the texel (its geodesic Voronoi region), sorted
  Similarity transform;    ///< maps the base texel (in the reference texel's frame) onto this texel
  /// RMS point-to-plane distance between the base texel mapped by `transform` and the surface,
  /// over the closest `icp.trimFraction` of its points (mesh units).
  double icpResidual = 0;
  /// False when the transform is rigid (scale 1): the similarity alignment did not fit clearly
  /// better, or drifted towards shrinking the base texel onto smooth surface, which a closest-point
  /// energy also rewards (texels with little relief on a curved surface).
  bool scaleEstimated = true;
  /// False when the last alignment of the base texel to this texel failed (too few
  /// correspondences): the synchronized transform stands and icpResidual is NaN.
  bool aligned = true;
};

/// The texels with their diagnostics.
struct TexelResult {
  /// One per location point of the structure's largest connected part, in their order.
  std::vector<Texel> texels;
  /// Location points without a texel: those of the structure's other connected parts, and those
  /// that failed pair alignments cut off from the reference.
  int skippedLocationPoints = 0;                ///< location points of the other parts (no texel: not related to these)
  std::vector<std::pair<int, int>> neighbours;  ///< texel pairs whose location points a curve joins
  int reference = 0;  ///< location point of the texel whose frame the base texel is in (T = I): the best connected
  Positions baseV;    ///< the base texel (trimmed), in the reference texel's frame
  Faces baseF;
  double spacing = 0;       ///< mean Euclidean distance between neighbouring centres (mesh units)
  double syncResidual = 0;  ///< of the last synchronization (eq. 15; see SimilaritySyncResult)
  int failedPairs = 0;      ///< neighbour pairs of the last round whose alignment failed (left out of the sync)
  int rigidPairs = 0;       ///< neighbour pairs of the last round aligned rigidly (see Texel::scaleEstimated)
  int iterations = 0;       ///< refinement rounds run
  bool converged = false;   ///< the last round moved no transform by more than the tolerance
  std::vector<std::pair<std::string, double>> timings;  ///< stage → seconds
};

/// Extracts the texels around the given centres (mesh vertices: the location points), with
/// `neighbours` the pairs of centre indices that a curve of the structure joins. Throws
/// InvalidInputError for bad ids, fewer than two centres or no neighbours, and SolverError when no
/// neighbour pair can be aligned or a texel is left unconnected by the pairs that could. A failed
/// alignment of one pair or texel is reported (failedPairs, Texel::aligned), not thrown.
[[nodiscard]] TexelResult extractTexels(const Mesh& mesh, const std::vector<int>& centres,
                                        const std::vector<std::pair<int, int>>& neighbours,
                                        const TexelOptions& options = {});

}  // namespace nrg
