// Boundary curves: the shorter way round a boundary loop.
#include "nrg/geodesic/boundary_curve.h"
#include "nrg/core/errors.h"
#include "nrg/mesh/procedural_shapes.h"

#include <gtest/gtest.h>

#include <numbers>

namespace nrg {
namespace {

TEST(BoundaryCurve, ShorterWayRoundACylinderRim) {
  const int n = 20;
  const Mesh m = makeCylinder(n, 3, 1.0, 1.0);
  const BoundaryCurveFinder finder(m);
  ASSERT_EQ(finder.loops().size(), 2u);
  const double chord = 2 * std::sin(std::numbers::pi / n);
  const auto c = finder.find(0, 5);  // bottom rim, 5 steps one way, 15 the other
  ASSERT_TRUE(c);
  EXPECT_EQ(c->vertices.size(), 6u);
  EXPECT_EQ(c->vertices.front(), 0);
  EXPECT_EQ(c->vertices.back(), 5);
  EXPECT_NEAR(c->length, 5 * chord, 1e-12);
  const auto back = finder.find(0, 15);
  ASSERT_TRUE(back);
  EXPECT_EQ(back->vertices.size(), 6u);
  EXPECT_NEAR(back->length, 5 * chord, 1e-12);
  for (std::size_t i = 1; i < back->vertices.size(); ++i) {
    EXPECT_GE(m.findEdge(back->vertices[i - 1], back->vertices[i]), 0) << "consecutive vertices share an edge";
  }
}

TEST(BoundaryCurve, NoCurveBetweenLoopsOrInteriorVertices) {
  const int n = 12;
  const Mesh m = makeCylinder(n, 3, 1.0, 1.0);
  const BoundaryCurveFinder finder(m);
  EXPECT_FALSE(finder.find(0, 3 * n));  // bottom and top rims
  EXPECT_FALSE(finder.find(0, n));      // n is an interior vertex
  EXPECT_FALSE(finder.find(2, 2));
  EXPECT_EQ(finder.loopOf(n), -1);
  EXPECT_THROW((void)computeBoundaryCurve(m, 0, 3 * n), InvalidInputError);
  EXPECT_NO_THROW((void)computeBoundaryCurve(m, 0, 1));
}

}  // namespace
}  // namespace nrg
