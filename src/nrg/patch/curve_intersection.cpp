// Curve–curve meeting tests in barycentric face coordinates (segment intersection is affine
// invariant), for Definition 2(i) of Huang, Guibas & Mitra 2014.
#include "nrg/patch/curve_intersection.h"

#include "nrg/core/errors.h"

#include <algorithm>
#include <cmath>
#include <iterator>

namespace nrg {

namespace {

constexpr double kEps = 1e-12;  // in barycentric units (the face has unit size)

std::vector<int> facesAround(const Mesh& mesh, const SurfacePoint& p) {
  std::vector<int> out;
  switch (p.kind) {
    case SurfacePoint::Kind::Vertex:
      mesh.forEachOutgoing(p.element, [&](int h) {
        if (!mesh.isBoundaryHalfedge(h)) out.push_back(mesh.face(h));
      });
      break;
    case SurfacePoint::Kind::Edge: {
      const int h = mesh.edgeHalfedge(p.element);
      for (const int g : {h, mesh.twin(h)}) {
        if (!mesh.isBoundaryHalfedge(g)) out.push_back(mesh.face(g));
      }
      break;
    }
    case SurfacePoint::Kind::Face: out.push_back(p.element); break;
  }
  std::sort(out.begin(), out.end());
  return out;
}

Eigen::Vector3d barycentricIn(const Mesh& mesh, int f, const SurfacePoint& p) {
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  auto slot = [&](int v) {
    for (int k = 0; k < 3; ++k) {
      if (mesh.F()(f, k) == v) return k;
    }
    throw InvalidInputError("a curve point does not lie on the face of its segment");
  };
  switch (p.kind) {
    case SurfacePoint::Kind::Vertex: b[slot(p.element)] = 1; break;
    case SurfacePoint::Kind::Edge: {
      const auto [u, w] = mesh.edgeVertices(p.element);
      b[slot(u)] = 1 - p.t;
      b[slot(w)] += p.t;
      break;
    }
    case SurfacePoint::Kind::Face: b = p.barycentric; break;
  }
  return b;
}

double orient(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c) {
  const Eigen::Vector2d u = b - a, w = c - a;
  return u.x() * w.y() - u.y() * w.x();
}

bool onSegment(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& p) {
  return p.x() >= std::min(a.x(), b.x()) - kEps && p.x() <= std::max(a.x(), b.x()) + kEps &&
         p.y() >= std::min(a.y(), b.y()) - kEps && p.y() <= std::max(a.y(), b.y()) + kEps;
}

// Closed segments ab and cd share a point (within kEps).
bool segmentsMeet(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c,
                  const Eigen::Vector2d& d) {
  const double d1 = orient(c, d, a), d2 = orient(c, d, b), d3 = orient(a, b, c), d4 = orient(a, b, d);
  if ((d1 > kEps && d2 > kEps) || (d1 < -kEps && d2 < -kEps)) return false;
  if ((d3 > kEps && d4 > kEps) || (d3 < -kEps && d4 < -kEps)) return false;
  if (std::abs(d1) > kEps && std::abs(d2) > kEps && std::abs(d3) > kEps && std::abs(d4) > kEps) return true;
  return (std::abs(d1) <= kEps && onSegment(c, d, a)) || (std::abs(d2) <= kEps && onSegment(c, d, b)) ||
         (std::abs(d3) <= kEps && onSegment(a, b, c)) || (std::abs(d4) <= kEps && onSegment(a, b, d));
}

}  // namespace

CurveIntersectionTester::CurveIntersectionTester(const Mesh& mesh,
                                                 const std::vector<std::vector<SurfacePoint>>& curves) {
  curves_.resize(curves.size());
  for (std::size_t i = 0; i < curves.size(); ++i) {
    const auto& pts = curves[i];
    Curve& c = curves_[i];
    for (const SurfacePoint& p : pts) {
      if (p.kind == SurfacePoint::Kind::Vertex) c.vertices.push_back(p.element);
    }
    std::sort(c.vertices.begin(), c.vertices.end());
    if (!pts.empty()) {
      if (pts.front().kind == SurfacePoint::Kind::Vertex) c.first = pts.front().element;
      if (pts.back().kind == SurfacePoint::Kind::Vertex) c.last = pts.back().element;
    }
    std::vector<int> prevFaces = pts.empty() ? std::vector<int>{} : facesAround(mesh, pts.front());
    for (std::size_t k = 1; k < pts.size(); ++k) {
      std::vector<int> faces = facesAround(mesh, pts[k]), common;
      std::set_intersection(prevFaces.begin(), prevFaces.end(), faces.begin(), faces.end(), std::back_inserter(common));
      for (const int f : common) {
        const Eigen::Vector3d bp = barycentricIn(mesh, f, pts[k - 1]), bq = barycentricIn(mesh, f, pts[k]);
        const int pv = pts[k - 1].kind == SurfacePoint::Kind::Vertex ? pts[k - 1].element : -1;
        const int qv = pts[k].kind == SurfacePoint::Kind::Vertex ? pts[k].element : -1;
        c.segments.push_back({f, bp.tail<2>(), bq.tail<2>(), pv, qv});
      }
      prevFaces = std::move(faces);
    }
    std::stable_sort(c.segments.begin(), c.segments.end(),
                     [](const Segment& x, const Segment& y) { return x.face < y.face; });
  }
}

bool CurveIntersectionTester::meet(int i, int j) const {
  const Curve& x = curves_[static_cast<std::size_t>(i)];
  const Curve& y = curves_[static_cast<std::size_t>(j)];
  // A common end vertex (adjacent curves of a loop share one).
  auto isEndOf = [](const Curve& c, int v) { return v >= 0 && (v == c.first || v == c.last); };
  auto shared = [&](int v) { return isEndOf(x, v) && isEndOf(y, v); };
  // Vertices both curves pass through, other than a common end.
  {
    auto a = x.vertices.begin(), b = y.vertices.begin();
    while (a != x.vertices.end() && b != y.vertices.end()) {
      if (*a < *b) {
        ++a;
      } else if (*b < *a) {
        ++b;
      } else {
        if (!shared(*a)) return true;
        ++a;
        ++b;
      }
    }
  }
  // Segments in common faces.
  auto sa = x.segments.begin(), sb = y.segments.begin();
  while (sa != x.segments.end() && sb != y.segments.end()) {
    if (sa->face < sb->face) {
      ++sa;
      continue;
    }
    if (sb->face < sa->face) {
      ++sb;
      continue;
    }
    const int f = sa->face;
    auto ea = sa, eb = sb;
    while (ea != x.segments.end() && ea->face == f) ++ea;
    while (eb != y.segments.end() && eb->face == f) ++eb;
    for (auto s = sa; s != ea; ++s) {
      for (auto t = sb; t != eb; ++t) {
        // Two segments leaving a common end vertex touch there; they meet only if they overlap.
        int common = -1;
        for (const int v : {s->pv, s->qv}) {
          if (v >= 0 && shared(v) && (v == t->pv || v == t->qv)) common = v;
        }
        if (common >= 0) {
          const Eigen::Vector2d o = s->pv == common ? s->p : s->q, u = (s->pv == common ? s->q : s->p) - o;
          const Eigen::Vector2d w = (t->pv == common ? t->q : t->p) - o;
          if (std::abs(u.x() * w.y() - u.y() * w.x()) <= kEps && u.dot(w) > 0) return true;
          continue;
        }
        if (segmentsMeet(s->p, s->q, t->p, t->q)) return true;
      }
    }
    sa = ea;
    sb = eb;
  }
  return false;
}

}  // namespace nrg
