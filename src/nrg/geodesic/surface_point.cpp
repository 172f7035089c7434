#include "nrg/geodesic/surface_point.h"

namespace nrg {

Eigen::Vector3d SurfacePoint::position(const Mesh& mesh) const {
  switch (kind) {
    case Kind::Vertex: return mesh.position(element);
    case Kind::Edge: {
      const auto [a, b] = mesh.edgeVertices(element);
      return (1 - t) * mesh.position(a) + t * mesh.position(b);
    }
    case Kind::Face:
      return barycentric[0] * mesh.position(mesh.F()(element, 0)) +
             barycentric[1] * mesh.position(mesh.F()(element, 1)) +
             barycentric[2] * mesh.position(mesh.F()(element, 2));
  }
  return Eigen::Vector3d::Zero();
}

}  // namespace nrg
