// Exact polyhedral geodesics by window propagation:
//  - J. Chen and Y. Han, "Shortest paths on a polyhedron", SoCG 1990 (the sequence tree of
//    windows, each a pseudo-source unfolded onto an edge interval; saddle and boundary vertices
//    become new pseudo-sources);
//  - S.-Q. Xin and G.-J. Wang, "Improving Chen and Han's algorithm on the discrete geodesic
//    problem", ACM TOG 28(4), 2009 (a priority queue ordered by distance, and the filter that
//    discards a window when an edge endpoint already offers a shorter route to all its points);
//  - J. S. B. Mitchell, D. M. Mount and C. H. Papadimitriou, "The discrete geodesic problem",
//    SIAM J. Comput. 16(4), 1987 (edge dominance between the windows of one edge, and saddles that
//    emit only into the cone where a shortest path can go on).
// The queue is a radix heap (core/radix_heap.h).
// The filter is applied in its provably safe form: for a window on edge XY with pseudo-source I,
// σ + |I p| − |X p| does not increase as p moves away from X, so comparing with d(X) at the
// interval end farthest from X decides for the whole interval (likewise for Y). All comparisons
// keep a small slack in the safe direction, so rounding never discards the shortest path.
#include "nrg/geodesic/exact_geodesic.h"

#include "nrg/core/errors.h"
#include "nrg/mesh/geometry.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <numeric>
#include <optional>
#include <string>
#include <tuple>

namespace nrg {

namespace {

// How far (relative to the window's scale) a child window's source may lie in front of its edge
// and still be taken for rounding.
constexpr double kBehindTolerance = 1e-12;
constexpr double kInf = std::numeric_limits<double>::infinity();
// Angular slack (radians) on each side of a saddle's continuation cone: far above the rounding of
// the polar angles, far below any corner.
constexpr double kConeSlack = 1e-7;

double pointSegmentDistance(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const Eigen::Vector3d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (a + t * ab - p).norm();
}

// The symmetric Hausdorff distance between two polylines (vertex-to-polyline both ways).
double polylineHausdorff(const std::vector<Eigen::Vector3d>& a, const std::vector<Eigen::Vector3d>& b) {
  auto oneWay = [](const std::vector<Eigen::Vector3d>& from, const std::vector<Eigen::Vector3d>& to) {
    double worst = 0;
    for (const auto& p : from) {
      double best = to.size() == 1 ? (p - to[0]).norm() : kInf;
      for (std::size_t i = 0; i + 1 < to.size(); ++i) best = std::min(best, pointSegmentDistance(p, to[i], to[i + 1]));
      worst = std::max(worst, best);
    }
    return worst;
  };
  return std::max(oneWay(a, b), oneWay(b, a));
}

/// sqrt(x² + y²) without hypot's overflow care (values here are mesh-scale).
inline double len2(double x, double y) {
  return std::sqrt(x * x + y * y);
}

double cross2(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return a.x() * b.y() - a.y() * b.x();
}

Eigen::Vector2d perp(const Eigen::Vector2d& u) {
  return {-u.y(), u.x()};
}

}  // namespace

struct GeodesicPropagator::Geometry {
  std::vector<double> length, cx, cy, frameAngle, angleSum, polarAt;
  std::vector<char> pseudo;
  double meanEdge = 1;

