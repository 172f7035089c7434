// Removing a row of texels: a ring around a bumpy cylinder (the shorter side moves one step,
// rigidly) and a ring around a bumpy torus's tube (the rest bends to close), with the surfaces
// valid, free of self-intersections, and their lattices intact; and rows that cannot be removed.
#include "nrg/edit/row_removal.h"
#include "nrg/core/errors.h"
#include "nrg/edit/edit_check.h"
#include "nrg/mesh/procedural_shapes.h"

#include "test_support.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

namespace nrg {
namespace {

constexpr double kPi = std::numbers::pi;

// An open cylinder of radius 1 with an `around` × `along` lattice of Gaussian bumps (index
// j · around + i), 8 grid cells per spacing s = 2π / around, half a spacing of margin at each end.
struct BumpyCylinder {
  Mesh mesh;
  std::vector<int> tops;
  std::vector<std::pair<int, int>> neighbours;
  double spacing = 0;
};

BumpyCylinder bumpyCylinder(int around, int along) {
  const int n = 8;
  const double s = 2 * kPi / around, h = s * along;
  const Mesh c = makeCylinder(around * n, along * n, 1.0, h);
  Positions V = c.V();
  BumpyCylinder b;
  b.spacing = s;
  std::vector<Eigen::Vector3d> feet;
  for (int j = 0; j < along; ++j) {
    for (int i = 0; i < around; ++i) {
      const double phi = 2 * kPi * (i + 0.5) / around;
      feet.emplace_back(std::cos(phi), std::sin(phi), (j + 0.5) * s);
    }
  }
  for (Eigen::Index v = 0; v < V.rows(); ++v) {
    const Eigen::Vector3d p = c.V().row(v).transpose();
    const Eigen::Vector3d radial(p.x(), p.y(), 0);
    double lift = 0;
    for (const auto& f : feet) lift += 0.08 * std::exp(-(p - f).squaredNorm() / (2 * std::pow(0.15 * s, 2)));
    V.row(v) = (p + lift * radial.normalized()).transpose();
  }
  b.mesh = Mesh(V, c.F());
  for (const auto& f : feet) {
    int best = 0;
    for (int v = 1; v < c.numVertices(); ++v) {
      if ((c.V().row(v).transpose() - f).norm() < (c.V().row(best).transpose() - f).norm()) best = v;
    }
    b.tops.push_back(best);
  }
  b.neighbours = test::gridNeighbours(along, around, true);
  return b;
}

int newVertexOf(const RowRemovalResult& r, int input) {
  const auto it = std::find(r.vertexOrigin.begin(), r.vertexOrigin.end(), input);
  return it == r.vertexOrigin.end() ? -1 : static_cast<int>(it - r.vertexOrigin.begin());
}

TEST(RowRemoval, ARingAroundACylinderMovesTheShorterSideOneStep) {
  const BumpyCylinder b = bumpyCylinder(12, 5);
  const TexelResult t = extractTexels(b.mesh, b.tops, b.neighbours);
  ASSERT_EQ(t.texels.size(), 60u);
  RowRemovalOptions o;
  o.throughPoint = 12 + 3, o.towardsPoint = 12 + 4;  // the second ring (j = 1)
  const RowRemovalResult r = removeTexelRow(b.mesh, t, o);
  EXPECT_EQ(r.closure, "moved");
  ASSERT_EQ(r.row.size(), 12u);
  for (const int p : r.row) EXPECT_EQ(p / 12, 1) << p;
  EXPECT_NEAR(r.stepLength, b.spacing, 1e-6);
  EXPECT_NEAR(r.stepAngle, 0.0, 1e-6);
  const Mesh out(r.V, r.F);  // a valid manifold
  EXPECT_EQ(checkEditedSurface(b.mesh, r.V, r.F, "cut").outputIntersections, 0);
  // The first ring moved up one spacing, rigidly; rings 2-4 stayed; ring 1 is gone.
  for (int k = 0; k < 60; ++k) {
    const int w = newVertexOf(r, b.tops[static_cast<std::size_t>(k)]);
    if (k / 12 == 1) {
      EXPECT_EQ(w, -1) << k;
      continue;
    }
    ASSERT_GE(w, 0) << k;
    const Eigen::Vector3d want = b.mesh.position(b.tops[static_cast<std::size_t>(k)]) +
                                 (k / 12 == 0 ? b.spacing : 0.0) * Eigen::Vector3d::UnitZ();
    EXPECT_LT((r.V.row(w).transpose() - want).norm(), 1e-6) << k;
  }
  // One spacing shorter, with its two ends.
  EXPECT_NEAR(r.V.col(2).maxCoeff() - r.V.col(2).minCoeff(), 4 * b.spacing, 1e-6);
  int loops = 0;
  for (int v = 0; v < out.numVertices(); ++v) loops += out.isBoundaryVertex(v) ? 1 : 0;
  EXPECT_EQ(loops, 2 * 12 * 8);  // both rims, 96 vertices each
}

TEST(RowRemoval, ARingAroundATorusTubeBendsTheRestToClose) {
  const LatticeSurface s = makeBumpyTorus();  // 12 around the axis × 6 around the tube
  const TexelResult t = extractTexels(s.mesh, s.bumpVertices, test::gridNeighbours(s.rows, s.columns, true, true));
  RowRemovalOptions o;
  o.throughPoint = 0, o.towardsPoint = 1;  // ring i = 0, around the tube
  const RowRemovalResult r = removeTexelRow(s.mesh, t, o);
  EXPECT_EQ(r.closure, "bent");
  ASSERT_EQ(r.row.size(), 6u);
  EXPECT_NEAR(r.stepAngle, 2 * kPi / 12, 1e-3);
  const Mesh out(r.V, r.F);
  for (int v = 0; v < out.numVertices(); ++v) ASSERT_FALSE(out.isBoundaryVertex(v));
  EXPECT_EQ(out.numVertices() - out.numEdges() + out.numFaces(), 0);  // still a torus
  EXPECT_EQ(checkEditedSurface(s.mesh, r.V, r.F, "cut").outputIntersections, 0);
  // The 11 remaining rings sit evenly around the axis, each ring's bumps at one angle.
  std::vector<double> angles;
  for (int i = 1; i < s.rows; ++i) {
    double mean = 0;
    for (int j = 0; j < s.columns; ++j) {
      const int w = newVertexOf(r, s.bumpVertices[static_cast<std::size_t>(i * s.columns + j)]);
      ASSERT_GE(w, 0);
      double a = std::atan2(r.V(w, 1), r.V(w, 0));
      if (a < 0) a += 2 * kPi;
      mean += a / s.columns;
    }
    angles.push_back(mean);
  }
  std::sort(angles.begin(), angles.end());
  for (std::size_t k = 0; k < angles.size(); ++k) {
    const double gap = (k + 1 < angles.size() ? angles[k + 1] : angles[0] + 2 * kPi) - angles[k];
    EXPECT_NEAR(gap, 2 * kPi / 11, 0.03 * 2 * kPi / 11) << k;
  }
}

TEST(RowRemoval, ARingAroundATorusAxisIsRefused) {
  // Across a ring around the axis the rings on either side differ in radius: no one step repeats
  // the structure there, and closing the gap would squash the tube.
  const LatticeSurface s = makeBumpyTorus();
  const TexelResult t = extractTexels(s.mesh, s.bumpVertices, test::gridNeighbours(s.rows, s.columns, true, true));
  RowRemovalOptions o;
  o.throughPoint = 0, o.towardsPoint = s.columns;  // j = 0, around the axis
  try {
    (void)removeTexelRow(s.mesh, t, o);
    ADD_FAILURE() << "a ring around the axis was removed";
  } catch (const InvalidInputError& e) {
    EXPECT_NE(std::string(e.what()).find("does not repeat"), std::string::npos) << e.what();
  }
}

TEST(RowRemoval, OpenRowsAndBadPointsAreRefused) {
  const BumpyCylinder b = bumpyCylinder(12, 4);
  const TexelResult t = extractTexels(b.mesh, b.tops, b.neighbours);
  RowRemovalOptions o;
  o.throughPoint = 3, o.towardsPoint = 15;  // along the cylinder: an open row
  EXPECT_THROW((void)removeTexelRow(b.mesh, t, o), InvalidInputError);
  o.throughPoint = 0, o.towardsPoint = 1;  // the bottom ring: no neighbours below
  EXPECT_THROW((void)removeTexelRow(b.mesh, t, o), InvalidInputError);
  o.throughPoint = 13, o.towardsPoint = 40;  // not neighbours
  EXPECT_THROW((void)removeTexelRow(b.mesh, t, o), InvalidInputError);
  o.throughPoint = 99, o.towardsPoint = 1;
  EXPECT_THROW((void)removeTexelRow(b.mesh, t, o), InvalidInputError);
}

}  // namespace
}  // namespace nrg
