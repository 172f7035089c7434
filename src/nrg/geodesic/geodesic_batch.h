// Many bounded geodesic propagations in parallel (TBB), with deterministic results.
#pragma once

#include "nrg/geodesic/exact_geodesic.h"

#include <functional>
#include <utility>
#include <vector>

namespace nrg {

/// Options of a batch of propagations.
struct GeodesicBatchOptions {
  ExactGeodesicOptions geodesic;  ///< applied to every source (the bound, the tie tolerance)
  int threads = 0;                ///< worker threads; 0 uses every core
};

/// Runs one propagation per source vertex, in parallel, with one propagator per worker thread.
/// `visit(i, propagator)` is called right after the propagation from sources[i], on the worker's
/// thread; it must only write to slot i of its outputs, which makes the results independent of
/// the thread count and scheduling. Exceptions from `visit` or bad source ids propagate.
/// `adjust(i, o)`, when given, edits a copy of options.geodesic before the run from sources[i]
/// (a per-source option, such as ExactGeodesicOptions::stopRankBelow).
void runGeodesicBatch(const Mesh& mesh, const std::vector<int>& sources, const GeodesicBatchOptions& options,
                      const std::function<void(std::size_t, const GeodesicPropagator&)>& visit,
                      const std::function<void(std::size_t, ExactGeodesicOptions&)>& adjust = {});

/// The vertices one source reaches within the bound.
struct SourceReach {
  int source = -1;
  std::vector<std::pair<int, double>> reached;  ///< (vertex, distance), by increasing vertex id
  std::vector<int> ties;                        ///< reached vertices with a near tie
  GeodesicStats stats;
};

/// Bounded distances from every source vertex (one entry per source, in order).
[[nodiscard]] std::vector<SourceReach> computeGeodesicBatch(const Mesh& mesh, const std::vector<int>& sources,
                                                            const GeodesicBatchOptions& options = {});

}  // namespace nrg