  explicit Geometry(const Mesh& mesh) {
    const auto& V = mesh.V();
    length.resize(mesh.numEdges());
    for (int e = 0; e < mesh.numEdges(); ++e) {
      const auto [a, b] = mesh.edgeVertices(e);
      length[e] = (V.row(a) - V.row(b)).norm();
    }
    if (!length.empty()) meanEdge = std::accumulate(length.begin(), length.end(), 0.0) / length.size();
    const int ni = mesh.numInteriorHalfedges();
    cx.resize(ni);
    cy.resize(ni);
    frameAngle.resize(3 * static_cast<std::size_t>(ni));
    angleSum.assign(mesh.numVertices(), 0.0);
    for (int h = 0; h < ni; ++h) {
      const Eigen::Vector3d A = V.row(mesh.tail(h)), B = V.row(mesh.head(h)), C = V.row(mesh.tail(mesh.prev(h)));
      const Eigen::Vector3d ab = B - A, ac = C - A;
      const double L = length[mesh.edge(h)];
      cx[h] = ab.dot(ac) / L;
      cy[h] = ab.cross(ac).norm() / L;
      frameAngle[3 * h] = std::atan2(cy[h], cx[h]);
      frameAngle[3 * h + 1] = std::atan2(cy[h], cx[h] - L);
      frameAngle[3 * h + 2] = std::atan2(-cy[h], -cx[h]);
      angleSum[mesh.tail(h)] += std::atan2(ab.cross(ac).norm(), ab.dot(ac));
    }
    // Polar angles: around each vertex in forEachOutgoing order, the sector face(h) spans from
    // the previous outgoing halfedge to h, so the angle of h is the sum of the corners swept so far.
    polarAt.assign(ni, 0.0);
    for (int v = 0; v < mesh.numVertices(); ++v) {
      double acc = 0;
      mesh.forEachOutgoing(v, [&](int h) {
        if (mesh.isBoundaryHalfedge(h)) return;
        acc += frameAngle[3 * h];
        polarAt[h] = acc;
      });
    }
    pseudo.resize(mesh.numVertices());
    for (int v = 0; v < mesh.numVertices(); ++v) {
      pseudo[v] = mesh.isBoundaryVertex(v) || angleSum[v] >= 2 * std::numbers::pi - 1e-9;
    }
  }
};

GeodesicPropagator::GeodesicPropagator(const Mesh& mesh)
    : mesh_(mesh),
      geometry_(mesh.derived<Geometry>([&] { return std::make_shared<const Geometry>(mesh); })),
      length_(geometry_->length),
      cx_(geometry_->cx),
      cy_(geometry_->cy),
      frameAngle_(geometry_->frameAngle),
      angleSum_(geometry_->angleSum),
      polarAt_(geometry_->polarAt),
      pseudo_(geometry_->pseudo),
      meanEdge_(geometry_->meanEdge) {
  const int nv = mesh.numVertices();
  dist_.assign(nv, kInf);
  parent_.assign(nv, Parent{});
  tie_.assign(nv, 0);
  tieParent_.assign(nv, Parent{});
  emitted_.assign(nv, 0);
  isSource_.assign(nv, 0);
  inTouched_.assign(nv, 0);
  edgeWindows_.resize(static_cast<std::size_t>(mesh.numEdges()));
}

void GeodesicPropagator::reset() {
  for (int v : touched_) {
    dist_[v] = kInf;
    parent_[v] = Parent{};
    tie_[v] = 0;
    tieParent_[v] = Parent{};
    emitted_[v] = 0;
    isSource_[v] = 0;
    inTouched_[v] = 0;
  }
  touched_.clear();
  for (int e : touchedEdges_) edgeWindows_[static_cast<std::size_t>(e)].clear();
  touchedEdges_.clear();
  windows_.clear();
  entryIndex_.clear();
  queue_.clear();
  faceIndexBuilt_ = false;
  stats_ = GeodesicStats{};
}

void GeodesicPropagator::touch(int v) {
  if (!inTouched_[v]) {
    inTouched_[v] = 1;
    touched_.push_back(v);
  }
}

template <class PolarFn>
void GeodesicPropagator::offer(int v, double distance, const Parent& parent, PolarFn&& polarOfCandidate) {
  if (!(distance < kInf)) return;
  const double best = dist_[v];
  const double tieTol = options_.tieTolerance * meanEdge_;
  if (distance > best + tieTol) return;  // the common case: no use, no tie
  touch(v);
  if (distance < best - tieTol) {
    tie_[v] = 0;
  } else if (best < kInf) {
    // Arrival directions are only compared here, for ties; otherwise they are worked out from
    // the parent when asked (arrivalPolar), which saves an atan2 on every improvement.
    const double polar = polarOfCandidate();
    double gap = std::fmod(std::abs(arrivalPolar(v, parent_[v]) - polar), angleSum_[v]);
    gap = std::min(gap, angleSum_[v] - gap);
    if (gap > 1e-7 && !tie_[v]) {
      tie_[v] = 1;
      tieParent_[v] = distance < best ? parent_[v] : parent;  // the path that is not kept
    }
  }
  if (distance < best) {
    if (options_.stopAtNearest && (*options_.stopAtNearest)[static_cast<std::size_t>(v)] && !isSource_[v]) {
      stopBest_ = std::min(stopBest_, distance);
    }
    if (options_.stopRank && (*options_.stopRank)[static_cast<std::size_t>(v)] < options_.stopRankBelow &&
        !isSource_[v] && distance <= options_.maxDistance) {
      stoppedEarly_ = true;
    }
    dist_[v] = distance;
    parent_[v] = parent;
    if ((pseudo_[v] || isSource_[v]) && !emitted_[v]) queue_.push(distance, -(v + 1));
  }
}

double GeodesicPropagator::arrivalPolar(int v, const Parent& p) const {
  if (p.window >= 0) {
    const Window& w = windows_[static_cast<std::size_t>(p.window)];
    const int h = w.h;
    const Eigen::Vector2d I(w.sx, w.sy);
    const Eigen::Vector2d q = mesh_.tail(h) == v   ? Eigen::Vector2d(0, 0)
                              : mesh_.head(h) == v ? Eigen::Vector2d(halfedgeLength(h), 0)
                                                   : Eigen::Vector2d(cx_[h], cy_[h]);
    return polarInFrame(h, v, I - q);
  }
  if (p.vertex >= 0) return p.vertex == v ? 0.0 : edgePolar(mesh_.findHalfedge(v, p.vertex));
  if (p.source >= 0) {
    const SurfacePoint& s = sources_[static_cast<std::size_t>(p.source)];
    const Eigen::Vector3d d = s.position(mesh_) - mesh_.position(v);
    return d.norm() > 0 ? polarOf(v, s.element, d) : 0.0;
  }
  return 0.0;
}

double GeodesicPropagator::polarOf(int v, int f, const Eigen::Vector3d& d) const {
  int h = 3 * f;
  while (mesh_.tail(h) != v) ++h;
  const Eigen::Vector3d A = mesh_.position(v);
  const Eigen::Vector3d e1 = (mesh_.position(mesh_.head(h)) - A) / halfedgeLength(h);
  const Eigen::Vector3d e2 = (mesh_.position(mesh_.tail(mesh_.prev(h))) - A - cx_[h] * e1) / cy_[h];
  const double p = polarAt_[h] - std::atan2(d.dot(e2), d.dot(e1));
  const double theta = angleSum_[v];
  return p - theta * std::floor(p / theta);
}

double GeodesicPropagator::polarInFrame(int h, int v, const Eigen::Vector2d& d) const {
  // The frames of a face's three halfedges differ by a rotation: find the one leaving v and the
  // angle of its direction in the frame of h.
  // The counter-clockwise angle of d from g is brought into the range where d can lie: below
  // the edge of h for its tail ([−π, 0]) and head ([0, corner + π)), inside the corner for the
  // third vertex ((−π, π]). Without this, atan2's 2π wrap shows up as a false angle of the
  // vertex's angle defect.
  constexpr double kTwoPi = 2 * std::numbers::pi;
  double rel = std::atan2(d.y(), d.x());
  int g = h;
  if (mesh_.tail(h) != v) {
    if (mesh_.head(h) == v) {
      g = mesh_.next(h);
      rel -= frameAngle_[3 * h + 1];
      if (rel < -1e-12) rel += kTwoPi;
    } else {
      g = mesh_.prev(h);
      rel -= frameAngle_[3 * h + 2];
      if (rel <= -std::numbers::pi) rel += kTwoPi;
      if (rel > std::numbers::pi) rel -= kTwoPi;
    }
  }
  const double p = polarAt_[g] - rel;
  const double theta = angleSum_[v];
  return p - theta * std::floor(p / theta);
}

double GeodesicPropagator::windowKey(const Window& w) const {
  const double x = std::clamp(w.sx, w.b0, w.b1);
  return w.sigma + len2(x - w.sx, w.sy);
}

bool GeodesicPropagator::useless(const Window& w) const {
  const int x = mesh_.tail(w.h), y = mesh_.head(w.h);
  const double L = halfedgeLength(w.h);
  const double d1 = w.sigma + len2(w.b1 - w.sx, w.sy);
  if (d1 > dist_[x] + w.b1 + tolerance_) return true;
  const double d0 = w.sigma + len2(w.b0 - w.sx, w.sy);
  return d0 > dist_[y] + (L - w.b0) + tolerance_;
}

namespace {

/// The distance function of a window along its edge: σ + sqrt((x − a)² + p).
struct EdgeDistance {
  double sigma, a, p;
  [[nodiscard]] double operator()(double x) const { return sigma + std::sqrt((x - a) * (x - a) + p); }
};

/// Breakpoints in (lo, hi) where f and g may cross (roots of f − g, plus possibly extraneous
/// roots of the squared equation, which only split a segment of constant sign).
int crossings(const EdgeDistance& f, const EdgeDistance& g, double lo, double hi, double out[2]) {
  // f = g  ⇔  r_f − r_g = c  with c = σ_g − σ_f; squaring twice gives a quadratic in x.
  const double c = g.sigma - f.sigma;
  const double alpha = 2 * (g.a - f.a);
  const double beta = f.a * f.a - g.a * g.a + f.p - g.p - c * c;
  double roots[2];
  int n = 0;
  if (c == 0) {
    if (alpha != 0) roots[n++] = -beta / alpha;
  } else {
    const double c2 = 4 * c * c;
    const double qa = alpha * alpha - c2;
    const double qb = 2 * alpha * beta + 2 * c2 * g.a;
    const double qc = beta * beta - c2 * (g.a * g.a + g.p);
    if (std::abs(qa) <= 1e-14 * (alpha * alpha + c2)) {
      if (qb != 0) roots[n++] = -qc / qb;
    } else {
      const double disc = qb * qb - 4 * qa * qc;
      if (disc >= 0) {
        const double sq = std::sqrt(disc);
        const double q = -0.5 * (qb + (qb >= 0 ? sq : -sq));
        roots[n++] = q / qa;
        if (q != 0) roots[n++] = qc / q;
      }
    }
  }
  int m = 0;
  for (int i = 0; i < n; ++i) {
    if (roots[i] > lo && roots[i] < hi) out[m++] = roots[i];
  }
  if (m == 2 && out[0] > out[1]) std::swap(out[0], out[1]);
  return m;
}

/// Trims [b0, b1] (the interval of f) from both ends where g is no worse than f + slack on the
/// overlap [lo, hi] of both windows. Returns false when nothing of f is left.
bool trimDominated(const EdgeDistance& f, double& b0, double& b1, const EdgeDistance& g, double lo, double hi,
                   double slack) {
  lo = std::max(lo, b0);
  hi = std::min(hi, b1);
  if (!(hi > lo)) return true;
  // g is no better than its distance to the overlap; f (convex) is largest at an end of it.
  const double ga = std::clamp(g.a, lo, hi) - g.a;
  const double gMin = g.sigma + std::sqrt(ga * ga + g.p);
  if (gMin > std::max(f(lo), f(hi)) - slack) return true;
  double cuts[4] = {lo, 0, 0, 0};
  double roots[2];
  const int n = crossings(f, g, lo, hi, roots);
  for (int i = 0; i < n; ++i) cuts[1 + i] = roots[i];
  cuts[1 + n] = hi;
  const int segments = n + 1;
  auto dominated = [&](int i) {
    const double mid = 0.5 * (cuts[i] + cuts[i + 1]);
    return g(mid) <= f(mid) - slack;
  };
  const double eps = 1e-12 * (1 + std::abs(b1 - b0));
  bool coversStart = lo <= b0 + eps, coversEnd = hi >= b1 - eps;
  if (coversStart) {
    int i = 0;
    while (i < segments && dominated(i)) ++i;
    if (i == segments && coversEnd) return false;
    b0 = cuts[i];
  }
  if (coversEnd) {
    int i = segments - 1;
    while (i >= 0 && dominated(i)) --i;
    b1 = cuts[i + 1];
  }
  return b1 > b0;
}

}  // namespace

void GeodesicPropagator::pushWindow(const Window& input) {
  Window w = input;
  const double L = halfedgeLength(w.h);
  if (!(w.b1 - w.b0 > 1e-13 * L)) return;  // a sliver carries no area; its end vertices are offered by its parent
  // Xin and Wang's filter, once, as the window is made. Repeating it when the window leaves the
  // queue (the edge's ends may have come nearer by then) removed 20 of 1.83 M windows on a 20k
  // torus grid, for 4% of the run's time.
  if (useless(w)) {
    ++stats_.windowsFiltered;
    return;
  }
  // Edge dominance (as in Mitchell, Mount & Papadimitriou 1987): windows already on this edge, in
  // either direction, give real path lengths to its points. Trim the new window where one of
  // them is no worse, then trim the queued ones where the new window is strictly better. Both
  // are compared in the frame of the edge's first halfedge.
  const int e = mesh_.edge(w.h);
  const int first = mesh_.edgeHalfedge(e);
  const bool flip = first != w.h;
  const EdgeDistance fw =
      flip ? EdgeDistance{w.sigma, L - w.sx, w.sy * w.sy} : EdgeDistance{w.sigma, w.sx, w.sy * w.sy};
  double lo = flip ? L - w.b1 : w.b0, hi = flip ? L - w.b0 : w.b1;
  auto& list = edgeWindows_[static_cast<std::size_t>(e)];
  // A few of the edge's windows overlap the new one (3% on a regular torus grid): one
  // branch-free pass collects the live ones, and both loops below visit only those (the new
  // interval only shrinks in between, and each entry is trimmed at most once).
  std::vector<int>& near = overlapScratch_;
  near.resize(list.size());
  std::size_t count = 0;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const EdgeEntry& o = list[i];
    near[count] = static_cast<int>(i);
    count += static_cast<std::size_t>((o.hi > o.lo) & (o.hi > lo) & (o.lo < hi));
  }
  for (std::size_t k = 0; k < count; ++k) {
    const EdgeEntry& o = list[static_cast<std::size_t>(near[k])];
    if (o.hi <= lo || o.lo >= hi) continue;  // out of the trimmed interval
    if (!trimDominated(fw, lo, hi, EdgeDistance{o.sigma, o.a, o.p}, o.lo, o.hi, 0.0)) {
      ++stats_.windowsFiltered;
      return;
    }
  }
  if (!(hi - lo > 1e-13 * L)) return;
  w.b0 = flip ? L - hi : lo;
  w.b1 = flip ? L - lo : hi;
  const double key = windowKey(w);
  if (key > options_.maxDistance) return;
  const int id = static_cast<int>(windows_.size());
  for (std::size_t k = 0; k < count; ++k) {
    EdgeEntry& o = list[static_cast<std::size_t>(near[k])];
    if (o.propagated || o.hi <= lo || o.lo >= hi) continue;
    double c0 = o.lo, c1 = o.hi;
    const bool alive = trimDominated(EdgeDistance{o.sigma, o.a, o.p}, c0, c1, fw, lo, hi, tolerance_);
    Window& ow = windows_[static_cast<std::size_t>(o.id)];
    if (!alive) {
      o.hi = o.lo;
      ow.b1 = ow.b0;  // dead: skipped when popped
    } else {
      o.lo = c0;
      o.hi = c1;
      const bool oflip = first != ow.h;
      ow.b0 = oflip ? L - c1 : c0;
      ow.b1 = oflip ? L - c0 : c1;
    }
  }
  if (list.empty()) touchedEdges_.push_back(e);
  entryIndex_.push_back(static_cast<int>(list.size()));
  list.push_back({lo, hi, fw.sigma, fw.a, fw.p, id, 0});
  windows_.push_back(w);
  ++stats_.windowsCreated;
  queue_.push(key, id);
  // The window's ends may reach the edge's vertices.
  const double endTol = 1e-12 * L;
  const Eigen::Vector2d I(w.sx, w.sy);
  if (w.b0 <= endTol) {
    const Eigen::Vector2d q(0, 0);
    offer(mesh_.tail(w.h), w.sigma + (I - q).norm(), Parent{id, -1, -1},
          [&] { return polarInFrame(w.h, mesh_.tail(w.h), I - q); });
  }
  if (w.b1 >= L - endTol) {
    const Eigen::Vector2d q(L, 0);
    offer(mesh_.head(w.h), w.sigma + (I - q).norm(), Parent{id, -1, -1},
          [&] { return polarInFrame(w.h, mesh_.head(w.h), I - q); });
  }
}

