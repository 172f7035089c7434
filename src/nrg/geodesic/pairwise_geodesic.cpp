// All-pairs bounded shortest geodesics by meeting in the middle, over the exact window propagation
// of exact_geodesic.cpp (Chen & Han 1990; Xin & Wang 2009; Mitchell, Mount & Papadimitriou 1987).
// Why half the bound suffices: the midpoint m of a shortest path of length d < D lies in a face F
// (or on its boundary). The path enters F from each end's side through a window on an edge of F,
// or through a corner of F, at a point within d/2 of that end; a bounded run keeps every window
// whose nearest point is within its bound, and every vertex within it. So both runs hold F's
// distance fields along the path, and d is the least d_a + d_b over the straight segments inside F
// between a source of one run (an unfolded window source or a corner) and one of the other.
// Propagation cost grows faster than the area covered: half the radius costs well under a quarter.
#include "nrg/geodesic/pairwise_geodesic.h"

#include "nrg/core/errors.h"
#include "nrg/core/parallel_for.h"
#include "nrg/geodesic/geodesic_batch.h"

#include <tbb/enumerable_thread_specific.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <numeric>
#include <optional>
#include <string>
#include <tuple>

namespace nrg {

namespace {

/// The pairs from one run to D per vertex, each pair found from its first end (the fallback when
/// the runs to D/2 would not fit the memory budget).
PairwiseGeodesicResult fullRuns(const Mesh& mesh, const std::vector<int>& vertices,
                                const PairwiseGeodesicOptions& options, PairwiseGeodesicResult out) {
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<int> index(static_cast<std::size_t>(mesh.numVertices()), -1);
  for (std::size_t i = 0; i < vertices.size(); ++i) index[static_cast<std::size_t>(vertices[i])] = static_cast<int>(i);
  std::vector<std::vector<VertexPairGeodesic>> found(vertices.size());
  std::atomic<std::int64_t> windows{0};
  GeodesicBatchOptions batch;
  batch.geodesic.maxDistance = options.maxDistance;
  batch.geodesic.tieTolerance = options.tieTolerance;
  batch.geodesic.tieSeparation = options.tieSeparation;
  batch.threads = options.threads;
  runGeodesicBatch(mesh, vertices, batch, [&](std::size_t i, const GeodesicPropagator& g) {
    windows += g.stats().windowsCreated;
    for (const int v : g.reachedVertices()) {
      const int j = index[static_cast<std::size_t>(v)];
      if (j <= static_cast<int>(i) || !(g.distance(v) < options.maxDistance)) continue;
      found[i].push_back({static_cast<int>(i), j, g.pathTo(v)});
    }
  });
  out.pairs.clear();
  for (auto& f : found) {
    for (auto& p : f) out.pairs.push_back(std::move(p));
  }
  std::sort(out.pairs.begin(), out.pairs.end(), [](const VertexPairGeodesic& x, const VertexPairGeodesic& y) {
    return std::tie(x.a, x.b) < std::tie(y.a, y.b);
  });
  out.stats.fullRuns = true;
  out.stats.peakTreeBytes = 0;
  out.stats.propagations = static_cast<std::int64_t>(vertices.size());
  out.stats.windows = windows;
  out.stats.propagationSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace

PairwiseGeodesicResult computePairwiseGeodesics(const Mesh& mesh, const std::vector<int>& vertices,
                                                const PairwiseGeodesicOptions& options) {
  const double D = options.maxDistance;
  if (!(D > 0) || !std::isfinite(D)) {
    throw InvalidInputError("the pairwise geodesic bound must be positive and finite, got " + std::to_string(D));
  }
  if (options.threads < 0) throw InvalidInputError("the thread count must be 0 (all cores) or positive");
  std::vector<char> seen(static_cast<std::size_t>(mesh.numVertices()), 0);
  for (const int v : vertices) {
    if (v < 0 || v >= mesh.numVertices()) {
      throw InvalidInputError("vertex " + std::to_string(v) + " is not in [0, " + std::to_string(mesh.numVertices()) +
                              ")");
    }
    if (seen[static_cast<std::size_t>(v)]) throw InvalidInputError("vertex " + std::to_string(v) + " is listed twice");
    seen[static_cast<std::size_t>(v)] = 1;
  }
  PairwiseGeodesicResult out;
  const std::size_t n = vertices.size();
  const auto t0 = std::chrono::steady_clock::now();

  // Pairs closer than D in space, from a sweep along x.
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(), [&](std::size_t i, std::size_t j) {
    const double xi = mesh.position(vertices[i]).x(), xj = mesh.position(vertices[j]).x();
    return xi < xj || (xi == xj && i < j);
  });
  std::vector<std::size_t> rank(n);
  for (std::size_t k = 0; k < n; ++k) rank[order[k]] = k;
  std::vector<std::pair<int, int>> pairs;
  const double near = D * (1 + 1e-9);
  for (std::size_t k = 0; k < n; ++k) {
    const Eigen::Vector3d p = mesh.position(vertices[order[k]]);
    for (std::size_t m = k + 1; m < n; ++m) {
      const Eigen::Vector3d q = mesh.position(vertices[order[m]]);
      // In space the pair must be closer than D too, up to rounding (a straight path on a flat part
      // has its geodesic and Euclidean lengths equal).
      if (q.x() - p.x() >= near) break;
      if ((q - p).norm() < near) {
        pairs.emplace_back(static_cast<int>(std::min(order[k], order[m])),
                           static_cast<int>(std::max(order[k], order[m])));
      }
    }
  }
  std::sort(pairs.begin(), pairs.end());
  out.stats.pairsMet = static_cast<std::int64_t>(pairs.size());

  // In blocks along x: run the block's vertices (to D/2), meet the pairs whose later end is in the
  // block, and free the runs whose pairs have all met. Only a slab of runs about D wide is kept.
  constexpr std::size_t kBlock = 128;
  const std::size_t blocks = (n + kBlock - 1) / kBlock;
  std::vector<std::vector<std::size_t>> pairsOfBlock(blocks);
  std::vector<std::size_t> lastBlock(n, 0);  // per vertex: the block of its last meeting
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    const auto i = static_cast<std::size_t>(pairs[k].first), j = static_cast<std::size_t>(pairs[k].second);
    const std::size_t blk = std::max(rank[i], rank[j]) / kBlock;
    pairsOfBlock[blk].push_back(k);
    lastBlock[i] = std::max(lastBlock[i], blk);
    lastBlock[j] = std::max(lastBlock[j], blk);
  }
  std::vector<GeodesicPropagator::Tree> trees(n);
  std::vector<std::optional<GeodesicPath>> paths(pairs.size());
  tbb::enumerable_thread_specific<std::optional<GeodesicPropagator>> workers;
  const GeodesicPropagator context(mesh);  // per-mesh data only: meet() is const and thread-safe
  ExactGeodesicOptions runOptions;
  runOptions.maxDistance = 0.5 * D * (1 + 1e-9);
  runOptions.tieTolerance = options.tieTolerance;
  runOptions.tieSeparation = options.tieSeparation;
  ExactGeodesicOptions meetOptions = runOptions;
  meetOptions.maxDistance = D;
  std::atomic<std::int64_t> windows{0};
  std::int64_t liveBytes = 0;
  double runSeconds = 0;
  for (std::size_t blk = 0; blk < blocks; ++blk) {
    const std::size_t k0 = blk * kBlock, k1 = std::min(n, k0 + kBlock);
    const auto tr = std::chrono::steady_clock::now();
    detail::parallelFor(k1 - k0, options.threads, [&](std::size_t q) {
      auto& g = workers.local();
      if (!g) g.emplace(mesh);
      const std::size_t i = order[k0 + q];
      g->propagate(vertices[i], runOptions);
      windows += g->stats().windowsCreated;
      trees[i] = g->snapshot();
    });
    runSeconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - tr).count();
    for (std::size_t k = k0; k < k1; ++k) liveBytes += static_cast<std::int64_t>(trees[order[k]].bytes());
    out.stats.peakTreeBytes = std::max(out.stats.peakTreeBytes, liveBytes);
    if (options.memoryBudget > 0) {
      // Over the budget now, or by the estimate after the first block: the most runs alive at once
      // are those of a slab D wide in x, plus a block either side.
      double expected = static_cast<double>(liveBytes);
      if (blk == 0) {
        std::size_t slab = 0;
        for (std::size_t lo = 0, hi = 0; lo < n; ++lo) {
          while (hi < n && mesh.position(vertices[order[hi]]).x() - mesh.position(vertices[order[lo]]).x() < D) ++hi;
          slab = std::max(slab, hi - lo);
        }
        expected *= static_cast<double>(std::min(n, slab + 2 * kBlock)) / static_cast<double>(k1 - k0);
      }
      if (expected > static_cast<double>(options.memoryBudget)) {
        trees.clear();
        return fullRuns(mesh, vertices, options, std::move(out));
      }
    }
    const auto& mine = pairsOfBlock[blk];
    detail::parallelFor(mine.size(), options.threads, [&](std::size_t q) {
      const std::size_t k = mine[q];
      paths[k] = context.meet(trees[static_cast<std::size_t>(pairs[k].first)],
                              trees[static_cast<std::size_t>(pairs[k].second)], meetOptions);
    });
    for (std::size_t k = 0; k < k1; ++k) {
      const std::size_t i = order[k];
      if (trees[i].source() >= 0 && lastBlock[i] <= blk) {
        liveBytes -= static_cast<std::int64_t>(trees[i].bytes());
        trees[i] = GeodesicPropagator::Tree{};
      }
    }
  }
  out.stats.propagations = static_cast<std::int64_t>(n);
  out.stats.windows = windows;
  out.stats.propagationSeconds = runSeconds;
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    if (!paths[k]) continue;
    out.pairs.push_back({pairs[k].first, pairs[k].second, std::move(*paths[k])});
  }
  out.stats.meetingSeconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() - out.stats.propagationSeconds;
  return out;
}

}  // namespace nrg
