// Parallel batches: the same results as one propagator, whatever the thread count.
#include "nrg/geodesic/geodesic_batch.h"
#include "nrg/core/errors.h"
#include "nrg/mesh/procedural_shapes.h"

#include <gtest/gtest.h>

namespace nrg {
namespace {

TEST(GeodesicBatch, DeterministicAndEqualToSequentialRuns) {
  const Mesh m = makeBumpyTorus().mesh;
  std::vector<int> sources;
  for (int i = 0; i < 40; ++i) sources.push_back((i * 379) % m.numVertices());
  GeodesicBatchOptions o;
  o.geodesic.maxDistance = 0.5;
  o.threads = 1;
  const auto one = computeGeodesicBatch(m, sources, o);
  o.threads = 2;
  const auto two = computeGeodesicBatch(m, sources, o);
  o.threads = 0;
  const auto all = computeGeodesicBatch(m, sources, o);
  ASSERT_EQ(one.size(), sources.size());
  GeodesicPropagator g(m);
  for (std::size_t i = 0; i < sources.size(); ++i) {
    EXPECT_EQ(one[i].source, sources[i]);
    EXPECT_EQ(one[i].reached, two[i].reached);
    EXPECT_EQ(one[i].reached, all[i].reached);
    EXPECT_EQ(one[i].ties, two[i].ties);
    g.propagate(sources[i], o.geodesic);
    ASSERT_EQ(one[i].reached.size(), g.reachedVertices().size());
    for (const auto& [v, d] : one[i].reached) {
      EXPECT_EQ(d, g.distance(v));
      EXPECT_LE(d, 0.5);
    }
  }
}

TEST(GeodesicBatch, BadSourcesAreRefused) {
  const Mesh m = makeGrid(2, 2);
  EXPECT_THROW((void)computeGeodesicBatch(m, {0, 42}), InvalidInputError);
  GeodesicBatchOptions o;
  o.threads = -3;
  EXPECT_THROW((void)computeGeodesicBatch(m, {0}, o), InvalidInputError);
}

}  // namespace
}  // namespace nrg