void GeodesicPropagator::emitFromVertex(int v) {
  emitted_[v] = 1;
  ++stats_.pseudoSources;
  const double sigma = dist_[v];
  // A shortest path through an interior vertex makes an angle of at least π on both sides there
  // (Mitchell, Mount & Papadimitriou 1987), so from a saddle it can only go on inside the cone
  // of directions at least π from its arrival both ways: width Θ − 2π, often a small fraction of
  // one corner. Each face that meets the cone gets a window on the part of its opposite edge that
  // the cone sees. Sources, boundary vertices and vertices reached by two near-equal paths emit
  // all around.
  const double theta = angleSum_[v];
  const bool cone = !isSource_[v] && !tie_[v] && !mesh_.isBoundaryVertex(v);
  const double arrival = cone ? arrivalPolar(v, parent_[v]) : 0.0;
  const double coneWidth = theta - 2 * std::numbers::pi + 2 * kConeSlack;
  mesh_.forEachOutgoing(v, [&](int h) {
    offer(mesh_.head(h), sigma + halfedgeLength(h), Parent{-1, v, -1}, [&] { return edgePolar(mesh_.twin(h)); });
    if (mesh_.isBoundaryHalfedge(h)) return;
    const int g = mesh_.next(h);  // the edge opposite v in face(h)
    const int t = mesh_.twin(g);
    if (mesh_.isBoundaryHalfedge(t)) return;
    const double L = halfedgeLength(g);
    double x0 = 0, x1 = L;
    if (cone) {
      // Directions in face(h) as polar offsets from its first side (polarAt_[h] − corner), in
      // [0, corner]; the cone as offsets too, once unwrapped (two pieces when it wraps).
      const double corner = frameAngle_[3 * h];
      double c = arrival + std::numbers::pi - kConeSlack - (polarAt_[h] - corner);
      c -= theta * std::floor(c / theta);
      double lo = kInf, hi = -kInf;
      for (const double start : {c, c - theta}) {
        const double a = std::max(0.0, start), b = std::min(corner, start + coneWidth);
        if (a <= b) lo = std::min(lo, a), hi = std::max(hi, b);
      }
      if (!(lo <= hi)) return;
      // Offset φ is the ray at angle corner − φ from h in h's frame (v at the origin); it meets
      // the opposite side B→C at μ (0 at B), which is x = (1 − μ) L in the frame of t = C→B.
      const Eigen::Vector2d B(halfedgeLength(h), 0), C(cx_[h], cy_[h]);
      auto along = [&](double phi) {
        const Eigen::Vector2d d(std::cos(corner - phi), std::sin(corner - phi));
        const double den = cross2(d, C - B);
        const double mu = den == 0 ? 0.0 : std::clamp(-cross2(d, B) / den, 0.0, 1.0);
        return (1 - mu) * L;
      };
      x0 = along(lo);
      x1 = along(hi);
      if (x0 > x1) std::swap(x0, x1);
    }
    pushWindow({t, x0, x1, L - cx_[g], std::min(-cy_[g], 0.0), sigma, -1, v});
  });
}

