// Texel extraction (Sec. 4.1): geodesic Voronoi regions, similarity ICP, synchronization (eq. 15)
// and the refined texels on lattices of identical and of scaled bumps.
#include "nrg/core/errors.h"
#include "nrg/mesh/geometry.h"
#include "nrg/mesh/procedural_shapes.h"
#include "nrg/texel/geodesic_voronoi.h"
#include "nrg/texel/similarity_icp.h"
#include "nrg/texel/texel_extraction.h"
#include "nrg/texel/transform_sync.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <set>

namespace nrg {
namespace {

Similarity randomSimilarity(std::mt19937& rng, double angle, double shift, double logScale) {
  std::normal_distribution<double> g(0, 1);
  const Eigen::Vector3d w(g(rng), g(rng), g(rng));
  const Eigen::Vector3d t(g(rng), g(rng), g(rng));
  return Similarity::fromIncrement(w.normalized() * angle, logScale, t.normalized() * shift);
}

double distance(const Similarity& a, const Similarity& b) {
  return (a.matrix() - b.matrix()).topRows<3>().norm();
}

std::vector<std::pair<int, int>> gridNeighbours(int rows, int cols) {
  std::vector<std::pair<int, int>> out;
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      if (c + 1 < cols) out.emplace_back(r * cols + c, r * cols + c + 1);
      if (r + 1 < rows) out.emplace_back(r * cols + c, (r + 1) * cols + c);
    }
  }
  return out;
}

TEST(Similarity, ComposeInvertAndMatrix) {
  std::mt19937 rng(3);
  const Similarity a = randomSimilarity(rng, 0.7, 2.0, 0.3), b = randomSimilarity(rng, 1.1, 0.5, -0.2);
  const Eigen::Vector3d x(0.3, -1.2, 2.5);
  EXPECT_LT((a.inverse().apply(a.apply(x)) - x).norm(), 1e-12);
  EXPECT_LT(((a * b).apply(x) - a.apply(b.apply(x))).norm(), 1e-12);
  EXPECT_LT(((a.matrix() * b.matrix()) - (a * b).matrix()).norm(), 1e-12);
}

TEST(SimilaritySync, RecoversConsistentTransformsOnANoisyCycle) {
  // Ground truth T_k on a cycle of 8 nodes (T_0 = I) with chords; the measured relative
  // transforms carry noise. Synchronization must return transforms closer to the truth than the
  // composition along the cycle (which accumulates the noise) and a small residual.
  std::mt19937 rng(11);
  const int n = 8;
  std::vector<Similarity> truth(n);
  for (int k = 1; k < n; ++k) truth[k] = randomSimilarity(rng, 0.4 * k, 1.0 * k, 0.05 * k);
  std::vector<RelativeSimilarity> pairs;
  for (int k = 0; k < n; ++k) {
    for (const int step : {1, 3}) {
      const int j = (k + step) % n;
      const Similarity noise = randomSimilarity(rng, 0.01, 0.01, 0.005);
      pairs.push_back({k, j, noise * truth[j] * truth[k].inverse(), 1.0});
    }
  }
  const SimilaritySyncResult r = synchronizeSimilarities(n, pairs);
  EXPECT_TRUE(r.converged);
  EXPECT_LT(r.residual, 0.05);
  EXPECT_LT(distance(r.transforms[0], Similarity{}), 1e-12);
  double worstSync = 0, worstChain = 0;
  Similarity chain;  // composing pairs 0→1→2→…
  for (int k = 1; k < n; ++k) {
    chain = pairs[static_cast<std::size_t>(2 * (k - 1))].T * chain;
    worstChain = std::max(worstChain, distance(chain, truth[k]));
    worstSync = std::max(worstSync, distance(r.transforms[k], truth[k]));
  }
  EXPECT_LT(worstSync, 0.08);
  EXPECT_LT(worstSync, worstChain);
  // Exact measurements give the truth exactly.
  for (auto& p : pairs) p.T = truth[p.j] * truth[p.i].inverse();
  const SimilaritySyncResult exact = synchronizeSimilarities(n, pairs);
  for (int k = 0; k < n; ++k) EXPECT_LT(distance(exact.transforms[k], truth[k]), 1e-9) << k;
  EXPECT_LT(exact.residual, 1e-9);
  EXPECT_THROW((void)synchronizeSimilarities(n, {{0, 9, Similarity{}, 1}}), InvalidInputError);
}

