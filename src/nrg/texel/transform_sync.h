// Synchronization of pairwise similarity transforms into one transform per texel (eq. 15).
#pragma once

#include "nrg/texel/similarity.h"

#include <vector>

namespace nrg {

/// A measured relative transform: T maps node i onto node j (T_j ≈ T T_i).
struct RelativeSimilarity {
  int i = -1, j = -1;
  Similarity T;
  double weight = 1;  ///< weight of its residual in the objective (≥ 0)
};

/// Options of synchronizeSimilarities().
struct SimilaritySyncOptions {
  /// Translations are divided by this in the residual (mesh units; e.g. the spacing d_s), so that
  /// the Frobenius norm of eq. 15 weighs rotation, scale and translation errors alike.
  double lengthScale = 1;
  /// Where each node is (mesh units; e.g. the texel centres), or empty for all at the origin. A
  /// pair's residual is measured in coordinates centred at node j, so that its translation part is
  /// the displacement at the texel, not at the mesh's origin (where a small rotation error would
  /// weigh by the texel's distance from it).
  std::vector<Eigen::Vector3d> positions;
  /// The surface normal at each node (e.g. at the texel centres), or empty. With normals, a
  /// pair's turn about node j's normal weighs by spinWeight: repeated elements are often round
  /// (a bump looks the same turned about its axis), so the pairwise alignments need not agree on
  /// that turn, and a cycle of them may close only up to it.
  std::vector<Eigen::Vector3d> normals;
  /// The weight of the squared turn about the normal in a pair's residual (in [0, 1]; 1 weighs it
  /// as the Frobenius norm does). Used only with normals.
  double spinWeight = 0.01;
  /// Scale c of the Cauchy loss c² log(1 + r²/c²) applied to each pair's residual r
  /// (dimensionless, as r). Pairs with r ≫ c, which disagree with the cycles they lie on, then
  /// barely pull on the solution. 0 gives plain least squares (eq. 15 as written).
  double robustScale = 0.1;
  int maxIterations = 100;   ///< Levenberg–Marquardt iterations
  double tolerance = 1e-12;  ///< stop when the objective falls by less than this fraction, or the step is this small
};

/// One transform per node with its diagnostics.
struct SimilaritySyncResult {
  std::vector<Similarity> transforms;  ///< T_i, with T_0 the identity (unreached nodes: identity)
  std::vector<char> reached;           ///< 1 for nodes connected to node 0 through the pairs
  /// Per pair: the discrepancy of C = T̄_ij T_i T_j⁻¹ from the identity at node j: the Frobenius
  /// norm of the top 3×4 block of C − I in coordinates centred at node j's position, translations
  /// over lengthScale; with normals, the turn of C about node j's normal weighs by spinWeight.
  std::vector<double> pairResiduals;
  /// Per pair: 1 when its residual exceeds 3 × robustScale (its Cauchy weight is below 0.1).
  std::vector<char> outliers;
  int outlierPairs = 0;  ///< the number of outliers
  /// RMS of the pair residuals over the pairs that are not outliers (all pairs when robustScale is 0).
  double residual = 0;
  int iterations = 0;
  bool converged = false;  ///< the objective stopped decreasing before maxIterations
};

/// Minimizes Σ w_ij ρ(r_ij²) over similarity transforms with T_0 = I, where r_ij is the pair's
/// residual (see pairResiduals) and ρ the Cauchy loss of options.robustScale, by
/// Levenberg–Marquardt on the manifold of similarities (Krishnan et al. 2005). This is eq. 15 with
/// each term multiplied on the right by T_j⁻¹: it depends on ratios of scales only, whereas eq. 15
/// as written is lowered by shrinking every transform but T_0 (on real meshes it collapsed scales
/// far from node 0 towards zero). The start composes the pairs along the spanning tree whose pairs
/// agree best with the 3- and 4-cycles they lie on, so that one wrong pair does not carry over to
/// every node behind it. Throws InvalidInputError for bad node ids, negative weights, non-finite
/// or degenerate transforms, or bad options.
[[nodiscard]] SimilaritySyncResult synchronizeSimilarities(int nodes, const std::vector<RelativeSimilarity>& pairs,
                                                           const SimilaritySyncOptions& options = {});

}  // namespace nrg