void GeodesicPropagator::emitFromFacePoint(int k) {
  const SurfacePoint& s = sources_[static_cast<std::size_t>(k)];
  const Eigen::Vector3d q = s.position(mesh_);
  const int f = s.element;
  for (int i = 0; i < 3; ++i) {
    const int g = 3 * f + i;
    const Eigen::Vector3d A = mesh_.position(mesh_.tail(g));
    const Eigen::Vector3d e1 = (mesh_.position(mesh_.head(g)) - A) / halfedgeLength(g);
    const Eigen::Vector3d e2 = (mesh_.position(mesh_.tail(mesh_.prev(g))) - A - cx_[g] * e1) / cy_[g];
    const double qx = (q - A).dot(e1), qy = (q - A).dot(e2);
    const int t = mesh_.twin(g);
    if (mesh_.isBoundaryHalfedge(t)) continue;
    const double L = halfedgeLength(g);
    pushWindow({t, 0.0, L, L - qx, std::min(-qy, 0.0), 0.0, -1, -(k + 1)});
  }
}

void GeodesicPropagator::propagateWindow(int id) {
  Window w = windows_[static_cast<std::size_t>(id)];
  edgeWindows_[static_cast<std::size_t>(mesh_.edge(w.h))]
              [static_cast<std::size_t>(entryIndex_[static_cast<std::size_t>(id)])]
                  .propagated = 1;
  if (!(w.b1 > w.b0)) return;  // trimmed away by a better window on its edge
  ++stats_.windowsPropagated;
  const int h = w.h;
  const double L = halfedgeLength(h);
  const Eigen::Vector2d I(w.sx, w.sy), B(L, 0), C(cx_[h], cy_[h]);
  const int hCA = mesh_.prev(h), hBC = mesh_.next(h);
  const int c = mesh_.tail(hCA);
  const double lAC = halfedgeLength(hCA), lCB = halfedgeLength(hBC);
  // Where the ray from I through C crosses the window's edge.
  const double xC = w.sx + (C.x() - w.sx) * (-w.sy) / (C.y() - w.sy);

  // Closed, with a rounding slack: a corner on the ray through an end of the window (as on
  // regular grids) must be offered by one of the two windows that share that ray. A corner of a
  // single face gets no other window: its two edges are on the boundary.
  const double cornerSlack = 1e-12 * L;
  if (w.b0 - cornerSlack <= xC && xC <= w.b1 + cornerSlack) {
    offer(c, w.sigma + (I - C).norm(), Parent{id, -1, -1}, [&] { return polarInFrame(h, c, I - C); });
  }
  // Rays through [b0, min(b1, xC)] leave the face through AC.
  if (w.b0 < xC) {
    auto s = [&](double x) {
      const Eigen::Vector2d d(x - w.sx, -w.sy);
      const double den = cross2(C, d);
      return den == 0 ? 1.0 : std::clamp(cross2(I, d) / den, 0.0, 1.0);
    };
    const double c0 = s(w.b0) * lAC;
    const double c1 = w.b1 < xC ? s(w.b1) * lAC : lAC;
    const int t = mesh_.twin(hCA);
    const Eigen::Vector2d u = C / lAC;
    const double sy = I.dot(perp(u));
    // A source in front of AC means no ray of w crosses the face to AC: only the ray through A
    // would, with zero length in the face (such children would fan around A with unfolded angles
    // past π). Rounding-level offsets are clamped onto the line.
    if (!mesh_.isBoundaryHalfedge(t) && sy <= kBehindTolerance * (I.norm() + lAC)) {
      pushWindow({t, c0, std::max(c0, c1), I.dot(u), std::min(sy, 0.0), w.sigma, id, w.origin});
    }
  }
  // Rays through [max(b0, xC), b1] leave the face through CB.
  if (w.b1 > xC) {
    const Eigen::Vector2d IC = I - C, BC = B - C;
    auto s = [&](double x) {
      const Eigen::Vector2d d(x - w.sx, -w.sy);
      const double den = cross2(BC, d);
      return den == 0 ? 0.0 : std::clamp(cross2(IC, d) / den, 0.0, 1.0);
    };
    const double c0 = w.b0 > xC ? s(w.b0) * lCB : 0.0;
    const double c1 = s(w.b1) * lCB;
    const int t = mesh_.twin(hBC);
    const Eigen::Vector2d u = BC / lCB;
    const double sy = IC.dot(perp(u));
    if (!mesh_.isBoundaryHalfedge(t) && sy <= kBehindTolerance * (IC.norm() + lCB)) {  // as for AC
      pushWindow({t, c0, std::max(c0, c1), IC.dot(u), std::min(sy, 0.0), w.sigma, id, w.origin});
    }
  }
}

void GeodesicPropagator::propagate(int sourceVertex, const ExactGeodesicOptions& options) {
  propagate(std::vector<SurfacePoint>{SurfacePoint::atVertex(sourceVertex)}, options);
}

