// Texel extraction (Sec. 4.1): geodesic Voronoi regions, similarity ICP, synchronization (eq. 15)
// and the refined texels on lattices of identical and of scaled bumps.
#include "nrg/core/errors.h"
#include "nrg/mesh/geometry.h"
#include "nrg/mesh/mesh_io.h"
#include "nrg/mesh/procedural_shapes.h"
#include "nrg/texel/geodesic_voronoi.h"
#include "nrg/texel/similarity_icp.h"
#include "nrg/texel/texel_extraction.h"
#include "nrg/texel/transform_sync.h"

#include "test_support.h"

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

using test::gridNeighbours;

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

// A 6×6 lattice of nodes in the plane (spacing 1) with one diagonal per cell, so that every pair
// lies on a 3-cycle; truth T_k moves node 0's element onto node k's, turned about the normal and
// scaled. Measurements carry noise local to node j; `corrupt` of them are replaced by wrong ones.
struct SyncLattice {
  std::vector<Eigen::Vector3d> positions;
  std::vector<Similarity> truth;
  std::vector<RelativeSimilarity> pairs;
  std::vector<char> corrupted;
};

Similarity atPoint(const Similarity& local, const Eigen::Vector3d& x) {  // Tr(x) local Tr(−x)
  const Similarity to{Eigen::Matrix3d::Identity(), x, 1}, from{Eigen::Matrix3d::Identity(), -x, 1};
  return to * local * from;
}

// Zero-mean noise of standard deviation sigma in each rotation, translation and log-scale component.
Similarity noisySimilarity(std::mt19937& rng, double sigma) {
  std::normal_distribution<double> g(0, sigma);
  return Similarity::fromIncrement(Eigen::Vector3d(g(rng), g(rng), g(rng)), g(rng),
                                   Eigen::Vector3d(g(rng), g(rng), g(rng)));
}

SyncLattice makeSyncLattice(unsigned seed, double noise, double corruptFraction) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> angle(-0.6, 0.6), logScale(-0.3, 0.3), u(0, 1);
  SyncLattice L;
  const int side = 6;
  for (int r = 0; r < side; ++r) {
    for (int c = 0; c < side; ++c) L.positions.emplace_back(c, r, 0.0);
  }
  for (std::size_t k = 0; k < L.positions.size(); ++k) {
    Similarity T;
    if (k > 0) {
      T.R = Eigen::AngleAxisd(angle(rng), Eigen::Vector3d::UnitZ()).toRotationMatrix();
      T.s = std::exp(logScale(rng));
    }
    T.t = L.positions[k] - T.s * (T.R * L.positions[0]);  // node 0's point onto node k's
    L.truth.push_back(T);
  }
  std::vector<std::pair<int, int>> edges = gridNeighbours(side, side);
  for (int r = 0; r + 1 < side; ++r) {
    for (int c = 0; c + 1 < side; ++c) {
      edges.emplace_back(r * side + c, (r + 1) * side + c + 1);
      edges.emplace_back(r * side + c + 1, (r + 1) * side + c);
    }
  }
  // Wrong pairs are drawn so that every node keeps at least three right ones: a node whose
  // pairs are mostly wrong cannot be told from one whose neighbours are.
  std::vector<int> degree(L.positions.size(), 0), wrong(L.positions.size(), 0);
  for (const auto& [i, j] : edges) ++degree[static_cast<std::size_t>(i)], ++degree[static_cast<std::size_t>(j)];
  for (const auto& [i, j] : edges) {
    const auto a = static_cast<std::size_t>(i), b = static_cast<std::size_t>(j);
    const bool bad = u(rng) < corruptFraction && degree[a] - wrong[a] > 3 && degree[b] - wrong[b] > 3;
    if (bad) ++wrong[a], ++wrong[b];
    const Eigen::Vector3d& x = L.positions[b];
    const Similarity error =
        bad ? randomSimilarity(rng, 0.5 + 0.5 * u(rng), 0.3 + 0.2 * u(rng), u(rng) < 0.5 ? -0.3 : 0.3)
            : noisySimilarity(rng, noise);
    L.pairs.push_back({i, j, atPoint(error, x) * L.truth[b] * L.truth[a].inverse(), 1.0});
    L.corrupted.push_back(bad ? 1 : 0);
  }
  return L;
}

