// Candidate curves (Huang, Guibas & Mitra 2014, Sec. 3.1(a) and the curve part of 3.1(c)), from
// bounded exact geodesics (Xin & Wang 2009) run in parallel: by default every pool vertex
// propagates to d_max/2 and the pairs meet in the middle (pairwise_geodesic.h); otherwise one
// propagation to d_max per sample not propagated in an earlier call on the same cache.
#include "nrg/patch/candidate_curves.h"

#include "nrg/core/errors.h"
#include "nrg/geodesic/boundary_curve.h"
#include "nrg/geodesic/geodesic_batch.h"
#include "nrg/geodesic/pairwise_geodesic.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <optional>
#include <string>
#include <tuple>
#include <utility>

namespace nrg {

std::vector<int> snapToMeshEdges(const Mesh& mesh, const std::vector<SurfacePoint>& points) {
  std::vector<int> out;
  out.reserve(points.size());
  for (const SurfacePoint& p : points) {
    int v = -1;
    switch (p.kind) {
      case SurfacePoint::Kind::Vertex: v = p.element; break;
      case SurfacePoint::Kind::Edge: {
        const auto [first, second] = mesh.edgeVertices(p.element);
        v = p.t < 0.5 ? first : p.t > 0.5 ? second : std::min(first, second);
        break;
      }
      case SurfacePoint::Kind::Face:
        throw InvalidInputError("a curve to snap onto mesh edges has a point inside a face");
    }
    if (out.empty() || out.back() != v) out.push_back(v);
  }
  return out;
}

namespace {

PathEnd boundaryEnd(const Mesh& mesh, const GeodesicPropagator& g, int v, int toward) {
  PathEnd end;
  end.angleSum = g.angleSums()[static_cast<std::size_t>(v)];
  const int h = mesh.findHalfedge(v, toward);
  end.polarAngle = g.polarAngle(h);
  end.tangent = (mesh.position(toward) - mesh.position(v)).normalized();
  return end;
}

/// The curve from b to a.
CandidateCurve reversed(const CandidateCurve& c) {
  CandidateCurve r = c;
  std::swap(r.a, r.b);
  std::swap(r.endA, r.endB);
  std::reverse(r.points.begin(), r.points.end());
  std::reverse(r.snapped.begin(), r.snapped.end());
  return r;
}

}  // namespace

CandidateCurveCache::CandidateCurveCache(int numVertices, const std::vector<int>& pool)
    : inPool(static_cast<std::size_t>(numVertices), 0),
      propagated(static_cast<std::size_t>(numVertices), 0),
      records(static_cast<std::size_t>(numVertices)) {
  for (const int v : pool) {
    if (v < 0 || v >= numVertices)
      throw InvalidInputError("curve cache: pool vertex " + std::to_string(v) + " is not in the mesh");
    inPool[static_cast<std::size_t>(v)] = 1;
  }
}

std::size_t CandidateCurveCache::size() const {
  std::size_t n = 0;
  for (const auto& r : records) n += r.size();
  return n;
}

CandidateCurveSet computeCandidateCurves(const Mesh& mesh, const std::vector<int>& samples,
                                         const CandidateCurveOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  if (!(options.maxDistance > 0) || !std::isfinite(options.maxDistance)) {
    throw InvalidInputError("the candidate curve length bound d_max must be positive and finite");
  }
  const int nv = mesh.numVertices();
  std::vector<int> sampleOf(static_cast<std::size_t>(nv), -1);
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const int v = samples[i];
    if (v < 0 || v >= nv) {
      throw InvalidInputError("sample vertex " + std::to_string(v) + " is not in [0, " + std::to_string(nv) + ")");
    }
    if (sampleOf[static_cast<std::size_t>(v)] >= 0) {
      throw InvalidInputError("vertex " + std::to_string(v) + " is listed twice as a sample");
    }
    sampleOf[static_cast<std::size_t>(v)] = static_cast<int>(i);
  }
  std::optional<CandidateCurveCache> local;
  if (!options.cache) local.emplace(nv, samples);
  CandidateCurveCache& cache = options.cache ? *options.cache : *local;
  if (cache.maxDistance == 0) {
    cache.maxDistance = options.maxDistance;
    cache.tieTolerance = options.tieTolerance;
  }
  if (cache.inPool.size() != static_cast<std::size_t>(nv) || cache.maxDistance != options.maxDistance ||
      cache.tieTolerance != options.tieTolerance) {
    throw InvalidInputError("the curve cache was filled for another mesh, d_max or tie tolerance");
  }
  for (const int v : samples) {
    if (!cache.inPool[static_cast<std::size_t>(v)])
      throw InvalidInputError("sample vertex " + std::to_string(v) + " is not in the curve cache's pool");
  }

