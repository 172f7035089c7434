// Triangle-to-triangle maps through a common reference triangle: the boundary by arc length, the
// inside by mean value coordinates (M. S. Floater, "Mean value coordinates", CAGD 20, 2003; the
// weights are positive, so the map onto a convex domain is bijective, Floater 2003 / Tutte 1963).
#include "nrg/correspond/patch_map.h"

#include "nrg/core/errors.h"

#include <Eigen/Geometry>
#include <Eigen/Sparse>
#include <Eigen/SparseLU>

#include <algorithm>
#include <cmath>

namespace nrg {

namespace {

const Eigen::Vector2d kCorner[3] = {{0.0, 0.0}, {1.0, 0.0}, {0.5, 0.8660254037844386}};

int localIndex(const std::vector<int>& sorted, int v) {
  const auto it = std::lower_bound(sorted.begin(), sorted.end(), v);
  return it != sorted.end() && *it == v ? static_cast<int>(it - sorted.begin()) : -1;
}

}  // namespace

TriangleParameterization parameterizeTrianglePatch(const Mesh& mesh, const TrianglePatchBoundary& p) {
  const int n = static_cast<int>(p.loop.size());
  if (n < 3 || !(0 <= p.corners[0] && p.corners[0] < p.corners[1] && p.corners[1] < p.corners[2] && p.corners[2] < n)) {
    throw InvalidInputError("triangle parameterization: need a loop of ≥ 3 vertices and 3 increasing corner positions");
  }
  TriangleParameterization r;
  r.faces = p.faces;
  for (const int f : p.faces) {
    for (int k = 0; k < 3; ++k) r.vertices.push_back(mesh.F()(f, k));
  }
  std::sort(r.vertices.begin(), r.vertices.end());
  r.vertices.erase(std::unique(r.vertices.begin(), r.vertices.end()), r.vertices.end());
  const int m = static_cast<int>(r.vertices.size());
  r.uv.setZero(m, 2);

  // The boundary: each side from corner k to corner k+1 by arc length.
  std::vector<char> fixed(static_cast<std::size_t>(m), 0);
  for (int side = 0; side < 3; ++side) {
    const int from = p.corners[static_cast<std::size_t>(side)];
    const int to = side < 2 ? p.corners[static_cast<std::size_t>(side) + 1] : p.corners[0] + n;
    std::vector<double> s(1, 0.0);
    for (int i = from; i < to; ++i) {
      s.push_back(s.back() + (mesh.position(p.loop[static_cast<std::size_t>((i + 1) % n)]) -
                              mesh.position(p.loop[static_cast<std::size_t>(i % n)]))
                                 .norm());
    }
    const double total = s.back();
    for (int i = from; i < to; ++i) {
      const int li = localIndex(r.vertices, p.loop[static_cast<std::size_t>(i % n)]);
      if (li < 0 || fixed[static_cast<std::size_t>(li)]) continue;  // not on an inside face, or seen already
      const double t = total > 0 ? s[static_cast<std::size_t>(i - from)] / total : 0.0;
      r.uv.row(li) = ((1 - t) * kCorner[side] + t * kCorner[(side + 1) % 3]).transpose();
      fixed[static_cast<std::size_t>(li)] = 1;
    }
  }

  // Mean value weights w_ij = (tan(α/2) + tan(β/2)) / |x_i − x_j| over the inside faces.
  std::vector<Eigen::Triplet<double>> t;
  Eigen::MatrixX2d rhs = Eigen::MatrixX2d::Zero(m, 2);
  std::vector<double> diag(static_cast<std::size_t>(m), 0.0);
  for (const int f : p.faces) {
    int id[3];
    Eigen::Vector3d x[3];
    for (int k = 0; k < 3; ++k) {
      id[k] = localIndex(r.vertices, mesh.F()(f, k));
      x[k] = mesh.position(mesh.F()(f, k));
    }
    for (int k = 0; k < 3; ++k) {
      const int i = id[k];
      if (fixed[static_cast<std::size_t>(i)]) continue;
      const Eigen::Vector3d e1 = x[(k + 1) % 3] - x[k], e2 = x[(k + 2) % 3] - x[k];
      const double l1 = e1.norm(), l2 = e2.norm();
      if (!(l1 > 0) || !(l2 > 0)) continue;
      const double angle = std::atan2(e1.cross(e2).norm(), e1.dot(e2));
      const double tanHalf = std::tan(0.5 * angle);
      const int js[2] = {id[(k + 1) % 3], id[(k + 2) % 3]};
      const double ws[2] = {tanHalf / l1, tanHalf / l2};
      for (int q = 0; q < 2; ++q) {
        diag[static_cast<std::size_t>(i)] += ws[q];
        if (fixed[static_cast<std::size_t>(js[q])]) {
          rhs.row(i) += ws[q] * r.uv.row(js[q]);
        } else {
          t.emplace_back(i, js[q], -ws[q]);
        }
      }
    }
  }
  bool anyFree = false;
  for (int i = 0; i < m; ++i) {
    if (fixed[static_cast<std::size_t>(i)]) {
      t.emplace_back(i, i, 1.0);
      rhs.row(i) = r.uv.row(i);
    } else {
      anyFree = true;
      // A free vertex without weights (all its angles degenerate) stays put at the centroid.
      t.emplace_back(i, i, diag[static_cast<std::size_t>(i)] > 0 ? diag[static_cast<std::size_t>(i)] : 1.0);
      if (!(diag[static_cast<std::size_t>(i)] > 0)) rhs.row(i) = (kCorner[0] + kCorner[1] + kCorner[2]).transpose() / 3;
    }
  }
  if (anyFree) {
    Eigen::SparseMatrix<double> A(m, m);
    A.setFromTriplets(t.begin(), t.end());
    Eigen::SparseLU<Eigen::SparseMatrix<double>> lu;
    lu.compute(A);
    if (lu.info() != Eigen::Success) throw SolverError("triangle parameterization: the mean value system is singular");
    r.uv = lu.solve(rhs);
  }
  return r;
}

std::vector<MappedPoint> mapThroughReference(const TriangleParameterization& s, const Mesh& target,
                                             const TriangleParameterization& tp) {
  std::vector<MappedPoint> out(s.vertices.size());
  struct Tri {
    int face;
    Eigen::Vector2d a, b, c;
    double det;
  };
  std::vector<Tri> tris;
  for (const int f : tp.faces) {
    Tri q{f, {}, {}, {}, 0};
    q.a = tp.uv.row(localIndex(tp.vertices, target.F()(f, 0))).transpose();
    q.b = tp.uv.row(localIndex(tp.vertices, target.F()(f, 1))).transpose();
    q.c = tp.uv.row(localIndex(tp.vertices, target.F()(f, 2))).transpose();
    const Eigen::Vector2d u = q.b - q.a, v = q.c - q.a;
    q.det = u.x() * v.y() - u.y() * v.x();
    tris.push_back(q);
  }
  for (std::size_t i = 0; i < s.vertices.size(); ++i) {
    const Eigen::Vector2d x = s.uv.row(static_cast<Eigen::Index>(i)).transpose();
    double best = -1e300;
    int bestFace = -1;
    Eigen::Vector3d bestBary = Eigen::Vector3d::Zero();
    for (const auto& q : tris) {
      if (std::abs(q.det) < 1e-300) continue;
      const Eigen::Vector2d d = x - q.a, u = q.b - q.a, v = q.c - q.a;
      const double b1 = (d.x() * v.y() - d.y() * v.x()) / q.det;
      const double b2 = (u.x() * d.y() - u.y() * d.x()) / q.det;
      const Eigen::Vector3d b(1 - b1 - b2, b1, b2);
      const double score = b.minCoeff();
      if (score > best) {
        best = score;
        bestFace = q.face;
        bestBary = b;
        if (score >= 0) break;
      }
    }
    if (bestFace < 0) continue;
    // Outside every face (a border point against a degenerate sliver): clamp onto the nearest face.
    bestBary = bestBary.cwiseMax(0.0);
    bestBary /= bestBary.sum();
    auto& m = out[i];
    m.covered = true;
    m.point = SurfacePoint::inFace(bestFace, bestBary);
    Eigen::Index k = 0;
    bestBary.maxCoeff(&k);
    m.vertex = target.F()(bestFace, static_cast<int>(k));
  }
  return out;
}

}  // namespace nrg
