// Candidate patches on surfaces with a known lattice: every true cell is a valid candidate and
// out-scores the other candidates that share its curves; Proposition 1 holds for every candidate;
// the count grows linearly; loops around a handle are rejected.
#include "nrg/patch/candidate_patches.h"

#include "nrg/core/errors.h"

#include "nrg/mesh/procedural_shapes.h"
#include "nrg/patch/candidate_stage.h"
#include "nrg/synth/synthetic_pattern.h"
#include "sampled_lattices.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>

namespace nrg {
namespace {

using test::SampledLattice;

struct Built {
  CandidateCurveSet curves;
  CandidatePatchSet patches;
};

Built build(const SampledLattice& L, double dmaxOverSpacing = 3.0, CandidatePatchOptions options = {}) {
  Built b;
  b.curves = computeCandidateCurves(L.mesh, L.samples, {.maxDistance = dmaxOverSpacing * L.spacing});
  options.pattern = L.sides == 3 ? PatchPattern::Triangle : PatchPattern::Quad;
  b.patches = computeCandidatePatches(L.mesh, b.curves, options);
  return b;
}

// Proposition 1, checked independently of the region grower: the perturbed loop's edges
// separate the inside from the rest (no inside face is adjacent to an outside face across a
// non-loop edge), the inside is on the left of every loop edge, and both sides are non-empty.
void expectProposition1(const Mesh& mesh, const CandidateCurveSet& curves, const CandidatePatch& p) {
  std::set<int> inside(p.faces.begin(), p.faces.end());
  ASSERT_FALSE(inside.empty());
  ASSERT_LT(inside.size(), static_cast<std::size_t>(mesh.numFaces()));
  std::map<int, int> chain;  // edge -> net count along edgeHalfedge
  for (const auto& [c, sign] : p.curves) {
    std::vector<int> sn = curves.curves[static_cast<std::size_t>(c)].snapped;
    if (sign < 0) std::reverse(sn.begin(), sn.end());
    for (std::size_t i = 0; i + 1 < sn.size(); ++i) {
      const int h = mesh.findHalfedge(sn[i], sn[i + 1]);
      ASSERT_GE(h, 0);
      chain[mesh.edge(h)] += h == mesh.edgeHalfedge(mesh.edge(h)) ? 1 : -1;
    }
  }
  for (int f = 0; f < mesh.numFaces(); ++f) {
    for (int k = 0; k < 3; ++k) {
      const int h = 3 * f + k, g = mesh.face(mesh.twin(h));
      const auto it = chain.find(mesh.edge(h));
      const int c = it == chain.end() ? 0 : it->second;
      if (c == 0) {
        if (g >= 0) {
          EXPECT_EQ(inside.count(f), inside.count(g)) << "sides meet across a non-loop edge";
        }
      } else {
        const bool along = (h == mesh.edgeHalfedge(mesh.edge(h))) == (c > 0);  // h runs with the loop
        if (along) {
          EXPECT_EQ(inside.count(f), 1U) << "the face left of a loop edge is not inside";
        } else {
          EXPECT_EQ(inside.count(f), 0U) << "the face right of a loop edge is inside";
        }
      }
    }
  }
}

// `slack`: how much a non-lattice candidate sharing a curve may out-score a lattice patch.
void expectLatticeRecovered(const SampledLattice& L, double slack = 1e-9) {
  SCOPED_TRACE(L.name);
  const Built b = build(L);
  ASSERT_GT(b.patches.patches.size(), 0U);
  const auto& P = b.patches.patches;
  std::vector<int> truthOf(P.size(), -1);
  for (std::size_t t = 0; t < L.patches.size(); ++t) {
    int found = -1;
    for (std::size_t q = 0; q < P.size(); ++q) {
      if (test::sameCycle(P[q].corners, L.patches[t])) found = static_cast<int>(q);
    }
    ASSERT_GE(found, 0) << "true patch " << t << " is not a candidate";
    truthOf[static_cast<std::size_t>(found)] = static_cast<int>(t);
  }
  std::map<int, std::vector<std::size_t>> byCurve;
  for (std::size_t q = 0; q < P.size(); ++q) {
    for (const auto& cs : P[q].curves) byCurve[cs.first].push_back(q);
  }
  for (std::size_t q = 0; q < P.size(); ++q) {
    if (truthOf[q] < 0) continue;
    for (const auto& cs : P[q].curves) {
      for (const std::size_t o : byCurve[cs.first]) {
        if (truthOf[o] >= 0) continue;
        EXPECT_LE(P[o].score, P[q].score + slack) << "true patch " << truthOf[q] << " is out-scored";
      }
    }
  }
  for (const auto& p : P) expectProposition1(L.mesh, b.curves, p);
  const PatchCollection pc = makePatchCollection(L.mesh, b.curves, b.patches);
  EXPECT_EQ(pc.patches.size(), P.size());
}

TEST(CandidatePatches, QuadLatticeOnGrid) {
  expectLatticeRecovered(test::quadLatticeOnGrid(5, 4));
}
TEST(CandidatePatches, TriLatticeOnGrid) {
  expectLatticeRecovered(test::triLatticeOnGrid(6, 5));
}
// On a torus of revolution the parallels bend (geodesic curvature), so a quad cell's corner
// angles split its angle excess unevenly, while a larger cell placed symmetrically about an
// equator has equal angles: the paper's max-deviation shape score can prefer it by 1–2%.
TEST(CandidatePatches, QuadLatticeOnTorus) {
  expectLatticeRecovered(test::quadLatticeOnTorus(16, 6), 0.02);
}
// 28 × 8 points with R = 4, r = 1: rows 2π/8 apart, columns 2πR/28, so cells are near equilateral.
TEST(CandidatePatches, TriLatticeOnTorus) {
  expectLatticeRecovered(test::triLatticeOnTorus(28, 8, 3));
}
TEST(CandidatePatches, CubeOnSphere) {
  expectLatticeRecovered(test::cubeOnSphere());
}
TEST(CandidatePatches, IcosahedronOnSphere) {
  expectLatticeRecovered(test::icosahedronOnSphere());
}

// The collection names the closed surface of each vertex, with its Euler characteristic: a
// sphere's (2) and a torus's (0); a grid's vertices lie on no closed surface.
TEST(CandidatePatches, TheCollectionKnowsItsClosedSurfaces) {
  auto expectSurfaces = [](const SampledLattice& L, const std::vector<int>& euler) {
    SCOPED_TRACE(L.name);
    const Built b = build(L);
    const PatchCollection pc = makePatchCollection(L.mesh, b.curves, b.patches);
    EXPECT_EQ(pc.closedEuler, euler);
    for (const auto& v : pc.vertices) EXPECT_EQ(v.closedSurface, euler.empty() ? -1 : 0);
  };
  expectSurfaces(test::icosahedronOnSphere(), {2});
  expectSurfaces(test::quadLatticeOnTorus(16, 6), {0});
  expectSurfaces(test::quadLatticeOnGrid(3, 3), {});
}

TEST(CandidatePatches, CornerAnglesOfASquareAreRight) {
  const SampledLattice L = test::quadLatticeOnGrid(3, 3);
  const Built b = build(L);
  for (const auto& p : b.patches.patches) {
    if (!test::sameCycle(p.corners, L.patches[4])) continue;  // the middle cell
    for (const double a : p.cornerAngles) EXPECT_NEAR(a, std::numbers::pi / 2, 1e-9);
    EXPECT_NEAR(p.score, 1.0, 1e-9);
    EXPECT_NEAR(p.area, 1.0, 1e-9);
    return;
  }
  FAIL() << "the middle cell is not a candidate";
}

// Roughness at the corners (the mesh vertices near each lattice point moved off the plane at
// random) turns the geodesics' tangents there, and so the tangent corner angles; the chords at
// half the curves' length (cornerScale 0.5) do not see it.
TEST(CandidatePatches, ChordCornersIgnoreRoughnessAtTheCorners) {
  SampledLattice L = test::quadLatticeOnGrid(3, 3, 8);
  Positions V = L.mesh.V();
  unsigned state = 12345;
  auto uniform = [&] {
    state = state * 1664525U + 1013904223U;
    return static_cast<double>(state >> 8) / static_cast<double>(1U << 24) - 0.5;
  };
  for (Eigen::Index v = 0; v < V.rows(); ++v) {
    for (const int s : L.samples) {
      const double d = (V.row(v) - L.mesh.V().row(s)).norm();
      if (d > 0 && d < 0.2) V(v, 2) += 0.2 * uniform();
    }
  }
  L.mesh = Mesh(V, L.mesh.F());
  auto middleCellDeviation = [&](double cornerScale) {
    CandidatePatchOptions o;
    o.cornerScale = cornerScale;
    const Built b = build(L, 3.0, o);
    for (const auto& p : b.patches.patches) {
      if (!test::sameCycle(p.corners, L.patches[4])) continue;
      double worst = 0;
      for (const double a : p.cornerAngles) worst = std::max(worst, std::abs(a - std::numbers::pi / 2));
      return worst;
    }
    ADD_FAILURE() << "the middle cell is not a candidate at corner scale " << cornerScale;
    return 0.0;
  };
  const double tangent = middleCellDeviation(0), chord = middleCellDeviation(0.5);
  std::printf("worst corner: tangent %.4f, chord %.4f rad\n", tangent, chord);
  EXPECT_GT(tangent, 0.15);  // radians: 12° here
  EXPECT_LT(chord, 0.1);     // 4° here
  EXPECT_LT(chord, tangent / 2);
  CandidatePatchOptions bad;
  bad.cornerScale = 1.5;
  EXPECT_THROW((void)build(L, 3.0, bad), InvalidInputError);
}

TEST(CandidatePatches, CountGrowsLinearlyWithTheSamples) {
  for (const bool quads : {false, true}) {
    SCOPED_TRACE(quads ? "quads" : "triangles");
    std::vector<double> perSample;
    for (const int n : {8, 16, 32}) {
      const SampledLattice L = quads ? test::quadLatticeOnGrid(n, n, 1) : test::triLatticeOnGrid(n, n, 1);
      const Built b = build(L);
      perSample.push_back(static_cast<double>(b.patches.patches.size()) / static_cast<double>(L.samples.size()));
    }
    // Samples near the boundary have fewer candidates; as the lattice grows the count per sample
    // must level off (on 1,089 samples the quad count is 187 per sample, triangles 55).
    EXPECT_LT(perSample[2] / perSample[1], 1.25);
    EXPECT_LT(perSample[2] - perSample[1], perSample[1] - perSample[0]);
  }
}

TEST(CandidatePatches, LoopsAroundAHandleAreRejected) {
  // Three samples around the tube of a torus: their triangle does not separate the surface.
  const Mesh torus = makeTorus(48, 24, 2.0, 1.0);
  const std::vector<int> samples = {0, 8, 16};  // minor angles 0, 120°, 240° at major angle 0
  const CandidateCurveSet curves = computeCandidateCurves(torus, samples, {.maxDistance = 3.0});
  ASSERT_EQ(curves.curves.size(), 3U);
  CandidatePatchOptions options;
  options.maxCornerDeviation = std::numbers::pi;  // keep every cycle
  const CandidatePatchSet set = computeCandidatePatches(torus, curves, options);
  EXPECT_EQ(set.stats.cycles, 1);
  EXPECT_EQ(set.stats.notSeparating, 1);
  EXPECT_TRUE(set.patches.empty());
}

TEST(CandidatePatches, EveryCycleIsAccountedFor) {
  const Built b = build(test::quadLatticeOnTorus(16, 6));
  const auto& s = b.patches.stats;
  EXPECT_EQ(s.cycles,
            s.prunedByAngle + s.crossing + s.notSeparating + s.degenerate + s.emptySide + s.dominated + s.candidates);
  EXPECT_GT(s.notSeparating + s.crossing, 0);
}

TEST(CandidatePatches, ThreadCountDoesNotChangeTheResult) {
  const SampledLattice L = test::triLatticeOnTorus(20, 6, 3);
  CandidatePatchOptions one, two;
  one.threads = 1;
  two.threads = 2;
  const Built a = build(L, 3.0, one), b = build(L, 3.0, two);
  ASSERT_EQ(a.patches.patches.size(), b.patches.patches.size());
  for (std::size_t i = 0; i < a.patches.patches.size(); ++i) {
    EXPECT_EQ(a.patches.patches[i].corners, b.patches.patches[i].corners);
    EXPECT_EQ(a.patches.patches[i].faces, b.patches.patches[i].faces);
    EXPECT_EQ(a.patches.patches[i].score, b.patches.patches[i].score);
  }
}

TEST(CandidatePatches, PluggableScoreAndDescriptors) {
  const SampledLattice L = test::quadLatticeOnGrid(3, 3);
  CandidateCurveSet curves = computeCandidateCurves(L.mesh, L.samples, {.maxDistance = 3.0});
  CandidatePatchOptions options;
  options.pattern = PatchPattern::Quad;
  options.score = [](const PatchScoreInput& p) { return p.area; };
  const CandidatePatchSet byArea = computeCandidatePatches(L.mesh, curves, options);
  for (const auto& p : byArea.patches) EXPECT_DOUBLE_EQ(p.score, p.area);
  // Descriptors: sample 0 has 0 where all others have 1, a relative difference of 1, so every
  // patch with corner 0 has s_edge = 0.
  options.score = nullptr;
  options.sampleDescriptors = Eigen::MatrixXd::Ones(static_cast<Eigen::Index>(L.samples.size()), 1);
  options.sampleDescriptors(0, 0) = 0;
  const CandidatePatchSet withHks = computeCandidatePatches(L.mesh, curves, options);
  for (const auto& p : withHks.patches) {
    const bool hasZero = std::find(p.corners.begin(), p.corners.end(), 0) != p.corners.end();
    if (hasZero) {
      EXPECT_EQ(p.score, 0.0);
    } else {
      EXPECT_GT(p.score, 0.0);
    }
  }
}

// The synthetic study's first sphere quad lattice (a cube: 56 points, 8 of valence 3) with 100%
// extra elements, at the study's d_max. Ranked on their curve sides against 90°, the 24 quads at
// the cube's corners (120° there) fall behind quads through the extras; ranked as singular
// candidates at their corners they stay. Either way the score w_P the LP sees is the paper's.
TEST(CandidatePatches, TheCubeCornersOfASphereSurviveThePruning) {
  const SyntheticPattern sp = test::studySphereQuads();
  // The candidate stage as detection runs it: d_max = 4 d_s, HKS descriptors for s_edge.
  CandidateOptions co;
  co.maxDistanceFactor = 4;
  co.patterns = {PatchPattern::Quad};
  co.patch.maxPerCurveSide = 0;
  const CandidateResult stage = computeCandidates(sp.mesh, sp.samples, co);
  const CandidateCurveSet& curves = stage.curves;
  std::map<int, int> valence;
  for (const auto& t : sp.patches) {
    for (const int v : t) ++valence[v];
  }
  auto isCornerQuad = [&](const std::vector<int>& t) {
    return std::any_of(t.begin(), t.end(), [&](int v) { return valence[v] == 3; });
  };
  auto asVertices = [&](const CandidatePatch& p) {
    std::vector<int> ids;
    for (const int c : p.corners) ids.push_back(sp.samples[static_cast<std::size_t>(c)]);
    return ids;
  };
  CandidatePatchOptions o;
  o.pattern = PatchPattern::Quad;
  o.sampleDescriptors = stage.sampleDescriptors;
  const CandidatePatchSet on = computeCandidatePatches(sp.mesh, curves, o);
  o.singularCorners = false;
  const CandidatePatchSet off = computeCandidatePatches(sp.mesh, curves, o);
  o.maxPerCurveSide = 0;
  const CandidatePatchSet all = computeCandidatePatches(sp.mesh, curves, o);
  auto find = [&](const CandidatePatchSet& set, const std::vector<int>& t) -> const CandidatePatch* {
    for (const auto& p : set.patches) {
      if (test::sameCycle(asVertices(p), t)) return &p;
    }
    return nullptr;
  };
  int cornerQuads = 0, keptOn = 0, keptOff = 0, interiorOn = 0, interiorOff = 0;
  for (const auto& t : sp.patches) {
    const CandidatePatch* a = find(all, t);
    ASSERT_NE(a, nullptr) << "a true quad is not a cycle of the curve graph";
    const CandidatePatch* p = find(on, t);
    const CandidatePatch* q = find(off, t);
    if (p != nullptr) {
      EXPECT_DOUBLE_EQ(p->score, a->score) << "the singular ranking changed w_P";
    }
    if (isCornerQuad(t)) {
      ++cornerQuads;
      keptOn += p != nullptr ? 1 : 0;
      keptOff += q != nullptr ? 1 : 0;
      if (p != nullptr) {
        ASSERT_GE(p->singularCorner, 0);
        EXPECT_GT(p->singularScore, p->score);
        EXPECT_EQ(
            valence[sp.samples[static_cast<std::size_t>(p->corners[static_cast<std::size_t>(p->singularCorner)])]], 3)
            << "the freed corner is not the cube's";
      }
    } else {
      interiorOn += p != nullptr ? 1 : 0;
      interiorOff += q != nullptr ? 1 : 0;
    }
  }
  // Measured: 22 of the 24 corner quads stay (2 without singular corners), and all 30 others.
  EXPECT_GE(keptOn, 20);
  EXPECT_LE(keptOff, 4);
  EXPECT_EQ(interiorOn, 30);
  EXPECT_EQ(interiorOff, 30);
  EXPECT_EQ(cornerQuads, 24);
  EXPECT_GT(on.stats.singular, 0);
  EXPECT_EQ(off.stats.singular, 0);
  const auto& s = on.stats;
  EXPECT_EQ(s.cycles,
            s.prunedByAngle + s.crossing + s.notSeparating + s.degenerate + s.emptySide + s.dominated + s.candidates);
}

// A torus needs no singular point (χ = 0): the singular ranking changes nothing there.
TEST(CandidatePatches, NoSingularCornersOnATorus) {
  const SampledLattice L = test::quadLatticeOnTorus(16, 6);
  CandidatePatchOptions off;
  off.singularCorners = false;
  const Built a = build(L), b = build(L, 3.0, off);
  EXPECT_EQ(a.patches.stats.singular, 0);
  ASSERT_EQ(a.patches.patches.size(), b.patches.patches.size());
  for (std::size_t i = 0; i < a.patches.patches.size(); ++i) {
    EXPECT_EQ(a.patches.patches[i].corners, b.patches.patches[i].corners);
    EXPECT_EQ(a.patches.patches[i].singularCorner, -1);
  }
}

TEST(CandidatePatches, BadPruningBoundsAreRejected) {
  const SampledLattice L = test::quadLatticeOnGrid(3, 3);
  const CandidateCurveSet curves = computeCandidateCurves(L.mesh, L.samples, {.maxDistance = 3.0});
  CandidatePatchOptions o;
  o.pattern = PatchPattern::Quad;
  o.maxPerSingularCorner = 0;
  EXPECT_THROW((void)computeCandidatePatches(L.mesh, curves, o), InvalidInputError);
  o.maxPerSingularCorner = 8;
  o.maxPerCurveSide = -1;
  EXPECT_THROW((void)computeCandidatePatches(L.mesh, curves, o), InvalidInputError);
  o.maxPerCurveSide = 4;
  o.singularMinDeviation = -0.1;
  EXPECT_THROW((void)computeCandidatePatches(L.mesh, curves, o), InvalidInputError);
}

}  // namespace
}  // namespace nrg