TEST(SimilarityIcp, RecoversAKnownSimilarityWithPartialOverlap) {
  BumpyPlaneOptions po;
  po.rows = po.columns = 1;
  po.samplesPerBump = 24;
  const LatticeSurface s = makeBumpyPlane(po);
  const Positions N = vertexNormals(s.mesh);
  std::mt19937 rng(5);
  const Similarity truth = randomSimilarity(rng, 0.15, 0.08, std::log(0.8));
  // Source: the inner part of the patch (partial overlap), moved by the inverse of the truth.
  std::vector<Eigen::Index> inner;
  for (Eigen::Index v = 0; v < s.mesh.V().rows(); ++v) {
    const Eigen::Vector3d p = s.mesh.V().row(v);
    if (std::abs(p.x() - 0.5) < 0.3 && std::abs(p.y() - 0.5) < 0.3) inner.push_back(v);
  }
  const Similarity inv = truth.inverse();
  Positions P(static_cast<Eigen::Index>(inner.size()), 3), PN(static_cast<Eigen::Index>(inner.size()), 3);
  for (std::size_t i = 0; i < inner.size(); ++i) {
    P.row(static_cast<Eigen::Index>(i)) = inv.apply(s.mesh.V().row(inner[i]).transpose()).transpose();
    PN.row(static_cast<Eigen::Index>(i)) = inv.rotate(N.row(inner[i]).transpose()).transpose();
  }
  // ICP is local: start within a few degrees, a few percent of the scale and of the size.
  const Similarity start = randomSimilarity(rng, 0.05, 0.03, 0.05) * truth;
  const SimilarityIcpResult r = alignSimilarity(P, PN, s.mesh.V(), N, start);
  EXPECT_TRUE(r.converged);
  EXPECT_NEAR(r.transform.s, truth.s, 0.01 * truth.s);
  EXPECT_LT((r.transform.R - truth.R).norm(), 0.01);
  EXPECT_LT((r.transform.t - truth.t).norm(), 0.01);
  EXPECT_LT(r.residual, 1e-3);
  // From far off, the one-sided energy shrinks the source onto the plane: refused, not returned.
  SimilarityIcpOptions tight;
  tight.maxScaleChange = 1.5;
  try {
    const SimilarityIcpResult far = alignSimilarity(P, PN, s.mesh.V(), N, Similarity{}, tight);
    EXPECT_LT(far.residual, 1e-3);  // when it does not collapse, it must have converged
    EXPECT_NEAR(far.transform.s, truth.s, 0.01);
  } catch (const SolverError& e) {
    EXPECT_NE(std::string(e.what()).find("scale drifted"), std::string::npos);
  }
}

TEST(GeodesicVoronoi, RegionsOfALatticeAreItsCells) {
  BumpyPlaneOptions po;
  po.rows = 3, po.columns = 4, po.samplesPerBump = 8;
  const LatticeSurface s = makeBumpyPlane(po);
  const GeodesicVoronoi v = computeGeodesicVoronoi(s.mesh, s.bumpVertices);
  std::size_t total = 0;
  for (std::size_t k = 0; k < s.bumpVertices.size(); ++k) {
    EXPECT_EQ(v.vertexRegion[static_cast<std::size_t>(s.bumpVertices[k])], static_cast<int>(k));
    EXPECT_EQ(v.distance[s.bumpVertices[k]], 0.0);
    total += v.regionFaces[k].size();
    // Each cell is about one lattice cell (1 × 1: 2 · 8² faces), up to its boundary faces.
    EXPECT_NEAR(static_cast<double>(v.regionFaces[k].size()), 128.0, 40.0) << k;
  }
  EXPECT_EQ(total, static_cast<std::size_t>(s.mesh.numFaces()));  // unbounded: every face has a region
  GeodesicVoronoiOptions bounded;
  bounded.maxDistance = 0.3;
  const GeodesicVoronoi b = computeGeodesicVoronoi(s.mesh, s.bumpVertices, bounded);
  for (int f = 0; f < s.mesh.numFaces(); ++f) {
    if (b.faceRegion[static_cast<std::size_t>(f)] >= 0) {
      EXPECT_EQ(b.faceRegion[static_cast<std::size_t>(f)], v.faceRegion[static_cast<std::size_t>(f)]);
    }
  }
  EXPECT_THROW((void)computeGeodesicVoronoi(s.mesh, {0, 0}), InvalidInputError);
}

// Every texel contains its own bump top and no other.
void expectOneBumpPerTexel(const Mesh& mesh, const TexelResult& r, const std::vector<int>& bumps) {
  for (std::size_t i = 0; i < r.texels.size(); ++i) {
    std::set<int> verts;
    for (const int f : r.texels[i].faces) {
      for (int c = 0; c < 3; ++c) verts.insert(mesh.F()(f, c));
    }
    for (std::size_t k = 0; k < bumps.size(); ++k) {
      EXPECT_EQ(verts.count(bumps[k]) > 0, k == i) << "texel " << i << ", bump " << k;
    }
  }
}

