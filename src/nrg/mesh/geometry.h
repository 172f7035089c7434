// Basic extrinsic geometry of a Mesh: areas, normals, edge lengths, bounding box.
#pragma once

#include "nrg/mesh/mesh.h"

#include <Eigen/Core>

namespace nrg {

/// Axis-aligned bounding box of the vertex positions.
struct BoundingBox {
  Eigen::Vector3d min = Eigen::Vector3d::Zero();
  Eigen::Vector3d max = Eigen::Vector3d::Zero();
  /// Length of the diagonal, in mesh units.
  [[nodiscard]] double diagonal() const { return (max - min).norm(); }
};

/// Area of each face, #F, in squared mesh units.
[[nodiscard]] Eigen::VectorXd faceAreas(const Mesh& mesh);

/// Sum of the face areas.
[[nodiscard]] double totalArea(const Mesh& mesh);

/// Unit normal of each face (#F×3), oriented by the face's vertex order; zero for a zero-area face.
[[nodiscard]] Positions faceNormals(const Mesh& mesh);

/// Unit vertex normals (#V×3), the tip-angle-weighted average of the incident face normals
/// (Thürmer & Wüthrich 1998).
[[nodiscard]] Positions vertexNormals(const Mesh& mesh);

/// Unit vertex normals of a triangle set that need not be a Mesh (#V × 3 positions, #F × 3
/// faces): the normalized sum of the area vectors of each vertex's faces; zero for a vertex with
/// none.
[[nodiscard]] Positions areaWeightedNormals(const Positions& V, const Faces& F);

/// Length of every edge, #E, in mesh units.
[[nodiscard]] Eigen::VectorXd edgeLengths(const Mesh& mesh);

/// Mean edge length, in mesh units; 0 for a mesh without edges.
[[nodiscard]] double meanEdgeLength(const Mesh& mesh);

/// Bounding box of the vertices.
[[nodiscard]] BoundingBox boundingBox(const Mesh& mesh);

/// Bounding box of a position array.
[[nodiscard]] BoundingBox boundingBox(const Positions& V);

}  // namespace nrg
