// Sample points: HKS extrema on a lattice of bumps, the spacing estimate, and geodesic
// farthest-point sampling.
#include "nrg/spectral/hks_samples.h"
#include "nrg/core/errors.h"
#include "nrg/geodesic/exact_geodesic.h"
#include "nrg/mesh/procedural_shapes.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <numbers>
#include <random>
#include <set>

namespace nrg {
namespace {

TEST(HksSamples, EveryBumpOfALatticeAndNothingElse) {
  const LatticeSurface s = makeBumpyTorus();  // 12 × 6 bumps, 8 edges apart, 4,608 vertices
  const HksSampleResult r = computeHksSamples(s.mesh);
  ASSERT_GT(r.spacing, 0);
  GeodesicPropagator g(s.mesh);
  std::vector<int> hits(s.bumpVertices.size(), 0);
  int stray = 0;
  ExactGeodesicOptions near;
  near.maxDistance = 0.25 * r.spacing;
  for (const int v : r.samples) {
    g.propagate(v, near);
    double best = std::numeric_limits<double>::infinity();
    std::size_t nearest = 0;
    for (std::size_t i = 0; i < s.bumpVertices.size(); ++i) {
      const double d = g.distance(s.bumpVertices[i]);
      if (d < best) {
        best = d;
        nearest = i;
      }
    }
    if (best <= 0.25 * r.spacing) {
      ++hits[nearest];
    } else {
      ++stray;
    }
  }
  EXPECT_EQ(stray, 0) << "samples away from every bump";
  EXPECT_TRUE(std::all_of(hits.begin(), hits.end(), [](int h) { return h == 1; })) << "each bump exactly once";
  EXPECT_EQ(r.samples.size(), s.bumpVertices.size());
  // Saliencies are sorted, and d_s is near the lattice's spacing (0.31 to 0.73 around, 0.42 across).
  EXPECT_TRUE(std::is_sorted(r.saliency.rbegin(), r.saliency.rend()));
  EXPECT_GT(r.spacing, 0.3);
  EXPECT_LT(r.spacing, 0.6);
}

// On a noisy surface with many HKS extrema, the samples are exactly the one-ring extrema that no
// other vertex within the suppression radius beats (ties broken by the lower id), maxima and
// minima, as a brute-force bounded run from every vertex finds them.
TEST(HksSamples, TheExtremaAreExactlyTheGeodesicNonMaximumSuppression) {
  const LatticeSurface s = makeBumpyTorus();
  Positions V = s.mesh.V();
  std::mt19937 rng(11);
  std::normal_distribution<double> noise(0, 0.004);
  for (Eigen::Index i = 0; i < V.rows(); ++i) V.row(i) += Eigen::RowVector3d(noise(rng), noise(rng), noise(rng));
  const Mesh m(V, s.mesh.F());
  HksSampleOptions o;
  o.spacing = 0.2;  // one round, r = 0.1
  o.minima = true;
  const HksSampleResult r = computeHksSamples(m, o);
  const double radius = o.suppressionRadius * o.spacing;
  std::set<std::pair<int, bool>> found;
  for (std::size_t i = 0; i < r.samples.size(); ++i) found.insert({r.samples[i], r.isMinimum[i] != 0});
  std::set<std::pair<int, bool>> reference;
  GeodesicPropagator g(m);
  for (int v = 0; v < m.numVertices(); ++v) {
    g.propagate(v, {.maxDistance = radius});
    std::vector<int> rivals = g.reachedVertices();  // and the one ring, wherever it is
    m.forEachOutgoing(v, [&](int h) { rivals.push_back(m.head(h)); });
    bool isMax = true, isMin = true;
    for (const int w : rivals) {
      if (w == v) continue;
      const double fv = r.hks[v], fw = r.hks[w];
      if (fw > fv || (fw == fv && w < v)) isMax = false;
      if (fw < fv || (fw == fv && w < v)) isMin = false;
    }
    if (isMax) reference.insert({v, false});
    if (isMin) reference.insert({v, true});
  }
  EXPECT_GT(reference.size(), 2 * s.bumpVertices.size());  // the noise makes extrema between the bumps
  EXPECT_EQ(found, reference);
}

TEST(HksSamples, EveryHksMethodFindsTheSameBumps) {
  const LatticeSurface s = makeBumpyTorus();
  HksSampleOptions o;
  o.method = HksMethod::Eigen;
  const HksSampleResult eigen = computeHksSamples(s.mesh, o);
  o.method = HksMethod::Probing;
  const HksSampleResult probe = computeHksSamples(s.mesh, o);
  EXPECT_EQ(std::set<int>(probe.samples.begin(), probe.samples.end()),
            std::set<int>(eigen.samples.begin(), eigen.samples.end()));
  EXPECT_EQ(probe.tailWeight, 0);
  o.method = HksMethod::Lanczos;
  const HksSampleResult lanczos = computeHksSamples(s.mesh, o);
  EXPECT_EQ(std::set<int>(lanczos.samples.begin(), lanczos.samples.end()),
            std::set<int>(eigen.samples.begin(), eigen.samples.end()));
  EXPECT_LT(((lanczos.hks - probe.hks).cwiseAbs().array() / probe.hks.array()).maxCoeff(), 0.01);
  o.method = HksMethod::Contour;
  const HksSampleResult contour = computeHksSamples(s.mesh, o);
  EXPECT_EQ(std::set<int>(contour.samples.begin(), contour.samples.end()),
            std::set<int>(eigen.samples.begin(), eigen.samples.end()));
  EXPECT_LT(((contour.hks - lanczos.hks).cwiseAbs().array() / lanczos.hks.array()).maxCoeff(), 1e-3);
}

TEST(HksSamples, SpacingOfAKnownLattice) {
  // Vertices of a plane grid at every 4th row and column: nearest neighbours are 4 cells apart.
  const Mesh m = makeGrid(20, 20, 2.0, 2.0);
  std::vector<int> s;
  for (int j = 0; j <= 20; j += 4) {
    for (int i = 0; i <= 20; i += 4) s.push_back(j * 21 + i);
  }
  EXPECT_NEAR(estimateSampleSpacing(m, s, 1.0), 0.4, 1e-12);
  EXPECT_EQ(estimateSampleSpacing(m, s, 0.1), 0.0) << "no neighbour within the search radius";
}

TEST(HksSamples, FarthestPointSamplesAreEvenlySpread) {
  const Mesh m = makeIcosphere(4);
  const std::vector<int> s = farthestPointSamples(m, 40);
  ASSERT_EQ(s.size(), 40u);
  EXPECT_EQ(std::set<int>(s.begin(), s.end()).size(), 40u) << "distinct";
  // The covering radius is close to the packing radius: min pairwise distance ≥ max distance to
  // the nearest sample (a property of farthest-point sampling).
  std::vector<SurfacePoint> all;
  for (const int v : s) all.push_back(SurfacePoint::atVertex(v));
  GeodesicPropagator g(m);
  g.propagate(all);
  const double covering = g.distances().maxCoeff();
  double packing = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < s.size(); ++i) {
    g.propagate(s[i]);
    for (std::size_t j = 0; j < s.size(); ++j) {
      if (j != i) packing = std::min(packing, g.distance(s[j]));
    }
  }
  EXPECT_GE(packing, covering * (1 - 1e-9));
  // About the radius of 40 equal caps on the unit sphere.
  EXPECT_LT(covering, 2.5 * std::sqrt(4 * std::numbers::pi / 40 / std::numbers::pi));
  EXPECT_THROW((void)farthestPointSamples(m, 0), InvalidInputError);
  EXPECT_THROW((void)farthestPointSamples(m, 3, {-1}), InvalidInputError);
}

}  // namespace
}  // namespace nrg