TEST(TexelExtraction, IdenticalBumpsAreTranslatesOfTheReference) {
  BumpyPlaneOptions po;
  po.rows = 4, po.columns = 5, po.samplesPerBump = 12;
  const LatticeSurface s = makeBumpyPlane(po);
  const TexelResult r = extractTexels(s.mesh, s.bumpVertices, gridNeighbours(po.rows, po.columns));
  ASSERT_EQ(r.texels.size(), s.bumpVertices.size());
  EXPECT_NEAR(r.spacing, 1.0, 1e-12);
  EXPECT_TRUE(r.converged);
  EXPECT_LE(r.iterations, 5);
  expectOneBumpPerTexel(s.mesh, r, s.bumpVertices);
  const Eigen::Vector3d top0 = s.mesh.position(s.bumpVertices[static_cast<std::size_t>(r.reference)]);
  for (std::size_t i = 0; i < r.texels.size(); ++i) {
    const Texel& x = r.texels[i];
    EXPECT_EQ(x.centre, s.bumpVertices[i]) << i;
    // T_i maps the reference bump onto bump i: a translation by the lattice offset.
    const Eigen::Vector3d offset = s.mesh.position(s.bumpVertices[i]) - top0;
    EXPECT_LT((x.transform.apply(top0) - s.mesh.position(s.bumpVertices[i])).norm(), 0.01) << i;
    EXPECT_LT((x.transform.R - Eigen::Matrix3d::Identity()).norm(), 0.01) << i;
    EXPECT_NEAR(x.transform.s, 1.0, 0.01) << i;
    EXPECT_LT((x.transform.t - offset).norm(), 0.01) << i;
    EXPECT_LE(x.icpResidual, 0.01 * r.spacing) << i;  // the 1% of the spacing the issue asks
  }
  EXPECT_LT(r.syncResidual, 0.01);
  EXPECT_GT(r.baseF.rows(), 0);
  // The trimmed base texel is the bump, not the flat ground around it.
  EXPECT_GT(r.baseV.col(2).minCoeff(), 0.0);
}

TEST(TexelExtraction, ScaledBumpsGiveTheirScales) {
  BumpyPlaneOptions po;
  po.rows = 3, po.columns = 4, po.samplesPerBump = 16;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.5, 1.0);  // s_min = 0.5
  for (int k = 0; k < po.rows * po.columns; ++k) po.scales.push_back(u(rng));
  const LatticeSurface s = makeBumpyPlane(po);
  const TexelResult r = extractTexels(s.mesh, s.bumpVertices, gridNeighbours(po.rows, po.columns));
  expectOneBumpPerTexel(s.mesh, r, s.bumpVertices);
  const double ref = po.scales[static_cast<std::size_t>(r.reference)];
  for (std::size_t i = 0; i < r.texels.size(); ++i) {
    const double expected = po.scales[i] / ref;
    EXPECT_NEAR(r.texels[i].transform.s, expected, 0.05 * expected) << "texel " << i;
  }
}

TEST(TexelExtraction, TexelsComeFromTheLargestConnectedPart) {
  BumpyPlaneOptions po;
  po.rows = 3, po.columns = 4, po.samplesPerBump = 10;
  const LatticeSurface s = makeBumpyPlane(po);
  std::vector<std::pair<int, int>> split;
  for (const auto& [a, b] : gridNeighbours(po.rows, po.columns)) {
    if ((a < 4) == (b < 4)) split.emplace_back(a, b);  // row 0 apart from rows 1-2
  }
  const TexelResult r = extractTexels(s.mesh, s.bumpVertices, split);
  ASSERT_EQ(r.texels.size(), 8u);
  EXPECT_EQ(r.skippedLocationPoints, 4);
  for (std::size_t i = 0; i < r.texels.size(); ++i) {
    EXPECT_EQ(r.texels[i].locationPoint, static_cast<int>(i) + 4);
    EXPECT_EQ(r.texels[i].centre, s.bumpVertices[i + 4]);
  }
  EXPECT_GE(r.reference, 4);
  for (const auto& [a, b] : r.neighbours) EXPECT_TRUE(a >= 4 && b >= 4);
}

TEST(TexelExtraction, BadInputsAreRefused) {
  const LatticeSurface s = makeBumpyPlane();
  EXPECT_THROW((void)extractTexels(s.mesh, {s.bumpVertices[0]}, {}), InvalidInputError);
  EXPECT_THROW((void)extractTexels(s.mesh, {s.bumpVertices[0], s.bumpVertices[1]}, {}), InvalidInputError);
  EXPECT_THROW((void)extractTexels(s.mesh, {s.bumpVertices[0], s.bumpVertices[1]}, {{0, 2}}), InvalidInputError);
  EXPECT_THROW((void)extractTexels(s.mesh, {s.bumpVertices[0], -3}, {{0, 1}}), InvalidInputError);
}

}  // namespace
}  // namespace nrg
