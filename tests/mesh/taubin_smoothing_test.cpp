// Taubin smoothing: noise removed without shrinkage, flat and straight parts kept, ids kept.
#include "nrg/mesh/taubin_smoothing.h"

#include "nrg/core/errors.h"
#include "nrg/mesh/geometry.h"
#include "nrg/mesh/procedural_shapes.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

namespace nrg {
namespace {

struct RadialError {
  double mean = 0;  ///< of |x|
  double rms = 0;   ///< of |x| − mean: the noise
};

RadialError radialError(const Positions& V) {
  RadialError e;
  const Eigen::VectorXd r = V.rowwise().norm();
  e.mean = r.mean();
  e.rms = std::sqrt((r.array() - e.mean).square().mean());
  return e;
}

TEST(TaubinSmoothing, RemovesNormalNoiseFromASphereWithoutShrinkingIt) {
  const Mesh sphere = makeIcosphere(4);
  const double h = meanEdgeLength(sphere);
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0.0, 0.3 * h);
  Positions V = sphere.V();
  for (Eigen::Index v = 0; v < V.rows(); ++v) V.row(v) *= 1 + noise(rng);
  const Mesh noisy(V, sphere.F());
  const RadialError before = radialError(noisy.V());
  ASSERT_GT(before.rms, 0.25 * h);

