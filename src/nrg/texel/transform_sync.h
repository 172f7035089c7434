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
  int maxIterations = 50;    ///< Gauss–Newton iterations
  double tolerance = 1e-12;  ///< stop when the norm of the update falls below this (dimensionless)
};

/// One transform per node with its diagnostics.
struct SimilaritySyncResult {
  std::vector<Similarity> transforms;  ///< T_i, with T_0 the identity (unreached nodes: identity)
  std::vector<char> reached;           ///< 1 for nodes connected to node 0 through the pairs
  /// RMS over the pairs of ||T_j − T̄_ij T_i||_F (top 3×4 block, translations / lengthScale).
  double residual = 0;
  int iterations = 0;
  bool converged = false;
};

/// Minimizes Σ w_ij ||T_j − T̄_ij T_i||_F² over similarity transforms with T_0 = I (eq. 15, with
/// the squared norm), by Gauss–Newton on the manifold of similarities (Krishnan et al. 2005),
/// started from the composition of the pairs along a breadth-first spanning tree. Throws
/// InvalidInputError for bad node ids, negative weights or a non-positive length scale.
[[nodiscard]] SimilaritySyncResult synchronizeSimilarities(int nodes, const std::vector<RelativeSimilarity>& pairs,
                                                           const SimilaritySyncOptions& options = {});

}  // namespace nrg
