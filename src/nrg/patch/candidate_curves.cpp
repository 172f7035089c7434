// Candidate curves (Huang, Guibas & Mitra 2014, Sec. 3.1(a) and the curve part of 3.1(c)), from
// bounded exact geodesics (Xin & Wang 2009) run in parallel, one per sample.
#include "nrg/patch/candidate_curves.h"

#include "nrg/core/errors.h"
#include "nrg/geodesic/boundary_curve.h"
#include "nrg/geodesic/geodesic_batch.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>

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

struct SourceSlot {
  std::vector<CandidateCurve> curves;
  std::int64_t pairs = 0, ties = 0, tooLong = 0;
};

PathEnd boundaryEnd(const Mesh& mesh, const GeodesicPropagator& g, int v, int toward) {
  PathEnd end;
  end.angleSum = g.angleSums()[static_cast<std::size_t>(v)];
  const int h = mesh.findHalfedge(v, toward);
  end.polarAngle = g.polarAngle(h);
  end.tangent = (mesh.position(toward) - mesh.position(v)).normalized();
  return end;
}

}  // namespace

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

  const BoundaryCurveFinder boundary(mesh);
  std::vector<SourceSlot> slots(samples.size());
  GeodesicBatchOptions batch;
  batch.geodesic.maxDistance = options.maxDistance;
  batch.geodesic.tieTolerance = options.tieTolerance;
  batch.threads = options.threads;
  runGeodesicBatch(mesh, samples, batch, [&](std::size_t i, const GeodesicPropagator& g) {
    SourceSlot& slot = slots[i];
    const int si = samples[i];
    for (const int v : g.reachedVertices()) {
      const int j = sampleOf[static_cast<std::size_t>(v)];
      if (j <= static_cast<int>(i) || !(g.distance(v) < options.maxDistance)) continue;
      ++slot.pairs;
      CandidateCurve c;
      c.a = static_cast<int>(i);
      c.b = j;
      const int loop = boundary.loopOf(si);
      if (loop >= 0 && loop == boundary.loopOf(v)) {
        const auto bc = boundary.find(si, v);
        if (!bc || !(bc->length < options.maxDistance)) {
          ++slot.tooLong;
          continue;
        }
        c.boundary = true;
        c.length = bc->length;
        for (const int u : bc->vertices) c.points.push_back(SurfacePoint::atVertex(u));
        c.snapped = bc->vertices;
        const auto& bv = bc->vertices;
        c.endA = boundaryEnd(mesh, g, bv.front(), bv[1]);
        c.endB = boundaryEnd(mesh, g, bv.back(), bv[bv.size() - 2]);
      } else {
        GeodesicPath path = g.pathTo(v);  // path.tie: GeodesicPropagator::hasTie(v)
        if (path.tie) {
          ++slot.ties;
          continue;
        }
        c.length = path.length;
        c.endA = path.source;
        c.endB = path.target;
        c.snapped = snapToMeshEdges(mesh, path.points);
        c.points = std::move(path.points);
      }
      slot.curves.push_back(std::move(c));
    }
    std::sort(slot.curves.begin(), slot.curves.end(),
              [](const CandidateCurve& x, const CandidateCurve& y) { return x.b < y.b; });
  });

  CandidateCurveSet out;
  out.samples = samples;
  out.maxDistance = options.maxDistance;
  out.adjacency.resize(samples.size());
  for (SourceSlot& slot : slots) {
    out.stats.pairsInRange += slot.pairs;
    out.stats.tiesDropped += slot.ties;
    out.stats.boundaryTooLong += slot.tooLong;
    for (CandidateCurve& c : slot.curves) {
      const int id = static_cast<int>(out.curves.size());
      out.adjacency[static_cast<std::size_t>(c.a)].emplace_back(c.b, id);
      out.adjacency[static_cast<std::size_t>(c.b)].emplace_back(c.a, id);
      (c.boundary ? out.stats.boundaryCurves : out.stats.interiorCurves) += 1;
      out.curves.push_back(std::move(c));
    }
  }
  for (auto& adj : out.adjacency) std::sort(adj.begin(), adj.end());
  out.stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

}  // namespace nrg
