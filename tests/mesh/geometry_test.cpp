// Areas, normals, edge lengths and bounding boxes against analytic values.
#include "nrg/mesh/geometry.h"
#include "nrg/mesh/procedural_shapes.h"

#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include <numbers>

namespace nrg {
namespace {

TEST(Geometry, GridAreaEdgeLengthAndBox) {
  const Mesh m = makeGrid(4, 2, 2.0, 1.0);
  EXPECT_NEAR(totalArea(m), 2.0, 1e-14);
  const BoundingBox b = boundingBox(m);
  EXPECT_EQ(b.min, Eigen::Vector3d(0, 0, 0));
  EXPECT_EQ(b.max, Eigen::Vector3d(2, 1, 0));
  EXPECT_NEAR(b.diagonal(), std::sqrt(5.0), 1e-14);
  // Cells are 0.5 × 0.5: 22 axis edges of length 0.5 and 8 diagonals of length 0.5·√2.
  const double expected = (22 * 0.5 + 8 * 0.5 * std::sqrt(2.0)) / 30;
  EXPECT_EQ(m.numEdges(), 30);
  EXPECT_NEAR(meanEdgeLength(m), expected, 1e-14);
  const Positions N = faceNormals(m);
  for (int f = 0; f < m.numFaces(); ++f) EXPECT_NEAR(N(f, 2), 1.0, 1e-14);
}

TEST(Geometry, SphereAreaAndOutwardNormals) {
  const Mesh m = makeIcosphere(5);
  EXPECT_NEAR(totalArea(m), 4 * std::numbers::pi, 4 * std::numbers::pi * 2e-3);
  const Positions N = vertexNormals(m);
  for (int v = 0; v < m.numVertices(); ++v) {
    EXPECT_GT(N.row(v).dot(m.V().row(v)), 0.999);
    EXPECT_NEAR(N.row(v).norm(), 1.0, 1e-12);
  }
}

TEST(Geometry, TorusAreaAndOutwardNormals) {
  const double R = 1.0, r = 0.3;
  const Mesh m = makeTorus(200, 80, R, r);
  const double exact = 4 * std::numbers::pi * std::numbers::pi * R * r;
  EXPECT_NEAR(totalArea(m), exact, 1e-3 * exact);  // inscribed polyhedron: O(h²) below
  const Positions N = faceNormals(m);
  for (int f = 0; f < m.numFaces(); ++f) {
    const Eigen::Vector3d c = (m.V().row(m.F()(f, 0)) + m.V().row(m.F()(f, 1)) + m.V().row(m.F()(f, 2))) / 3.0;
    const Eigen::Vector3d axisPoint = R * Eigen::Vector3d(c.x(), c.y(), 0).normalized();
    EXPECT_GT(N.row(f).dot(c - axisPoint), 0);
  }
}

TEST(Geometry, CylinderArea) {
  const Mesh m = makeCylinder(400, 3, 1.0, 2.0);
  EXPECT_NEAR(totalArea(m), 2 * std::numbers::pi * 2.0, 1e-3);
}

}  // namespace
}  // namespace nrg
