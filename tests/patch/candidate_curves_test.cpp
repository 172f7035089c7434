#include "nrg/patch/candidate_curves.h"

#include "nrg/core/errors.h"
#include "nrg/mesh/procedural_shapes.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace nrg {
namespace {

TEST(CandidateCurves, FlatGridPairsLengthsAndOrientation) {
  const Mesh grid = makeGrid(12, 12, 12, 12);  // unit cells; vertex (i, j) = 13 j + i
  std::vector<int> samples;
  std::vector<Eigen::Vector2d> xy;
  for (int j = 2; j <= 10; j += 2) {
    for (int i = 2; i <= 10; i += 2) {
      samples.push_back(13 * j + i);
      xy.emplace_back(i, j);
    }
  }
  const double dmax = 4.5;
  const CandidateCurveSet set = computeCandidateCurves(grid, samples, {.maxDistance = dmax});
  int expected = 0;
  for (std::size_t a = 0; a < xy.size(); ++a) {
    for (std::size_t b = a + 1; b < xy.size(); ++b) expected += (xy[a] - xy[b]).norm() < dmax;
  }
  EXPECT_EQ(static_cast<int>(set.curves.size()), expected);
  EXPECT_EQ(set.stats.pairsInRange, expected);
  EXPECT_EQ(set.stats.tiesDropped, 0);
  for (const auto& c : set.curves) {
    EXPECT_LT(c.a, c.b);
    EXPECT_FALSE(c.boundary);
    EXPECT_NEAR(c.length, (xy[static_cast<std::size_t>(c.a)] - xy[static_cast<std::size_t>(c.b)]).norm(), 1e-9);
    ASSERT_GE(c.snapped.size(), 2U);
    EXPECT_EQ(c.snapped.front(), samples[static_cast<std::size_t>(c.a)]);
    EXPECT_EQ(c.snapped.back(), samples[static_cast<std::size_t>(c.b)]);
    for (std::size_t i = 0; i + 1 < c.snapped.size(); ++i) EXPECT_GE(grid.findEdge(c.snapped[i], c.snapped[i + 1]), 0);
    // The end tangents point at each other on a plane.
    EXPECT_NEAR(c.endA.tangent.dot(c.endB.tangent), -1.0, 1e-9);
  }
  for (std::size_t s = 0; s < samples.size(); ++s) {
    for (const auto& [other, id] : set.adjacency[s]) {
      const auto& c = set.curves[static_cast<std::size_t>(id)];
      EXPECT_TRUE((c.a == static_cast<int>(s) && c.b == other) || (c.b == static_cast<int>(s) && c.a == other));
    }
  }
}

TEST(CandidateCurves, BoundarySamplesUseTheBoundary) {
  const Mesh grid = makeGrid(4, 4, 4, 4);  // vertex (i, j) = 5 j + i
  // (1,0), (0,1), (2,0): all on the one boundary loop. (1,0)-(0,1) goes round the corner (2, not
  // the geodesic √2); (1,0)-(2,0) is 1; (0,1)-(2,0) is √5 < 3 apart but 3 along the boundary.
  const std::vector<int> samples = {1, 5, 2};
  const CandidateCurveSet set = computeCandidateCurves(grid, samples, {.maxDistance = 3.0});
  ASSERT_EQ(set.curves.size(), 2U);
  EXPECT_TRUE(set.curves[0].boundary);
  EXPECT_NEAR(set.curves[0].length, 2.0, 1e-12);
  EXPECT_TRUE(set.curves[1].boundary);
  EXPECT_NEAR(set.curves[1].length, 1.0, 1e-12);
  EXPECT_EQ(set.stats.pairsInRange, 3);
  EXPECT_EQ(set.stats.boundaryTooLong, 1);
  EXPECT_EQ(set.stats.boundaryCurves, 2);
}

TEST(CandidateCurves, TiesAreDroppedAndCounted) {
  // Two samples on opposite sides of a cylinder: the two ways around are equally short.
  const Mesh cyl = makeCylinder(16, 4, 1.0, 2.0);  // ring r has vertices 16 r + k
  const std::vector<int> samples = {32, 40};
  const CandidateCurveSet set = computeCandidateCurves(cyl, samples, {.maxDistance = 4.0});
  EXPECT_EQ(set.stats.pairsInRange, 1);
  EXPECT_EQ(set.stats.tiesDropped, 1);
  EXPECT_TRUE(set.curves.empty());
}

// A cache across calls (the rounds of detection): the second call propagates only its new
// samples, and every curve, including those found from the other end in the first call and
// boundary curves, is the one a fresh call finds, oriented from the smaller sample index.
TEST(CandidateCurves, ACacheGivesTheFreshCurvesAndPropagatesOnlyNewSamples) {
  Mesh grid = makeGrid(24, 24, 6, 6);  // vertex (i, j) = 25 j + i; bumped so that no pair ties
  Positions V = grid.V();
  for (int v = 0; v < grid.numVertices(); ++v) V(v, 2) = 0.3 * std::sin(1.3 * V(v, 0)) * std::cos(0.9 * V(v, 1));
  const Mesh m(V, grid.F());
  std::vector<int> pool;
  for (int j = 0; j <= 24; j += 4) {
    for (int i = (j / 4) % 2 * 2; i <= 24; i += 4) pool.push_back(25 * j + i);
  }
  const std::vector<int> first(pool.begin(), pool.begin() + static_cast<std::ptrdiff_t>(2 * pool.size() / 3));
  std::vector<int> second(pool.begin() + static_cast<std::ptrdiff_t>(pool.size() / 3), pool.end());
  std::reverse(second.begin(), second.end());  // cached pairs come back flipped
  const double dmax = 2.6;
  for (const bool meet : {true, false}) {
    SCOPED_TRACE(meet ? "meeting in the middle" : "one run per sample");
    CandidateCurveCache cache(m.numVertices(), pool);
    CandidateCurveOptions o{.maxDistance = dmax, .meetInTheMiddle = meet};
    o.cache = &cache;
    const CandidateCurveSet a = computeCandidateCurves(m, first, o);
    // Meeting in the middle runs the whole pool at the first call; one run per sample runs the
    // call's samples, and later only the new ones.
    const std::size_t firstRuns = meet ? pool.size() : first.size();
    EXPECT_EQ(a.stats.propagations, static_cast<std::int64_t>(firstRuns));
    const CandidateCurveSet b = computeCandidateCurves(m, second, o);
    EXPECT_EQ(b.stats.propagations, static_cast<std::int64_t>(pool.size() - firstRuns)) << "only the new samples";
    const CandidateCurveSet fresh = computeCandidateCurves(m, second, {.maxDistance = dmax, .meetInTheMiddle = meet});
    EXPECT_EQ(fresh.stats.propagations, static_cast<std::int64_t>(second.size()));
    // Every pool vertex is now a propagated source, and each pair in range was found once.
    EXPECT_EQ(static_cast<std::int64_t>(cache.size()),
              computeCandidateCurves(m, pool, {.maxDistance = dmax}).stats.pairsInRange);
    EXPECT_EQ(b.stats.pairsInRange, fresh.stats.pairsInRange);
    EXPECT_EQ(b.stats.tiesDropped, fresh.stats.tiesDropped);
    EXPECT_GT(b.stats.boundaryCurves, 0) << "the pool reaches the boundary";
    ASSERT_EQ(b.curves.size(), fresh.curves.size());
    EXPECT_EQ(b.adjacency, fresh.adjacency);
    for (std::size_t k = 0; k < b.curves.size(); ++k) {
      SCOPED_TRACE(k);
      const CandidateCurve &x = b.curves[k], &y = fresh.curves[k];
      EXPECT_EQ(x.a, y.a);
      EXPECT_EQ(x.b, y.b);
      EXPECT_EQ(x.boundary, y.boundary);
      EXPECT_NEAR(x.length, y.length, 1e-9);
      EXPECT_EQ(x.snapped, y.snapped);
      ASSERT_EQ(x.points.size(), y.points.size());
      for (std::size_t i = 0; i < x.points.size(); ++i)
        EXPECT_LT((x.points[i].position(m) - y.points[i].position(m)).norm(), 1e-9);
      EXPECT_LT((x.endA.tangent - y.endA.tangent).norm(), 1e-7);
      EXPECT_LT((x.endB.tangent - y.endB.tangent).norm(), 1e-7);
    }
    // A sample outside the pool, or another d_max, is refused.
    EXPECT_THROW((void)computeCandidateCurves(m, {1, 2, 3}, o), InvalidInputError);
    o.maxDistance = 2.0;
    EXPECT_THROW((void)computeCandidateCurves(m, first, o), InvalidInputError);
  }
}

TEST(CandidateCurves, BadInput) {
  const Mesh grid = makeGrid(4, 4);
  EXPECT_THROW((void)computeCandidateCurves(grid, {1, 1}, {.maxDistance = 1}), InvalidInputError);
  EXPECT_THROW((void)computeCandidateCurves(grid, {1, 99}, {.maxDistance = 1}), InvalidInputError);
  EXPECT_THROW((void)computeCandidateCurves(grid, {1, 2}, {.maxDistance = 0}), InvalidInputError);
}

TEST(CandidateCurves, SnappingRule) {
  const Mesh grid = makeGrid(1, 1);  // vertices 0 (0,0), 1 (1,0), 2 (0,1), 3 (1,1)
  const int e = grid.findEdge(0, 1);
  const auto [first, second] = grid.edgeVertices(e);
  EXPECT_EQ(snapToMeshEdges(grid, {SurfacePoint::onEdge(e, 0.3)}), std::vector<int>({first}));
  EXPECT_EQ(snapToMeshEdges(grid, {SurfacePoint::onEdge(e, 0.7)}), std::vector<int>({second}));
  EXPECT_EQ(snapToMeshEdges(grid, {SurfacePoint::onEdge(e, 0.5)}), std::vector<int>({0}));
  EXPECT_EQ(snapToMeshEdges(grid, {SurfacePoint::atVertex(0), SurfacePoint::onEdge(e, 0.2), SurfacePoint::atVertex(1)}),
            std::vector<int>({0, 1}));
  EXPECT_THROW((void)snapToMeshEdges(grid, {SurfacePoint::inFace(0, Eigen::Vector3d(0.3, 0.3, 0.4))}),
               InvalidInputError);
}

}  // namespace
}  // namespace nrg