void GeodesicPropagator::propagate(const std::vector<SurfacePoint>& sources, const ExactGeodesicOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  if (sources.empty()) throw InvalidInputError("geodesic propagation needs at least one source");
  if (!(options.maxDistance > 0) || std::isnan(options.maxDistance)) {
    throw InvalidInputError("the geodesic distance bound must be positive, got " + std::to_string(options.maxDistance));
  }
  if (!(options.tieTolerance >= 0) || !std::isfinite(options.tieTolerance) || !(options.tieSeparation >= 0) ||
      !std::isfinite(options.tieSeparation)) {
    throw InvalidInputError("the geodesic tie tolerance and separation must be finite and non-negative, got " +
                            std::to_string(options.tieTolerance) + " and " + std::to_string(options.tieSeparation));
  }
  reset();
  if (options.stopAtNearest && options.stopAtNearest->size() != static_cast<std::size_t>(mesh_.numVertices())) {
    throw InvalidInputError("the stop mask of a geodesic propagation needs one entry per vertex");
  }
  if (options.stopRank && options.stopRank->size() != static_cast<std::size_t>(mesh_.numVertices())) {
    throw InvalidInputError("the stop ranks of a geodesic propagation need one entry per vertex");
  }
  options_ = options;
  tolerance_ = 1e-10 * meanEdge_;
  stopBest_ = kInf;
  stoppedEarly_ = false;
  sources_.clear();
  for (const SurfacePoint& s : sources) {
    switch (s.kind) {
      case SurfacePoint::Kind::Vertex:
        if (s.element < 0 || s.element >= mesh_.numVertices()) {
          throw InvalidInputError("source vertex " + std::to_string(s.element) + " is not in [0, " +
                                  std::to_string(mesh_.numVertices()) + ")");
        }
        sources_.push_back(s);
        break;
      case SurfacePoint::Kind::Edge: {
        if (s.element < 0 || s.element >= mesh_.numEdges() || !(s.t >= 0 && s.t <= 1)) {
          throw InvalidInputError("source edge point (" + std::to_string(s.element) + ", " + std::to_string(s.t) +
                                  ") is not on the mesh");
        }
        int h = mesh_.edgeHalfedge(s.element);
        const auto [a, b] = mesh_.edgeVertices(s.element);
        Eigen::Vector3d bary = Eigen::Vector3d::Zero();
        const int f = mesh_.face(h);
        for (int k = 0; k < 3; ++k) {
          if (mesh_.F()(f, k) == a) bary[k] = 1 - s.t;
          if (mesh_.F()(f, k) == b) bary[k] = s.t;
        }
        sources_.push_back(SurfacePoint::inFace(f, bary));
        break;
      }
      case SurfacePoint::Kind::Face: {
        const auto& b = s.barycentric;
        if (s.element < 0 || s.element >= mesh_.numFaces() || !b.allFinite() || b.minCoeff() < -1e-12 ||
            std::abs(b.sum() - 1) > 1e-9) {
          throw InvalidInputError("source face point in face " + std::to_string(s.element) +
                                  " needs non-negative barycentric coordinates that sum to 1");
        }
        sources_.push_back(s);
        break;
      }
    }
  }
  for (std::size_t k = 0; k < sources_.size(); ++k) {
    const SurfacePoint& s = sources_[k];
    if (s.kind == SurfacePoint::Kind::Vertex) {
      touch(s.element);
      isSource_[s.element] = 1;
      offer(s.element, 0.0, Parent{-1, s.element, -1}, [] { return 0.0; });
    } else {
      const Eigen::Vector3d q = s.position(mesh_);
      for (int i = 0; i < 3; ++i) {
        const int v = mesh_.F()(s.element, i);
        const Eigen::Vector3d pv = mesh_.position(v);
        const double d = (q - pv).norm();
        offer(v, d, Parent{-1, -1, static_cast<int>(k)}, [&] { return d > 0 ? polarOf(v, s.element, q - pv) : 0.0; });
      }
      emitFromFacePoint(static_cast<int>(k));
    }
  }
  while (!queue_.empty()) {
    const auto [key, id] = queue_.pop();
    // The next window is seldom near this one in memory: fetching it now hides the miss (4% of
    // a whole-mesh run on a 20k torus grid).
    if (const int* next = queue_.peek(); next && *next >= 0) {
      __builtin_prefetch(&windows_[static_cast<std::size_t>(*next)]);
      __builtin_prefetch(&entryIndex_[static_cast<std::size_t>(*next)]);
    }
    if (key > options_.maxDistance || stoppedEarly_) break;
    if (key > stopBest_) {  // nothing can come nearer than the nearest masked vertex found
      options_.maxDistance = stopBest_;
      break;
    }
    if (id < 0) {
      const int v = -id - 1;
      // Events of a vertex come out in the order of its improving distances, so the first one
      // emits at its final distance and the rest are stale.
      if (emitted_[v]) continue;
      emitFromVertex(v);
    } else {
      propagateWindow(id);
    }
  }
  queue_.clear();
  for (int v : touched_) {
    if (dist_[v] <= options_.maxDistance) ++stats_.verticesReached;
  }
  stats_.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

double GeodesicPropagator::distance(int v) const {
  if (v < 0 || v >= mesh_.numVertices()) throw InvalidInputError("vertex " + std::to_string(v) + " is not in the mesh");
  return dist_[v] <= options_.maxDistance ? dist_[v] : kInf;
}

Eigen::VectorXd GeodesicPropagator::distances() const {
  Eigen::VectorXd d = Eigen::VectorXd::Constant(mesh_.numVertices(), kInf);
  for (int v : touched_) d[v] = distance(v);
  return d;
}

bool GeodesicPropagator::hasTie(int v) const {
  if (!(distance(v) < kInf) || !tie_[v]) return false;
  // Two near-equal paths that stay within the separation of each other (they pass a vertex on
  // either side, often by symmetry of the mesh) are one path for every use we have.
  const SurfacePoint target = SurfacePoint::atVertex(v);
  const GeodesicPath a = trace(parent_[v], target, dist_[v], false);
  const GeodesicPath b = trace(tieParent_[v], target, dist_[v], false);
  std::vector<Eigen::Vector3d> pa, pb;
  for (const auto& p : a.points) pa.push_back(p.position(mesh_));
  for (const auto& p : b.points) pb.push_back(p.position(mesh_));
  return polylineHausdorff(pa, pb) > options_.tieSeparation * meanEdge_;
}

std::vector<int> GeodesicPropagator::reachedVertices() const {
  std::vector<int> out;
  for (int v : touched_) {
    if (dist_[v] <= options_.maxDistance) out.push_back(v);
  }
  std::sort(out.begin(), out.end());
  return out;
}

void GeodesicPropagator::buildFaceIndex() const {
  if (faceIndexBuilt_) return;
  faceWindowStart_.assign(static_cast<std::size_t>(mesh_.numFaces()) + 1, 0);
  for (const Window& w : windows_) ++faceWindowStart_[static_cast<std::size_t>(mesh_.face(w.h)) + 1];
  for (std::size_t f = 0; f + 1 < faceWindowStart_.size(); ++f) faceWindowStart_[f + 1] += faceWindowStart_[f];
  faceWindowIds_.resize(windows_.size());
  std::vector<int> fill(faceWindowStart_.begin(), faceWindowStart_.end() - 1);
  for (std::size_t i = 0; i < windows_.size(); ++i) {
    faceWindowIds_[static_cast<std::size_t>(fill[static_cast<std::size_t>(mesh_.face(windows_[i].h))]++)] =
        static_cast<int>(i);
  }
  faceIndexBuilt_ = true;
}

GeodesicPropagator::Candidate GeodesicPropagator::bestInFace(int f, const Eigen::Vector3d& q) const {
  buildFaceIndex();
  Candidate best{kInf, Parent{}};
  for (int i = 0; i < 3; ++i) {
    const int v = mesh_.F()(f, i);
    if (!(dist_[v] < kInf)) continue;
    const double d = dist_[v] + (q - mesh_.position(v)).norm();
    if (d < best.distance) best = {d, Parent{-1, v, -1}};
  }
  for (std::size_t k = 0; k < sources_.size(); ++k) {
    if (sources_[k].kind != SurfacePoint::Kind::Face || sources_[k].element != f) continue;
    const double d = (q - sources_[k].position(mesh_)).norm();
    if (d < best.distance) best = {d, Parent{-1, -1, static_cast<int>(k)}};
  }
  for (int j = faceWindowStart_[static_cast<std::size_t>(f)]; j < faceWindowStart_[static_cast<std::size_t>(f) + 1];
       ++j) {
    const int id = faceWindowIds_[static_cast<std::size_t>(j)];
    const Window& w = windows_[static_cast<std::size_t>(id)];
    const Eigen::Vector3d A = mesh_.position(mesh_.tail(w.h));
    const Eigen::Vector3d e1 = (mesh_.position(mesh_.head(w.h)) - A) / halfedgeLength(w.h);
    const Eigen::Vector3d e2 = (mesh_.position(mesh_.tail(mesh_.prev(w.h))) - A - cx_[w.h] * e1) / cy_[w.h];
    const Eigen::Vector2d q2((q - A).dot(e1), std::max((q - A).dot(e2), 0.0));
    const Eigen::Vector2d I(w.sx, w.sy);
    // The ray from I to q crosses the edge at x; q is seen through the window when x ∈ [b0, b1].
    const double x = q2.y() - w.sy > 0 ? w.sx + (q2.x() - w.sx) * (-w.sy) / (q2.y() - w.sy) : q2.x();
    const double slack = 1e-12 * halfedgeLength(w.h);
    if (x < w.b0 - slack || x > w.b1 + slack) continue;
    const double d = w.sigma + (q2 - I).norm();
    if (d < best.distance) best = {d, Parent{id, -1, -1}};
  }
  return best;
}

double GeodesicPropagator::distance(const SurfacePoint& p) const {
  double d = kInf;
  switch (p.kind) {
    case SurfacePoint::Kind::Vertex: return distance(p.element);
    case SurfacePoint::Kind::Edge: {
      const Eigen::Vector3d q = p.position(mesh_);
      const int h = mesh_.edgeHalfedge(p.element);
      for (const int g : {h, mesh_.twin(h)}) {
        if (!mesh_.isBoundaryHalfedge(g)) d = std::min(d, bestInFace(mesh_.face(g), q).distance);
      }
      break;
    }
    case SurfacePoint::Kind::Face: d = bestInFace(p.element, p.position(mesh_)).distance; break;
  }
  return d <= options_.maxDistance ? d : kInf;
}

PathEnd GeodesicPropagator::vertexEnd(int v, const Eigen::Vector3d& toward) const {
  PathEnd end;
  end.angleSum = angleSum_[v];
  if (toward.norm() == 0) return end;
  const Eigen::Vector3d dir = toward.normalized();
  const Eigen::Vector3d pv = mesh_.position(v);
  Eigen::Vector3d n = Eigen::Vector3d::Zero();  // the angle-weighted normal: the tangent plane
  double best = kInf, accumulated = 0;
  // The sector from the direction of halfedge `from` to that of `to` (one face): if dir lies in
  // it, its polar angle is the angle swept before the sector plus the angle within it.
  auto sector = [&](int from, int to) {
    const Eigen::Vector3d a = (mesh_.position(mesh_.head(from)) - pv).normalized();
    const Eigen::Vector3d b = (mesh_.position(mesh_.head(to)) - pv).normalized();
    const double corner = std::acos(std::clamp(a.dot(b), -1.0, 1.0));
    const double ta = std::acos(std::clamp(a.dot(dir), -1.0, 1.0));
    const double tb = std::acos(std::clamp(dir.dot(b), -1.0, 1.0));
    const double miss = std::abs(ta + tb - corner);
    if (miss < best) {
      best = miss;
      end.polarAngle = accumulated + ta;
    }
    accumulated += corner;
  };
  int prevOut = -1;
  mesh_.forEachOutgoing(v, [&](int h) {
    if (!mesh_.isBoundaryHalfedge(h)) {
      const Eigen::Vector3d a = mesh_.position(mesh_.head(h)) - pv;
      const Eigen::Vector3d b = mesh_.position(mesh_.tail(mesh_.prev(h))) - pv;
      n += std::atan2(a.cross(b).norm(), a.dot(b)) * a.cross(b).normalized();
      if (prevOut >= 0) sector(prevOut, h);  // face(h) spans from the previous halfedge to h
    }
    prevOut = h;
  });
  const int first = mesh_.vertexHalfedge(v);
  if (!mesh_.isBoundaryHalfedge(first)) sector(prevOut, first);  // close the fan of an interior vertex
  if (n.norm() > 0) n.normalize();
  const Eigen::Vector3d t = dir - dir.dot(n) * n;
  end.tangent = t.norm() > 0 ? Eigen::Vector3d(t.normalized()) : dir;
  return end;
}

/// Run state as path tracing reads it, from the propagator itself.
struct GeodesicPropagator::LiveState {
  const GeodesicPropagator& g;
  [[nodiscard]] const Window& window(int id) const { return g.windows_[static_cast<std::size_t>(id)]; }
  [[nodiscard]] std::size_t windowCount() const { return g.windows_.size(); }
  [[nodiscard]] const Parent& parent(int v) const { return g.parent_[static_cast<std::size_t>(v)]; }
  [[nodiscard]] bool isSource(int v) const { return g.isSource_[static_cast<std::size_t>(v)] != 0; }
  [[nodiscard]] const SurfacePoint& source(int k) const { return g.sources_[static_cast<std::size_t>(k)]; }
};

/// Run state as path tracing reads it, from a detached tree (one vertex source).
struct GeodesicPropagator::TreeState {
  const Tree& t;
  [[nodiscard]] const Window& window(int id) const { return t.windows_[static_cast<std::size_t>(id)]; }
  [[nodiscard]] std::size_t windowCount() const { return t.windows_.size(); }
  [[nodiscard]] const Parent& parent(int v) const {
    const auto it = std::lower_bound(t.vertices_.begin(), t.vertices_.end(), v);
    if (it == t.vertices_.end() || *it != v) throw SolverError("geodesic tree lost a vertex (internal error)");
    return t.parent_[static_cast<std::size_t>(it - t.vertices_.begin())];
  }
  [[nodiscard]] bool isSource(int v) const { return v == t.source_; }
  [[nodiscard]] const SurfacePoint& source(int /*k*/) const {
    throw SolverError("a geodesic tree has no face-point source (internal error)");
  }
};

GeodesicPath GeodesicPropagator::trace(const Parent& start, const SurfacePoint& target, double length, bool tie) const {
  return finishPath(tracePoints(LiveState{*this}, start, target), length, tie);
}

template <class State>
std::vector<SurfacePoint> GeodesicPropagator::tracePoints(const State& state, const Parent& start,
                                                          const SurfacePoint& target) const {
  std::vector<SurfacePoint> pts{target};
  std::vector<Eigen::Vector3d> pos{target.position(mesh_)};
  auto pushVertex = [&](int v) {
    if (pts.back().kind == SurfacePoint::Kind::Vertex && pts.back().element == v) return;
    pts.push_back(SurfacePoint::atVertex(v));
    pos.push_back(mesh_.position(v));
  };
  Parent p = start;
  const std::size_t guard = state.windowCount() + static_cast<std::size_t>(mesh_.numVertices()) + 8;
  for (std::size_t step = 0;; ++step) {
    if (step > guard) throw SolverError("geodesic path tracing did not reach the source (internal error)");
    if (p.window >= 0) {
      const Window& w = state.window(p.window);
      const int h = w.h;
      const double L = halfedgeLength(h);
      const Eigen::Vector3d A = mesh_.position(mesh_.tail(h));
      const Eigen::Vector3d e1 = (mesh_.position(mesh_.head(h)) - A) / L;
      const Eigen::Vector3d e2 = (mesh_.position(mesh_.tail(mesh_.prev(h))) - A - cx_[h] * e1) / cy_[h];
      const Eigen::Vector3d cur = pos.back();
      const Eigen::Vector2d q((cur - A).dot(e1), (cur - A).dot(e2));
      if (q.y() > 1e-12 * L) {
        const double x = std::clamp(q.x() + (w.sx - q.x()) * q.y() / (q.y() - w.sy), w.b0, w.b1);
        const int e = mesh_.edge(h);
        const bool forward = mesh_.edgeVertices(e).first == mesh_.tail(h);
        const double t = forward ? x / L : 1 - x / L;
        if (t <= 1e-12) {
          pushVertex(mesh_.edgeVertices(e).first);
        } else if (t >= 1 - 1e-12) {
          pushVertex(mesh_.edgeVertices(e).second);
        } else {
          pts.push_back(SurfacePoint::onEdge(e, t));
          pos.emplace_back(A + x * e1);
        }
      }
      if (w.parent >= 0) {
        p = Parent{w.parent, -1, -1};
        continue;
      }
      if (w.origin >= 0) {
        p = Parent{-1, w.origin, -1};
        continue;
      }
      p = Parent{-1, -1, -w.origin - 1};
      continue;
    }
    if (p.vertex >= 0) {
      pushVertex(p.vertex);
      if (state.isSource(p.vertex)) break;
      p = state.parent(p.vertex);
      continue;
    }
    if (p.source >= 0) {
      pts.push_back(state.source(p.source));
      break;
    }
    throw SolverError("geodesic path tracing lost its way (internal error)");
  }
  std::reverse(pts.begin(), pts.end());
  return pts;
}

GeodesicPath GeodesicPropagator::finishPath(std::vector<SurfacePoint> points, double length, bool tie) const {
  GeodesicPath path;
  path.points = std::move(points);
  path.length = length;
  path.tie = tie;
  if (path.points.size() >= 2) {
    const std::size_t n = path.points.size();
    const Eigen::Vector3d ds = path.points[1].position(mesh_) - path.points[0].position(mesh_);
    const Eigen::Vector3d dt = path.points[n - 2].position(mesh_) - path.points[n - 1].position(mesh_);
    if (path.points.front().kind == SurfacePoint::Kind::Vertex) {
      path.source = vertexEnd(path.points.front().element, ds);
    } else {
      path.source.tangent = ds.normalized();
    }
    if (path.points.back().kind == SurfacePoint::Kind::Vertex) {
      path.target = vertexEnd(path.points.back().element, dt);
    } else {
      path.target.tangent = dt.normalized();
    }
  }
  return path;
}

std::size_t GeodesicPropagator::Tree::bytes() const {
  return windows_.capacity() * sizeof(Window) +
         (faces_.capacity() + faceStart_.capacity() + faceWindows_.capacity() + vertices_.capacity()) * sizeof(int) +
         (faceLow_.capacity() + dist_.capacity()) * sizeof(double) + parent_.capacity() * sizeof(Parent);
}

double GeodesicPropagator::Tree::distanceOf(int v) const {
  const auto it = std::lower_bound(vertices_.begin(), vertices_.end(), v);
  return it != vertices_.end() && *it == v ? dist_[static_cast<std::size_t>(it - vertices_.begin())] : kInf;
}

GeodesicPropagator::Tree GeodesicPropagator::snapshot() const {
  if (sources_.size() != 1 || sources_[0].kind != SurfacePoint::Kind::Vertex) {
    throw InvalidInputError("only a run from one source vertex can be detached as a geodesic tree");
  }
  Tree t;
  t.source_ = sources_[0].element;
  t.windows_ = windows_;
  t.vertices_ = reachedVertices();
  t.dist_.reserve(t.vertices_.size());
  t.parent_.reserve(t.vertices_.size());
  for (const int v : t.vertices_) {
    t.dist_.push_back(dist_[static_cast<std::size_t>(v)]);
    t.parent_.push_back(parent_[static_cast<std::size_t>(v)]);
  }
  // (face, window id) of each window left, and (face, −1) for each face at a reached vertex.
  std::vector<std::pair<int, int>> byFace;
  byFace.reserve(windows_.size() + 6 * t.vertices_.size());
  for (std::size_t id = 0; id < windows_.size(); ++id) {
    const Window& w = windows_[id];
    if (w.b1 > w.b0) byFace.emplace_back(mesh_.face(w.h), static_cast<int>(id));
  }
  for (const int v : t.vertices_) {
    mesh_.forEachOutgoing(v, [&](int h) {
      if (!mesh_.isBoundaryHalfedge(h)) byFace.emplace_back(mesh_.face(h), -1);
    });
  }
  std::sort(byFace.begin(), byFace.end());
  byFace.erase(std::unique(byFace.begin(), byFace.end()), byFace.end());
  for (const auto& [f, id] : byFace) {
    if (t.faces_.empty() || t.faces_.back() != f) {
      t.faces_.push_back(f);
      t.faceStart_.push_back(static_cast<int>(t.faceWindows_.size()));
      double low = kInf;
      for (int k = 0; k < 3; ++k) low = std::min(low, t.distanceOf(mesh_.F()(f, k)));
      t.faceLow_.push_back(low);
    }
    if (id >= 0) {
      t.faceWindows_.push_back(id);
      t.faceLow_.back() = std::min(t.faceLow_.back(), windowKey(windows_[static_cast<std::size_t>(id)]));
    }
  }
  t.faceStart_.push_back(static_cast<int>(t.faceWindows_.size()));
  return t;
}

std::pair<Eigen::Vector2d, Eigen::Vector2d> GeodesicPropagator::faceFrameOf(int h) const {
  const int r = 3 * mesh_.face(h);
  if (h == r) return {Eigen::Vector2d(0, 0), Eigen::Vector2d(1, 0)};
  const Eigen::Vector2d B(halfedgeLength(r), 0), C(cx_[r], cy_[r]);
  const bool fromB = h == mesh_.next(r);  // h runs B → C, else C → A
  const Eigen::Vector2d o = fromB ? B : C;
  return {o, ((fromB ? C : Eigen::Vector2d(0, 0)) - o).normalized()};
}

Eigen::Vector2d GeodesicPropagator::toFaceFrame(int h, const Eigen::Vector2d& p) const {
  const auto [o, u] = faceFrameOf(h);
  return o + p.x() * u + p.y() * perp(u);
}

Eigen::Vector2d GeodesicPropagator::fromFaceFrame(int h, const Eigen::Vector2d& p) const {
  const auto [o, u] = faceFrameOf(h);
  return {(p - o).dot(u), (p - o).dot(perp(u))};
}

std::optional<GeodesicPath> GeodesicPropagator::meet(const Tree& a, const Tree& b,
                                                     const ExactGeodesicOptions& options) const {
  if (a.source_ < 0 || b.source_ < 0) throw InvalidInputError("cannot meet an empty geodesic tree");
  const double tieTol = options.tieTolerance * meanEdge_;
  std::vector<Meeting> near;  // meetings within the tie tolerance of the best so far
  double best = kInf;
  auto consider = [&](const Meeting& m) {
    if (!(m.distance <= best + tieTol)) return;
    best = std::min(best, m.distance);
    near.push_back(m);
  };
  // Vertices both runs reached.
  for (std::size_t i = 0, j = 0; i < a.vertices_.size() && j < b.vertices_.size();) {
    if (a.vertices_[i] < b.vertices_[j]) {
      ++i;
    } else if (b.vertices_[j] < a.vertices_[i]) {
      ++j;
    } else {
      const MeetingEnd end{a.vertices_[i], -1, -1, 0.0};
      consider({a.dist_[i] + b.dist_[j], end, end});
      ++i, ++j;
    }
  }
  const double tolerance = 1e-10 * meanEdge_;
  // Faces both runs reached. Each run's distance field in a face is given by the windows that
  // propagate into it and by its reached corners, each a (pseudo-)source in the face's plane; a
  // source of one run and one of the other meet along the segment between them when that
  // segment enters the face through the interval of each window involved.
  struct End {
    Eigen::Vector2d at;  // the source, in the face's frame
    double sigma;        // its distance
    MeetingEnd end;      // the window, or the corner vertex
  };
  std::vector<End> ea, eb;
  auto gather = [&](const Tree& t, std::size_t k, int f, std::vector<End>& out) {
    out.clear();
    const int r = 3 * f;
    const Eigen::Vector2d corners[3] = {{0, 0}, {halfedgeLength(r), 0}, {cx_[r], cy_[r]}};
    const int cv[3] = {mesh_.tail(r), mesh_.head(r), mesh_.tail(mesh_.prev(r))};
    for (int c = 0; c < 3; ++c) {
      const double d = t.distanceOf(cv[c]);
      if (d < kInf) out.push_back({corners[c], d, {cv[c], -1, -1, 0.0}});
    }
    for (int q = t.faceStart_[k]; q < t.faceStart_[k + 1]; ++q) {
      const int id = t.faceWindows_[static_cast<std::size_t>(q)];
      const Window& w = t.windows_[static_cast<std::size_t>(id)];
      out.push_back({toFaceFrame(w.h, {w.sx, w.sy}), w.sigma, {-1, id, mesh_.edge(w.h), 0.0}});
    }
  };
  // Where the segment from p to q enters face(h) through the window w of halfedge h: the edge
  // parameter of the crossing, or a negative number when it does not cross inside [b0, b1].
  auto crossing = [&](const Window& w, const Eigen::Vector2d& from, const Eigen::Vector2d& to) {
    const Eigen::Vector2d p = fromFaceFrame(w.h, from), q = fromFaceFrame(w.h, to);
    const double L = halfedgeLength(w.h);
    // A source on the edge's line sends its rays along the edge to an end, which is a corner
    // source of its own; taken here, rounding would let the segment cross anywhere.
    if (p.y() > -1e-12 * (L + p.norm())) return -1.0;
    if (q.y() < -1e-12 * L) return -1.0;  // the segment must reach the edge
    const double x = p.x() + (q.x() - p.x()) * (-p.y()) / (std::max(q.y(), 0.0) - p.y());
    const double slack = 1e-12 * L;
    if (x < w.b0 - slack || x > w.b1 + slack) return -1.0;
    const double xc = std::clamp(x, 0.0, L);
    const int e = mesh_.edge(w.h);
    return mesh_.edgeVertices(e).first == mesh_.tail(w.h) ? xc / L : 1 - xc / L;
  };
  for (std::size_t i = 0, j = 0; i < a.faces_.size() && j < b.faces_.size();) {
    const int f = a.faces_[i];
    if (f < b.faces_[j]) {
      ++i;
      continue;
    }
    if (b.faces_[j] < f) {
      ++j;
      continue;
    }
    // Every path of length v is met in the face of its midpoint (with a slack for rounding),
    // where both runs' least distances are at most v / 2: faces farther from the middle are skipped.
    if (std::max(a.faceLow_[i], b.faceLow_[j]) <= 0.5 * (best + tieTol) + tolerance) {
      gather(a, i, f, ea);
      gather(b, j, f, eb);
      for (const End& x : ea) {
        for (const End& y : eb) {
          if (x.end.vertex >= 0 && x.end.vertex == y.end.vertex) continue;  // a vertex meeting
          const double d = x.sigma + y.sigma + (x.at - y.at).norm();
          if (!(d <= best + tieTol)) continue;
          Meeting m{d, x.end, y.end};
          if (x.end.window >= 0) {
            m.a.t = crossing(a.windows_[static_cast<std::size_t>(x.end.window)], x.at, y.at);
            if (m.a.t < 0) continue;
          }
          if (y.end.window >= 0) {
            m.b.t = crossing(b.windows_[static_cast<std::size_t>(y.end.window)], y.at, x.at);
            if (m.b.t < 0) continue;
          }
          consider(m);
        }
      }
    }
    ++i;
    ++j;
  }
  if (!(best < options.maxDistance)) return std::nullopt;
  std::size_t bi = 0;
  for (std::size_t k = 0; k < near.size(); ++k) {
    if (near[k].distance < near[bi].distance) bi = k;
  }
  GeodesicPath path = joinAt(a, b, near[bi]);
  path.length = best;
  std::vector<Eigen::Vector3d> pos;
  for (const auto& p : path.points) pos.push_back(p.position(mesh_));
  auto distanceToPath = [&](const Eigen::Vector3d& q) {
    double d = pos.size() == 1 ? (q - pos[0]).norm() : kInf;
    for (std::size_t i = 0; i + 1 < pos.size(); ++i) d = std::min(d, pointSegmentDistance(q, pos[i], pos[i + 1]));
    return d;
  };
  auto where = [&](const MeetingEnd& e) {
    return e.window < 0 ? mesh_.position(e.vertex) : SurfacePoint::onEdge(e.edge, e.t).position(mesh_);
  };
  const double separation = options.tieSeparation * meanEdge_;
  for (std::size_t k = 0; k < near.size() && !path.tie; ++k) {
    const Meeting& m = near[k];
    if (k == bi || m.distance > best + tieTol) continue;
    const double off = std::max(distanceToPath(where(m.a)), distanceToPath(where(m.b)));
    if (off <= 1e-9 * meanEdge_) continue;  // the same path, met in another face
    if (off > separation) {
      path.tie = true;
      break;
    }
    const GeodesicPath other = joinAt(a, b, m);
    std::vector<Eigen::Vector3d> po;
    for (const auto& p : other.points) po.push_back(p.position(mesh_));
    if (polylineHausdorff(pos, po) > separation) path.tie = true;
  }
  return path;
}

GeodesicPath GeodesicPropagator::joinAt(const Tree& a, const Tree& b, const Meeting& m) const {
  auto half = [&](const TreeState& s, const MeetingEnd& e) {
    if (e.window >= 0) {
      // As tracePoints() does for the points it crosses, an edge point at rounding distance from
      // an end is that end vertex.
      const auto [v0, v1] = mesh_.edgeVertices(e.edge);
      const SurfacePoint at = e.t <= 1e-12       ? SurfacePoint::atVertex(v0)
                              : e.t >= 1 - 1e-12 ? SurfacePoint::atVertex(v1)
                                                 : SurfacePoint::onEdge(e.edge, e.t);
      return tracePoints(s, Parent{e.window, -1, -1}, at);
    }
    if (s.isSource(e.vertex)) return std::vector<SurfacePoint>{SurfacePoint::atVertex(e.vertex)};
    return tracePoints(s, s.parent(e.vertex), SurfacePoint::atVertex(e.vertex));
  };
  std::vector<SurfacePoint> pts = half(TreeState{a}, m.a);
  const std::vector<SurfacePoint> hb = half(TreeState{b}, m.b);
  for (std::size_t k = hb.size(); k-- > 0;) {
    const SurfacePoint& p = hb[k];
    const SurfacePoint& last = pts.back();
    const bool repeat =
        p.kind == SurfacePoint::Kind::Vertex && last.kind == SurfacePoint::Kind::Vertex && p.element == last.element;
    if (!repeat) pts.push_back(p);
  }
  return finishPath(std::move(pts), m.distance, false);
}

GeodesicPath GeodesicPropagator::pathTo(int v) const {
  const double d = distance(v);
  if (!(d < kInf)) {
    throw InvalidInputError("vertex " + std::to_string(v) + " is beyond the geodesic distance bound (or unreachable)");
  }
  return trace(parent_[v], SurfacePoint::atVertex(v), d, hasTie(v));
}

GeodesicPath GeodesicPropagator::pathTo(const SurfacePoint& p) const {
  if (p.kind == SurfacePoint::Kind::Vertex) return pathTo(p.element);
  const Eigen::Vector3d q = p.position(mesh_);
  Candidate best{kInf, Parent{}};
  if (p.kind == SurfacePoint::Kind::Edge) {
    const int h = mesh_.edgeHalfedge(p.element);
    for (const int g : {h, mesh_.twin(h)}) {
      if (mesh_.isBoundaryHalfedge(g)) continue;
      const Candidate c = bestInFace(mesh_.face(g), q);
      if (c.distance < best.distance) best = c;
    }
  } else {
    best = bestInFace(p.element, q);
  }
  if (!(best.distance <= options_.maxDistance)) {
    throw InvalidInputError("the target point is beyond the geodesic distance bound (or unreachable)");
  }
  return trace(best.parent, p, best.distance, false);
}

ExactGeodesicResult computeExactGeodesic(const Mesh& mesh, const std::vector<SurfacePoint>& sources,
                                         const ExactGeodesicOptions& options) {
  GeodesicPropagator g(mesh);
  g.propagate(sources, options);
  ExactGeodesicResult r;
  r.distance = g.distances();
  r.tie.assign(static_cast<std::size_t>(mesh.numVertices()), 0);
  for (int v = 0; v < mesh.numVertices(); ++v) r.tie[static_cast<std::size_t>(v)] = g.hasTie(v) ? 1 : 0;
  r.stats = g.stats();
  return r;
}

}  // namespace nrg
