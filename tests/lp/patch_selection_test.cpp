// Patch selection by LP on hand-made collections with known optima (eq. 11 and eq. 14):
// lattices with competitors, a fractional instance and its rounding, infeasibility, Cbc
// certificates, barrier vs dual, and an MPS round trip.
#include "lattice_collections.h"
#include "nrg/core/errors.h"
#include "nrg/lp/patch_selection_program.h"
#include "nrg/lp/patch_selection_solver.h"
#include "nrg/mesh/procedural_shapes.h"
#include "test_support.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <string>

namespace nrg {
namespace {

using test::competingFans;
using test::quadGrid;
using test::triGrid;

/// Selected patches cover every cell at most once (exactly once when `complete`), and every
/// interior curve has as many selected patches on its left as on its right (complete).
void expectValidSubdivision(const PatchCollection& pc, const std::vector<int>& selected, bool complete) {
  std::vector<int> cover(static_cast<std::size_t>(pc.numCells), 0);
  for (int p : selected) {
    for (int f : pc.patches[static_cast<std::size_t>(p)].cells) ++cover[static_cast<std::size_t>(f)];
  }
  for (int f = 0; f < pc.numCells; ++f) {
    EXPECT_LE(cover[static_cast<std::size_t>(f)], 1) << "cell " << f;
    if (complete) {
      EXPECT_EQ(cover[static_cast<std::size_t>(f)], 1) << "cell " << f;
    }
  }
  if (!complete) return;
  const std::set<int> s(selected.begin(), selected.end());
  for (std::size_t c = 0; c < pc.curves.size(); ++c) {
    if (pc.curves[c].boundary) continue;
    int d = 0;
    for (int p : pc.leftPatches[c]) d += s.count(p) ? 1 : 0;
    for (int p : pc.rightPatches[c]) d -= s.count(p) ? 1 : 0;
    EXPECT_EQ(d, 0) << "curve " << c;
  }
}

void expectExactly(const SelectionResult& r, const std::set<int>& truth) {
  EXPECT_TRUE(r.integral) << r.fractional << " fractional variables";
  EXPECT_EQ(std::set<int>(r.selected.begin(), r.selected.end()), truth);
  EXPECT_TRUE(r.rounding.empty());
}

/// A lattice collection is recovered exactly and integrally in both modes, and Cbc agrees.
void expectLatticeRecovered(const PatchCollection& pc, const std::set<int>& truth, double eta) {
  for (const SelectionMode mode : {SelectionMode::Partial, SelectionMode::Complete}) {
    SCOPED_TRACE(mode == SelectionMode::Partial ? "partial" : "complete");
    SelectionProgramOptions o;
    o.mode = mode;
    o.eta = eta;
    SelectionSolveOptions so;
    so.exact = true;
    const SelectionResult r = solveSelection(buildSelectionProgram(pc, o), pc, so);
    expectExactly(r, truth);
    expectValidSubdivision(pc, r.selected, mode == SelectionMode::Complete);
    // On an integral instance the LP and Cbc agree.
    EXPECT_EQ(r.exactStatus, "optimal");
    EXPECT_EQ(r.exactSelected, r.selected);
    EXPECT_NEAR(r.exactObjective, r.objective, 1e-7);
    EXPECT_NEAR(r.integralityGap, 0, 1e-7);
  }
}

TEST(PatchSelection, QuadGridIsRecoveredExactlyAndIntegrally) {
  const auto [pc, truth] = quadGrid(6);
  expectLatticeRecovered(pc, truth, 4);
}

TEST(PatchSelection, TriangulatedGridIsRecoveredExactlyAndIntegrally) {
  const auto [pc, truth] = triGrid(6);
  expectLatticeRecovered(pc, truth, 6);
}

TEST(PatchSelection, BarrierAndDualAgree) {
  const auto [pc, truth] = triGrid(5);
  const SelectionProgram sp = buildSelectionProgram(pc);
  SelectionSolveOptions dual, barrier;
  barrier.method = LpMethod::Barrier;
  const SelectionResult a = solveSelection(sp, pc, dual), b = solveSelection(sp, pc, barrier);
  EXPECT_NEAR(a.objective, b.objective, 1e-6 * std::max(1.0, std::abs(a.objective)));
  EXPECT_EQ(a.selected, b.selected);
}

TEST(PatchSelection, AutomaticAndIdiotReachTheDualOptimum) {
  // Partial mode without the vertex term and with uniqueness on a 5% sample: about 3 columns per
  // row, the shape of the correspondence's hyper-patch programs. At n = 24 Clp's automatic choice
  // leaves the dual simplex (3x the iterations here) and ends at another vertex of the optimal
  // face, one with a fractional value; the optimum is the same. At n = 45 the program has more
  // than 12,000 columns, where the Idiot method runs its crash (below, it is Automatic).
  for (const int n : {5, 24, 45}) {
    const auto [pc, truth] = triGrid(n);
    SelectionProgramOptions po;
    po.uniqueness = UniquenessCells::Sample;
    po.lambdaV = 0;
    const SelectionProgram sp = buildSelectionProgram(pc, po);
    if (n == 45) {
      EXPECT_GE(sp.program.numCols(), kIdiotMinColumns);
    }
    SelectionSolveOptions dual;
    dual.decomposeAbove = 0;
    const SelectionResult a = solveSelection(sp, pc, dual);
    EXPECT_TRUE(a.integral) << n;
    for (const LpMethod method : {LpMethod::Automatic, LpMethod::Idiot}) {
      if (n == 45 && method == LpMethod::Automatic) continue;  // the same path as at n = 24
      SelectionSolveOptions other = dual;
      other.method = method;
      const SelectionResult b = solveSelection(sp, pc, other);
      EXPECT_EQ(b.status, "optimal") << n << " " << lpMethodName(method);
      EXPECT_NEAR(a.objective, b.objective, 1e-6 * std::max(1.0, std::abs(a.objective))) << n;
      // Rounded from its vertex, the run keeps within 0.1% of the optimum.
      EXPECT_LE(b.finalObjective, a.objective + 1e-3 * std::abs(a.objective)) << n << " " << lpMethodName(method);
    }
  }
}

TEST(PatchSelection, FractionalInstanceIsRoundedToAValidSubdivision) {
  const PatchCollection pc = competingFans();
  SelectionProgramOptions o;
  o.mode = SelectionMode::Complete;
  o.eta = 6;
  SelectionSolveOptions so;
  so.exact = true;
  const SelectionResult r = solveSelection(buildSelectionProgram(pc, o), pc, so);
  EXPECT_FALSE(r.integral);
  EXPECT_EQ(r.fractional, 12) << "every patch at 1/2";
  EXPECT_NEAR(r.objective, -1.0, 1e-9);
  ASSERT_FALSE(r.rounding.empty());
  EXPECT_EQ(r.rounding.back().fractional, 0);
  EXPECT_TRUE(r.selected.size() == 5 || r.selected.size() == 7) << "one of the two fans";
  expectValidSubdivision(pc, r.selected, true);
  EXPECT_NEAR(r.finalObjective, -1.0 + 1.0, 1e-9) << "score 1, vertex penalty λ_v |5 or 7 − 6| = 1";
  // Cbc certifies the integer optimum, and the gap to the LP bound is the vertex penalty.
  EXPECT_EQ(r.exactStatus, "optimal");
  EXPECT_NEAR(r.exactObjective, 0.0, 1e-9);
  EXPECT_NEAR(r.integralityGap, 1.0, 1e-9);
}

TEST(PatchSelection, BatchRoundingMatchesThePapersSingleSteps) {
  const PatchCollection pc = competingFans();
  SelectionProgramOptions o;
  o.mode = SelectionMode::Complete;
  o.eta = 6;
  const SelectionProgram sp = buildSelectionProgram(pc, o);
  SelectionSolveOptions single, batch;
  single.roundingBatch = 1;
  batch.roundingBatch = 32;
  const SelectionResult a = solveSelection(sp, pc, single), b = solveSelection(sp, pc, batch);
  expectValidSubdivision(pc, a.selected, true);
  expectValidSubdivision(pc, b.selected, true);
  EXPECT_NEAR(a.finalObjective, b.finalObjective, 1e-9);
  EXPECT_LE(b.rounding.size(), a.rounding.size());
  for (const auto& step : a.rounding) EXPECT_EQ(step.batch, 1);
}

/// A strip of n squares, each holding five patches over a ring of five cells (patch k covers cells
/// k and k + 1), and a lone triangle of score 2 at the first square's corner (0, 1).
PatchCollection ringStrip(int n) {
  test::LatticeBuilder b(n);
  const std::vector<std::vector<std::pair<int, int>>> shapes = {{{0, 0}, {1, 0}, {1, 1}},
                                                                {{0, 0}, {1, 1}, {0, 1}},
                                                                {{0, 0}, {1, 0}, {0, 1}},
                                                                {{1, 0}, {1, 1}, {0, 1}},
                                                                {{0, 0}, {1, 0}, {1, 1}, {0, 1}}};
  for (int i = 0; i < n; ++i) {
    for (int k = 0; k < 5; ++k) {
      std::vector<std::pair<int, int>> corners;
      for (const auto& [x, y] : shapes[static_cast<std::size_t>(k)]) corners.emplace_back(i + x, y);
      b.addPatch(corners, {5 * i + k, 5 * i + (k + 1) % 5}, 1.0);
    }
  }
  b.addPatch({{0, 1}, {1, 2}, {0, 2}}, {5 * n}, 2.0);
  b.pc.buildIncidences();
  return b.pc;
}

/// The ring strip's program: scores alone, a uniqueness row on every cell.
SelectionProgramOptions ringStripProgramOptions() {
  SelectionProgramOptions o;
  o.lambdaV = 0;
  o.lambdaC = 0;
  o.reward = PatchReward::Score;
  o.uniqueness = UniquenessCells::Sample;
  o.uniquenessFraction = 1;
  return o;
}

// A strip of squares, each holding five patches over a ring of five cells (patch k covers cells k
// and k + 1), so that the relaxation puts every one at 1/2 (an odd cycle of overlaps), and a
// lone triangle at 1 at the strip's start. Rounding grows from the triangle. Drawn from next to
// the selection, a batch holds at most two patches of the first square; grown as the paper's
// single steps would on the current values, it runs down the strip. Both end at the optimum.
TEST(PatchSelection, AGrownRoundingBatchRunsAlongTheStructure) {
  const int n = 10;
  const PatchCollection pc = ringStrip(n);
  const SelectionProgram sp = buildSelectionProgram(pc, ringStripProgramOptions());
  SelectionSolveOptions drawn, grown;
  drawn.localRounding = grown.localRounding = false;
  drawn.roundingBatch = grown.roundingBatch = 64;
  grown.growBatch = true;
  const SelectionResult a = solveSelection(sp, pc, drawn), c = solveSelection(sp, pc, grown);
  ASSERT_EQ(a.fractional, 5 * n) << "every ring's patches at 1/2";
  EXPECT_NEAR(a.objective, -(2.5 * n + 2), 1e-9);
  const double optimum = -(2.0 * n + 2);  // two of each ring's five, and the triangle
  EXPECT_NEAR(a.finalObjective, optimum, 1e-9);
  EXPECT_NEAR(c.finalObjective, optimum, 1e-9);
  EXPECT_EQ(a.selected.size(), c.selected.size());
  for (const auto& step : a.rounding) EXPECT_LE(step.batch, 2);
  ASSERT_FALSE(c.rounding.empty());
  EXPECT_GE(c.rounding.front().batch, 2 * n) << "the first batch runs down the whole strip";
  EXPECT_LT(c.rounding.size(), a.rounding.size());
}

/// Complete mode over a ring of five cells, each its own uniqueness group: the pairs {i, i + 1}
/// (score 1) and the triples {i, i + 1, i + 2} (score 1.2). Every patch has its own corners and
/// boundary curves, so no curve rows join them and none is next to another.
PatchCollection cellRing() {
  PatchCollection pc;
  pc.numCells = 5;
  for (int c = 0; c < 5; ++c) pc.cellGroupStart.push_back(c);
  const auto add = [&pc](std::vector<int> cells, double score) {
    PatchCollection::Patch p;
    const auto v0 = static_cast<int>(pc.vertices.size());
    for (int k = 0; k < 3; ++k) {
      pc.vertices.push_back({v0 + k, true});
      pc.curves.push_back({v0 + k, v0 + (k + 1) % 3, true});
      p.corners.push_back(v0 + k);
      p.curves.emplace_back(static_cast<int>(pc.curves.size()) - 1, 1);
    }
    std::sort(cells.begin(), cells.end());
    p.cells = std::move(cells);
    p.score = score;
    pc.patches.push_back(p);
  };
  for (int i = 0; i < 5; ++i) add({i, (i + 1) % 5}, 1.0);
  for (int i = 0; i < 5; ++i) add({i, (i + 1) % 5, (i + 2) % 5}, 1.2);
  pc.buildIncidences();
  return pc;
}

// A batch of patches that share no cell can still be infeasible together in complete mode: on the
// cell ring the relaxation puts every pair at 1/2 (an odd cycle), and two disjoint pairs leave a
// cell that only patches overlapping them cover. The step then keeps its first patch alone, and
// rounding ends at the optimum: a pair and the triple beside it.
TEST(PatchSelection, AnInfeasibleRoundingBatchFallsBackToItsFirstPatch) {
  const PatchCollection pc = cellRing();
  SelectionProgramOptions po = ringStripProgramOptions();
  po.mode = SelectionMode::Complete;
  const SelectionProgram sp = buildSelectionProgram(pc, po);
  SelectionSolveOptions so;
  so.localRounding = false;
  so.roundingBatch = 8;
  const SelectionResult r = solveSelection(sp, pc, so);
  ASSERT_EQ(r.fractional, 5) << "every pair at 1/2";
  EXPECT_NEAR(r.objective, -2.5, 1e-9);
  ASSERT_FALSE(r.rounding.empty());
  EXPECT_EQ(r.rounding.front().batch, 1) << "two disjoint pairs were fixed together";
  EXPECT_EQ(r.rounding.back().fractional, 0);
  EXPECT_NEAR(r.finalObjective, -2.2, 1e-9);
  ASSERT_EQ(r.selected.size(), 2u);
  expectValidSubdivision(pc, r.selected, true);
  // One patch per step never tries a batch; it ends at the same optimum.
  so.roundingBatch = 1;
  const SelectionResult single = solveSelection(sp, pc, so);
  EXPECT_NEAR(single.finalObjective, -2.2, 1e-9);
}

// Presolved re-solves (SelectionSolveOptions::presolveResolves) round the strip above to the same
// optimum, by grown and by drawn batches.
TEST(PatchSelection, PresolvedRoundingResolvesReachTheOptimum) {
  const int n = 10;
  const PatchCollection pc = ringStrip(n);
  const SelectionProgram sp = buildSelectionProgram(pc, ringStripProgramOptions());
  for (const bool grow : {false, true}) {
    for (const LpMethod method : {LpMethod::DualSimplex, LpMethod::Idiot}) {
      SelectionSolveOptions so;
      so.localRounding = false;
      so.roundingBatch = 64;
      so.growBatch = grow;
      so.method = method;
      so.presolveResolves = true;
      const SelectionResult r = solveSelection(sp, pc, so);
      EXPECT_FALSE(r.integral);
      EXPECT_FALSE(r.rounding.empty());
      EXPECT_NEAR(r.finalObjective, -(2.0 * n + 2), 1e-9) << grow << " " << lpMethodName(method);
      EXPECT_EQ(r.selected.size(), static_cast<std::size_t>(2 * n + 1));
      expectValidSubdivision(pc, r.selected, false);
    }
  }
}

// With a uniqueness row on every overlapping pair, rounding also gives the patches overlapping a
// fixed one the upper bound 0 (implied by those rows). The program, and so the rounded answer,
// stays what it is without those bounds.
TEST(PatchSelection, ZeroingOverlapsInRoundingKeepsTheAnswer) {
  const PatchCollection pc = competingFans();
  SelectionProgramOptions o;
  o.eta = 6;
  SelectionProgram sp = buildSelectionProgram(pc, o);
  ASSERT_TRUE(sp.overlapsExcluded);
  const SelectionResult with = solveSelection(sp, pc);
  sp.overlapsExcluded = false;
  const SelectionResult without = solveSelection(sp, pc);
  EXPECT_FALSE(with.integral) << "the instance must need rounding to test it";
  EXPECT_FALSE(with.rounding.empty());
  expectValidSubdivision(pc, with.selected, false);
  EXPECT_NEAR(with.objective, without.objective, 1e-9);
  EXPECT_NEAR(with.finalObjective, without.finalObjective, 1e-9);
  o.uniqueness = UniquenessCells::Sample;
  EXPECT_FALSE(buildSelectionProgram(pc, o).overlapsExcluded);
  // A row on every covered cell (a fraction of 1, at any offset) excludes overlaps too, and its
  // rounding with the bounds ends where it ends without them.
  o.uniquenessFraction = 1;
  for (const int offset : {0, 3}) {
    o.sampleOffset = offset;
    SelectionProgram all = buildSelectionProgram(pc, o);
    ASSERT_TRUE(all.overlapsExcluded) << offset;
    const SelectionResult a = solveSelection(all, pc);
    all.overlapsExcluded = false;
    const SelectionResult b = solveSelection(all, pc);
    EXPECT_NEAR(a.finalObjective, b.finalObjective, 1e-9) << offset;
    expectValidSubdivision(pc, a.selected, false);
  }
  o.sampleOffset = 0;
  o.uniquenessFraction = 0.5;
  EXPECT_FALSE(buildSelectionProgram(pc, o).overlapsExcluded);
  o.uniqueness = UniquenessCells::SampleAndOverlaps;
  o.mode = SelectionMode::Complete;
  EXPECT_FALSE(buildSelectionProgram(pc, o).overlapsExcluded);
}

/// The least eq. 11 / eq. 14 objective over every 0/1 choice of the patches, evaluated directly
/// from the paper's terms (with the program's resolved weights and uniqueness cells):
/// −Σ w_P z_P + λ_v Σ_v w_v |Σ_{A(v)} z_P − η x_v| (+ λ_c Σ_c w_c |Σ_L z − Σ_R z| when partial),
/// x_v = 1 exactly when a patch at v is chosen. +inf when no choice is feasible.
double bruteForceOptimum(const PatchCollection& pc, const SelectionProgram& sp, const SelectionProgramOptions& o) {
  const auto np = static_cast<int>(pc.patches.size());
  const bool complete = o.mode == SelectionMode::Complete;
  double best = std::numeric_limits<double>::infinity();
  for (int mask = 0; mask < (1 << np); ++mask) {
    auto z = [&](int p) { return (mask >> p) & 1; };
    bool feasible = true;
    for (const int f : sp.uniquenessCells) {
      int n = 0;
      for (const int p : pc.cellPatches[static_cast<std::size_t>(f)]) n += z(p);
      feasible = feasible && (complete ? n == 1 : n <= 1);
    }
    double value = 0;
    for (std::size_t c = 0; c < pc.curves.size() && feasible; ++c) {
      if (pc.curves[c].boundary) continue;
      int d = 0;
      for (const int p : pc.leftPatches[c]) d += z(p);
      for (const int p : pc.rightPatches[c]) d -= z(p);
      if (complete) {
        feasible = d == 0;
      } else {
        value += o.lambdaC * sp.curveWeight[c] * std::abs(d);
      }
    }
    if (!feasible) continue;
    for (int p = 0; p < np; ++p) value -= sp.patchReward[static_cast<std::size_t>(p)] * z(p);
    for (std::size_t v = 0; v < pc.vertices.size(); ++v) {
      int n = 0;
      for (const int p : pc.vertexPatches[v]) n += z(p);
      value += o.lambdaV * sp.vertexWeight[v] * std::abs(n - (n > 0 ? o.eta : 0.0));
    }
    best = std::min(best, value);
  }
  return best;
}

// The program (split absolute values, no x_v where w_v = 0) has the integer optimum of the
// paper's objective, which Cbc reaches; the LP relaxation bounds it from below.
TEST(PatchSelection, ProgramOptimumIsTheObjectiveOfTheBestChoice) {
  const PatchCollection pc = competingFans();
  ASSERT_LE(pc.patches.size(), 16u);
  for (const SelectionMode mode : {SelectionMode::Partial, SelectionMode::Complete}) {
    for (const double lambdaV : {1.0, 0.3}) {
      SCOPED_TRACE(std::string(mode == SelectionMode::Partial ? "partial" : "complete") + ", λ_v " +
                   std::to_string(lambdaV));
      SelectionProgramOptions o;
      o.mode = mode;
      o.eta = 6;
      o.lambdaV = lambdaV;
      const SelectionProgram sp = buildSelectionProgram(pc, o);
      if (mode == SelectionMode::Partial) {
        EXPECT_TRUE(std::any_of(sp.vertexWeight.begin(), sp.vertexWeight.end(), [](double w) { return w > 0; }));
        EXPECT_TRUE(std::any_of(sp.vertexColumn.begin(), sp.vertexColumn.end(), [](int c) { return c < 0; }))
            << "vertices of weight 0 need no x_v";
      }
      SelectionSolveOptions so;
      so.exact = true;
      const SelectionResult r = solveSelection(sp, pc, so);
      ASSERT_EQ(r.exactStatus, "optimal");
      const double brute = bruteForceOptimum(pc, sp, o);
      EXPECT_NEAR(r.exactObjective, brute, 1e-9);
      EXPECT_LE(r.objective, brute + 1e-9);
    }
  }
}

TEST(PatchSelection, InfeasibleProgramIsASolverError) {
  // One patch whose interior side has nothing on its other side, in complete mode.
  PatchCollection pc;
  pc.vertices = {{0, false}, {1, false}, {2, false}};
  pc.curves = {{0, 1, false}, {1, 2, true}, {0, 2, true}};
  PatchCollection::Patch p;
  p.corners = {0, 1, 2};
  p.curves = {{0, 1}, {1, 1}, {2, -1}};
  p.cells = {0};
  p.score = 1;
  pc.patches = {p};
  pc.numCells = 1;
  pc.buildIncidences();
  SelectionProgramOptions o;
  o.mode = SelectionMode::Complete;
  EXPECT_THROW((void)solveSelection(buildSelectionProgram(pc, o), pc), SolverError);
  o.mode = SelectionMode::Partial;  // partial mode only penalizes the open side
  EXPECT_NO_THROW((void)solveSelection(buildSelectionProgram(pc, o), pc));
}

TEST(PatchSelection, BadCollectionsAreRefused) {
  PatchCollection pc;
  pc.vertices = {{0, false}, {1, false}, {2, false}};
  pc.curves = {{0, 1, false}, {1, 2, false}, {0, 2, false}};
  PatchCollection::Patch p;
  p.corners = {0, 1, 2};
  p.curves = {{0, 1}, {1, 1}, {2, 1}};  // the last side runs 0→2, not 2→0
  pc.patches = {p};
  EXPECT_THROW(pc.buildIncidences(), InvalidInputError);
  PatchCollection empty;
  empty.buildIncidences();
  EXPECT_THROW((void)buildSelectionProgram(empty), InvalidInputError);
  const auto [grid, truth] = quadGrid(2);
  SelectionProgramOptions o;
  o.eta = 0;
  EXPECT_THROW((void)buildSelectionProgram(grid, o), InvalidInputError);
}

TEST(PatchSelection, MpsRoundTripGivesTheSameOptimum) {
  const auto [pc, truth] = triGrid(4);
  const SelectionProgram sp = buildSelectionProgram(pc);
  test::TempDir dir;
  const std::string path = dir.file("selection.mps");
  writeMps(sp.program, path);
  const IntegerProgram back = readMps(path);
  EXPECT_EQ(back.numCols(), sp.program.numCols());
  EXPECT_EQ(back.numRows(), sp.program.numRows());
  EXPECT_EQ(back.numEntries(), sp.program.numEntries());
  double a = 0, b = 0;
  (void)solveLpRelaxation(sp.program, LpMethod::DualSimplex, &a);
  (void)solveLpRelaxation(back, LpMethod::DualSimplex, &b);
  EXPECT_NEAR(a, b, 1e-9 * std::max(1.0, std::abs(a)));
  EXPECT_EQ(std::count(back.integer.begin(), back.integer.end(), 1),
            std::count(sp.program.integer.begin(), sp.program.integer.end(), 1));
  EXPECT_THROW(writeMps(sp.program, dir.file("missing/x.mps")), IoError);
}

TEST(PatchSelection, TwoSurfacesAsForHyperPatches) {
  // Two lattices in one collection, as the correspondence stage fills it: uniqueness holds on
  // each surface's cells separately and the vertex term is off.
  const auto [a, truthA] = quadGrid(3);
  const auto [b, truthB] = triGrid(3);
  PatchCollection pc = a;
  const int nv = static_cast<int>(a.vertices.size()), nc = static_cast<int>(a.curves.size());
  const int np = static_cast<int>(a.patches.size());
  for (const auto& v : b.vertices) pc.vertices.push_back(v);
  for (auto c : b.curves) {
    c.a += nv;
    c.b += nv;
    pc.curves.push_back(c);
  }
  for (auto p : b.patches) {
    for (int& v : p.corners) v += nv;
    for (auto& [c, s] : p.curves) c += nc;
    for (int& f : p.cells) f += a.numCells;
    pc.patches.push_back(p);
  }
  pc.numCells = a.numCells + b.numCells;
  pc.cellGroupStart = {0, a.numCells};
  pc.buildIncidences();
  std::set<int> truth = truthA;
  for (int p : truthB) truth.insert(p + np);
  for (const SelectionMode mode : {SelectionMode::Complete, SelectionMode::Partial}) {
    SelectionProgramOptions o;
    o.mode = mode;
    o.lambdaV = 0;
    const SelectionProgram sp = buildSelectionProgram(pc, o);
    if (mode == SelectionMode::Complete) {
      ASSERT_EQ(sp.uniquenessCells.size(), 2u);
      EXPECT_LT(sp.uniquenessCells[0], a.numCells);
      EXPECT_GE(sp.uniquenessCells[1], a.numCells);
    }
    expectExactly(solveSelection(sp, pc), truth);
  }
}

TEST(PatchSelection, WithoutTheVertexTermThereAreNoVertexColumns) {
  const auto [pc, truth] = quadGrid(3);
  SelectionProgramOptions o;
  o.lambdaV = 0;
  o.eta = 4;
  const SelectionProgram sp = buildSelectionProgram(pc, o);
  EXPECT_TRUE(std::all_of(sp.vertexColumn.begin(), sp.vertexColumn.end(), [](int c) { return c < 0; }));
  expectExactly(solveSelection(sp, pc), truth);
}

/// A unit square (corners 0–3, cells 0–3 around its centre 4) as one quad of score 0.9, or as the
/// four triangles of its centre, of score 0.8 each.
PatchCollection splitSquare() {
  PatchCollection pc;
  pc.vertices = {{0, true}, {1, true}, {2, true}, {3, true}, {4, false}};
  pc.curves = {{0, 1, true}, {1, 2, true}, {2, 3, true}, {0, 3, true}, {0, 4}, {1, 4}, {2, 4}, {3, 4}};
  pc.numCells = 4;
  pc.patches.push_back({{0, 1, 2, 3}, {{0, 1}, {1, 1}, {2, 1}, {3, -1}}, {0, 1, 2, 3}, 1.0, 0.9});
  for (int k = 0; k < 4; ++k) {  // triangle k, n, 4 with the side k → n
    const int n = (k + 1) % 4;
    const std::pair<int, int> side = k == 3 ? std::pair{3, -1} : std::pair{k, 1};
    pc.patches.push_back({{k, n, 4}, {side, {4 + n, 1}, {4 + k, -1}}, {k}, 0.25, 0.8});
  }
  pc.buildIncidences();
  return pc;
}

TEST(PatchSelection, AreaRewardMakesSplittingAPatchUnprofitable) {
  const PatchCollection pc = splitSquare();
  SelectionProgramOptions o;
  o.lambdaV = 0;
  o.reward = PatchReward::Score;  // the paper's: four triangles earn 3.2 against 0.9
  EXPECT_EQ(solveSelection(buildSelectionProgram(pc, o), pc).selected, (std::vector<int>{1, 2, 3, 4}));
  o.reward = PatchReward::ScoreTimesArea;  // regular area: 0.8 (1 + 4γ)/(1 + γ) against 0.9
  const SelectionProgram sp = buildSelectionProgram(pc, o);
  EXPECT_EQ(solveSelection(sp, pc).selected, (std::vector<int>{0}));
  // The median candidate area is 0.25, so the triangles earn their score (1 + γ)/(1 + γ).
  EXPECT_NEAR(sp.patchReward[1], 0.8, 1e-12);
  EXPECT_NEAR(sp.patchReward[0], 0.9 * (4 + o.countWeight) / (1 + o.countWeight), 1e-12);
}

TEST(PatchSelection, CountWeightPrefersTheFinerOfTwoEqualLattices) {
  // Two unit squares side by side (cells 0, 1) or the 2 × 1 rectangle around both, all right
  // angled (score 1): equal regular area, so only γ decides.
  PatchCollection pc;
  pc.vertices = {{0, true}, {1, true}, {2, true}, {3, true}, {4, true}, {5, true}};  // 0 1 2 / 3 4 5
  pc.curves = {{0, 1, true}, {1, 2, true}, {2, 5, true}, {4, 5, true}, {3, 4, true},
               {0, 3, true}, {1, 4},       {0, 2, true}, {3, 5, true}};
  pc.numCells = 2;
  pc.patches.push_back({{0, 1, 4, 3}, {{0, 1}, {6, 1}, {4, -1}, {5, -1}}, {0}, 1.0, 1.0});
  pc.patches.push_back({{1, 2, 5, 4}, {{1, 1}, {2, 1}, {3, -1}, {6, -1}}, {1}, 1.0, 1.0});
  pc.patches.push_back({{0, 2, 5, 3}, {{7, 1}, {2, 1}, {8, -1}, {5, -1}}, {0, 1}, 2.0, 1.0});
  pc.buildIncidences();
  SelectionProgramOptions o;
  o.lambdaV = 0;
  EXPECT_EQ(solveSelection(buildSelectionProgram(pc, o), pc).selected, (std::vector<int>{0, 1}));
  o.countWeight = -0.1;
  EXPECT_THROW((void)buildSelectionProgram(pc, o), InvalidInputError);
}

// The icosahedron as a collection: 12 vertices of valence 5, 30 curves, 20 triangles of one cell
// each, all of score 1, on one closed surface of Euler characteristic `euler` (-1: not known).
PatchCollection icosahedronCollection(int euler) {
  const Mesh ico = makeIcosphere(0);
  PatchCollection pc;
  if (euler != -1) pc.closedEuler.push_back(euler);
  for (int v = 0; v < 12; ++v) pc.vertices.push_back({v, false, euler != -1 ? 0 : -1});
  std::map<std::pair<int, int>, int> curve;
  for (int f = 0; f < 20; ++f) {
    PatchCollection::Patch p;
    for (int k = 0; k < 3; ++k) {
      const int a = ico.F()(f, k), b = ico.F()(f, (k + 1) % 3);
      const auto key = std::minmax(a, b);
      auto [it, added] = curve.try_emplace(key, static_cast<int>(pc.curves.size()));
      if (added) pc.curves.push_back({key.first, key.second, false});
      p.corners.push_back(a);
      p.curves.emplace_back(it->second, a < b ? 1 : -1);
    }
    p.cells = {f};
    p.area = 1;
    p.score = 1;
    pc.patches.push_back(p);
  }
  pc.numCells = 20;
  pc.buildIncidences();
  return pc;
}

// Euler's formula forces 6χ = 12 units of valence deficit on any triangulation of a sphere. With
// forcedDefectsFree they cost nothing; the paper's eq. 8 charges λ_v w_v for each (complete
// mode: w_v = 1), and a budget of ηχ units allows no more than that.
TEST(PatchSelection, TheValenceDefectsAClosedSurfaceForcesAreFree) {
  SelectionProgramOptions o;
  o.mode = SelectionMode::Complete;
  auto objective = [&](int euler, bool free) {
    o.forcedDefectsFree = free;
    const PatchCollection pc = icosahedronCollection(euler);
    const SelectionProgram sp = buildSelectionProgram(pc, o);
    EXPECT_EQ(sp.budgetRows.size(), free && euler > 0 ? 1U : 0U);
    const SelectionResult r = solveSelection(sp, pc);
    EXPECT_TRUE(r.integral);
    EXPECT_EQ(r.selected.size(), 20U);
    return r.objective;
  };
  EXPECT_NEAR(objective(2, true), -20, 1e-9);
  EXPECT_NEAR(objective(2, false), -20 + 12, 1e-9);  // the paper's eq. 8
  EXPECT_NEAR(objective(-1, true), -20 + 12, 1e-9);  // no closed surface known
  EXPECT_NEAR(objective(0, true), -20 + 12, 1e-9);   // a torus's lattice needs no defect
  EXPECT_NEAR(objective(1, true), -20 + 6, 1e-9);    // a budget of 6 units: 6 of the 12 are free
  EXPECT_NEAR(objective(-2, true), -20 + 12, 1e-9);  // χ < 0 frees nothing
  o.lambdaV = 2;
  EXPECT_NEAR(objective(2, true), -20, 1e-9);
  EXPECT_NEAR(objective(2, false), -20 + 24, 1e-9);
}

TEST(PatchSelection, AVertexOnNoListedClosedSurfaceIsRejected) {
  PatchCollection pc = icosahedronCollection(2);
  pc.vertices[3].closedSurface = 1;
  EXPECT_THROW(pc.buildIncidences(), InvalidInputError);
}

}  // namespace
}  // namespace nrg
