// Bounded pairwise geodesic distances kept across queries, over the exact window propagation
// (Chen & Han 1990; Xin & Wang 2009) and the meeting in the middle of pairwise_geodesic.cpp.
// Why the kept pairs stay complete: the cache holds every pair of X closer than B. After a query
// (Y, D ≤ B), a pair of X ∪ Y closer than D either lies in X (held, since D ≤ B) or has an end in
// Y \ X, whose run to D reached the other end.
#include "nrg/geodesic/pairwise_distance_cache.h"

#include "nrg/core/errors.h"
#include "nrg/geodesic/geodesic_batch.h"
#include "nrg/geodesic/pairwise_geodesic.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <tuple>

namespace nrg {

PairwiseDistanceCache::PairwiseDistanceCache(const Mesh& mesh, const PairwiseDistanceCacheOptions& options)
    : mesh_(mesh), options_(options) {
  if (!(options.freshFraction >= 0 && options.freshFraction <= 1)) {
    throw InvalidInputError("the pairwise distance cache's fresh fraction must lie in [0, 1]");
  }
  if (options.threads < 0) throw InvalidInputError("the thread count must be 0 (all cores) or positive");
  known_.assign(static_cast<std::size_t>(mesh.numVertices()), 0);
  near_.resize(static_cast<std::size_t>(mesh.numVertices()));
}

std::vector<VertexPairDistance> PairwiseDistanceCache::distances(const std::vector<int>& vertices, double D) {
  if (!(D > 0) || !std::isfinite(D)) {
    throw InvalidInputError("the pairwise distance bound must be positive and finite, got " + std::to_string(D));
  }
  const std::size_t nv = known_.size();
  std::vector<int> index(nv, -1);  // per mesh vertex: its index in the query
  for (std::size_t i = 0; i < vertices.size(); ++i) {
    const int v = vertices[i];
    if (v < 0 || static_cast<std::size_t>(v) >= nv) {
      throw InvalidInputError("vertex " + std::to_string(v) + " is not in [0, " + std::to_string(nv) + ")");
    }
    if (index[static_cast<std::size_t>(v)] >= 0) {
      throw InvalidInputError("vertex " + std::to_string(v) + " is listed twice");
    }
    index[static_cast<std::size_t>(v)] = static_cast<int>(i);
  }
  ++stats_.queries;
  std::vector<int> fresh;
  for (const int v : vertices)
    if (!known_[static_cast<std::size_t>(v)]) fresh.push_back(v);
  const bool reusable = !knownList_.empty() && D <= bound_;
  if (!reusable || static_cast<double>(fresh.size()) > options_.freshFraction * static_cast<double>(vertices.size())) {
    // Met in the middle; the cache then knows this query alone.
    for (const int v : knownList_) {
      known_[static_cast<std::size_t>(v)] = 0;
      near_[static_cast<std::size_t>(v)].clear();
    }
    knownList_ = vertices;
    for (const int v : vertices) known_[static_cast<std::size_t>(v)] = 1;
    bound_ = D;
    ++stats_.metQueries;
    PairwiseGeodesicOptions po;
    po.maxDistance = D;
    po.threads = options_.threads;
    for (const VertexPairGeodesic& p : computePairwiseGeodesics(mesh_, vertices, po).pairs) {
      const int a = vertices[static_cast<std::size_t>(p.a)], b = vertices[static_cast<std::size_t>(p.b)];
      near_[static_cast<std::size_t>(a)].emplace_back(b, p.path.length);
      near_[static_cast<std::size_t>(b)].emplace_back(a, p.path.length);
    }
  } else if (!fresh.empty()) {
    // Each new vertex runs alone to D and finds its pairs among the known and the new ones; a pair
    // of two new vertices is taken from the run of its smaller vertex id.
    std::vector<char> isFresh(nv, 0);
    for (const int v : fresh) isFresh[static_cast<std::size_t>(v)] = 1;
    std::vector<std::vector<std::pair<int, double>>> found(fresh.size());
    GeodesicBatchOptions bo;
    bo.geodesic.maxDistance = D;
    bo.threads = options_.threads;
    runGeodesicBatch(mesh_, fresh, bo, [&](std::size_t i, const GeodesicPropagator& g) {
      const int v = fresh[i];
      for (const int w : g.reachedVertices()) {
        const auto wi = static_cast<std::size_t>(w);
        if (w == v || !(known_[wi] || (isFresh[wi] && w > v))) continue;
        const double d = g.distance(w);
        if (d < D) found[i].emplace_back(w, d);
      }
    });
    for (std::size_t i = 0; i < fresh.size(); ++i) {
      const int v = fresh[i];
      for (const auto& [w, d] : found[i]) {
        near_[static_cast<std::size_t>(v)].emplace_back(w, d);
        near_[static_cast<std::size_t>(w)].emplace_back(v, d);
      }
    }
    for (const int v : fresh) {
      known_[static_cast<std::size_t>(v)] = 1;
      knownList_.push_back(v);
    }
    bound_ = D;
    stats_.singleRuns += static_cast<std::int64_t>(fresh.size());
    stats_.reusedVertices += static_cast<std::int64_t>(vertices.size() - fresh.size());
  } else {
    bound_ = D;
    stats_.reusedVertices += static_cast<std::int64_t>(vertices.size());
  }
  std::vector<VertexPairDistance> out;
  for (std::size_t i = 0; i < vertices.size(); ++i) {
    for (const auto& [w, d] : near_[static_cast<std::size_t>(vertices[i])]) {
      const int j = index[static_cast<std::size_t>(w)];
      if (j > static_cast<int>(i) && d < D) out.push_back({static_cast<int>(i), j, d});
    }
  }
  std::sort(out.begin(), out.end(), [](const VertexPairDistance& x, const VertexPairDistance& y) {
    return std::tie(x.a, x.b) < std::tie(y.a, y.b);
  });
  return out;
}

}  // namespace nrg
