// A point on a mesh surface: a vertex, a point on an edge, or a point inside a face.
#pragma once

#include "nrg/mesh/mesh.h"

#include <Eigen/Core>

namespace nrg {

/// A point on the surface, tagged by the simplex it lies on. Geodesic paths are sequences of
/// these (the representation Sec. 3.1(c) perturbs).
struct SurfacePoint {
  enum class Kind { Vertex, Edge, Face };
  Kind kind = Kind::Vertex;
  int element = -1;  ///< vertex id, edge id or face id, by kind
  /// Edge: position along the edge, 0 at edgeVertices(e).first and 1 at .second.
  double t = 0;
  /// Face: barycentric coordinates with respect to F(f,0), F(f,1), F(f,2) (sum 1).
  Eigen::Vector3d barycentric = Eigen::Vector3d::Zero();

  /// A vertex point.
  [[nodiscard]] static SurfacePoint atVertex(int v) { return {Kind::Vertex, v, 0, Eigen::Vector3d::Zero()}; }
  /// A point on edge e at parameter t ∈ [0, 1].
  [[nodiscard]] static SurfacePoint onEdge(int e, double t) { return {Kind::Edge, e, t, Eigen::Vector3d::Zero()}; }
  /// A point in face f with barycentric coordinates b.
  [[nodiscard]] static SurfacePoint inFace(int f, const Eigen::Vector3d& b) { return {Kind::Face, f, 0, b}; }

  /// The point's position in space.
  [[nodiscard]] Eigen::Vector3d position(const Mesh& mesh) const;
};

}  // namespace nrg
