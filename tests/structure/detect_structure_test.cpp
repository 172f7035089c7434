// nrg detect end to end on surfaces with a known lattice of bumps: with the lattice given as
// samples plus 100% distractors the true structure comes out exactly, with integral LPs (the
// sphere's only without the vertex term, see there); from HKS extrema at least 95% of the true
// patches are found; a surface without a pattern gives next to nothing.
#include "nrg/structure/detect_structure.h"

#include "../patch/sampled_lattices.h"
#include "nrg/core/errors.h"
#include "nrg/mesh/geometry.h"
#include "nrg/mesh/mesh_io.h"
#include "nrg/mesh/procedural_shapes.h"
#include "nrg/mesh/taubin_smoothing.h"
#include "nrg/synth/synthetic_pattern.h"
#include "test_support.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <limits>
#include <map>
#include <random>

namespace nrg {
namespace {

using test::SampledLattice;

// Gaussian bumps of the given height (absolute) and width σ (absolute) at the lattice samples,
// along the vertex normals.
SampledLattice withBumps(SampledLattice L, double height, double sigma) {
  const Positions N = vertexNormals(L.mesh);
  Positions V = L.mesh.V();
  for (int v = 0; v < L.mesh.numVertices(); ++v) {
    double h = 0;
    for (const int c : L.samples)
      h += height * std::exp(-(L.mesh.position(v) - L.mesh.position(c)).squaredNorm() / (2 * sigma * sigma));
    V.row(v) += h * N.row(v);
  }
  L.mesh = Mesh(V, L.mesh.F());
  return L;
}

// The bumpy torus of the demo as a lattice fixture.
SampledLattice bumpyTorus() {
  const LatticeSurface s = makeBumpyTorus();
  SampledLattice L{"bumpy torus (quad)", s.mesh, s.bumpVertices, {}, 4, 0};
  const int R = s.rows, C = s.columns;
  for (int i = 0; i < R; ++i) {
    for (int j = 0; j < C; ++j) {
      L.patches.push_back({i * C + j, ((i + 1) % R) * C + j, ((i + 1) % R) * C + (j + 1) % C, i * C + (j + 1) % C});
    }
  }
  L.spacing = estimateSampleSpacing(L.mesh, L.samples);
  return L;
}

// Random distractor vertices, as many as the lattice has points, at least `gap` × the spacing
// away from every lattice point (closer ones would be the same element).
std::vector<int> withDistractors(const SampledLattice& L, double gap, unsigned seed) {
  std::vector<int> samples = L.samples;
  std::mt19937 rng(seed);
  std::vector<char> used(static_cast<std::size_t>(L.mesh.numVertices()), 0);
  for (const int s : samples) used[static_cast<std::size_t>(s)] = 1;
  while (samples.size() < 2 * L.samples.size()) {
    const int v = static_cast<int>(rng() % static_cast<unsigned>(L.mesh.numVertices()));
    bool far = !used[static_cast<std::size_t>(v)];
    for (const int c : L.samples) far = far && (L.mesh.position(v) - L.mesh.position(c)).norm() >= gap * L.spacing;
    if (far) {
      used[static_cast<std::size_t>(v)] = 1;
      samples.push_back(v);
    }
  }
  return samples;
}

// Number of true patches (cycles of lattice sample indices) found among the structure's patches.
int truePatchesFound(const SampledLattice& L, const StructureResult& r, int* extra = nullptr) {
  int found = 0, other = 0;
  for (const auto& p : r.patches) {
    std::vector<int> cycle;
    for (const int v : p.corners) {
      const auto it = std::find(L.samples.begin(), L.samples.end(), v);
      cycle.push_back(it == L.samples.end() ? -1 : static_cast<int>(it - L.samples.begin()));
    }
    const bool isTrue =
        std::any_of(L.patches.begin(), L.patches.end(), [&](const auto& t) { return test::sameCycle(cycle, t); });
    (isTrue ? found : other) += 1;
  }
  if (extra) *extra = other;
  return found;
}

// The per-program records add up: one per solve, rounds in order per pattern; each pattern's last
// program holds the final structure's patches of its pattern, and no earlier program holds any.
void expectProgramRecords(const StructureResult& r) {
  ASSERT_EQ(r.lp.programs.size(), static_cast<std::size_t>(r.lp.solves));
  std::map<PatchPattern, int> lastRound;
  for (const auto& q : r.lp.programs) {
    EXPECT_LE(q.kept, q.selected);
    EXPECT_EQ(q.round, lastRound[q.pattern] + 1);
    lastRound[q.pattern] = q.round;
  }
  int rounds = 0;
  for (const auto& [pattern, last] : lastRound) rounds = std::max(rounds, last);
  EXPECT_EQ(rounds, r.iterations);
  for (const auto& q : r.lp.programs) {
    const auto ofPattern = std::count_if(r.patches.begin(), r.patches.end(),
                                         [&](const StructurePatch& p) { return p.pattern == q.pattern; });
    const bool last = q.round == lastRound[q.pattern];
    EXPECT_EQ(q.kept, last ? static_cast<int>(ofPattern) : 0) << "round " << q.round;
  }
}

// Every program of the detected pattern had an integral first relaxation (no rounding).
void expectIntegralPrograms(const StructureResult& r) {
  for (const auto& q : r.lp.programs) {
    if ((q.pattern == PatchPattern::Triangle ? "tri" : "quad") != r.pattern) continue;
    EXPECT_TRUE(q.integral) << "round " << q.round << ": " << q.fractional << " fractional";
    EXPECT_EQ(q.roundingSteps, 0) << "round " << q.round;
  }
}

// With the lattice plus 100% distractors as samples, the structure comes out exactly, and (with
// `integral`) its pattern's LPs were integral.
void expectExact(const SampledLattice& L, PatternChoice pattern, bool integral = true,
                 const SelectionProgramOptions& program = {}) {
  SCOPED_TRACE(L.name);
  DetectOptions o;
  o.samples = withDistractors(L, 0.25, 7);
  o.spacing = L.spacing;  // d_s of the lattice: with 100% distractors the nearest-neighbour estimate halves
  o.pattern = pattern;
  o.program = program;
  const StructureResult r = detectStructure(L.mesh, o);
  int extra = 0;
  EXPECT_EQ(truePatchesFound(L, r, &extra), static_cast<int>(L.patches.size()));
  EXPECT_EQ(extra, 0);
  EXPECT_EQ(r.lp.status, "optimal");
  EXPECT_EQ(r.pattern, L.sides == 3 ? "tri" : "quad");
  EXPECT_EQ(r.locationPoints.size(), L.samples.size());
  expectProgramRecords(r);
  if (integral) expectIntegralPrograms(r);
}

void expectMostFromHks(const SampledLattice& L, PatternChoice pattern = PatternChoice::Auto) {
  SCOPED_TRACE(L.name);
  DetectOptions o;
  o.pattern = pattern;
  o.hksSamples.spacing = L.spacing;
  const StructureResult r = detectStructure(L.mesh, o);
  EXPECT_GE(truePatchesFound(L, r), static_cast<int>(std::ceil(0.95 * static_cast<double>(L.patches.size()))));
}

TEST(DetectStructure, QuadTorusWithDistractors) {
  expectExact(bumpyTorus(), PatternChoice::Auto);
}

TEST(DetectStructure, QuadTorusFromHksSamples) {
  expectMostFromHks(bumpyTorus());
}

SampledLattice bumpyTriTorus() {
  SampledLattice L = withBumps(test::triLatticeOnTorus(28, 8, 3, 4.0, 1.0), 0.1, 0.15);
  L.name = "bumpy torus (tri)";
  return L;
}

// A triangular lattice is also a centred rectangular one: every other row, with the middle row
// inside the rectangles. Their right angles score slightly better than the triangles' near-60°
// ones (0.961 against 0.947 here) over the same area, and the finer lattice must still win.
TEST(DetectStructure, TriTorusWithDistractors) {
  expectExact(bumpyTriTorus(), PatternChoice::Auto);
}

TEST(DetectStructure, TriTorusFromHksSamples) {
  expectMostFromHks(bumpyTriTorus());
}

SampledLattice bumpyIcosahedron() {
  SampledLattice L = withBumps(test::icosahedronOnSphere(4), 0.08, 0.15);
  L.name = "icosahedral bumps on a sphere";
  return L;
}

// True when some program of the detected pattern had a fractional relaxation.
bool anyFractionalProgram(const StructureResult& r) {
  return std::any_of(r.lp.programs.begin(), r.lp.programs.end(), [&](const LpSummary::Program& q) {
    return (q.pattern == PatchPattern::Triangle ? "tri" : "quad") == r.pattern && !q.integral;
  });
}

// Every triangulation of a sphere has vertices of valence other than 6: Euler's formula forces
// Σ (6 − valence) = 12, here twelve vertices of valence 5. The paper's vertex term (eq. 8, η = 6)
// charges them, so the truth has R_v > 0 and the relaxation lowers that penalty with
// overlapping triangles at fractions (Corollary 2 needs λ_v R_v = 0); the rounding of Sec. 3.4
// then finishes the program. With the forced defects free (the default) every relaxation is
// integral, as it is without the vertex term.
TEST(DetectStructure, IcosahedralSphereWithDistractors) {
  const SampledLattice L = bumpyIcosahedron();
  expectExact(L, PatternChoice::Auto);
  SelectionProgramOptions noVertexTerm;
  noVertexTerm.lambdaV = 0;
  expectExact(L, PatternChoice::Auto, true, noVertexTerm);
  SelectionProgramOptions paper;
  paper.forcedDefectsFree = false;
  expectExact(L, PatternChoice::Auto, false, paper);
}

// The icosahedron subdivided once (a geodesic dome): 42 points, 80 triangles, the 12 of valence 5
// among 30 of valence 6.
SampledLattice bumpyGeodesicSphere() {
  SampledLattice L = withBumps(test::icosahedronOnSphere(4, 1), 0.04, 0.075);
  L.name = "geodesic-dome bumps on a sphere";
  return L;
}

TEST(DetectStructure, GeodesicSphereWithDistractors) {
  const SampledLattice L = bumpyGeodesicSphere();
  expectExact(L, PatternChoice::Auto);
  // With the paper's eq. 8 the structure is the same, but a relaxation was fractional.
  DetectOptions o;
  o.samples = withDistractors(L, 0.25, 7);
  o.spacing = L.spacing;
  o.program.forcedDefectsFree = false;
  const StructureResult paper = detectStructure(L.mesh, o);
  EXPECT_EQ(truePatchesFound(L, paper), static_cast<int>(L.patches.size()));
  EXPECT_TRUE(anyFractionalProgram(paper));
}

TEST(DetectStructure, GeodesicSphereFromHksSamples) {
  expectMostFromHks(bumpyGeodesicSphere());
}

TEST(DetectStructure, IcosahedralSphereFromHksSamples) {
  expectMostFromHks(bumpyIcosahedron());
}

SampledLattice bumpyGrid() {
  SampledLattice L = withBumps(test::quadLatticeOnGrid(6, 5, 6), 0.12, 0.15);
  L.name = "bumpy grid with boundary";
  return L;
}

TEST(DetectStructure, GridWithBoundaryWithDistractors) {
  expectExact(bumpyGrid(), PatternChoice::Auto);
}

TEST(DetectStructure, GridWithBoundaryFromHksSamples) {
  expectMostFromHks(bumpyGrid());
}

// Options for the lattice given as samples, first, with 100% distractors after it.
DetectOptions withLatticeFirst(const SampledLattice& L) {
  DetectOptions o;
  o.samples = withDistractors(L, 0.25, 11);
  o.spacing = L.spacing;
  return o;
}

// The tri and quad programs are solved concurrently with more than one thread: the structure,
// the LP figures and the rounding are those of the sequential run.
// Two disjoint tori in one mesh (Fig. 9), one carrying a triangular lattice and one a quad
// lattice, each with 100% extra elements. Each component keeps its own pattern exactly. The two
// patterns refine their samples separately, so their patches index different sample lists, and
// the choice compares corners as mesh vertices (comparing the indices joined the tori into one
// group that the triangles won, with 90 triangles on the quad torus).
TEST(DetectStructure, TwoComponentsKeepTheirOwnPatterns) {
  SyntheticPatternOptions so;
  so.genus = 1;
  so.extra = 1;
  so.refinement = 8;
  so.lattice = SyntheticLattice::Tri;
  const SyntheticPattern tri = makeSyntheticPattern(so);
  so.lattice = SyntheticLattice::Quad;
  const SyntheticPattern quad = makeSyntheticPattern(so);
  // The quad torus beside the tri one, its ids after the tri torus's.
  const int offset = tri.mesh.numVertices();
  Positions V(offset + quad.mesh.numVertices(), 3);
  V.topRows(offset) = tri.mesh.V();
  V.bottomRows(quad.mesh.numVertices()) = quad.mesh.V();
  const double shift = 1.5 * (tri.mesh.V().colwise().maxCoeff() - tri.mesh.V().colwise().minCoeff()).maxCoeff();
  V.bottomRows(quad.mesh.numVertices()).col(0).array() += shift;
  Faces F(tri.mesh.numFaces() + quad.mesh.numFaces(), 3);
  F.topRows(tri.mesh.numFaces()) = tri.mesh.F();
  F.bottomRows(quad.mesh.numFaces()) = quad.mesh.F().array() + offset;
  const Mesh mesh(V, F);
  DetectOptions o;
  for (std::size_t i = 0; i < std::max(tri.samples.size(), quad.samples.size()); ++i) {  // interleaved
    if (i < tri.samples.size()) o.samples.push_back(tri.samples[i]);
    if (i < quad.samples.size()) o.samples.push_back(quad.samples[i] + offset);
  }
  o.maxDistanceFactor = 4;  // the synthetic study's d_max: d_s is halved by the extra elements
  const StructureResult r = detectStructure(mesh, o);
  EXPECT_EQ(r.pattern, "mixed");
  std::vector<std::vector<int>> truth = tri.patches;
  for (auto patch : quad.patches) {
    for (int& v : patch) v += offset;
    truth.push_back(patch);
  }
  int found = 0, other = 0;
  for (const StructurePatch& p : r.patches) {
    const bool isTrue = std::any_of(truth.begin(), truth.end(), [&](const auto& t) {
      return t.size() == p.corners.size() && test::sameCycle(p.corners, t);
    });
    (isTrue ? found : other) += 1;
  }
  EXPECT_EQ(found, static_cast<int>(truth.size()));
  EXPECT_EQ(other, 0);
  expectProgramRecords(r);
}

// The synthetic study's first sphere quad lattice (a cube of 3 × 3 quads per face, 8 points of
// valence 3) with 100% extra elements. The quads at the cube's corners reach the LP as singular
// candidates (CandidatePatchOptions::singularCorners) and the whole cube is found; ranked on their
// curve sides against 90°, as the paper does, none is a candidate and the 8 corners are missed.
TEST(DetectStructure, ASphereQuadLatticeKeepsItsCubeCorners) {
  const SyntheticPattern sp = test::studySphereQuads();
  DetectOptions o;
  o.samples = sp.samples;
  o.maxDistanceFactor = 4;  // the synthetic study's
  o.pattern = PatternChoice::Quad;
  auto found = [&](const StructureResult& r) {
    int n = 0;
    for (const StructurePatch& p : r.patches) {
      n += std::any_of(sp.patches.begin(), sp.patches.end(),
                       [&](const auto& t) { return test::sameCycle(p.corners, t); });
    }
    return n;
  };
  const StructureResult r = detectStructure(sp.mesh, o);
  EXPECT_EQ(found(r), 54);
  EXPECT_EQ(r.patches.size(), 54U);
  EXPECT_EQ(r.locationPoints.size(), 56U);
  o.patch.singularCorners = false;
  const StructureResult paper = detectStructure(sp.mesh, o);
  EXPECT_LT(found(paper), 40);
  for (const int v : sp.locationPoints) {
    if (std::count_if(sp.patches.begin(), sp.patches.end(),
                      [&](const auto& t) { return std::find(t.begin(), t.end(), v) != t.end(); }) == 3) {
      EXPECT_FALSE(std::binary_search(paper.locationPoints.begin(), paper.locationPoints.end(), v));
    }
  }
}

TEST(DetectStructure, ConcurrentProgramsGiveTheSequentialResult) {
  const SampledLattice L = bumpyGrid();
  DetectOptions o = withLatticeFirst(L);
  o.threads = 1;
  const StructureResult one = detectStructure(L.mesh, o);
  o.threads = 2;
  const StructureResult two = detectStructure(L.mesh, o);
  ASSERT_EQ(one.lp.solves, two.lp.solves);
  EXPECT_GE(one.lp.solves, 2);  // both patterns, every round
  EXPECT_EQ(one.lp.objective, two.lp.objective);
  EXPECT_EQ(one.lp.roundingSteps, two.lp.roundingSteps);
  EXPECT_EQ(one.lp.variables, two.lp.variables);
  EXPECT_EQ(one.pattern, two.pattern);
  ASSERT_EQ(one.lp.programs.size(), two.lp.programs.size());
  for (std::size_t i = 0; i < one.lp.programs.size(); ++i) {
    const auto &a = one.lp.programs[i], &b = two.lp.programs[i];
    EXPECT_EQ(a.round, b.round);
    EXPECT_EQ(a.pattern, b.pattern);
    EXPECT_EQ(a.objective, b.objective);
    EXPECT_EQ(a.fractional, b.fractional);
    EXPECT_EQ(a.roundingSteps, b.roundingSteps);
    EXPECT_EQ(a.selected, b.selected);
    EXPECT_EQ(a.kept, b.kept);
  }
  ASSERT_EQ(one.patches.size(), two.patches.size());
  for (std::size_t i = 0; i < one.patches.size(); ++i) {
    EXPECT_EQ(one.patches[i].corners, two.patches[i].corners);
    EXPECT_EQ(one.patches[i].faces, two.patches[i].faces);
  }
}

// A first round from part of the samples (Sec. 4.1's progressive start) takes that part, in the
// samples' order.
TEST(DetectStructure, InitialFractionTakesTheFirstSamples) {
  const SampledLattice L = bumpyGrid();
  DetectOptions o = withLatticeFirst(L);
  o.maxIterations = 1;
  o.initialFraction = 0.5;
  const StructureResult r = detectStructure(L.mesh, o);
  std::vector<int> first(o.samples.begin(), o.samples.begin() + static_cast<std::ptrdiff_t>(L.samples.size()));
  std::sort(first.begin(), first.end());
  EXPECT_EQ(r.activeSamples, first);  // the lattice: withDistractors puts it first
  for (const double bad : {0.0, -0.5, 1.5, std::nan("")}) {
    o.initialFraction = bad;
    EXPECT_THROW((void)detectStructure(L.mesh, o), InvalidInputError) << bad;
  }
}

// When the geometry is smoothed, and what the result then measures. (The synthetic study's noisy
// lattices, SyntheticStudy.TheNoisyTorusIsDetectedAfterAutomaticSmoothing, show what it is for.)
TEST(DetectStructure, SmoothingAppliesWhenAskedOrWhenTheInputIsRough) {
  const int n = 16;
  const Mesh flat = makeGrid(n, n, 1.0, 1.0);
  std::vector<int> samples;  // a 5 × 5 lattice of vertices, spacing 0.25
  for (int i = 0; i <= n; i += 4)
    for (int j = 0; j <= n; j += 4) samples.push_back(j * (n + 1) + i);
  for (const int v : samples) ASSERT_NEAR(flat.position(v).x() * n, std::round(flat.position(v).x() * n), 1e-12);
  const double h = meanEdgeLength(flat);
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0.0, 0.5 * h);
  Positions V = flat.V();
  for (int v = 0; v < flat.numVertices(); ++v) V(v, 2) = noise(rng);
  const Mesh rough(V, flat.F());
  DetectOptions o;
  o.samples = samples;
  o.maxIterations = 1;

