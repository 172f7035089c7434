// Exact geodesics: analytic truth on developable surfaces, CGAL as the oracle elsewhere, paths,
// bounds, ties, and bad inputs.
#include "nrg/geodesic/exact_geodesic.h"
#include "cgal_geodesic_oracle.h"
#include "geodesic_test_meshes.h"
#include "nrg/core/errors.h"
#include "nrg/mesh/geometry.h"
#include "nrg/mesh/mesh_io.h"
#include "nrg/mesh/procedural_shapes.h"
#include "test_support.h"

#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include <cmath>
#include <filesystem>
#include <limits>
#include <numbers>
#include <random>

namespace nrg {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

using test::bumpyJitteredGrid;
using test::saddleSurface;

/// Long open cylinder with one row: long, thin, obtuse triangles (needles).
Mesh needleCylinder() {
  return makeCylinder(48, 1, 1.0, 6.0);
}

void expectMatchesOracle(const Mesh& m, const std::vector<int>& sources, const std::string& what) {
  GeodesicPropagator g(m);
  for (int s : sources) {
    SCOPED_TRACE(what + ", source " + std::to_string(s));
    g.propagate(s);
    const Eigen::VectorXd ours = g.distances();
    const Eigen::VectorXd cgal = test::cgalGeodesicDistances(m, s);
    int bad = 0;
    double worst = 0;
    for (int v = 0; v < m.numVertices(); ++v) {
      const double a = ours[v], b = cgal[v];
      if (std::isinf(b)) {
        if (!std::isinf(a)) ++bad;
        continue;
      }
      const double err = std::abs(a - b);
      const double allowed = b < 1e-9 ? 1e-12 : 1e-9 * b;
      worst = std::max(worst, err / std::max(b, 1e-300));
      if (!(err <= allowed)) {
        if (bad < 5) ADD_FAILURE() << "vertex " << v << ": nrg " << a << " CGAL " << b;
        ++bad;
      }
    }
    EXPECT_EQ(bad, 0) << "worst relative error " << worst;
  }
}

TEST(ExactGeodesic, PlaneMatchesEuclideanDistance) {
  const Mesh m = makeGrid(24, 17, 1.3, 0.9);
  GeodesicPropagator g(m);
  for (int s : {0, 100, 233}) {
    g.propagate(s);
    for (int v = 0; v < m.numVertices(); ++v) {
      EXPECT_NEAR(g.distance(v), (m.position(v) - m.position(s)).norm(), 1e-12) << "source " << s << " vertex " << v;
    }
  }
}

TEST(ExactGeodesic, EverySourceOnARegularGridGivesTheEuclideanDistance) {
  // On a regular grid, window boundary rays pass exactly through vertices. A grid corner lies in
  // one face only, and must be reached by a window whose end ray passes through it (from 122 to
  // the corner 210 of this grid, a strict test gave 0.456083 instead of 0.451754).
  for (const int n : {10, 14, 20}) {
    const Mesh m = makeGrid(n, n);
    GeodesicPropagator g(m);
    int bad = 0;
    for (int s = 0; s < m.numVertices(); ++s) {
      g.propagate(s);
      for (int v = 0; v < m.numVertices(); ++v) {
        if (std::abs(g.distance(v) - (m.position(v) - m.position(s)).norm()) > 1e-12) ++bad;
      }
    }
    EXPECT_EQ(bad, 0) << n << " x " << n << " grid";
  }
}

TEST(ExactGeodesic, FacePointSourceOnAPlane) {
  const Mesh m = makeGrid(10, 10);
  const SurfacePoint src = SurfacePoint::inFace(57, Eigen::Vector3d(0.2, 0.5, 0.3));
  GeodesicPropagator g(m);
  g.propagate({src});
  const Eigen::Vector3d q = src.position(m);
  for (int v = 0; v < m.numVertices(); ++v) EXPECT_NEAR(g.distance(v), (m.position(v) - q).norm(), 1e-12);
  // Any surface point, too.
  const SurfacePoint target = SurfacePoint::inFace(3, Eigen::Vector3d(0.1, 0.1, 0.8));
  EXPECT_NEAR(g.distance(target), (target.position(m) - q).norm(), 1e-12);
}

TEST(ExactGeodesic, CylinderMatchesTheUnrolledStrip) {
  const int n = 40, rows = 12;
  const double r = 1.0, h = 3.0;
  const Mesh m = makeCylinder(n, rows, r, h);
  const double chord = 2 * r * std::sin(std::numbers::pi / n);
  GeodesicPropagator g(m);
  for (int s : {0, 5 * n + 7}) {
    g.propagate(s);
    const int si = s % n, sj = s / n;
    for (int v = 0; v < m.numVertices(); ++v) {
      const int di = std::abs(v % n - si);
      const double dx = std::min(di, n - di) * chord;
      const double dz = (v / n - sj) * h / rows;
      EXPECT_NEAR(g.distance(v), std::hypot(dx, dz), 1e-12) << "source " << s << " vertex " << v;
    }
  }
}

TEST(ExactGeodesic, MatchesCgalOnClosedSurfaces) {
  expectMatchesOracle(makeIcosphere(3), {0, 77, 400}, "icosphere");
  expectMatchesOracle(makeTorus(36, 14, 1.0, 0.4), {0, 250}, "torus");
  BumpyTorusOptions o;
  o.bumpsAround = 8;
  o.bumpsAcross = 4;
  o.samplesPerBump = 5;
  const LatticeSurface bumpy = makeBumpyTorus(o);
  expectMatchesOracle(bumpy.mesh, {0, 333}, "bumpy torus");
  expectMatchesOracle(makeGenusSurface(2, 3), {0, 150}, "genus-2 plate");
}

TEST(ExactGeodesic, MatchesCgalWithBoundaryObtuseNeedlesAndSaddles) {
  expectMatchesOracle(bumpyJitteredGrid(18, 0.45, 7), {0, 170, 200}, "jittered bumpy grid (boundary, obtuse)");
  expectMatchesOracle(needleCylinder(), {0, 30, 60}, "needle cylinder");
  expectMatchesOracle(saddleSurface(16), {144, 0, 30}, "saddle surface");
}

TEST(ExactGeodesic, MatchesCgalOnSharedMeshes) {
  const std::string dir = test::sharedDataDir();
  if (dir.empty()) GTEST_SKIP() << "the shared data folder " << NRG_DATA_DIR << " is absent; skipping real meshes";
  for (const char* name : {"bumpy.off", "knot1.off", "3holes.off"}) {
    const std::string path = dir + "/" + name;
    if (!std::filesystem::exists(path)) continue;
    const LoadedMesh m = loadMesh(path);
    expectMatchesOracle(m.mesh, {0, m.mesh.numVertices() / 2}, name);
  }
}

TEST(ExactGeodesic, IsSymmetric) {
  const Mesh m = bumpyJitteredGrid(14, 0.4, 3);
  GeodesicPropagator g(m);
  const std::vector<int> pts = {0, 31, 97, 150, 224};
  Eigen::MatrixXd D(pts.size(), pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) {
    g.propagate(pts[i]);
    for (std::size_t j = 0; j < pts.size(); ++j)
      D(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = g.distance(pts[j]);
  }
  EXPECT_LT((D - D.transpose()).cwiseAbs().maxCoeff(), 1e-12 * D.maxCoeff());
}

TEST(ExactGeodesic, PropagatorsOfOneMeshShareItsPrecomputation) {
  const Mesh m = bumpyJitteredGrid(14, 0.4, 3);
  GeodesicPropagator first(m);
  const GeodesicPropagator second(m);
  EXPECT_EQ(&first.angleSums(), &second.angleSums());  // one copy of the per-mesh data
  // A mesh built from the same arrays has its own, equal data, and gives the same distances.
  const Mesh rebuilt(m.V(), m.F());
  GeodesicPropagator third(rebuilt);
  EXPECT_NE(&third.angleSums(), &first.angleSums());
  EXPECT_EQ(third.angleSums(), first.angleSums());
  first.propagate(17);
  third.propagate(17);
  for (int v = 0; v < m.numVertices(); ++v) ASSERT_EQ(first.distance(v), third.distance(v)) << v;
}

TEST(ExactGeodesic, BoundedRunsEqualUnboundedWithinTheBound) {
  const Mesh m = makeTorus(40, 16, 1.0, 0.35);
  GeodesicPropagator g(m);
  g.propagate(5);
  const Eigen::VectorXd full = g.distances();
  const auto fullStats = g.stats();
  for (double D : {0.3, 0.8, 1.5}) {
    ExactGeodesicOptions o;
    o.maxDistance = D;
    g.propagate(5, o);
    for (int v = 0; v < m.numVertices(); ++v) {
      if (full[v] <= D) {
        EXPECT_EQ(g.distance(v), full[v]) << "vertex " << v << " bound " << D;
      } else {
        EXPECT_EQ(g.distance(v), kInf) << "vertex " << v << " bound " << D;
      }
    }
    EXPECT_LT(g.stats().windowsPropagated, fullStats.windowsPropagated);
  }
}

TEST(ExactGeodesic, SeveralSourcesGiveTheMinimum) {
  const Mesh m = makeIcosphere(2);
  GeodesicPropagator g(m);
  Eigen::VectorXd expected = Eigen::VectorXd::Constant(m.numVertices(), kInf);
  for (int s : {3, 90}) {
    g.propagate(s);
    expected = expected.cwiseMin(g.distances());
  }
  g.propagate({SurfacePoint::atVertex(3), SurfacePoint::atVertex(90)});
  EXPECT_LT((g.distances() - expected).cwiseAbs().maxCoeff(), 1e-12);
}

/// Sum of segment lengths, and the straightness of the path across each crossed edge.
void checkPath(const Mesh& m, const GeodesicPath& p, double expectedLength) {
  ASSERT_GE(p.points.size(), 2u);
  double len = 0;
  for (std::size_t i = 1; i < p.points.size(); ++i)
    len += (p.points[i].position(m) - p.points[i - 1].position(m)).norm();
  EXPECT_NEAR(len, expectedLength, 1e-9 * expectedLength);
  EXPECT_NEAR(p.length, expectedLength, 1e-12 * expectedLength);
  for (std::size_t i = 1; i + 1 < p.points.size(); ++i) {
    if (p.points[i].kind != SurfacePoint::Kind::Edge) continue;
    const auto [a, b] = m.edgeVertices(p.points[i].element);
    const Eigen::Vector3d e = (m.position(b) - m.position(a)).normalized();
    const Eigen::Vector3d q = p.points[i].position(m);
    const Eigen::Vector3d in = (p.points[i - 1].position(m) - q).normalized();
    const Eigen::Vector3d out = (p.points[i + 1].position(m) - q).normalized();
    const double sum = std::acos(std::clamp(in.dot(e), -1.0, 1.0)) + std::acos(std::clamp(out.dot(e), -1.0, 1.0));
    EXPECT_NEAR(sum, std::numbers::pi, 1e-7) << "path bends at point " << i;
  }
  EXPECT_NEAR(p.source.tangent.norm(), 1.0, 1e-12);
  EXPECT_NEAR(p.target.tangent.norm(), 1.0, 1e-12);
}

TEST(ExactGeodesic, PathsHaveTheDistanceAsLengthAndAreStraightWhenUnfolded) {
  for (const auto& [name, m] :
       {std::pair{"bumpy grid", bumpyJitteredGrid(16, 0.4, 11)}, std::pair{"torus", makeTorus(30, 12, 1.0, 0.4)},
        std::pair{"saddle", saddleSurface(14)}}) {
    SCOPED_TRACE(name);
    GeodesicPropagator g(m);
    g.propagate(0);
    std::mt19937 rng(5);
    for (int k = 0; k < 40; ++k) {
      const int t = static_cast<int>(rng() % static_cast<unsigned>(m.numVertices()));
      if (t == 0) continue;
      const GeodesicPath p = g.pathTo(t);
      EXPECT_EQ(p.points.front().kind, SurfacePoint::Kind::Vertex);
      EXPECT_EQ(p.points.front().element, 0);
      EXPECT_EQ(p.points.back().element, t);
      checkPath(m, p, g.distance(t));
    }
    // A path to a point inside a face.
    const SurfacePoint target = SurfacePoint::inFace(m.numFaces() / 2, Eigen::Vector3d(0.3, 0.3, 0.4));
    const GeodesicPath p = g.pathTo(target);
    checkPath(m, p, g.distance(target));
  }
}

TEST(ExactGeodesic, PathTangentsOnAPlane) {
  const Mesh m = makeGrid(8, 8);
  GeodesicPropagator g(m);
  g.propagate(0);
  const int target = 8 * 9 + 3;  // (3, 8) / 8
  const GeodesicPath p = g.pathTo(target);
  const Eigen::Vector3d dir = (m.position(target) - m.position(0)).normalized();
  EXPECT_LT((p.source.tangent - dir).norm(), 1e-9);
  EXPECT_LT((p.target.tangent + dir).norm(), 1e-9);
  // The corner vertex 0 has a quarter-turn fan; the polar angle is measured within it.
  EXPECT_NEAR(p.source.angleSum, std::numbers::pi / 2, 1e-12);
  EXPECT_GE(p.source.polarAngle, 0);
  EXPECT_LE(p.source.polarAngle, std::numbers::pi / 2 + 1e-12);
}

TEST(ExactGeodesic, TiesAreReported) {
  const int n = 40;
  const Mesh m = makeCylinder(n, 4, 1.0, 1.0);
  GeodesicPropagator g(m);
  g.propagate(2 * n);  // row 2, column 0
  EXPECT_TRUE(g.hasTie(2 * n + n / 2)) << "the opposite vertex is reached both ways round";
  EXPECT_FALSE(g.hasTie(2 * n + n / 4));
  EXPECT_FALSE(g.hasTie(2 * n + 3));
}

TEST(ExactGeodesic, PathsPastAVertexOnEitherSideAreNoTie) {
  // Along a meridian of a torus mesh, the shortest paths pass each (positively curved) vertex on
  // its left or right with equal length. They are one curve, not a tie; their arrival angles
  // differ by the vertices' angle defects, which polar angles must not mistake for a 2π wrap.
  const Mesh torus = makeTorus(48, 24, 2.0, 1.0);
  GeodesicPropagator g(torus);
  g.propagate(0, {.maxDistance = 3.0});
  for (const int v : g.reachedVertices()) EXPECT_FALSE(g.hasTie(v)) << "vertex " << v;
  for (int j = 1; j <= 6; ++j) EXPECT_FALSE(g.pathTo(j).tie);  // up the meridian through 1, 2, …
  // Across the tube's far side both ways round are far apart: a tie.
  g.propagate(0);
  EXPECT_TRUE(g.hasTie(24 * 24 + 12));  // major angle π, minor angle π: the antipode on the inner equator
}

TEST(ExactGeodesic, StopAtTheNearestMaskedVertex) {
  const Mesh m = makeTorus(60, 30, 2.0, 0.7);
  std::vector<char> mask(static_cast<std::size_t>(m.numVertices()), 0);
  for (const int v : {0, 300, 905, 1500}) mask[static_cast<std::size_t>(v)] = 1;  // 0 is the source
  GeodesicPropagator full(m), early(m);
  full.propagate(0);
  double nearest = std::numeric_limits<double>::infinity();
  for (const int v : {300, 905, 1500}) nearest = std::min(nearest, full.distance(v));
  early.propagate(0, {.stopAtNearest = &mask});
  int found = 0;
  for (const int v : {300, 905, 1500}) {
    if (early.distance(v) < std::numeric_limits<double>::infinity()) {
      EXPECT_NEAR(early.distance(v), nearest, 1e-12);
      ++found;
    }
  }
  EXPECT_EQ(found, 1);
  for (const int v : early.reachedVertices()) EXPECT_NEAR(early.distance(v), full.distance(v), 1e-9);
  EXPECT_LT(early.stats().windowsCreated, full.stats().windowsCreated / 4);
}

// A run with stop ranks stops exactly when a better-ranked vertex lies within the bound: for each
// bound around that vertex's distance, as the full run's distances say, and never at the source.
TEST(ExactGeodesic, StopAtTheFirstBetterRankedVertexWithinTheBound) {
  const Mesh m = makeTorus(60, 30, 2.0, 0.7);
  const int source = 0, better = 905;
  std::vector<int> rank(static_cast<std::size_t>(m.numVertices()), 10);
  rank[static_cast<std::size_t>(source)] = 0;  // the source ranks above all: it must not stop its own run
  rank[static_cast<std::size_t>(better)] = 3;
  GeodesicPropagator full(m), early(m);
  full.propagate(source);
  const double d = full.distance(better);
  ASSERT_GT(d, 0.5);
  ExactGeodesicOptions o{.stopRank = &rank, .stopRankBelow = 5};
  for (const double bound : {0.5 * d, d * (1 - 1e-9), d * (1 + 1e-9), 2 * d}) {
    o.maxDistance = bound;
    early.propagate(source, o);
    EXPECT_EQ(early.stoppedEarly(), bound >= d) << bound / d;
    if (!early.stoppedEarly()) {  // a normal bounded run: every distance within the bound
      GeodesicPropagator bounded(m);
      bounded.propagate(source, {.maxDistance = bound});
      EXPECT_EQ(early.reachedVertices(), bounded.reachedVertices());
    }
  }
  o.maxDistance = 2 * d;
  o.stopRankBelow = 3;  // 905 is not below 3
  early.propagate(source, o);
  EXPECT_FALSE(early.stoppedEarly());
  o.stopRankBelow = 11;  // every other vertex is better: the first step stops it
  early.propagate(source, o);
  EXPECT_TRUE(early.stoppedEarly());
  EXPECT_LT(early.stats().windowsCreated, full.stats().windowsCreated / 100);
  std::vector<int> short_(3, 0);
  o.stopRank = &short_;
  EXPECT_THROW(early.propagate(source, o), InvalidInputError);
}

TEST(ExactGeodesic, BadInputsAreRefused) {
  const Mesh m = makeGrid(3, 3);
  GeodesicPropagator g(m);
  EXPECT_THROW(g.propagate(std::vector<SurfacePoint>{}), InvalidInputError);
  EXPECT_THROW(g.propagate(99), InvalidInputError);
  EXPECT_THROW(g.propagate({SurfacePoint::inFace(0, Eigen::Vector3d(0.5, 0.6, 0.2))}), InvalidInputError);
  ExactGeodesicOptions o;
  o.maxDistance = -1;
  EXPECT_THROW(g.propagate(0, o), InvalidInputError);
  o.maxDistance = 0.2;
  g.propagate(0, o);
  EXPECT_THROW((void)g.pathTo(15), InvalidInputError);
  // A negative tie tolerance would reject true improvements (wrong distances): refused.
  ExactGeodesicOptions tie;
  tie.tieTolerance = -1;
  EXPECT_THROW(g.propagate(0, tie), InvalidInputError);
  tie.tieTolerance = 0;
  tie.tieSeparation = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(g.propagate(0, tie), InvalidInputError);
}

}  // namespace
}  // namespace nrg
