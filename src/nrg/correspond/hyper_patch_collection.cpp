// The hyper-patch collection of Huang, Guibas & Mitra, "Near-Regular Structure Discovery Using
// Linear Programming", ACM TOG 2014, Sec. 4.2 (hyper-vertices, hyper-curves, hyper-patches and
// their weights; Fig. 11 for the orientation rule).
#include "nrg/correspond/hyper_patch_collection.h"

#include "nrg/core/errors.h"
#include "nrg/mesh/geometry.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <numeric>
#include <unordered_map>

namespace nrg {

namespace {

/// The triangle set of a candidate stage (the first Triangle pattern).
const CandidatePatchSet& triangles(const CandidateResult& c, const char* which) {
  for (const auto& set : c.patches) {
    if (set.pattern == PatchPattern::Triangle) return set;
  }
  throw InvalidInputError(std::string("correspondence: the ") + which + " shape has no triangle candidates");
}

/// Curve id between samples i and j of a candidate set, or -1.
/// Per face, its cell id or −1: a greedy Poisson-disk sample of the face centroids (face order)
/// with radius r (Euclidean, mesh units), through a hash grid of cell size r. r ≤ 0: every face.
std::vector<int> sampleCells(const Mesh& m, double r, int& count) {
  const int nf = m.numFaces();
  std::vector<int> cell(static_cast<std::size_t>(nf), -1);
  count = 0;
  if (!(r > 0)) {
    std::iota(cell.begin(), cell.end(), 0);
    count = nf;
    return cell;
  }
  auto centroid = [&](int f) {
    return (m.V().row(m.F()(f, 0)) + m.V().row(m.F()(f, 1)) + m.V().row(m.F()(f, 2))).transpose() / 3.0;
  };
  auto keyOf = [&](const Eigen::Vector3d& c, int dx, int dy, int dz) {
    const auto q = [&](double x, int d) { return static_cast<std::int64_t>(std::floor(x / r)) + d; };
    return (q(c.x(), dx) * 73856093) ^ (q(c.y(), dy) * 19349663) ^ (q(c.z(), dz) * 83492791);
  };
  std::unordered_map<std::int64_t, std::vector<int>> grid;
  std::vector<Eigen::Vector3d> accepted;
  for (int f = 0; f < nf; ++f) {
    const Eigen::Vector3d c = centroid(f);
    bool near = false;
    for (int dx = -1; dx <= 1 && !near; ++dx) {
      for (int dy = -1; dy <= 1 && !near; ++dy) {
        for (int dz = -1; dz <= 1 && !near; ++dz) {
          const auto it = grid.find(keyOf(c, dx, dy, dz));
          if (it == grid.end()) continue;
          for (const int a : it->second) {
            if ((accepted[static_cast<std::size_t>(a)] - c).squaredNorm() < r * r) {
              near = true;
              break;
            }
          }
        }
      }
    }
    if (near) continue;
    grid[keyOf(c, 0, 0, 0)].push_back(static_cast<int>(accepted.size()));
    accepted.push_back(c);
    cell[static_cast<std::size_t>(f)] = count++;
  }
  return cell;
}

int curveBetween(const CandidateCurveSet& cs, int i, int j) {
  const auto& adj = cs.adjacency[static_cast<std::size_t>(i)];
  const auto it = std::lower_bound(adj.begin(), adj.end(), std::make_pair(j, -1));
  return it != adj.end() && it->first == j ? it->second : -1;
}

std::uint64_t key(int a, int b) {
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(a)) << 32) | static_cast<std::uint32_t>(b);
}

}  // namespace