  const StructureResult clean = detectStructure(flat, o);  // auto, the default
  EXPECT_EQ(clean.roughness, 0.0);
  EXPECT_EQ(clean.smoothingIterations, 0);
  auto timed = [](const StructureResult& r) {
    return std::any_of(r.timings.begin(), r.timings.end(), [](const auto& t) { return t.first == "smoothing"; });
  };
  EXPECT_FALSE(timed(clean));

  const StructureResult automatic = detectStructure(rough, o);
  EXPECT_GT(automatic.roughness, o.autoSmoothingRoughness);
  EXPECT_EQ(automatic.smoothingIterations, o.autoSmoothingIterations);
  EXPECT_TRUE(timed(automatic));
  // Its lengths are the smoothed surface's: d_s, and every curve's polyline there.
  TaubinSmoothingOptions so;
  so.iterations = o.autoSmoothingIterations;
  const Mesh geometry(computeTaubinSmoothing(rough, so).V, rough.F());
  EXPECT_EQ(automatic.spacing, estimateSampleSpacing(geometry, samples));
  ASSERT_FALSE(automatic.curves.empty());
  for (const auto& c : automatic.curves) {
    double length = 0;
    for (std::size_t k = 1; k < c.points.size(); ++k)
      length += (c.points[k].position(geometry) - c.points[k - 1].position(geometry)).norm();
    EXPECT_NEAR(length, c.length, 1e-9 * c.length);
  }