  const BoundaryCurveFinder boundary(mesh);
  // The record of the pair (si, v) within d_max; `path` gives their shortest geodesic, from si,
  // and `angles` a propagator for the angles at a boundary curve's ends (asked for only then).
  auto recordFor = [&](auto&& angles, int si, int v, auto&& path) {
    CandidateCurveRecord rec;
    CandidateCurve& c = rec.curve;
    c.a = si;
    c.b = v;
    const int loop = boundary.loopOf(si);
    if (loop >= 0 && loop == boundary.loopOf(v)) {
      const auto bc = boundary.find(si, v);
      if (!bc || !(bc->length < options.maxDistance)) {
        rec.kind = CandidateCurveRecord::Kind::TooLong;
        return rec;
      }
      c.boundary = true;
      c.length = bc->length;
      for (const int u : bc->vertices) c.points.push_back(SurfacePoint::atVertex(u));
      c.snapped = bc->vertices;
      const auto& bv = bc->vertices;
      const GeodesicPropagator& g = angles();
      c.endA = boundaryEnd(mesh, g, bv.front(), bv[1]);
      c.endB = boundaryEnd(mesh, g, bv.back(), bv[bv.size() - 2]);
      return rec;
    }
    GeodesicPath p = path();
    if (p.tie) {
      rec.kind = CandidateCurveRecord::Kind::Tie;
      return rec;
    }
    c.length = p.length;
    c.endA = p.source;
    c.endB = p.target;
    c.snapped = snapToMeshEdges(mesh, p.points);
    c.points = std::move(p.points);
    return rec;
  };