HyperPatchCollection buildHyperPatchCollection(const Mesh& source, const CandidateResult& sc, const Eigen::MatrixXd& sd,
                                               const Mesh& target, const CandidateResult& tc, const Eigen::MatrixXd& td,
                                               const HyperPatchOptions& o, const std::vector<int>& fixedTarget) {
  const auto t0 = std::chrono::steady_clock::now();
  if (o.neighbours < 1 || !(o.curveTolerance > 0) || !(o.sigma >= 0) || !(o.cellSpacing >= 0) ||
      !std::isfinite(o.cellSpacing)) {
    throw InvalidInputError(
        "correspondence: need neighbours ≥ 1, curveTolerance > 0, sigma ≥ 0 and a finite cellSpacing ≥ 0");
  }
  const auto& sTri = triangles(sc, "source");
  const auto& tTri = triangles(tc, "target");
  const int ns = static_cast<int>(sc.curves.samples.size());
  const int nt = static_cast<int>(tc.curves.samples.size());
  if (sd.rows() != ns || td.rows() != nt || sd.cols() != td.cols() || sd.cols() < 1) {
    throw InvalidInputError(
        "correspondence: descriptors must have one row per sample and the same columns on both shapes");
  }
  if (!fixedTarget.empty() && static_cast<int>(fixedTarget.size()) != ns) {
    throw InvalidInputError("correspondence: fixedTarget must have one entry per source sample");
  }
  for (const int j : fixedTarget) {
    if (j < -1 || j >= nt) throw InvalidInputError("correspondence: fixedTarget entry out of range");
  }
  HyperPatchCollection h;
  h.scale = o.normalizeScale ? std::sqrt(totalArea(target) / totalArea(source)) : 1.0;
  if (!(h.scale > 0) || !std::isfinite(h.scale)) throw InvalidInputError("correspondence: a shape has zero area");
  h.spacing = 0.5 * (sc.spacing + tc.spacing / h.scale);
  const double tolerance = o.curveTolerance * h.spacing;

  // Hyper-vertices: each source sample with its nearest target samples in descriptor space.
  const int k = std::min(o.neighbours, nt);
  std::unordered_map<std::uint64_t, int> vertexId;
  std::vector<int> firstVertex(static_cast<std::size_t>(ns) + 1, 0);  // hyper-vertices of sample i are contiguous
  for (int i = 0; i < ns; ++i) {
    firstVertex[static_cast<std::size_t>(i)] = static_cast<int>(h.vertices.size());
    if (!fixedTarget.empty() && fixedTarget[static_cast<std::size_t>(i)] >= 0) {
      const int j = fixedTarget[static_cast<std::size_t>(i)];
      vertexId.emplace(key(i, j), static_cast<int>(h.vertices.size()));
      h.vertices.push_back({i, j});
      continue;
    }
    std::vector<std::pair<double, int>> d(static_cast<std::size_t>(nt));
    for (int j = 0; j < nt; ++j) d[static_cast<std::size_t>(j)] = {(sd.row(i) - td.row(j)).squaredNorm(), j};
    std::partial_sort(d.begin(), d.begin() + k, d.end());
    std::vector<int> chosen;
    for (int r = 0; r < k; ++r) chosen.push_back(d[static_cast<std::size_t>(r)].second);
    std::sort(chosen.begin(), chosen.end());
    for (const int j : chosen) {
      vertexId.emplace(key(i, j), static_cast<int>(h.vertices.size()));
      h.vertices.push_back({i, j});
    }
  }
  firstVertex[static_cast<std::size_t>(ns)] = static_cast<int>(h.vertices.size());
  auto hyperVertex = [&](int i, int j) {
    const auto it = vertexId.find(key(i, j));
    return it == vertexId.end() ? -1 : it->second;
  };

  // Target triangles by corner: (triangle, corner position).
  std::vector<std::vector<std::pair<int, int>>> byCorner(static_cast<std::size_t>(nt));
  for (int p = 0; p < static_cast<int>(tTri.patches.size()); ++p) {
    const auto& c = tTri.patches[static_cast<std::size_t>(p)].corners;
    if (c.size() != 3) continue;
    for (int pos = 0; pos < 3; ++pos)
      byCorner[static_cast<std::size_t>(c[static_cast<std::size_t>(pos)])].emplace_back(p, pos);
  }

  // Hyper-curves are made on demand, keyed by their hyper-vertex pair.
  std::unordered_map<std::uint64_t, int> curveId;
  auto hyperCurve = [&](int u, int v) -> int {  // u, v hyper-vertex ids; -1 when not a hyper-curve
    const int a = std::min(u, v), b = std::max(u, v);
    const auto it = curveId.find(key(a, b));
    if (it != curveId.end()) return it->second;
    const auto& A = h.vertices[static_cast<std::size_t>(a)];
    const auto& B = h.vertices[static_cast<std::size_t>(b)];
    const int cs = curveBetween(sc.curves, A.source, B.source);
    const int ct = curveBetween(tc.curves, A.target, B.target);
    int id = -1;
    if (cs >= 0 && ct >= 0) {
      const auto& s = sc.curves.curves[static_cast<std::size_t>(cs)];
      const auto& t = tc.curves.curves[static_cast<std::size_t>(ct)];
      const double dev = std::abs(s.length - t.length / h.scale);
      if (dev < tolerance) {
        id = static_cast<int>(h.curves.size());
        h.curves.push_back({a, b, cs, ct, dev, s.boundary || t.boundary});
      }
    }
    curveId.emplace(key(a, b), id);
    return id;
  };

  // Hyper-patches: a source triangle (a0, a1, a2) and a target triangle whose corners, read from
  // the one paired with a0, pair with a1 and a2 in the same loop order. Both loops have their inside
  // on the left, so equal loop order is the orientation match of Fig. 11.
  struct Pending {
    HyperPatch patch;
    int curves[3];
    double maxDeviation;
  };
  std::vector<Pending> pending;
  for (int sp = 0; sp < static_cast<int>(sTri.patches.size()); ++sp) {
    const auto& sCorners = sTri.patches[static_cast<std::size_t>(sp)].corners;
    if (sCorners.size() != 3) continue;
    const int a0 = sCorners[0], a1 = sCorners[1], a2 = sCorners[2];
    for (int h0 = firstVertex[static_cast<std::size_t>(a0)]; h0 < firstVertex[static_cast<std::size_t>(a0) + 1]; ++h0) {
      const int j = h.vertices[static_cast<std::size_t>(h0)].target;
      for (const auto& [tp, pos] : byCorner[static_cast<std::size_t>(j)]) {
        const auto& tCorners = tTri.patches[static_cast<std::size_t>(tp)].corners;
        const int h1 = hyperVertex(a1, tCorners[static_cast<std::size_t>((pos + 1) % 3)]);
        if (h1 < 0) continue;
        const int h2 = hyperVertex(a2, tCorners[static_cast<std::size_t>((pos + 2) % 3)]);
        if (h2 < 0) continue;
        ++h.stats.pairsTried;
        const int c0 = hyperCurve(h0, h1), c1 = hyperCurve(h1, h2), c2 = hyperCurve(h2, h0);
        if (c0 < 0 || c1 < 0 || c2 < 0) {
          ++h.stats.curveRejected;
          continue;
        }
        Pending p;
        p.patch.sourcePatch = sp;
        p.patch.targetPatch = tp;
        p.patch.rotation = pos;
        p.patch.corners[0] = h0;
        p.patch.corners[1] = h1;
        p.patch.corners[2] = h2;
        p.curves[0] = c0;
        p.curves[1] = c1;
        p.curves[2] = c2;
        p.maxDeviation = 0;
        for (const int c : p.curves)
          p.maxDeviation = std::max(p.maxDeviation, h.curves[static_cast<std::size_t>(c)].deviation);
        pending.push_back(p);
      }
    }
  }
  if (pending.empty()) {
    throw InvalidInputError(
        "correspondence: no hyper-patch: no candidate triangle of the source matches one of the target");
  }

  // Weights (Sec. 4.2): w = exp(−max d² / 2σ²), σ = max over hyper-curves of d / 2.
  double maxDev = 0;
  for (const auto& c : h.curves) maxDev = std::max(maxDev, c.deviation);
  h.sigma = o.sigma > 0 ? o.sigma : std::max(0.5 * maxDev, 1e-12 * std::max(1.0, h.spacing));

  std::vector<double> vertexDistance(h.vertices.size());  // descriptor distance δ of each hyper-vertex
  for (std::size_t v = 0; v < h.vertices.size(); ++v) {
    vertexDistance[v] = (sd.row(h.vertices[v].source) - td.row(h.vertices[v].target)).norm();
  }
  double tau = 0;
  if (o.descriptorWeight) {
    std::vector<double> sorted = vertexDistance;
    std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(sorted.size() / 2), sorted.end());
    tau = std::max(sorted[sorted.size() / 2], 1e-12);
  }
  for (auto& p : pending) {
    p.patch.score = std::exp(-p.maxDeviation * p.maxDeviation / (2 * h.sigma * h.sigma));
    if (o.descriptorWeight) {
      double m = 0;
      for (const int v : p.patch.corners) m = std::max(m, vertexDistance[static_cast<std::size_t>(v)]);
      p.patch.score *= std::exp(-m * m / (2 * tau * tau));
    }
  }
  if (o.maxPerTriangle > 0) {
    // The K-th best weight on each source and each target triangle.
    auto kthBest = [&](bool sourceSide, std::size_t count) {
      std::vector<std::vector<double>> w(count);
      for (const auto& p : pending) {
        w[static_cast<std::size_t>(sourceSide ? p.patch.sourcePatch : p.patch.targetPatch)].push_back(p.patch.score);
      }
      std::vector<double> kth(count, 0.0);
      for (std::size_t i = 0; i < count; ++i) {
        auto& v = w[i];
        if (v.empty()) continue;
        const std::size_t kk = std::min(v.size(), static_cast<std::size_t>(o.maxPerTriangle)) - 1;
        std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(kk), v.end(), std::greater<>());
        kth[i] = v[kk];
      }
      return kth;
    };
    const std::vector<double> ks = kthBest(true, sTri.patches.size());
    const std::vector<double> kt = kthBest(false, tTri.patches.size());
    std::vector<Pending> kept;
    for (const auto& p : pending) {
      if (p.patch.score >= ks[static_cast<std::size_t>(p.patch.sourcePatch)] &&
          p.patch.score >= kt[static_cast<std::size_t>(p.patch.targetPatch)]) {
        kept.push_back(p);
      } else {
        ++h.stats.pruned;
      }
    }
    pending = std::move(kept);
  }

  // Only hyper-curves on a kept hyper-patch enter the collection.
  std::vector<int> curveMap(h.curves.size(), -1);
  {
    std::vector<HyperCurve> used;
    for (auto& p : pending) {
      for (int& c : p.curves) {
        if (curveMap[static_cast<std::size_t>(c)] < 0) {
          curveMap[static_cast<std::size_t>(c)] = static_cast<int>(used.size());
          used.push_back(h.curves[static_cast<std::size_t>(c)]);
        }
        c = curveMap[static_cast<std::size_t>(c)];
      }
    }
    h.curves = std::move(used);
  }

  PatchCollection& pc = h.collection;
  for (int v = 0; v < static_cast<int>(h.vertices.size()); ++v) pc.vertices.push_back({v, false});
  for (const auto& c : h.curves) pc.curves.push_back({c.a, c.b, c.boundary});
  int cellsS = 0, cellsT = 0;
  const std::vector<int> cellOfS = sampleCells(source, o.cellSpacing * sc.spacing, cellsS);
  const std::vector<int> cellOfT = sampleCells(target, o.cellSpacing * tc.spacing, cellsT);
  pc.numCells = cellsS + cellsT;
  pc.cellGroupStart = {0, cellsS};
  for (auto& p : pending) {
    const auto& s = sTri.patches[static_cast<std::size_t>(p.patch.sourcePatch)];
    const auto& t = tTri.patches[static_cast<std::size_t>(p.patch.targetPatch)];
    PatchCollection::Patch q;
    q.corners = {p.patch.corners[0], p.patch.corners[1], p.patch.corners[2]};
    for (int e = 0; e < 3; ++e) {
      const int c = p.curves[e];
      q.curves.emplace_back(c,
                            h.curves[static_cast<std::size_t>(c)].a == q.corners[static_cast<std::size_t>(e)] ? 1 : -1);
    }
    for (const int f : s.faces) {
      if (cellOfS[static_cast<std::size_t>(f)] >= 0) q.cells.push_back(cellOfS[static_cast<std::size_t>(f)]);
    }
    for (const int f : t.faces) {
      if (cellOfT[static_cast<std::size_t>(f)] >= 0) q.cells.push_back(cellsS + cellOfT[static_cast<std::size_t>(f)]);
    }
    std::sort(q.cells.begin(), q.cells.end());
    q.area = s.area + t.area;
    q.score = p.patch.score;
    pc.patches.push_back(std::move(q));
    h.patches.push_back(p.patch);
  }
  pc.buildIncidences();
  h.stats.hyperPatches = static_cast<std::int64_t>(h.patches.size());
  h.stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return h;
}

}  // namespace nrg
