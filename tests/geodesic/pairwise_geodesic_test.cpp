// All-pairs bounded geodesics by meeting in the middle: CGAL as the oracle for every pair, the same
// paths and ties as one full run per vertex, thread independence, and bad inputs.
#include "nrg/geodesic/pairwise_geodesic.h"
#include "cgal_geodesic_oracle.h"
#include "geodesic_test_meshes.h"
#include "nrg/core/errors.h"
#include "nrg/mesh/procedural_shapes.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <string>
#include <utility>

namespace nrg {
namespace {

using test::bumpyJitteredGrid;
using test::saddleSurface;

double polylineLength(const Mesh& m, const GeodesicPath& p) {
  double len = 0;
  for (std::size_t i = 1; i < p.points.size(); ++i) {
    len += (p.points[i].position(m) - p.points[i - 1].position(m)).norm();
  }
  return len;
}

std::vector<int> everyKth(const Mesh& m, int k) {
  std::vector<int> out;
  for (int v = 0; v < m.numVertices(); v += k) out.push_back(v);
  return out;
}

TEST(PairwiseGeodesics, MatchTheOracleOnEveryPairWithinTheBound) {
  struct Case {
    std::string name;
    Mesh mesh;
    int every;
    double bound;
  };
  const std::vector<Case> cases = {
      {"jittered bumpy grid with boundary", bumpyJitteredGrid(18, 0.6, 7), 7, 0.45},
      {"saddle surface", saddleSurface(14), 5, 0.9},
      {"needle cylinder", makeCylinder(48, 1, 1.0, 6.0), 3, 2.5},
      // Paths along columns of edges through flat vertices: window sources on their edges' lines.
      {"cylinder", makeCylinder(16, 6, 1.0, 2.0), 1, 1.9},
      {"regular grid", makeGrid(14, 14), 3, 0.6},
      {"icosphere", makeIcosphere(3), 9, 1.2},
      {"torus", makeTorus(40, 16, 1.0, 0.4), 11, 1.3},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const std::vector<int> vs = everyKth(c.mesh, c.every);
    PairwiseGeodesicOptions o;
    o.maxDistance = c.bound;
    const PairwiseGeodesicResult r = computePairwiseGeodesics(c.mesh, vs, o);
    std::map<std::pair<int, int>, const GeodesicPath*> got;
    for (const VertexPairGeodesic& p : r.pairs) {
      ASSERT_LT(p.a, p.b);
      got[{p.a, p.b}] = &p.path;
    }
    int expected = 0;
    for (std::size_t i = 0; i < vs.size(); ++i) {
      const Eigen::VectorXd d = test::cgalGeodesicDistances(c.mesh, vs[i]);
      for (std::size_t j = i + 1; j < vs.size(); ++j) {
        const double truth = d[vs[j]];
        const auto it = got.find({static_cast<int>(i), static_cast<int>(j)});
        if (std::abs(truth - c.bound) < 1e-9 * c.bound) continue;  // at the bound: either way
        if (!(truth < c.bound)) {
          EXPECT_TRUE(it == got.end()) << "pair " << i << "-" << j << " is beyond the bound";
          continue;
        }
        ++expected;
        ASSERT_TRUE(it != got.end()) << "pair " << i << "-" << j << " at " << truth << " is missing";
        const GeodesicPath& path = *it->second;
        EXPECT_NEAR(path.length, truth, 1e-9 * truth);
        EXPECT_NEAR(polylineLength(c.mesh, path), truth, 1e-9 * truth);
        ASSERT_GE(path.points.size(), 2U);
        EXPECT_EQ(path.points.front().kind, SurfacePoint::Kind::Vertex);
        EXPECT_EQ(path.points.front().element, vs[i]);
        EXPECT_EQ(path.points.back().element, vs[j]);
        for (const SurfacePoint& q : path.points) EXPECT_NE(q.kind, SurfacePoint::Kind::Face);
      }
    }
    EXPECT_EQ(static_cast<int>(r.pairs.size()), expected);
    EXPECT_GT(expected, 20) << "the case tests something";
    EXPECT_EQ(r.stats.propagations, static_cast<std::int64_t>(vs.size()));
  }
}

TEST(PairwiseGeodesics, SamePathsAndEndsAsOneFullRunPerVertex) {
  const Mesh m = bumpyJitteredGrid(24, 0.6, 3);
  const std::vector<int> vs = everyKth(m, 13);
  const double D = 0.4;
  PairwiseGeodesicOptions o;
  o.maxDistance = D;
  const PairwiseGeodesicResult r = computePairwiseGeodesics(m, vs, o);
  std::map<std::pair<int, int>, const GeodesicPath*> got;
  for (const VertexPairGeodesic& p : r.pairs) got[{p.a, p.b}] = &p.path;
  GeodesicPropagator g(m);
  ExactGeodesicOptions full;
  full.maxDistance = D;
  std::size_t compared = 0;
  for (std::size_t i = 0; i < vs.size(); ++i) {
    g.propagate(vs[i], full);
    for (std::size_t j = i + 1; j < vs.size(); ++j) {
      if (!(g.distance(vs[j]) < D)) continue;
      SCOPED_TRACE(std::to_string(i) + "-" + std::to_string(j));
      const auto it = got.find({static_cast<int>(i), static_cast<int>(j)});
      ASSERT_TRUE(it != got.end());
      const GeodesicPath ref = g.pathTo(vs[j]);
      const GeodesicPath& p = *it->second;
      EXPECT_EQ(p.tie, ref.tie);
      ASSERT_EQ(p.points.size(), ref.points.size());
      for (std::size_t k = 0; k < p.points.size(); ++k) {
        EXPECT_EQ(p.points[k].kind, ref.points[k].kind);
        EXPECT_EQ(p.points[k].element, ref.points[k].element);
        EXPECT_LT((p.points[k].position(m) - ref.points[k].position(m)).norm(), 1e-12);
      }
      EXPECT_LT((p.source.tangent - ref.source.tangent).norm(), 1e-9);
      EXPECT_LT((p.target.tangent - ref.target.tangent).norm(), 1e-9);
      EXPECT_NEAR(p.source.polarAngle, ref.source.polarAngle, 1e-9);
      EXPECT_NEAR(p.target.polarAngle, ref.target.polarAngle, 1e-9);
      ++compared;
    }
  }
  EXPECT_EQ(compared, r.pairs.size());
  EXPECT_GT(compared, 50U);
}

TEST(PairwiseGeodesics, FlagsTheTieOverAndUnderATorusTube) {
  // The outer and the inner equator vertex of one meridian are joined by two mirror-image shortest
  // paths, over the top of the tube and under it; a vertex near the outer one is not.
  const Mesh m = makeTorus(48, 24, 1.0, 0.4);
  int outer = 0, inner = 0, nearOuter = 0;
  for (int v = 0; v < m.numVertices(); ++v) {
    const Eigen::Vector3d p = m.position(v);
    if (std::abs(p.y()) > 1e-9) continue;
    if (p.x() > m.position(outer).x()) outer = v;
    if (p.x() > 0 && p.x() < 0.6 + 1e-9 && std::abs(p.z()) < 1e-9) inner = v;
  }
  ASSERT_NEAR(m.position(outer).x(), 1.4, 1e-9);
  ASSERT_NEAR(m.position(inner).x(), 0.6, 1e-9);
  double best = 1e9;
  for (int v = 0; v < m.numVertices(); ++v) {
    const double d = (m.position(v) - m.position(outer)).norm();
    if (v != outer && d < best) best = d, nearOuter = v;
  }
  PairwiseGeodesicOptions o;
  o.maxDistance = 1.5;  // above π r = 1.257
  const PairwiseGeodesicResult r = computePairwiseGeodesics(m, {outer, inner, nearOuter}, o);
  auto tieOf = [&](int a, int b) {
    for (const VertexPairGeodesic& p : r.pairs) {
      if (p.a == a && p.b == b) return p.path.tie ? 1 : 0;
    }
    return -1;  // not found
  };
  EXPECT_EQ(tieOf(0, 1), 1) << "over and under the tube";
  EXPECT_EQ(tieOf(0, 2), 0);
  GeodesicPropagator g(m);
  g.propagate(outer, {.maxDistance = 1.5});
  EXPECT_TRUE(g.hasTie(inner)) << "one full run agrees";
  EXPECT_FALSE(g.hasTie(nearOuter));
}

TEST(PairwiseGeodesics, DoesNotDependOnTheThreadCount) {
  const Mesh m = saddleSurface(20);
  const std::vector<int> vs = everyKth(m, 3);  // more than one block of runs
  ASSERT_GT(vs.size(), 128U);
  PairwiseGeodesicOptions o;
  o.maxDistance = 0.5;
  o.threads = 1;
  const PairwiseGeodesicResult one = computePairwiseGeodesics(m, vs, o);
  o.threads = 2;
  const PairwiseGeodesicResult two = computePairwiseGeodesics(m, vs, o);
  ASSERT_EQ(one.pairs.size(), two.pairs.size());
  for (std::size_t k = 0; k < one.pairs.size(); ++k) {
    EXPECT_EQ(one.pairs[k].a, two.pairs[k].a);
    EXPECT_EQ(one.pairs[k].b, two.pairs[k].b);
    EXPECT_EQ(one.pairs[k].path.length, two.pairs[k].path.length);
    EXPECT_EQ(one.pairs[k].path.points.size(), two.pairs[k].path.points.size());
  }
  EXPECT_GT(one.stats.peakTreeBytes, 0);
}

TEST(PairwiseGeodesics, OverTheMemoryBudgetEachVertexRunsToTheBound) {
  const Mesh m = bumpyJitteredGrid(20, 0.6, 11);
  const std::vector<int> vs = everyKth(m, 9);
  PairwiseGeodesicOptions o;
  o.maxDistance = 0.45;
  const PairwiseGeodesicResult met = computePairwiseGeodesics(m, vs, o);
  EXPECT_FALSE(met.stats.fullRuns);
  o.memoryBudget = 1000;  // bytes: no run fits
  const PairwiseGeodesicResult full = computePairwiseGeodesics(m, vs, o);
  EXPECT_TRUE(full.stats.fullRuns);
  EXPECT_EQ(full.stats.peakTreeBytes, 0);
  ASSERT_EQ(full.pairs.size(), met.pairs.size());
  ASSERT_GT(full.pairs.size(), 20U);
  for (std::size_t k = 0; k < full.pairs.size(); ++k) {
    EXPECT_EQ(full.pairs[k].a, met.pairs[k].a);
    EXPECT_EQ(full.pairs[k].b, met.pairs[k].b);
    EXPECT_NEAR(full.pairs[k].path.length, met.pairs[k].path.length, 1e-12);
    EXPECT_EQ(full.pairs[k].path.tie, met.pairs[k].path.tie);
    EXPECT_EQ(full.pairs[k].path.points.size(), met.pairs[k].path.points.size());
  }
}

TEST(PairwiseGeodesics, BadInput) {
  const Mesh m = makeGrid(6, 6);
  PairwiseGeodesicOptions o;
  EXPECT_THROW((void)computePairwiseGeodesics(m, {1, 2}, o), InvalidInputError) << "no bound";
  o.maxDistance = std::nan("");
  EXPECT_THROW((void)computePairwiseGeodesics(m, {1, 2}, o), InvalidInputError);
  o.maxDistance = std::numeric_limits<double>::infinity();
  EXPECT_THROW((void)computePairwiseGeodesics(m, {1, 2}, o), InvalidInputError);
  o.maxDistance = 0.5;
  EXPECT_THROW((void)computePairwiseGeodesics(m, {1, 1}, o), InvalidInputError) << "a repeat";
  EXPECT_THROW((void)computePairwiseGeodesics(m, {1, 99}, o), InvalidInputError) << "out of range";
  o.threads = -1;
  EXPECT_THROW((void)computePairwiseGeodesics(m, {1, 2}, o), InvalidInputError);
  EXPECT_TRUE(computePairwiseGeodesics(m, {}, {.maxDistance = 0.5}).pairs.empty());
  // Only a run from one vertex detaches.
  GeodesicPropagator g(m);
  g.propagate({SurfacePoint::atVertex(1), SurfacePoint::atVertex(5)});
  EXPECT_THROW((void)g.snapshot(), InvalidInputError);
}

}  // namespace
}  // namespace nrg
