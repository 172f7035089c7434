// Shortest geodesics between every pair of a vertex set closer than a bound, found by meeting in
// the middle: each vertex propagates only to half the bound, and each pair's path is joined where
// the two distance fields meet (exact; see GeodesicPropagator::meet).
#pragma once

#include "nrg/geodesic/exact_geodesic.h"
#include "nrg/mesh/mesh.h"

#include <cstdint>
#include <vector>

namespace nrg {

/// Options of computePairwiseGeodesics().
struct PairwiseGeodesicOptions {
  /// D: pairs at geodesic distance ≥ D are not reported (absolute, mesh units). Required > 0.
  double maxDistance = 0;
  /// Near-equal distinct paths are a tie (relative to the mean edge length; see
  /// ExactGeodesicOptions::tieTolerance and tieSeparation).
  double tieTolerance = 1e-6;
  double tieSeparation = 0.5;
  int threads = 0;  ///< worker threads; 0 uses every core
  /// Bytes of detached runs to keep at once (0: no limit), estimated after the first block and
  /// checked after each. Above it (D spans most of the mesh, so few runs can be freed early), each
  /// vertex instead runs to D and finds its pairs from its own end, which keeps no runs; its ties
  /// are then those of one run (GeodesicPropagator::hasTie at the far end).
  std::int64_t memoryBudget = std::int64_t{2} << 30;
};

/// The shortest geodesic between two vertices of the set.
struct VertexPairGeodesic {
  int a = -1, b = -1;  ///< indices into the vertex list, a < b
  GeodesicPath path;   ///< from vertex a to vertex b; path.tie flags a near-equal distinct path
};

/// Counters of computePairwiseGeodesics().
struct PairwiseGeodesicStats {
  std::int64_t propagations = 0;   ///< one per vertex
  std::int64_t windows = 0;        ///< windows created, over all propagations
  std::int64_t pairsMet = 0;       ///< pairs closer than D in space, whose runs were met
  std::int64_t peakTreeBytes = 0;  ///< memory of the detached runs kept at once, at the peak
  bool fullRuns = false;           ///< the memory budget was exceeded: one run to D per vertex
  double propagationSeconds = 0;   ///< wall time of the propagations
  double meetingSeconds = 0;       ///< wall time of the meetings and the paths
};

/// The result: every pair closer than D, by increasing (a, b).
struct PairwiseGeodesicResult {
  std::vector<VertexPairGeodesic> pairs;
  PairwiseGeodesicStats stats;
};

/// Shortest geodesics between all pairs of `vertices` (distinct, in range; else InvalidInputError)
/// at distance below D. Each vertex propagates to D/2 (GeodesicPropagator::Tree), and each pair
/// closer than D in space meets in the face that holds its path's midpoint. The vertices are run
/// in blocks along x, and a run is freed once its pairs have met, so memory stays at a slab of
/// runs about D wide. The result does not depend on the thread count.
[[nodiscard]] PairwiseGeodesicResult computePairwiseGeodesics(const Mesh& mesh, const std::vector<int>& vertices,
                                                              const PairwiseGeodesicOptions& options);

}  // namespace nrg
