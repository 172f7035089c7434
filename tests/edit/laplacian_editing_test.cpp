// Laplacian surface editing: the identity edit, recovery of a known deformation from its
// Laplacian coordinates, the fixed part left bit-exact, and the errors of bad regions.
#include "nrg/edit/laplacian_editing.h"
#include "nrg/core/errors.h"
#include "nrg/mesh/procedural_shapes.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

namespace nrg {
namespace {

// The vertices of a torus within `radius` (Euclidean) of vertex 0: a disc-like region.
std::vector<int> discAround(const Mesh& m, int centre, double radius) {
  std::vector<int> region;
  for (int v = 0; v < m.numVertices(); ++v) {
    if ((m.V().row(v) - m.V().row(centre)).norm() < radius) region.push_back(v);
  }
  return region;
}

TEST(LaplacianEditing, TheMeshsOwnCoordinatesReproduceIt) {
  const Mesh m = makeTorus(48, 24);
  LaplacianEditOptions o;
  o.freeVertices = discAround(m, 0, 0.5);
  ASSERT_GT(o.freeVertices.size(), 40u);
  const LaplacianEditResult r = computeLaplacianEdit(m, o);
  EXPECT_EQ(r.freeCount, static_cast<int>(o.freeVertices.size()));
  EXPECT_LT((r.V - m.V()).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT(r.residual, 1e-9);
  // Given explicitly, the same coordinates give the same surface.
  const Eigen::MatrixXd delta = laplacianCoordinates(m);
  o.targetCoordinates.resize(static_cast<Eigen::Index>(o.freeVertices.size()), 3);
  for (std::size_t i = 0; i < o.freeVertices.size(); ++i)
    o.targetCoordinates.row(static_cast<Eigen::Index>(i)) = delta.row(o.freeVertices[i]);
  EXPECT_LT((computeLaplacianEdit(m, o).V - m.V()).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(LaplacianEditing, RecoversADeformationFromItsCoordinatesAndLeavesTheRestExactly) {
  // A smooth bump pushed along the normal inside the region, zero beyond its border: its
  // coordinates under the rest pose's operator, L · V_bumped, imposed on the rest pose give it
  // back (the operator of linear Laplacian editing is the rest pose's).
  const Mesh m = makeTorus(48, 24);
  const int centre = 0;
  const double radius = 0.5;
  const std::vector<int> region = discAround(m, centre, radius);
  Positions target = m.V();
  const Eigen::RowVector3d c = m.V().row(centre);
  const Eigen::RowVector3d axis(c.x(), c.y(), 0);
  for (const int v : region) {
    const double d = (m.V().row(v) - c).norm() / radius;
    const Eigen::RowVector3d n = (m.V().row(v) - axis.normalized()).normalized();  // from the tube's core
    target.row(v) += 0.05 * std::pow(std::cos(0.5 * std::numbers::pi * d), 4) * n;
  }
  const Eigen::MatrixXd delta = cotanLaplacian(m) * target;
  LaplacianEditOptions o;
  o.freeVertices = region;
  o.targetCoordinates.resize(static_cast<Eigen::Index>(region.size()), 3);
  for (std::size_t i = 0; i < region.size(); ++i)
    o.targetCoordinates.row(static_cast<Eigen::Index>(i)) = delta.row(region[i]);
  const LaplacianEditResult r = computeLaplacianEdit(m, o);
  // Only the region moves; outside it the input is kept bit for bit.
  std::vector<char> inRegion(static_cast<std::size_t>(m.numVertices()), 0);
  for (const int v : region) inRegion[static_cast<std::size_t>(v)] = 1;
  double moved = 0;
  for (int v = 0; v < m.numVertices(); ++v) {
    if (inRegion[static_cast<std::size_t>(v)]) {
      EXPECT_LT((r.V.row(v) - target.row(v)).norm(), 1e-9) << "vertex " << v;
      moved = std::max(moved, (r.V.row(v) - m.V().row(v)).norm());
    } else {
      EXPECT_EQ(r.V.row(v), m.V().row(v)) << "vertex " << v;
    }
  }
  EXPECT_GT(moved, 0.04);  // the bump is there
}

TEST(LaplacianEditing, BadRegionsAreRefused) {
  const Mesh m = makeTorus(24, 12);
  LaplacianEditOptions o;
  EXPECT_THROW((void)computeLaplacianEdit(m, o), InvalidInputError);  // empty
  o.freeVertices = {0, m.numVertices()};
  EXPECT_THROW((void)computeLaplacianEdit(m, o), InvalidInputError);  // out of range
  o.freeVertices = {0, 1, 0};
  EXPECT_THROW((void)computeLaplacianEdit(m, o), InvalidInputError);  // twice
  o.freeVertices.clear();
  for (int v = 0; v < m.numVertices(); ++v) o.freeVertices.push_back(v);
  EXPECT_THROW((void)computeLaplacianEdit(m, o), InvalidInputError);  // a closed surface, nothing fixed
  o.freeVertices = {0, 1};
  o.targetCoordinates = Eigen::MatrixXd::Zero(3, 3);
  EXPECT_THROW((void)computeLaplacianEdit(m, o), InvalidInputError);  // wrong shape
  o.targetCoordinates = Eigen::MatrixXd::Constant(2, 3, std::nan(""));
  EXPECT_THROW((void)computeLaplacianEdit(m, o), InvalidInputError);  // not finite
}

}  // namespace
}  // namespace nrg
