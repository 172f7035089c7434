// Parallel batches of exact bounded geodesics over TBB: one GeodesicPropagator per thread.
#include "nrg/geodesic/geodesic_batch.h"

#include "nrg/core/errors.h"

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <optional>
#include <string>

namespace nrg {

void runGeodesicBatch(const Mesh& mesh, const std::vector<int>& sources, const GeodesicBatchOptions& options,
                      const std::function<void(std::size_t, const GeodesicPropagator&)>& visit,
                      const std::function<void(std::size_t, ExactGeodesicOptions&)>& adjust) {
  for (const int s : sources) {
    if (s < 0 || s >= mesh.numVertices()) {
      throw InvalidInputError("source vertex " + std::to_string(s) + " is not in [0, " +
                              std::to_string(mesh.numVertices()) + ")");
    }
  }
  if (options.threads < 0) throw InvalidInputError("the thread count must be 0 (all cores) or positive");
  tbb::enumerable_thread_specific<std::optional<GeodesicPropagator>> local;
  auto body = [&] {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, sources.size(), 1),
                      [&](const tbb::blocked_range<std::size_t>& r) {
                        auto& slot = local.local();
                        if (!slot) slot.emplace(mesh);
                        for (std::size_t i = r.begin(); i != r.end(); ++i) {
                          if (adjust) {
                            ExactGeodesicOptions o = options.geodesic;
                            adjust(i, o);
                            slot->propagate(sources[i], o);
                          } else {
                            slot->propagate(sources[i], options.geodesic);
                          }
                          visit(i, *slot);
                        }
                      });
  };
  if (options.threads > 0) {
    tbb::task_arena arena(options.threads);
    arena.execute(body);
  } else {
    body();
  }
}

std::vector<SourceReach> computeGeodesicBatch(const Mesh& mesh, const std::vector<int>& sources,
                                              const GeodesicBatchOptions& options) {
  std::vector<SourceReach> out(sources.size());
  runGeodesicBatch(mesh, sources, options, [&](std::size_t i, const GeodesicPropagator& g) {
    SourceReach& r = out[i];
    r.source = sources[i];
    for (const int v : g.reachedVertices()) {
      r.reached.emplace_back(v, g.distance(v));
      if (g.hasTie(v)) r.ties.push_back(v);
    }
    r.stats = g.stats();
  });
  return out;
}

}  // namespace nrg
