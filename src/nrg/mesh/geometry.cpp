// Face areas and normals, angle-weighted vertex normals (Thürmer & Wüthrich 1998), edge lengths.
#include "nrg/mesh/geometry.h"

#include <Eigen/Geometry>

#include <cmath>

namespace nrg {

Eigen::VectorXd faceAreas(const Mesh& mesh) {
  const auto& V = mesh.V();
  const auto& F = mesh.F();
  Eigen::VectorXd A(mesh.numFaces());
  for (int f = 0; f < mesh.numFaces(); ++f) {
    const Eigen::Vector3d a = V.row(F(f, 0)), b = V.row(F(f, 1)), c = V.row(F(f, 2));
    A[f] = 0.5 * (b - a).cross(c - a).norm();
  }
  return A;
}

double totalArea(const Mesh& mesh) {
  return faceAreas(mesh).sum();
}

Positions faceNormals(const Mesh& mesh) {
  const auto& V = mesh.V();
  const auto& F = mesh.F();
  Positions N(mesh.numFaces(), 3);
  for (int f = 0; f < mesh.numFaces(); ++f) {
    const Eigen::Vector3d a = V.row(F(f, 0)), b = V.row(F(f, 1)), c = V.row(F(f, 2));
    Eigen::Vector3d n = (b - a).cross(c - a);
    const double len = n.norm();
    N.row(f) = len > 0 ? Eigen::Vector3d(n / len) : Eigen::Vector3d::Zero();
  }
  return N;
}

Positions vertexNormals(const Mesh& mesh) {
  const auto& V = mesh.V();
  const auto& F = mesh.F();
  const Positions FN = faceNormals(mesh);
  Positions N = Positions::Zero(mesh.numVertices(), 3);
  for (int f = 0; f < mesh.numFaces(); ++f) {
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d p = V.row(F(f, k));
      const Eigen::Vector3d u = Eigen::Vector3d(V.row(F(f, (k + 1) % 3))) - p;
      const Eigen::Vector3d w = Eigen::Vector3d(V.row(F(f, (k + 2) % 3))) - p;
      const double angle = std::atan2(u.cross(w).norm(), u.dot(w));
      N.row(F(f, k)) += angle * FN.row(f);
    }
  }
  for (int v = 0; v < mesh.numVertices(); ++v) {
    const double len = N.row(v).norm();
    if (len > 0) N.row(v) /= len;
  }
  return N;
}

Eigen::VectorXd edgeLengths(const Mesh& mesh) {
  Eigen::VectorXd L(mesh.numEdges());
  for (int e = 0; e < mesh.numEdges(); ++e) {
    const auto [a, b] = mesh.edgeVertices(e);
    L[e] = (mesh.V().row(a) - mesh.V().row(b)).norm();
  }
  return L;
}

double meanEdgeLength(const Mesh& mesh) {
  return mesh.numEdges() == 0 ? 0.0 : edgeLengths(mesh).mean();
}

BoundingBox boundingBox(const Positions& V) {
  BoundingBox box;
  if (V.rows() == 0) return box;
  box.min = V.colwise().minCoeff().transpose();
  box.max = V.colwise().maxCoeff().transpose();
  return box;
}

BoundingBox boundingBox(const Mesh& mesh) {
  return boundingBox(mesh.V());
}

Positions areaWeightedNormals(const Positions& V, const Faces& F) {
  Positions N = Positions::Zero(V.rows(), 3);
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const Eigen::Vector3d a = V.row(F(f, 0)), b = V.row(F(f, 1)), c = V.row(F(f, 2));
    const Eigen::Vector3d n = (b - a).cross(c - a);
    for (int k = 0; k < 3; ++k) N.row(F(f, k)) += n.transpose();
  }
  for (Eigen::Index v = 0; v < N.rows(); ++v) {
    const double len = N.row(v).norm();
    if (len > 0) N.row(v) /= len;
  }
  return N;
}

}  // namespace nrg