  const TaubinSmoothingResult r = computeTaubinSmoothing(noisy);
  EXPECT_EQ(r.iterations, 10);
  const RadialError after = radialError(r.V);
  // A low-pass filter keeps the noise below its pass band: measured 0.0226 -> 0.0077.
  EXPECT_LT(after.rms, before.rms / 2.5) << "radial noise " << before.rms << " -> " << after.rms;
  // No shrinkage. Below the pass band the filter gains slightly, (1 + (−μ − λ) k) per pair: the
  // sphere grows by 0.12% (measured 1.00071 -> 1.00187), where ten Laplacian steps of λ alone
  // would shrink it by about 10 λ h² / 2 ≈ 1.8% (a one-ring's mean lies h²/2 inside).
  EXPECT_GT(after.mean, before.mean);
  EXPECT_LT(after.mean, before.mean * 1.003);
  EXPECT_GT(r.maxDisplacement, r.meanDisplacement);
  EXPECT_GT(r.meanDisplacement, 0.1 * h);
  // The connectivity is untouched: the smoothed positions make the same mesh.
  const Mesh smoothed(r.V, noisy.F());
  EXPECT_EQ(smoothed.numEdges(), noisy.numEdges());
  EXPECT_EQ(smoothed.numHalfedges(), noisy.numHalfedges());
}

TEST(TaubinSmoothing, KeepsAFlatGridFlatAndItsBoundaryFixed) {
  const Mesh grid = makeGrid(30, 20, 1.5, 1.0);
  Positions V = grid.V();
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> jitter(-0.01, 0.01);
  for (int v = 0; v < grid.numVertices(); ++v) {
    if (!grid.isBoundaryVertex(v)) V(v, 0) += jitter(rng), V(v, 1) += jitter(rng);
  }
  const Mesh jittered(V, grid.F());
  TaubinSmoothingOptions o;
  o.iterations = 20;
  const TaubinSmoothingResult r = computeTaubinSmoothing(jittered, o);
  int boundary = 0;
  for (int v = 0; v < grid.numVertices(); ++v) {
    EXPECT_NEAR(r.V(v, 2), 0.0, 1e-15);
    if (!grid.isBoundaryVertex(v)) continue;
    EXPECT_EQ(r.V.row(v), V.row(v)) << "vertex " << v;
    ++boundary;
  }
  EXPECT_EQ(boundary, 2 * (30 + 20));
  EXPECT_GT(r.maxDisplacement, 1e-3);  // the interior jitter is smoothed
}

TEST(TaubinSmoothing, ASmallHoleKeepsItsShape) {
  // A torus with one face removed: a three-vertex boundary loop, whose every mode lies far above
  // the pass band. Smoothed as a curve it would collapse to a point; it stays as it is.
  const Mesh torus = makeTorus(48, 24);
  const Faces F = torus.F().bottomRows(torus.numFaces() - 1);
  const Mesh holed(torus.V(), F);
  std::mt19937 rng(4);
  std::normal_distribution<double> noise(0.0, 0.3 * meanEdgeLength(holed));
  const Positions N = vertexNormals(holed);
  Positions V = holed.V();
  for (int v = 0; v < holed.numVertices(); ++v) V.row(v) += noise(rng) * N.row(v);
  const Mesh noisy(V, F);
  const TaubinSmoothingResult r = computeTaubinSmoothing(noisy);
  for (int k = 0; k < 3; ++k) EXPECT_EQ(r.V.row(torus.F()(0, k)), V.row(torus.F()(0, k)));
  EXPECT_GT(faceAreas(Mesh(r.V, F)).minCoeff(), 0.1 * faceAreas(torus).minCoeff());
}

TEST(TaubinSmoothing, KeepsACylindersRimsWhereTheyAre) {
  const Mesh cylinder = makeCylinder(48, 20, 1.0, 2.0);
  Positions V = cylinder.V();
  std::mt19937 rng(6);
  std::normal_distribution<double> noise(0.0, 0.01);
  for (int v = 0; v < cylinder.numVertices(); ++v) V.row(v) *= 1 + noise(rng);
  const Mesh noisy(V, cylinder.F());
  const TaubinSmoothingResult r = computeTaubinSmoothing(noisy);
  int rim = 0;
  double interior = 0;
  for (int v = 0; v < cylinder.numVertices(); ++v) {
    if (cylinder.isBoundaryVertex(v)) {
      EXPECT_EQ(r.V.row(v), V.row(v)) << "vertex " << v;
      ++rim;
    } else {
      interior = std::max(interior, std::abs(std::hypot(r.V(v, 0), r.V(v, 1)) - 1.0));
    }
  }
  EXPECT_EQ(rim, 96);
  // The interior keeps its radius to well within the noise (a one-ring average alone would
  // shrink it; Taubin's pass band gains 1.00034 per pair at a 48-gon's frequency).
  EXPECT_LT(interior, 0.02);
}

TEST(TaubinSmoothing, CotanWeightsKeepAnUnevenFlatGridInPlace) {
  // A flat grid whose columns are unevenly spaced (x = u + u²/2, right triangles, so no cotan
  // weight is clamped): the uniform average pulls the vertices toward even spacing, the cotan
  // average is exact on a plane (linear precision). One pair: the corners' rounding reaches two
  // rings, so the vertices three rings in are checked.
  const int nx = 20, ny = 10;
  const Mesh grid = makeGrid(nx, ny, 1.0, 1.0);
  Positions V = grid.V();
  for (int v = 0; v < grid.numVertices(); ++v) V(v, 0) += 0.5 * V(v, 0) * V(v, 0);
  const Mesh uneven(V, grid.F());
  TaubinSmoothingOptions o;
  o.iterations = 1;
  o.weights = SmoothingWeights::Cotan;
  const TaubinSmoothingResult cotan = computeTaubinSmoothing(uneven, o);
  o.weights = SmoothingWeights::Uniform;
  const TaubinSmoothingResult uniform = computeTaubinSmoothing(uneven, o);
  double cotanMoved = 0, uniformMoved = 0;
  int checked = 0;
  for (int v = 0; v < uneven.numVertices(); ++v) {
    const double i = std::round(grid.V()(v, 0) * nx), j = std::round(grid.V()(v, 1) * ny);
    if (std::min(i, nx - i) < 3 || std::min(j, ny - j) < 3) continue;
    cotanMoved = std::max(cotanMoved, (cotan.V.row(v) - V.row(v)).norm());
    uniformMoved = std::max(uniformMoved, (uniform.V.row(v) - V.row(v)).norm());
    ++checked;
  }
  EXPECT_EQ(checked, (nx - 5) * (ny - 5));
  EXPECT_LT(cotanMoved, 1e-12);
  EXPECT_GT(uniformMoved, 1e-5);  // measured 3.5e-5: a pair keeps most of this low frequency
}

TEST(TaubinSmoothing, RoughnessSeparatesNoiseFromShapeAndStopsTheSmoothing) {
  const Mesh sphere = makeIcosphere(4);
  const double h = meanEdgeLength(sphere);
  // Curvature alone, even where the mesh barely resolves it, varies little between neighbours.
  const double clean = meshRoughness(sphere);
  EXPECT_LT(clean, 0.02);
  EXPECT_LT(meshRoughness(makeIcosphere(1)), 0.05);
  EXPECT_LT(meshRoughness(makeTorus(12, 6)), 0.05);
  // Scale-free: the same mesh ten times larger is as rough.
  const Positions big = 10 * sphere.V();
  EXPECT_NEAR(meshRoughness(Mesh(big, sphere.F())), clean, 1e-12);
  std::mt19937 rng(5);
  std::normal_distribution<double> noise(0.0, 0.5 * h);
  Positions V = sphere.V();
  for (Eigen::Index v = 0; v < V.rows(); ++v) V.row(v) *= 1 + noise(rng);
  const Mesh noisy(V, sphere.F());
  const double rough = meshRoughness(noisy);
  EXPECT_GT(rough, 0.4);  // about σ/h = 0.5
  EXPECT_LT(rough, 1.0);
  EXPECT_GT(rough, 10 * clean);

  TaubinSmoothingOptions o;
  o.iterations = 100;
  o.targetRoughness = 0.1;
  const TaubinSmoothingResult r = computeTaubinSmoothing(noisy, o);
  EXPECT_EQ(r.roughnessBefore, rough);
  EXPECT_LE(r.roughness, 0.1);
  EXPECT_GT(r.iterations, 0);
  EXPECT_LT(r.iterations, 100);
  EXPECT_NEAR(meshRoughness(noisy, r.V), r.roughness, 1e-15);
  // One pair fewer is still over the target.
  o.iterations = r.iterations - 1;
  o.targetRoughness = 0;
  EXPECT_GT(meshRoughness(noisy, computeTaubinSmoothing(noisy, o).V), 0.1);
}

TEST(TaubinSmoothing, NoIterationsReturnsThePositionsUnchanged) {
  const Mesh torus = makeTorus(24, 12);
  TaubinSmoothingOptions o;
  o.iterations = 0;
  const TaubinSmoothingResult r = computeTaubinSmoothing(torus, o);
  EXPECT_EQ(r.V, torus.V());
  EXPECT_EQ(r.maxDisplacement, 0.0);
}

// Vertices marked fixed stay where they are, as the boundary does; the others are smoothed into
// them, and without the mask they move too.
TEST(TaubinSmoothing, FixedVerticesStayAndTheRestIsSmoothedIntoThem) {
  const Mesh sphere = makeIcosphere(3);
  std::mt19937 rng(5);
  std::normal_distribution<double> noise(0.0, 0.3 * meanEdgeLength(sphere));
  Positions V = sphere.V();
  for (Eigen::Index v = 0; v < V.rows(); ++v) V.row(v) *= 1 + noise(rng);
  const Mesh noisy(V, sphere.F());
  TaubinSmoothingOptions o;
  o.fixed.assign(static_cast<std::size_t>(noisy.numVertices()), 0);
  int fixedCount = 0;
  for (int v = 0; v < noisy.numVertices(); ++v) {
    if (noisy.position(v).z() < 0) o.fixed[static_cast<std::size_t>(v)] = 1, ++fixedCount;
  }
  ASSERT_GT(fixedCount, 0);
  const TaubinSmoothingResult r = computeTaubinSmoothing(noisy, o);
  const TaubinSmoothingResult all = computeTaubinSmoothing(noisy);
  double movedFree = 0, movedFixedWithoutMask = 0;
  for (int v = 0; v < noisy.numVertices(); ++v) {
    const double d = (r.V.row(v) - noisy.V().row(v)).norm();
    if (o.fixed[static_cast<std::size_t>(v)]) {
      EXPECT_EQ(d, 0.0) << v;
      movedFixedWithoutMask += (all.V.row(v) - noisy.V().row(v)).norm();
    } else {
      movedFree += d;
    }
  }
  EXPECT_GT(movedFree, 0);
  EXPECT_GT(movedFixedWithoutMask, 0);
  o.fixed.pop_back();  // one entry short
  EXPECT_THROW((void)computeTaubinSmoothing(noisy, o), InvalidInputError);
}

TEST(TaubinSmoothing, BadOptionsAreRefused) {
  const Mesh torus = makeTorus(24, 12);
  TaubinSmoothingOptions o;
  o.iterations = -1;
  EXPECT_THROW((void)computeTaubinSmoothing(torus, o), InvalidInputError);
  o = {};
  o.lambda = 1.0;
  EXPECT_THROW((void)computeTaubinSmoothing(torus, o), InvalidInputError);
  o = {};
  o.passBand = 0.0;
  EXPECT_THROW((void)computeTaubinSmoothing(torus, o), InvalidInputError);
  o.passBand = std::nan("");
  EXPECT_THROW((void)computeTaubinSmoothing(torus, o), InvalidInputError);
  o = {};
  o.lambda = 0.8;  // with k_PB = 0.1, a pair's gain at k = 2 is (1 − 1.6)(1 + 2·0.87) = −1.6: divergent
  EXPECT_THROW((void)computeTaubinSmoothing(torus, o), InvalidInputError);
  o = {};
  o.targetRoughness = -1;
  EXPECT_THROW((void)computeTaubinSmoothing(torus, o), InvalidInputError);
  EXPECT_THROW((void)meshRoughness(torus, Positions(3, 3)), InvalidInputError);
}

}  // namespace
}  // namespace nrg
