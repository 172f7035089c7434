#include "nrg/patch/curve_intersection.h"

#include "nrg/mesh/procedural_shapes.h"
#include "nrg/patch/candidate_curves.h"
#include "nrg/patch/candidate_patches.h"

#include <gtest/gtest.h>

namespace nrg {
namespace {

// An 8 × 8 grid of side 8; vertex (i, j).
int at(int i, int j) {
  return j * 9 + i;
}

struct Fixture {
  Mesh grid = makeGrid(8, 8, 8, 8);
  // Samples: a square (2,2) (4,2) (4,4) (2,4) and a point (6,2) in line with the bottom side.
  std::vector<int> samples = {at(2, 2), at(4, 2), at(4, 4), at(2, 4), at(6, 2)};
  CandidateCurveSet curves = computeCandidateCurves(grid, samples, {.maxDistance = 4.5});
  std::vector<std::vector<SurfacePoint>> polylines() const {
    std::vector<std::vector<SurfacePoint>> out;
    for (const auto& c : curves.curves) out.push_back(c.points);
    return out;
  }
  int curve(int a, int b) const {
    for (std::size_t i = 0; i < curves.curves.size(); ++i) {
      const auto& c = curves.curves[i];
      if ((c.a == a && c.b == b) || (c.a == b && c.b == a)) return static_cast<int>(i);
    }
    return -1;
  }
};

TEST(CurveIntersection, CrossingSharingAndDisjoint) {
  const Fixture f;
  const CurveIntersectionTester t(f.grid, f.polylines());
  const int d02 = f.curve(0, 2), d13 = f.curve(1, 3), s01 = f.curve(0, 1), s12 = f.curve(1, 2), s23 = f.curve(2, 3),
            s03 = f.curve(0, 3);
  ASSERT_GE(std::min({d02, d13, s01, s12, s23, s03}), 0);
  EXPECT_TRUE(t.meet(d02, d13));   // the diagonals cross at (3, 3)
  EXPECT_FALSE(t.meet(s01, s12));  // adjacent sides share only their end
  EXPECT_FALSE(t.meet(s01, d02));  // a side and a diagonal from the same corner
  EXPECT_FALSE(t.meet(s01, s23));  // opposite sides
  EXPECT_FALSE(t.meet(s03, s12));
  EXPECT_EQ(t.meet(d02, d13), t.meet(d13, d02));
}

TEST(CurveIntersection, PassingThroughAnotherCurvesEnd) {
  const Fixture f;
  const CurveIntersectionTester t(f.grid, f.polylines());
  const int long04 = f.curve(0, 4), up12 = f.curve(1, 2);
  ASSERT_GE(std::min(long04, up12), 0);
  EXPECT_TRUE(t.meet(long04, up12));           // (2,2)-(6,2) runs through (4,2), where (4,2)-(4,4) starts
  EXPECT_TRUE(t.meet(long04, f.curve(0, 1)));  // they share the stretch (2,2)-(4,2)
}

TEST(CurveIntersection, BowtieQuadIsACrossingLoop) {
  const Fixture f;
  CandidatePatchOptions options;
  options.pattern = PatchPattern::Quad;
  options.maxCornerDeviation = std::numbers::pi;
  const CandidatePatchSet set = computeCandidatePatches(f.grid, f.curves, options);
  EXPECT_GT(set.stats.crossing, 0);
  for (const auto& p : set.patches) {  // the square is a candidate, the bowtie 0-1-3-2 is not
    EXPECT_FALSE(p.corners == std::vector<int>({0, 1, 3, 2}) || p.corners == std::vector<int>({0, 2, 3, 1}));
  }
}

}  // namespace
}  // namespace nrg