// How far T places node 0's element from where the truth does: the largest displacement of four
// points of it (node 0's point and three at half the spacing), in units of the spacing.
double placementError(const SyncLattice& L, const Similarity& T, std::size_t k) {
  double worst = 0;
  const Eigen::Vector3d p = L.positions[0];
  for (const Eigen::Vector3d& x :
       {p, Eigen::Vector3d(p + Eigen::Vector3d(0.5, 0, 0)), Eigen::Vector3d(p + Eigen::Vector3d(0, 0.5, 0)),
        Eigen::Vector3d(p + Eigen::Vector3d(0, 0, 0.5))}) {
    worst = std::max(worst, (T.apply(x) - L.truth[k].apply(x)).norm());
  }
  return worst;
}

TEST(SimilaritySync, WrongPairsAreFlaggedAndDoNotPullTheTransforms) {
  const SyncLattice L = makeSyncLattice(21, 0.005, 0.12);
  const int corrupt = static_cast<int>(std::count(L.corrupted.begin(), L.corrupted.end(), 1));
  ASSERT_GE(corrupt, 6);  // the seed gives a fair share of wrong pairs
  SimilaritySyncOptions o;
  o.positions = L.positions;
  const SimilaritySyncResult r = synchronizeSimilarities(static_cast<int>(L.positions.size()), L.pairs, o);
  EXPECT_TRUE(r.converged);
  for (std::size_t k = 0; k < L.positions.size(); ++k) EXPECT_LT(placementError(L, r.transforms[k], k), 0.03) << k;
  for (std::size_t e = 0; e < L.pairs.size(); ++e) EXPECT_EQ(r.outliers[e], L.corrupted[e]) << "pair " << e;
  EXPECT_EQ(r.outlierPairs, corrupt);
  EXPECT_LT(r.residual, 0.03);
  // Plain least squares (eq. 15 as written) is pulled off by the same wrong pairs.
  o.robustScale = 0;
  const SimilaritySyncResult plain = synchronizeSimilarities(static_cast<int>(L.positions.size()), L.pairs, o);
  double worstPlain = 0;
  for (std::size_t k = 0; k < L.positions.size(); ++k)
    worstPlain = std::max(worstPlain, placementError(L, plain.transforms[k], k));
  EXPECT_GT(worstPlain, 0.05);
}

