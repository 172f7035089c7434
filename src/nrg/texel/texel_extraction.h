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
  /// Rounds stop when no point of the base texel, placed on any texel, moves off its previous
  /// placement by more than this along the placed normal between two rounds (relative to the
  /// spacing). Motion within the placed surface (a turn about the axis of a round bump, which
  /// the geometry does not fix) does not count.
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
  /// The refinement rounds keep each texel's scale within this factor (either way) of the scale
  /// the synchronization of the pairwise alignments gave it; a larger change is refused and the
  /// texel aligned rigidly. Fitting the base texel to the surface alone is also rewarded by
  /// shrinking it onto smooth surface (dimensionless, ≥ 1).
  double maxScaleRefinement = 1.25;
  /// Alignments move a texel (or the base texel) onto the surface within this Euclidean distance
  /// of the target texel's centre (relative to the spacing), not onto the target's region only:
  /// closest points then lie on the surface itself, which a region's border would cut off.
  double targetRadius = 1.0;
  /// A texel's centre stays within this of its location point (relative to the spacing): an
  /// alignment that would place the base texel's centre farther away is refused (the
  /// synchronized transform stands and the texel is marked not aligned), so that texels cannot
  /// slide onto their neighbours over the rounds.
  double maxCentreShift = 0.25;
  /// A texel fits the base texel when its ICP residual is at most this fraction of the base
  /// texel's relief (TexelResult::relief); see TexelResult::consistent.
  double fitTolerance = 0.1;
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
  /// correspondences, or it would move the centre more than maxCentreShift from the location
  /// point): the previous transform stands and icpResidual is NaN.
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
  double spacing = 0;  ///< mean Euclidean distance between neighbouring centres (mesh units)
  /// Of the first round's synchronization of the pairwise alignments (eq. 15; see
  /// SimilaritySyncResult::residual).
  double syncResidual = 0;
  /// Aligned neighbour pairs that the synchronization found inconsistent with the cycles they
  /// lie on (SimilaritySyncResult::outliers): they barely shaped the transforms.
  int outlierPairs = 0;
  int failedPairs = 0;  ///< neighbour pairs whose alignment failed (left out of the synchronization)
  int rigidPairs = 0;   ///< neighbour pairs aligned rigidly (see Texel::scaleEstimated)
  /// The base texel's relief: the RMS distance of its vertices from their least-squares plane
  /// (mesh units). ICP residuals are small or large against this.
  double relief = 0;
  int fittedTexels = 0;  ///< texels aligned with an ICP residual of at most fitTolerance × relief
  /// The texels are similar copies of one base texel, as far as the alignments can tell: at most a
  /// quarter of the aligned pairs are outliers and at least three quarters of the texels fit.
  /// False for a structure whose elements differ (or that the alignments could not resolve).
  bool consistent = false;
  int iterations = 0;  ///< refinement rounds run
  /// The last round's change: the farthest any point of the base texel, placed on any texel,
  /// moved along the placed normal (relative to the spacing; infinite after a single round).
  double change = 0;
  bool converged = false;                               ///< the last round's change was below the tolerance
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
