// The checks of edited surfaces: self-intersections (CGAL) and validation.
#include "nrg/edit/edit_check.h"
#include "nrg/mesh/procedural_shapes.h"
#include "nrg/mesh/self_intersection.h"

#include <gtest/gtest.h>

namespace nrg {
namespace {

TEST(EditCheck, APushedThroughVertexIntersectsAndACollapsedFaceIsInvalid) {
  const Mesh t = makeTorus(24, 12, 1.0, 0.35);
  EXPECT_EQ(countSelfIntersections(t.V(), t.F()), 0);
  const EditCheck same = checkEditedSurface(t, t.V(), "same");
  EXPECT_TRUE(same.ok) << same.message;
  // Vertex 0 sits on the outer equator, (1.35, 0, 0); pushed to x = 0.3 it passes through the tube.
  Positions V = t.V();
  ASSERT_NEAR(V(0, 0), 1.35, 1e-12);
  V.row(0) << 0.3, 0, 0;
  const EditCheck pushed = checkEditedSurface(t, V, "pushed");
  EXPECT_FALSE(pushed.ok);
  EXPECT_GT(pushed.outputIntersections, 0);
  EXPECT_EQ(pushed.inputIntersections, 0);
  EXPECT_NE(pushed.message.find("intersect itself"), std::string::npos) << pushed.message;
  // A vertex moved onto its neighbour collapses faces: the validation's error.
  Positions W = t.V();
  W.row(0) = W.row(1);
  const EditCheck collapsed = checkEditedSurface(t, W, "collapsed");
  EXPECT_FALSE(collapsed.ok);
  EXPECT_NE(collapsed.message.find("degenerate"), std::string::npos) << collapsed.message;
}

}  // namespace
}  // namespace nrg