TEST(SimilaritySync, NoisyScalesAreNotBiasedTowardsShrinking) {
  // With noisy, unbiased measurements the scales come out unbiased. Eq. 15 as written lowers its
  // residual by shrinking every transform but T_0: on these lattices its mean log-scale error
  // was −0.17 to −0.34 (measured with the former solver); this one's is within ±0.07.
  double meanBias = 0;
  for (const unsigned seed : {5U, 6U, 7U, 8U}) {
    const SyncLattice L = makeSyncLattice(seed, 0.05, 0.0);
    SimilaritySyncOptions o;
    o.positions = L.positions;
    o.robustScale = 0;
    const SimilaritySyncResult r = synchronizeSimilarities(static_cast<int>(L.positions.size()), L.pairs, o);
    EXPECT_TRUE(r.converged);
    double bias = 0, worst = 0;
    for (std::size_t k = 1; k < L.positions.size(); ++k) {
      bias += std::log(r.transforms[k].s / L.truth[k].s);
      worst = std::max(worst, placementError(L, r.transforms[k], k));
    }
    bias /= static_cast<double>(L.positions.size() - 1);
    EXPECT_GT(bias, -0.1) << "seed " << seed;
    EXPECT_LT(worst, 0.25) << "seed " << seed;
    meanBias += bias / 4;
  }
  EXPECT_LT(std::abs(meanBias), 0.06);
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
  EXPECT_TRUE(r.consistent);
  EXPECT_EQ(r.fittedTexels, static_cast<int>(r.texels.size()));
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
  EXPECT_TRUE(r.consistent);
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

// bumpy.off (../shared/data) is a rounded cube with a bump on each face, symmetric about the
// coordinate planes: the bump tips are vertices 276, 285 (±x), 249, 267 (±y), 240, 258 (±z);
// the cube's corners are vertices 15, 27, 3, 39, 12, 24, 0, 36.
TEST(TexelExtraction, BumpsOfARealMeshAreCongruentAndCornersAreNotBumps) {
  const std::string dir = test::sharedDataDir();
  if (dir.empty()) GTEST_SKIP() << "the shared data folder " << NRG_DATA_DIR << " is absent; skipping bumpy.off";
  const Mesh mesh = loadMesh(dir + "/bumpy.off").mesh;
  const std::vector<int> tips = {276, 285, 249, 267, 240, 258};
  const std::vector<int> corners = {15, 27, 3, 39, 12, 24, 0, 36};
  auto axisOf = [&](int v) {  // the axis a tip lies on
    const Eigen::Vector3d p = mesh.position(v);
    int a = 0;
    p.cwiseAbs().maxCoeff(&a);
    return a;
  };
  std::vector<std::pair<int, int>> octahedron;  // tips on different axes are neighbours
  for (int i = 0; i < 6; ++i) {
    for (int j = i + 1; j < 6; ++j) {
      if (axisOf(tips[static_cast<std::size_t>(i)]) != axisOf(tips[static_cast<std::size_t>(j)]))
        octahedron.emplace_back(i, j);
    }
  }
  ASSERT_EQ(octahedron.size(), 12U);
  const TexelResult r = extractTexels(mesh, tips, octahedron);
  ASSERT_EQ(r.texels.size(), 6U);
  EXPECT_TRUE(r.consistent);
  EXPECT_EQ(r.fittedTexels, 6);
  EXPECT_EQ(r.outlierPairs, 0);
  EXPECT_EQ(r.failedPairs, 0);
  EXPECT_TRUE(r.converged);
  const Eigen::Vector3d top = mesh.position(tips[static_cast<std::size_t>(r.reference)]);
  for (std::size_t i = 0; i < 6; ++i) {
    const Texel& x = r.texels[i];
    EXPECT_TRUE(x.aligned) << i;
    EXPECT_NEAR(x.transform.s, 1.0, 0.02) << i;  // congruent bumps
    EXPECT_LT((x.transform.apply(top) - mesh.position(tips[i])).norm(), 0.02 * r.spacing) << i;
    EXPECT_LE(x.icpResidual, 0.01 * r.spacing) << i;
  }
  // Bumps and corners joined as the detected structure joins them (each bump to the four corners
  // of its face) are not copies of one element: the result says so rather than fit them anyway.
  std::vector<int> both = tips;
  both.insert(both.end(), corners.begin(), corners.end());
  std::vector<std::pair<int, int>> faces;
  for (int i = 0; i < 6; ++i) {
    const Eigen::Vector3d t = mesh.position(tips[static_cast<std::size_t>(i)]);
    for (int k = 0; k < 8; ++k) {
      const Eigen::Vector3d c = mesh.position(corners[static_cast<std::size_t>(k)]);
      if (c[axisOf(tips[static_cast<std::size_t>(i)])] * t[axisOf(tips[static_cast<std::size_t>(i)])] > 0)
        faces.emplace_back(i, 6 + k);
    }
  }
  ASSERT_EQ(faces.size(), 24U);
  const TexelResult mixed = extractTexels(mesh, both, faces);
  EXPECT_EQ(mixed.texels.size(), 14U);
  EXPECT_FALSE(mixed.consistent);
  // The base texel is a bump (bumps have four neighbours, corners three): the corners do not fit it.
  EXPECT_LT(mixed.reference, 6);
  for (std::size_t i = 0; i < 14; ++i) {
    const Texel& x = mixed.texels[i];
    EXPECT_EQ(x.aligned && x.icpResidual <= TexelOptions{}.fitTolerance * mixed.relief, i < 6) << i;
  }
  EXPECT_EQ(mixed.fittedTexels, 6);
  EXPECT_GT(mixed.outlierPairs, 0);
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
