// The pairwise distance cache against fresh pairwise geodesics on query sequences that repeat
// most of their vertices, shrink and grow the bound, and bad inputs.
#include "nrg/geodesic/pairwise_distance_cache.h"
#include "geodesic_test_meshes.h"
#include "nrg/core/errors.h"
#include "nrg/geodesic/pairwise_geodesic.h"
#include "nrg/mesh/procedural_shapes.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <random>
#include <utility>
#include <vector>

namespace nrg {
namespace {

/// The pairs computePairwiseGeodesics() reports, as vertex pairs → distance.
std::map<std::pair<int, int>, double> oracle(const Mesh& m, const std::vector<int>& vs, double D) {
  PairwiseGeodesicOptions o;
  o.maxDistance = D;
  std::map<std::pair<int, int>, double> out;
  for (const VertexPairGeodesic& p : computePairwiseGeodesics(m, vs, o).pairs) {
    out[{vs[static_cast<std::size_t>(p.a)], vs[static_cast<std::size_t>(p.b)]}] = p.path.length;
  }
  return out;
}

std::map<std::pair<int, int>, double> asMap(const std::vector<int>& vs, const std::vector<VertexPairDistance>& ps) {
  std::map<std::pair<int, int>, double> out;
  for (const VertexPairDistance& p : ps) {
    EXPECT_LT(p.a, p.b);
    out[{vs[static_cast<std::size_t>(p.a)], vs[static_cast<std::size_t>(p.b)]}] = p.distance;
  }
  return out;
}

void expectSame(const std::map<std::pair<int, int>, double>& got, const std::map<std::pair<int, int>, double>& want) {
  ASSERT_EQ(got.size(), want.size());
  for (const auto& [pair, d] : want) {
    const auto it = got.find(pair);
    ASSERT_NE(it, got.end()) << pair.first << "-" << pair.second;
    EXPECT_NEAR(it->second, d, 1e-9 * (1 + d));
  }
}

TEST(PairwiseDistanceCache, AgreesWithFreshPairwiseGeodesicsOverASequenceOfQueries) {
  const Mesh mesh = test::bumpyJitteredGrid(30, 0.6, 3);
  std::mt19937 rng(11);
  std::vector<int> all(static_cast<std::size_t>(mesh.numVertices()));
  for (int v = 0; v < mesh.numVertices(); ++v) all[static_cast<std::size_t>(v)] = v;
  std::shuffle(all.begin(), all.end(), rng);
  // Queries that keep most of the last one's vertices and add a few, with a shrinking bound, then
  // one with many new vertices and one with a larger bound (both met in the middle again).
  std::vector<int> q0(all.begin(), all.begin() + 120);
  std::vector<int> q1(all.begin() + 10, all.begin() + 135);   // 15 new of 125
  std::vector<int> q2(all.begin() + 5, all.begin() + 130);    // all known
  std::vector<int> q3(all.begin() + 100, all.begin() + 260);  // mostly new
  std::vector<int> q4(all.begin() + 110, all.begin() + 250);  // known, but a larger bound
  const std::vector<std::pair<std::vector<int>, double>> queries = {
      {q0, 0.30}, {q1, 0.30}, {q2, 0.25}, {q3, 0.25}, {q4, 0.35}};
  PairwiseDistanceCache cache(mesh);
  std::size_t totalPairs = 0;
  for (std::size_t k = 0; k < queries.size(); ++k) {
    SCOPED_TRACE(k);
    const auto& [vs, D] = queries[k];
    const auto want = oracle(mesh, vs, D);
    expectSame(asMap(vs, cache.distances(vs, D)), want);
    totalPairs += want.size();
  }
  EXPECT_GT(totalPairs, 500u);  // the queries have pairs to agree on
  EXPECT_EQ(cache.stats().queries, 5);
  EXPECT_EQ(cache.stats().metQueries, 3);  // q0, q3 (too many new), q4 (a larger bound)
  EXPECT_EQ(cache.stats().singleRuns, 15);
  EXPECT_EQ(cache.stats().reusedVertices, 110 + 125);
}

TEST(PairwiseDistanceCache, RunsEveryNewVertexAloneWhenAllowedAndMeetsWhenNot) {
  const Mesh mesh = makeTorus(40, 16, 1.0, 0.4);
  std::vector<int> a, b;
  for (int v = 0; v < mesh.numVertices(); v += 7) a.push_back(v);
  for (int v = 3; v < mesh.numVertices(); v += 7) b.push_back(v);  // none in common with a
  const auto want = oracle(mesh, b, 0.8);
  PairwiseDistanceCacheOptions always;
  always.freshFraction = 1;
  PairwiseDistanceCache alone(mesh, always);
  (void)alone.distances(a, 1.0);
  expectSame(asMap(b, alone.distances(b, 0.8)), want);
  EXPECT_EQ(alone.stats().metQueries, 1);
  EXPECT_EQ(alone.stats().singleRuns, static_cast<std::int64_t>(b.size()));
  PairwiseDistanceCacheOptions never;
  never.freshFraction = 0;
  PairwiseDistanceCache met(mesh, never);
  (void)met.distances(a, 1.0);
  expectSame(asMap(b, met.distances(b, 0.8)), want);
  EXPECT_EQ(met.stats().metQueries, 2);
  EXPECT_EQ(met.stats().singleRuns, 0);
  // The union a ∪ b is known to the first cache now: its pairs between a and b are complete too.
  std::vector<int> ab = a;
  ab.insert(ab.end(), b.begin(), b.end());
  expectSame(asMap(ab, alone.distances(ab, 0.8)), oracle(mesh, ab, 0.8));
  EXPECT_EQ(alone.stats().metQueries, 1);
}

TEST(PairwiseDistanceCache, RejectsBadInput) {
  const Mesh mesh = makeGrid(6, 6);
  PairwiseDistanceCache cache(mesh);
  EXPECT_THROW((void)cache.distances({0, 1}, 0.0), InvalidInputError);
  EXPECT_THROW((void)cache.distances({0, 1}, std::numeric_limits<double>::infinity()), InvalidInputError);
  EXPECT_THROW((void)cache.distances({0, 0}, 1.0), InvalidInputError);
  EXPECT_THROW((void)cache.distances({0, mesh.numVertices()}, 1.0), InvalidInputError);
  EXPECT_THROW((void)cache.distances({-1}, 1.0), InvalidInputError);
  PairwiseDistanceCacheOptions bad;
  bad.freshFraction = 1.5;
  EXPECT_THROW(PairwiseDistanceCache(mesh, bad), InvalidInputError);
  bad.freshFraction = 0.4;
  bad.threads = -1;
  EXPECT_THROW(PairwiseDistanceCache(mesh, bad), InvalidInputError);
  EXPECT_TRUE(cache.distances({}, 1.0).empty());
  EXPECT_EQ(cache.stats().queries, 1);  // the rejected queries are not counted
}

}  // namespace
}  // namespace nrg
