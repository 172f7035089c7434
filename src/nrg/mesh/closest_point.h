// Exact closest points on a triangle mesh (or soup), through a kd-tree over the face centroids.
#pragma once

#include "nrg/mesh/mesh.h"

#include <Eigen/Core>

#include <memory>

namespace nrg {

/// The point of a triangle set closest to a query.
struct ClosestPoint {
  int face = -1;                                          ///< the face it lies in
  Eigen::Vector3d barycentric = Eigen::Vector3d::Zero();  ///< with respect to F(face, 0..2), summing to 1
  Eigen::Vector3d point = Eigen::Vector3d::Zero();        ///< its position (mesh units)
  double distance = 0;                                    ///< Euclidean distance from the query (mesh units)
};

/// The closest point of triangle (a, b, c) to p, as barycentric coordinates (Ericson,
/// Real-Time Collision Detection, 2005, Sec. 5.1.5). Degenerate triangles are handled.
[[nodiscard]] Eigen::Vector3d closestPointOnTriangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                                     const Eigen::Vector3d& b, const Eigen::Vector3d& c);

/// Closest-point queries on a fixed set of triangles (#V × 3 positions, #F × 3 faces), exact: the
/// kd-tree over face centroids is searched within the distance of a first candidate plus the
/// largest centroid-to-corner radius, so no nearer face is missed. The positions and faces are
/// copied. Throws InvalidInputError for an empty face set or a face id out of range.
class TriangleClosestPoints {
 public:
  TriangleClosestPoints(const Positions& V, const Faces& F);
  ~TriangleClosestPoints();
  TriangleClosestPoints(const TriangleClosestPoints&) = delete;
  TriangleClosestPoints& operator=(const TriangleClosestPoints&) = delete;

  /// The closest point to q. Thread-safe (queries do not modify the index).
  [[nodiscard]] ClosestPoint query(const Eigen::Vector3d& q) const;

 private:
  struct Index;
  std::unique_ptr<Index> index_;
};

}  // namespace nrg
