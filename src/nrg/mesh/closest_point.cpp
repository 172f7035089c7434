// Closest points on triangles: Ericson, "Real-Time Collision Detection" (2005), Sec. 5.1.5, with
// a centroid kd-tree (nanoflann) bounding the search.
#include "nrg/mesh/closest_point.h"

#include "nrg/core/errors.h"
#include "nrg/mesh/point_kd_tree.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <utility>
#include <vector>

namespace nrg {

Eigen::Vector3d closestPointOnTriangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                       const Eigen::Vector3d& c) {
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return {1, 0, 0};
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return {0, 1, 0};
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) {
    const double v = d1 - d3 > 0 ? d1 / (d1 - d3) : 0.0;
    return {1 - v, v, 0};
  }
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return {0, 0, 1};
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) {
    const double w = d2 - d6 > 0 ? d2 / (d2 - d6) : 0.0;
    return {1 - w, 0, w};
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0) {
    const double den = (d4 - d3) + (d5 - d6);
    const double w = den > 0 ? (d4 - d3) / den : 0.0;
    return {0, 1 - w, w};
  }
  const double den = va + vb + vc;
  if (!(den > 0)) {  // degenerate (collinear) triangle: the best of its three edges
    Eigen::Vector3d best(1, 0, 0);
    double bestD = (p - a).squaredNorm();
    const Eigen::Vector3d P[3] = {a, b, c};
    for (int e = 0; e < 3; ++e) {
      const Eigen::Vector3d& u = P[e];
      const Eigen::Vector3d& w = P[(e + 1) % 3];
      const double len2 = (w - u).squaredNorm();
      const double s = len2 > 0 ? std::clamp((p - u).dot(w - u) / len2, 0.0, 1.0) : 0.0;
      const double d = (p - (u + s * (w - u))).squaredNorm();
      if (d < bestD) {
        bestD = d;
        best.setZero();
        best[e] = 1 - s;
        best[(e + 1) % 3] = s;
      }
    }
    return best;
  }
  const double v = vb / den, w = vc / den;
  return {1 - v - w, v, w};
}

struct TriangleClosestPoints::Index {
  Positions V;
  Faces F;
  Positions centroids;
  double radius = 0;  // largest centroid-to-corner distance
  detail::PositionCloud cloud{centroids};
  detail::PositionTree tree{3, cloud, nanoflann::KDTreeSingleIndexAdaptorParams(16)};
  Index(Positions v, Faces f, Positions c) : V(std::move(v)), F(std::move(f)), centroids(std::move(c)) {}

  [[nodiscard]] ClosestPoint at(int f, const Eigen::Vector3d& q) const {
    const Eigen::Vector3d a = V.row(F(f, 0)).transpose(), b = V.row(F(f, 1)).transpose(),
                          c = V.row(F(f, 2)).transpose();
    ClosestPoint r;
    r.face = f;
    r.barycentric = closestPointOnTriangle(q, a, b, c);
    r.point = r.barycentric[0] * a + r.barycentric[1] * b + r.barycentric[2] * c;
    r.distance = (r.point - q).norm();
    return r;
  }
};

TriangleClosestPoints::TriangleClosestPoints(const Positions& V, const Faces& F) {
  if (F.rows() == 0) throw InvalidInputError("closest points: the triangle set is empty");
  if (F.minCoeff() < 0 || F.maxCoeff() >= V.rows()) {
    throw InvalidInputError("closest points: a face refers to a vertex outside the " + std::to_string(V.rows()) +
                            " positions");
  }
  Positions c(F.rows(), 3);
  double radius = 0;
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const Eigen::RowVector3d m = (V.row(F(f, 0)) + V.row(F(f, 1)) + V.row(F(f, 2))) / 3.0;
    c.row(f) = m;
    for (int k = 0; k < 3; ++k) radius = std::max(radius, (V.row(F(f, k)) - m).norm());
  }
  index_ = std::make_unique<Index>(V, F, std::move(c));
  index_->radius = radius;
  index_->tree.buildIndex();
}

TriangleClosestPoints::~TriangleClosestPoints() = default;

ClosestPoint TriangleClosestPoints::query(const Eigen::Vector3d& q) const {
  const Index& x = *index_;
  const double p[3] = {q.x(), q.y(), q.z()};
  std::size_t id = 0;
  double d2 = 0;
  x.tree.knnSearch(p, 1, &id, &d2);
  ClosestPoint best = x.at(static_cast<int>(id), q);
  // Any face holding a nearer point has its centroid within best.distance + radius of q.
  const double r = best.distance + x.radius;
  std::vector<std::pair<std::size_t, double>> found;
  nanoflann::SearchParams params;
  params.sorted = false;
  x.tree.radiusSearch(p, r * r * (1 + 1e-12) + 1e-300, found, params);
  for (const auto& [f, dist2] : found) {
    (void)dist2;
    const ClosestPoint c = x.at(static_cast<int>(f), q);
    if (c.distance < best.distance || (c.distance == best.distance && c.face < best.face)) best = c;
  }
  return best;
}

}  // namespace nrg
