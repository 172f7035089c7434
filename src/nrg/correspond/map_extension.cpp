// Extension of a sparse correspondence by least-squares geodesic multilateration: a point is placed
// on the target where its geodesic distances to matched landmarks agree with those on the source
// (the distance-preservation principle of isometric matching, Bronstein, Bronstein & Kimmel,
// "Generalized multidimensional scaling", PNAS 2006; here one point at a time, over target
// vertices), continued outwards from the matched structure of Huang, Guibas & Mitra 2014, Sec. 4.2.
#include "nrg/correspond/map_extension.h"

#include "nrg/core/errors.h"
#include "nrg/correspond/sparse_field.h"
#include "nrg/geodesic/geodesic_batch.h"
#include "nrg/mesh/edge_graph_distance.h"

#include <Eigen/Dense>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>

namespace nrg {
namespace {

/// The least squares of Σ_i (d_i(b) − g_i)² over the barycentric coordinates b of a face, where
/// d_i(b) = Σ_k b_k D[i][k] interpolates landmark i's distances at the face's corners: the
/// unconstrained optimum when it lies in the face, otherwise the best point on the face's sides
/// (the cost is convex).
struct FaceFit {
  double cost = std::numeric_limits<double>::infinity();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
};

FaceFit fitInFace(const std::vector<std::array<double, 3>>& D, const std::vector<double>& g) {
  const auto costAt = [&](const Eigen::Vector3d& b) {
    double c = 0;
    for (std::size_t i = 0; i < D.size(); ++i) {
      const double r = b[0] * D[i][0] + b[1] * D[i][1] + b[2] * D[i][2] - g[i];
      c += r * r;
    }
    return c;
  };
  // b = (1 − u − v, u, v): residual r_i = r0_i + u e1_i + v e2_i.
  Eigen::Matrix2d A = Eigen::Matrix2d::Zero();
  Eigen::Vector2d rhs = Eigen::Vector2d::Zero();
  for (std::size_t i = 0; i < D.size(); ++i) {
    const Eigen::Vector2d e(D[i][1] - D[i][0], D[i][2] - D[i][0]);
    A += e * e.transpose();
    rhs -= e * (D[i][0] - g[i]);
  }
  FaceFit best;
  if (std::abs(A.determinant()) > 1e-12 * (A.squaredNorm() + 1e-300)) {
    const Eigen::Vector2d uv = A.ldlt().solve(rhs);
    if (uv.allFinite() && uv[0] >= 0 && uv[1] >= 0 && uv[0] + uv[1] <= 1) {
      best.b = Eigen::Vector3d(1 - uv[0] - uv[1], uv[0], uv[1]);
      best.cost = costAt(best.b);
      return best;
    }
  }
  for (int p = 0; p < 3; ++p) {  // the side from corner p to corner q
    const int q = (p + 1) % 3;
    double num = 0, den = 0;
    for (std::size_t i = 0; i < D.size(); ++i) {
      const double e = D[i][static_cast<std::size_t>(q)] - D[i][static_cast<std::size_t>(p)];
      num -= e * (D[i][static_cast<std::size_t>(p)] - g[i]);
      den += e * e;
    }
    const double t = den > 0 ? std::clamp(num / den, 0.0, 1.0) : 0.0;
    Eigen::Vector3d b = Eigen::Vector3d::Zero();
    b[p] = 1 - t;
    b[q] = t;
    const double c = costAt(b);
    if (c < best.cost) {
      best.cost = c;
      best.b = b;
    }
  }
  return best;
}

}  // namespace

MapExtensionStats extendMap(const Mesh& S, const Mesh& T, const std::vector<std::pair<int, int>>& landmarks,
                            double spacing, double scale, std::vector<MappedPoint>& map, const MapExtensionOptions& o) {
  const auto start = std::chrono::steady_clock::now();
  if (map.size() != static_cast<std::size_t>(S.numVertices())) {
    throw InvalidInputError("map extension: the map has " + std::to_string(map.size()) + " entries for " +
                            std::to_string(S.numVertices()) + " source vertices");
  }
  if (!(spacing > 0) || !std::isfinite(spacing) || !(scale > 0) || !std::isfinite(scale) || !(o.radius > 0) ||
      !std::isfinite(o.radius) || !(o.fallbackRadius >= 0) || !std::isfinite(o.fallbackRadius) || o.minLandmarks < 3 ||
      o.landmarks < o.minLandmarks || !(o.tolerance >= 0) || !std::isfinite(o.tolerance) ||
      !(o.relativeTolerance >= 0) || !std::isfinite(o.relativeTolerance)) {
    throw InvalidInputError(
        "map extension: need a finite spacing > 0 and scale > 0, a finite radius > 0 and fallback radius ≥ 0, "
        "3 ≤ minLandmarks ≤ landmarks and finite tolerances ≥ 0");
  }
  for (const auto& [s, t] : landmarks) {
    if (s < 0 || s >= S.numVertices() || t < 0 || t >= T.numVertices()) {
      throw InvalidInputError("map extension: landmark (" + std::to_string(s) + ", " + std::to_string(t) +
                              ") has a vertex outside its mesh");
    }
  }
  MapExtensionStats stats;
  std::vector<char> covered(map.size(), 0);
  std::vector<char> pending(map.size(), 0);  // to place
  const auto done = [&] {
    for (std::size_t v = 0; v < map.size(); ++v) stats.unreached += pending[v] && !covered[v] ? 1 : 0;
    stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return stats;
  };

  // One target per landmark source vertex; a source given two is ambiguous and dropped.
  std::map<int, int> targetOf;
  std::vector<int> ambiguous;
  for (const auto& [s, t] : landmarks) {
    const auto [it, inserted] = targetOf.emplace(s, t);
    if (!inserted && it->second != t) ambiguous.push_back(s);
  }
  for (const int s : ambiguous) targetOf.erase(s);

  bool anyPending = false;
  for (std::size_t v = 0; v < map.size(); ++v) {
    covered[v] = map[v].covered ? 1 : 0;
    pending[v] = (covered[v] ? o.placeCovered : o.placeUncovered) ? 1 : 0;
    anyPending = anyPending || pending[v];
  }
  if (!anyPending || targetOf.size() < static_cast<std::size_t>(o.minLandmarks)) return done();

  // Target vertices on the boundary or next to it: where a source part the target lacks ends up.
  std::vector<char> nearBoundary(static_cast<std::size_t>(T.numVertices()), 0);
  for (int v = 0; v < T.numVertices(); ++v) {
    if (!T.isBoundaryVertex(v)) continue;
    nearBoundary[static_cast<std::size_t>(v)] = 1;
    T.forEachOutgoing(v, [&](int h) { nearBoundary[static_cast<std::size_t>(T.head(h))] = 1; });
  }
  std::vector<int> best(map.size(), -1);  // per source vertex: its best target vertex (or its structure's)
  for (std::size_t v = 0; v < map.size(); ++v) {
    if (covered[v]) best[v] = map[v].vertex;
  }
  const std::vector<double> fromCovered = edgeGraphDistances(S, covered);
  GeodesicBatchOptions go;
  go.threads = o.threads;

  // The first pass places what the landmarks within the radius reach, the second (with the
  // fallback radius) what the first left unreached.
  std::vector<char> used(targetOf.size(), 0);
  const double radii[2] = {o.radius * spacing, std::max(o.radius, o.fallbackRadius) * spacing};
  for (int pass = 0; pass < 2; ++pass) {
    const double radius = radii[pass];
    if (pass == 1 && !(radius > radii[0])) break;
    // Only landmarks near pending vertices place any (edge-graph distances bound geodesic ones
    // from above, and exceed them by far less than half on usable meshes).
    const std::vector<double> fromPending = edgeGraphDistances(S, pending);
    std::vector<int> srcS, srcT;
    std::size_t li = 0;
    for (const auto& [s, t] : targetOf) {
      if (fromPending[static_cast<std::size_t>(s)] <= 1.5 * radius) {
        srcS.push_back(s);
        srcT.push_back(t);
        used[li] = 1;
      }
      ++li;
    }
    if (srcS.size() < static_cast<std::size_t>(o.minLandmarks)) break;

    // Per pending source vertex, its nearest landmarks within the radius.
    const std::size_t nl = srcS.size();
    std::vector<SparseField> fieldS(nl);
    go.geodesic.maxDistance = radius;
    runGeodesicBatch(S, srcS, go, [&](std::size_t i, const GeodesicPropagator& g) {
      for (const int w : g.reachedVertices()) {
        if (pending[static_cast<std::size_t>(w)]) fieldS[i].emplace_back(w, g.distance(w));
      }
    });
    std::vector<std::vector<std::pair<double, int>>> near(map.size());  // (g_S, landmark), nearest first
    for (std::size_t i = 0; i < nl; ++i) {
      for (const auto& [w, d] : fieldS[i]) near[static_cast<std::size_t>(w)].emplace_back(d, static_cast<int>(i));
    }
    fieldS.clear();
    std::vector<double> reach(nl, 0.0);  // per landmark: the farthest vertex it places
    for (auto& n : near) {
      const std::size_t k = std::min(n.size(), static_cast<std::size_t>(o.landmarks));
      std::partial_sort(n.begin(), n.begin() + static_cast<std::ptrdiff_t>(k), n.end());
      n.resize(k);
      for (const auto& [d, i] : n) reach[static_cast<std::size_t>(i)] = std::max(reach[static_cast<std::size_t>(i)], d);
    }
    // Each landmark's target field runs far enough to tell a placement that fails the residual
    // test from one that passes; farther, a distance counts as the bound.
    const auto boundOf = [&](std::size_t i) {
      return scale * (reach[i] * (1 + o.relativeTolerance) + (o.tolerance + 1) * spacing);
    };
    std::vector<std::size_t> placing;  // the landmarks that place any vertex
    std::vector<int> placingT;
    for (std::size_t i = 0; i < nl; ++i) {
      if (reach[i] > 0) {
        placing.push_back(i);
        placingT.push_back(srcT[i]);
      }
    }
    std::vector<SparseField> fieldT(nl);
    runGeodesicBatch(
        T, placingT, go,
        [&](std::size_t j, const GeodesicPropagator& g) {
          auto& f = fieldT[placing[j]];
          for (const int w : g.reachedVertices()) f.emplace_back(w, g.distance(w));
          std::sort(f.begin(), f.end());
        },
        [&](std::size_t j, ExactGeodesicOptions& eo) { eo.maxDistance = boundOf(placing[j]); });

    // Placement order: outwards from the covered vertices (then the rest, by nearest landmark).
    std::vector<int> order;
    for (int v = 0; v < S.numVertices(); ++v) {
      if (pending[static_cast<std::size_t>(v)]) order.push_back(v);
    }
    std::vector<double> nearest(map.size(), std::numeric_limits<double>::infinity());
    for (std::size_t v = 0; v < map.size(); ++v) {
      if (!near[v].empty()) nearest[v] = near[v].front().first;
    }
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
      const auto ia = static_cast<std::size_t>(a), ib = static_cast<std::size_t>(b);
      if (fromCovered[ia] != fromCovered[ib]) return fromCovered[ia] < fromCovered[ib];
      return nearest[ia] < nearest[ib];
    });
    std::vector<std::array<double, 3>> faceDistances;  // per landmark: its distances at a face's corners
    std::vector<double> targets;                       // per landmark: the target distance to keep
    for (const int x : order) {
      const auto& n = near[static_cast<std::size_t>(x)];
      if (n.size() < static_cast<std::size_t>(o.minLandmarks)) continue;  // pending still
      const std::size_t k = n.size();
      faceDistances.resize(k);
      targets.resize(k);
      double meanDistance = 0;
      for (std::size_t j = 0; j < k; ++j) {
        meanDistance += n[j].first;
        targets[j] = scale * n[j].first;
      }
      meanDistance /= static_cast<double>(k);
      const auto cost = [&](int y) {
        double c = 0;
        for (std::size_t j = 0; j < k; ++j) {
          const auto i = static_cast<std::size_t>(n[j].second);
          const double r = lookup(fieldT[i], y, boundOf(i)) - targets[j];
          c += r * r;
        }
        return c;
      };
      int y = -1;
      double c = std::numeric_limits<double>::infinity();
      const auto consider = [&](int w) {
        if (w < 0) return;
        const double cw = cost(w);
        if (cw < c || (cw == c && w < y)) {
          c = cw;
          y = w;
        }
      };
      consider(best[static_cast<std::size_t>(x)]);
      S.forEachOutgoing(x, [&](int h) { consider(best[static_cast<std::size_t>(S.head(h))]); });
      if (y < 0) {
        // No placed neighbour: the vertices of the nearest landmark's target field.
        for (const auto& entry : fieldT[static_cast<std::size_t>(n[0].second)]) consider(entry.first);
      }
      if (y < 0) continue;
      for (bool moved = true; moved;) {  // descent over the target's one-rings
        const int from = y;
        T.forEachOutgoing(from, [&](int h) { consider(T.head(h)); });
        moved = y != from;
      }
      best[static_cast<std::size_t>(x)] = y;
      pending[static_cast<std::size_t>(x)] = 0;
      SurfacePoint point = SurfacePoint::atVertex(y);
      int nearestVertex = y;
      if (o.subVertex) {  // into the faces around y
        T.forEachOutgoing(y, [&](int h) {
          const int f = T.face(h);
          if (f < 0) return;
          for (std::size_t j = 0; j < k; ++j) {
            const auto i = static_cast<std::size_t>(n[j].second);
            for (int corner = 0; corner < 3; ++corner) {
              faceDistances[j][static_cast<std::size_t>(corner)] = lookup(fieldT[i], T.F()(f, corner), boundOf(i));
            }
          }
          const FaceFit fit = fitInFace(faceDistances, targets);
          if (fit.cost < c) {
            c = fit.cost;
            point = SurfacePoint::inFace(f, fit.b);
            Eigen::Index corner = 0;
            fit.b.maxCoeff(&corner);
            nearestVertex = T.F()(f, corner);
          }
        });
      }
      const double rms = std::sqrt(c / static_cast<double>(k));
      if (nearBoundary[static_cast<std::size_t>(y)] &&
          rms > scale * (o.tolerance * spacing + o.relativeTolerance * meanDistance)) {
        ++stats.rejected;
        continue;
      }
      auto& m = map[static_cast<std::size_t>(x)];
      m.vertex = nearestVertex;
      m.point = point;
      if (covered[static_cast<std::size_t>(x)]) {
        ++stats.replaced;
      } else {
        m.extended = true;
        ++stats.extended;
      }
    }
  }
  stats.landmarks = static_cast<int>(std::count(used.begin(), used.end(), 1));
  return done();
}

}  // namespace nrg
