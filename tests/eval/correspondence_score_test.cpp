// The correspondence benchmark's scoring (the BIM protocol) against distances known on a plane.
#include "nrg/eval/correspondence_benchmark.h"

#include "nrg/core/errors.h"
#include "nrg/mesh/procedural_shapes.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace nrg {
namespace {

// A map of the unit square onto itself that moves each vertex along x by a shift that depends on
// its row: 0.05, 0.3 or 0.75 (cut at the border), so errors fall below half the threshold,
// between it and twice the threshold, and beyond (the scoring's three bounded passes). Even
// columns are in the structure, odd ones extended, and the top row unmapped. On a plane the
// geodesic error is the shift itself.
TEST(CorrespondenceScore, ErrorsAreTheGeodesicDistancesToTheTruth) {
  constexpr int n = 40;
  const LoadedMesh s = loadedFromMesh(makeGrid(n, n, 1.0, 1.0), "source"), t = loadedFromMesh(s.mesh, "target");
  const auto id = [](int i, int j) { return j * (n + 1) + i; };
  const int shifts[3] = {2, 12, 30};
  CorrespondenceResult r;
  r.map.resize(static_cast<std::size_t>(s.mesh.numVertices()));
  std::vector<double> expected(r.map.size(), std::nan(""));
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i <= n; ++i) {
      const int to = std::min(n, i + shifts[j % 3]);
      MappedPoint& m = r.map[static_cast<std::size_t>(id(i, j))];
      m.point = SurfacePoint::atVertex(id(to, j));
      m.vertex = id(to, j);
      (i % 2 == 0 ? m.covered : m.extended) = true;
      expected[static_cast<std::size_t>(id(i, j))] = static_cast<double>(to - i) / n;
    }
  }
  CorrespondenceBenchmarkOptions o;
  o.samples = 300;
  const PairScore p = scoreCorrespondence(s, t, r, o);
  ASSERT_EQ(p.samples, 300);
  int covered = 0, extended = 0, coveredUnder = 0, allUnder = 0, far = 0;
  for (int k = 0; k < p.samples; ++k) {
    const auto v = static_cast<std::size_t>(p.sampleVertices[static_cast<std::size_t>(k)]);
    const double e = p.errors[static_cast<std::size_t>(k)];
    if (std::isnan(expected[v])) {
      EXPECT_TRUE(std::isnan(e)) << "an unmapped sample has no error";
      EXPECT_EQ(p.mappedVertices[static_cast<std::size_t>(k)], -1);
      continue;
    }
    EXPECT_NEAR(e, expected[v], 1e-9) << "sample " << k;
    far += expected[v] > 0.5 ? 1 : 0;
    allUnder += expected[v] < 0.25 ? 1 : 0;
    if (r.map[v].covered) {
      ++covered;
      coveredUnder += expected[v] < 0.25 ? 1 : 0;
    } else {
      ++extended;
    }
  }
  EXPECT_GT(far, 10) << "some errors must need the unbounded pass";
  EXPECT_EQ(p.mapped, covered);
  EXPECT_EQ(p.extended, extended);
  EXPECT_NEAR(p.fractionUnder, static_cast<double>(coveredUnder) / p.samples, 1e-12);
  EXPECT_NEAR(p.extendedFractionUnder, static_cast<double>(allUnder) / p.samples, 1e-12);
}

TEST(CorrespondenceScore, FilesOfDifferentSizesAreRejected) {
  const LoadedMesh s = loadedFromMesh(makeGrid(4, 4), "source"), t = loadedFromMesh(makeGrid(5, 4), "target");
  CorrespondenceResult r;
  r.map.resize(static_cast<std::size_t>(s.mesh.numVertices()));
  EXPECT_THROW((void)scoreCorrespondence(s, t, r), InvalidInputError);
}

}  // namespace
}  // namespace nrg
