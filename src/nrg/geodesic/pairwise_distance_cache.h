// Bounded geodesic distances between the pairs of a vertex set, kept across queries on sets that
// mostly repeat (the correspondence's consensus test asks for the distances among its landmarks
// in every round, and most landmarks are those of the round before).
#pragma once

#include "nrg/mesh/mesh.h"

#include <cstdint>
#include <utility>
#include <vector>

namespace nrg {

/// Options of PairwiseDistanceCache.
struct PairwiseDistanceCacheOptions {
  /// A query whose vertices the cache does not know are at most this fraction of it runs each of
  /// them alone to the bound; above it the whole query is met in the middle
  /// (computePairwiseGeodesics: every vertex run to D/2). A run to D cost 2–3 runs to D/2 on the
  /// consensus test's landmarks (TOSCA's cats, D = 4–5 d_s), hence 0.4. 0 always meets the whole
  /// query.
  double freshFraction = 0.4;
  int threads = 0;  ///< worker threads; 0 uses every core
};

/// One pair of a query, closer than its bound.
struct VertexPairDistance {
  int a = -1, b = -1;   ///< indices into the query's vertex list, a < b
  double distance = 0;  ///< exact geodesic distance (mesh units)
};

/// Counters of a PairwiseDistanceCache, over all its queries.
struct PairwiseDistanceCacheStats {
  std::int64_t queries = 0;
  std::int64_t metQueries = 0;      ///< queries met in the middle (every vertex run to D/2)
  std::int64_t singleRuns = 0;      ///< vertices run alone to the bound
  std::int64_t reusedVertices = 0;  ///< query vertices whose pairs came from earlier queries
};

/// Exact geodesic distances between every pair of a query's vertices closer than a bound D,
/// remembered for later queries on the same mesh. The cache holds, for a set X of vertices it
/// knows and a bound B, every pair of X closer than B. A query (Y, D) with D ≤ B takes the pairs
/// among Y ∩ X from it and runs each vertex of Y \ X alone to D; X grows by Y and B becomes D.
/// With D > B, or too many new vertices (PairwiseDistanceCacheOptions::freshFraction), the query's
/// pairs are met in the middle and the cache then knows Y alone, with B = D. The distances are those
/// of computePairwiseGeodesics() up to rounding (a run's vertex distance or two runs' meeting). The
/// mesh must outlive the cache; a cache is not thread-safe.
class PairwiseDistanceCache {
 public:
  explicit PairwiseDistanceCache(const Mesh& mesh, const PairwiseDistanceCacheOptions& options = {});

  /// Every pair of `vertices` (distinct and in range, else InvalidInputError) at geodesic distance
  /// below D (> 0 and finite, else InvalidInputError), by increasing (a, b).
  [[nodiscard]] std::vector<VertexPairDistance> distances(const std::vector<int>& vertices, double D);

  [[nodiscard]] const Mesh& mesh() const { return mesh_; }
  [[nodiscard]] const PairwiseDistanceCacheStats& stats() const { return stats_; }

 private:
  const Mesh& mesh_;
  PairwiseDistanceCacheOptions options_;
  std::vector<char> known_;                                // per mesh vertex: in X
  std::vector<int> knownList_;                             // X
  std::vector<std::vector<std::pair<int, double>>> near_;  // per mesh vertex of X: (vertex of X, distance)
  double bound_ = 0;                                       // B; 0 while X is empty
  PairwiseDistanceCacheStats stats_;
};

}  // namespace nrg