  o.smoothing = 0;
  const StructureResult off = detectStructure(rough, o);
  EXPECT_EQ(off.smoothingIterations, 0);
  EXPECT_EQ(off.spacing, estimateSampleSpacing(rough, samples));
  EXPECT_GT(off.spacing, automatic.spacing);  // noise lengthens the geodesics

  o.smoothing = 3;
  EXPECT_EQ(detectStructure(flat, o).smoothingIterations, 3);  // asked for, so applied even when clean
  o.smoothing = -1;
  o.autoSmoothingRoughness = 10;
  EXPECT_EQ(detectStructure(rough, o).smoothingIterations, 0);

  // Rough enough that the first pairs leave more than the residual: the pairs grow with the cube
  // of what is left, up to the maximum, and the result is their composition.
  o = {};
  o.samples = samples;
  o.maxIterations = 1;
  ASSERT_LE(automatic.smoothedRoughness, o.autoSmoothingResidual) << "this input needs the first pairs alone";
  EXPECT_GT(automatic.smoothedRoughness, 0);
  o.autoSmoothingResidual = 0.6 * automatic.smoothedRoughness;
  const StructureResult more = detectStructure(rough, o);
  EXPECT_EQ(more.smoothingIterations, std::lround(o.autoSmoothingIterations / (0.6 * 0.6 * 0.6)));  // 74
  EXPECT_LT(more.smoothedRoughness, automatic.smoothedRoughness);
  so.iterations = more.smoothingIterations;
  EXPECT_EQ(more.spacing, estimateSampleSpacing(Mesh(computeTaubinSmoothing(rough, so).V, rough.F()), samples));
  o.autoSmoothingMaxIterations = 40;
  EXPECT_EQ(detectStructure(rough, o).smoothingIterations, 40);
  o.autoSmoothingResidual = 0;  // never more than the first pairs
  EXPECT_EQ(detectStructure(rough, o).smoothingIterations, o.autoSmoothingIterations);
}

TEST(DetectStructure, BadInput) {
  const Mesh grid = makeGrid(4, 4);
  DetectOptions o;
  o.samples = {0, 1};
  EXPECT_THROW((void)detectStructure(grid, o), InvalidInputError);
  o.samples = {0, 1, 1};
  EXPECT_THROW((void)detectStructure(grid, o), InvalidInputError);
  o.samples = {0, 1, 99};
  EXPECT_THROW((void)detectStructure(grid, o), InvalidInputError);
  o.samples = {0, 1, 2};
  o.maxIterations = 0;
  EXPECT_THROW((void)detectStructure(grid, o), InvalidInputError);
  o.maxIterations = 3;
  o.solve.roundingHops = 0;  // refused at the entry, before any samples or candidates
  EXPECT_THROW((void)detectStructure(grid, o), InvalidInputError);
  o.solve = {};
  o.smoothing = -2;
  EXPECT_THROW((void)detectStructure(grid, o), InvalidInputError);
  o.smoothing = -1;
  o.autoSmoothingRoughness = 0;
  EXPECT_THROW((void)detectStructure(grid, o), InvalidInputError);
  o.autoSmoothingRoughness = 0.25;
  o.autoSmoothingResidual = -1;
  EXPECT_THROW((void)detectStructure(grid, o), InvalidInputError);
  o.autoSmoothingResidual = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW((void)detectStructure(grid, o), InvalidInputError);
  o.autoSmoothingResidual = 0.022;
  o.autoSmoothingMaxIterations = o.autoSmoothingIterations - 1;
  EXPECT_THROW((void)detectStructure(grid, o), InvalidInputError);
}

TEST(DetectStructure, CompleteModeFailsWithoutACover) {
  // A plain torus has no pattern. Four samples round its outer equator give only loops that do
  // not separate it (no candidate patches); three close samples give one small patch that cannot
  // cover it. Partial mode reports what it finds; complete mode (eq. 11) fails either way.
  const Mesh torus = makeTorus(48, 16);
  DetectOptions o;
  o.samples = {0, 12 * 16, 24 * 16, 36 * 16};
  const StructureResult partial = detectStructure(torus, o);
  EXPECT_EQ(partial.candidates, 0U);
  EXPECT_TRUE(partial.patches.empty());
  o.mode = SelectionMode::Complete;
  EXPECT_THROW((void)detectStructure(torus, o), SolverError);
  o.samples = {0, 3, 100};
  EXPECT_THROW((void)detectStructure(torus, o), SolverError);
}

TEST(DetectStructure, KnotHasNoLattice) {
  const std::string path = test::sharedDataDir() + "/knot1.off";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << "needs ../shared/data (knot1.off); not found";
  const LoadedMesh m = loadMesh(path);
  const StructureResult r = detectStructure(m.mesh);
  // A smooth knot has no repeated elements: at most a few patches, not an invented lattice.
  EXPECT_LE(r.patches.size(), 10U) << r.pattern;
}

}  // namespace
}  // namespace nrg
