#include "nrg/patch/loop_regions.h"

#include "nrg/mesh/procedural_shapes.h"

#include <gtest/gtest.h>

#include <algorithm>

namespace nrg {
namespace {

int at(int i, int j) {
  return j * 5 + i;
}  // vertex (i, j) of makeGrid(4, 4, 4, 4)

TEST(LoopRegions, SquareOnAGridFromBothSides) {
  const Mesh grid = makeGrid(4, 4, 4, 4);
  LoopRegionGrower grower(grid);
  std::vector<int> loop = {at(1, 1), at(2, 1), at(3, 1), at(3, 2), at(3, 3), at(2, 3), at(1, 3), at(1, 2)};
  const LoopRegions ccw = grower.grow(loop);
  ASSERT_EQ(ccw.status, LoopRegionStatus::Ok);
  EXPECT_TRUE(ccw.insideIsLeft);
  EXPECT_NEAR(ccw.insideArea, 4.0, 1e-12);
  EXPECT_NEAR(ccw.outsideArea, 12.0, 1e-12);
  EXPECT_EQ(ccw.inside.size(), 8U);
  std::reverse(loop.begin(), loop.end());
  const LoopRegions cw = grower.grow(loop);
  ASSERT_EQ(cw.status, LoopRegionStatus::Ok);
  EXPECT_FALSE(cw.insideIsLeft);
  EXPECT_EQ(cw.inside, ccw.inside);
}

TEST(LoopRegions, LargerSideIsTheOutsideEvenWhenItClosesFirst) {
  // A loop around 3 × 3 of the 4 × 4 cells: the inside (9) has more faces than the outside (7).
  const Mesh grid = makeGrid(4, 4, 4, 4);
  LoopRegionGrower grower(grid);
  const std::vector<int> loop = {at(0, 0), at(1, 0), at(2, 0), at(3, 0), at(3, 1), at(3, 2),
                                 at(3, 3), at(2, 3), at(1, 3), at(0, 3), at(0, 2), at(0, 1)};
  const LoopRegions r = grower.grow(loop);
  ASSERT_EQ(r.status, LoopRegionStatus::Ok);
  EXPECT_NEAR(r.insideArea, 7.0, 1e-12);
  EXPECT_FALSE(r.insideIsLeft);
  EXPECT_EQ(r.inside.size(), 14U);
}

TEST(LoopRegions, FailureModes) {
  const Mesh grid = makeGrid(4, 4, 4, 4);
  LoopRegionGrower grower(grid);
  EXPECT_EQ(grower.grow({at(1, 1), at(2, 1)}).status, LoopRegionStatus::Degenerate);  // there and back
  EXPECT_EQ(grower.grow({at(1, 1), at(3, 1), at(3, 3)}).status, LoopRegionStatus::NotAdjacent);
  std::vector<int> border;  // the whole boundary: nothing lies outside it
  for (int i = 0; i < 4; ++i) border.push_back(at(i, 0));
  for (int j = 0; j < 4; ++j) border.push_back(at(4, j));
  for (int i = 4; i > 0; --i) border.push_back(at(i, 4));
  for (int j = 4; j > 0; --j) border.push_back(at(0, j));
  EXPECT_EQ(grower.grow(border).status, LoopRegionStatus::EmptySide);
  // A loop around the tube of a torus does not separate it.
  const Mesh torus = makeTorus(12, 8);
  LoopRegionGrower tg(torus);
  std::vector<int> meridian;
  for (int j = 0; j < 8; ++j) meridian.push_back(j);  // major index 0, every minor index
  EXPECT_EQ(tg.grow(meridian).status, LoopRegionStatus::NotSeparating);
  // Stamps are per run: a good loop after the failures still works.
  EXPECT_EQ(grower.grow({at(1, 1), at(2, 1), at(2, 2), at(1, 2)}).status, LoopRegionStatus::Ok);
}

}  // namespace
}  // namespace nrg