  std::size_t propagations = 0;
  std::int64_t windows = 0, peakRunBytes = 0;
  bool fullRuns = false;
  if (options.meetInTheMiddle) {
    // Every pool vertex never propagated meets every other one; pairs with an end propagated
    // before are held by that end already.
    std::vector<int> fresh;
    for (int v = 0; v < nv; ++v) {
      if (cache.inPool[static_cast<std::size_t>(v)] && !cache.propagated[static_cast<std::size_t>(v)]) {
        fresh.push_back(v);
      }
    }
    PairwiseGeodesicOptions po;
    po.maxDistance = options.maxDistance;
    po.tieTolerance = options.tieTolerance;
    po.threads = options.threads;
    PairwiseGeodesicResult met = computePairwiseGeodesics(mesh, fresh, po);
    // Built at the first boundary curve (a closed mesh needs none).
    std::optional<GeodesicPropagator> angles;
    auto anglesOnce = [&]() -> const GeodesicPropagator& {
      if (!angles) angles.emplace(mesh);
      return *angles;
    };
    for (VertexPairGeodesic& pair : met.pairs) {
      const int si = fresh[static_cast<std::size_t>(pair.a)], v = fresh[static_cast<std::size_t>(pair.b)];
      cache.records[static_cast<std::size_t>(si)].emplace_back(
          v, recordFor(anglesOnce, si, v, [&] { return std::move(pair.path); }));
    }
    for (const int v : fresh) cache.propagated[static_cast<std::size_t>(v)] = 1;
    propagations = fresh.size();
    windows = met.stats.windows;
    peakRunBytes = met.stats.peakTreeBytes;
    fullRuns = met.stats.fullRuns;
  } else {
    // Sources: the samples never propagated, in sample order. Source k records each pool vertex
    // in range unless that vertex was propagated before (its record holds the pair) or is source
    // k' < k.
    std::vector<int> sources;
    std::vector<int> sourceOf(static_cast<std::size_t>(nv), -1);
    for (const int v : samples) {
      if (cache.propagated[static_cast<std::size_t>(v)]) continue;
      sourceOf[static_cast<std::size_t>(v)] = static_cast<int>(sources.size());
      sources.push_back(v);
    }
    std::vector<std::vector<std::pair<int, CandidateCurveRecord>>> found(sources.size());
    std::vector<std::int64_t> windowsOf(sources.size(), 0);
    GeodesicBatchOptions batch;
    batch.geodesic.maxDistance = options.maxDistance;
    batch.geodesic.tieTolerance = options.tieTolerance;
    batch.threads = options.threads;
    runGeodesicBatch(mesh, sources, batch, [&](std::size_t k, const GeodesicPropagator& g) {
      const int si = sources[k];
      windowsOf[k] = g.stats().windowsCreated;
      for (const int v : g.reachedVertices()) {
        const auto uv = static_cast<std::size_t>(v);
        if (v == si || !cache.inPool[uv] || cache.propagated[uv] ||
            (sourceOf[uv] >= 0 && sourceOf[uv] < static_cast<int>(k)) || !(g.distance(v) < options.maxDistance)) {
          continue;
        }
        found[k].emplace_back(v, recordFor([&]() -> const GeodesicPropagator& { return g; }, si, v,
                                           [&] { return g.pathTo(v); }));  // tie: hasTie(v)
      }
    });
    for (std::size_t k = 0; k < sources.size(); ++k) {
      cache.records[static_cast<std::size_t>(sources[k])] = std::move(found[k]);
      cache.propagated[static_cast<std::size_t>(sources[k])] = 1;
    }
    propagations = sources.size();
    for (const std::int64_t w : windowsOf) windows += w;
  }

  // The pairs of this call's samples, each held by one of its ends, oriented from the smaller
  // sample index.
  CandidateCurveSet out;
  out.samples = samples;
  out.maxDistance = options.maxDistance;
  out.adjacency.resize(samples.size());
  out.stats.propagations = static_cast<std::int64_t>(propagations);
  out.stats.windows = windows;
  out.stats.peakRunBytes = peakRunBytes;
  out.stats.fullRuns = fullRuns;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    for (const auto& [v, rec] : cache.records[static_cast<std::size_t>(samples[i])]) {
      const int j = sampleOf[static_cast<std::size_t>(v)];
      if (j < 0) continue;  // a pool vertex that is not a sample of this call
      ++out.stats.pairsInRange;
      if (rec.kind == CandidateCurveRecord::Kind::Tie) {
        ++out.stats.tiesDropped;
        continue;
      }
      if (rec.kind == CandidateCurveRecord::Kind::TooLong) {
        ++out.stats.boundaryTooLong;
        continue;
      }
      const bool flip = j < static_cast<int>(i);
      CandidateCurve c = flip ? reversed(rec.curve) : rec.curve;
      c.a = std::min(static_cast<int>(i), j);
      c.b = std::max(static_cast<int>(i), j);
      (c.boundary ? out.stats.boundaryCurves : out.stats.interiorCurves) += 1;
      out.curves.push_back(std::move(c));
    }
  }
  std::sort(out.curves.begin(), out.curves.end(),
            [](const CandidateCurve& x, const CandidateCurve& y) { return std::tie(x.a, x.b) < std::tie(y.a, y.b); });
  for (std::size_t id = 0; id < out.curves.size(); ++id) {
    const CandidateCurve& c = out.curves[id];
    out.adjacency[static_cast<std::size_t>(c.a)].emplace_back(c.b, static_cast<int>(id));
    out.adjacency[static_cast<std::size_t>(c.b)].emplace_back(c.a, static_cast<int>(id));
  }
  for (auto& adj : out.adjacency) std::sort(adj.begin(), adj.end());
  out.stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

}  // namespace nrg
