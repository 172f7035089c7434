// The partial program solved by overlapping blocks, and the rounding with local re-solves
// (src/nrg/lp/block_selection.cpp): exact when the blocks are the program's disjoint parts,
// feasible and on the lattice when blocks cut a connected one, the whole rounding's answer
// when the neighbourhood is the whole program, and feasible integral packings otherwise.
#include "lattice_collections.h"
#include "nrg/core/errors.h"
#include "nrg/lp/patch_selection_program.h"
#include "nrg/lp/patch_selection_solver.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <set>
#include <vector>

namespace nrg {
namespace {

using test::competingFans;
using test::disjointUnion;
using test::quadGrid;
using test::triGrid;

SelectionSolveOptions inBlocksOf(int patches) {
  SelectionSolveOptions o;
  o.decomposeAbove = 1;
  o.maxBlockOverlap = 0;  // these lattices are dense: blocks only when forced
  o.blockPatches = patches;
  return o;
}

SelectionSolveOptions whole() {
  SelectionSolveOptions o;
  o.decomposeAbove = 0;
  return o;
}

SelectionProgram partialProgram(const PatchCollection& pc, double eta) {
  SelectionProgramOptions o;
  o.eta = eta;
  return buildSelectionProgram(pc, o);
}

/// Every patch value integral, and no cell covered twice by the selection.
void expectIntegralPacking(const PatchCollection& pc, const SelectionResult& r) {
  for (const double v : r.patchValue) EXPECT_TRUE(v < 1e-6 || v > 1 - 1e-6) << v;
  std::vector<int> cover(static_cast<std::size_t>(pc.numCells), 0);
  for (const int p : r.selected) {
    for (const int f : pc.patches[static_cast<std::size_t>(p)].cells) ++cover[static_cast<std::size_t>(f)];
  }
  for (int f = 0; f < pc.numCells; ++f) EXPECT_LE(cover[static_cast<std::size_t>(f)], 1) << "cell " << f;
}

// Each connected part gets a seed of its own, and with a block as large as the program no part
// gets more, so the blocks are the parts: block coordinate descent is then exact (the LP
// optimum and the lattice, integrally).
TEST(BlockSelection, DisjointPartsAreSolvedExactly) {
  std::vector<PatchCollection> parts;
  std::set<int> truth;
  int offset = 0;
  for (const int n : {4, 5, 6}) {
    auto [pc, t] = quadGrid(n);
    for (const int p : t) truth.insert(offset + p);
    offset += static_cast<int>(pc.patches.size());
    parts.push_back(std::move(pc));
  }
  const PatchCollection pc = disjointUnion(parts);
  ASSERT_EQ(pc.patches.size(), 293U);
  const SelectionProgram sp = partialProgram(pc, 4);
  const SelectionResult w = solveSelection(sp, pc, whole());
  const SelectionResult b = solveSelection(sp, pc, inBlocksOf(293));
  EXPECT_EQ(w.blocks, 0);
  EXPECT_EQ(b.blocks, 3);
  EXPECT_EQ(b.sweeps, 1);
  EXPECT_NEAR(b.blockOverlap, 1.0, 1e-12);  // each column is in one block's program
  EXPECT_NEAR(b.objective, w.objective, 1e-7);
  EXPECT_TRUE(b.integral);
  EXPECT_EQ(std::set<int>(b.selected.begin(), b.selected.end()), truth);
  EXPECT_EQ(b.selected, w.selected);
}

// Blocks cutting one lattice: every iterate is feasible (the solver checks the last), the value
// is at or above the LP optimum, and here the sweeps still reach the lattice.
TEST(BlockSelection, BlocksCuttingALatticeFindIt) {
  const auto [pc, truth] = quadGrid(16);
  const SelectionProgram sp = partialProgram(pc, 4);
  const SelectionResult w = solveSelection(sp, pc, whole());
  SelectionSolveOptions o = inBlocksOf(120);
  o.blockSweeps = 3;
  const SelectionResult b = solveSelection(sp, pc, o);
  EXPECT_GE(b.blocks, 6);
  EXPECT_GE(b.objective, w.objective - 1e-9);
  expectIntegralPacking(pc, b);
  EXPECT_EQ(std::set<int>(b.selected.begin(), b.selected.end()), truth);
  EXPECT_NEAR(b.finalObjective, w.finalObjective, 1e-7);
}

// Blocks of 40 on a 16 × 16 lattice with its competing patches each free a ring of neighbours
// larger than their own: their programs together hold the program's columns more than 2.5
// times. Above the overlap limit the program is solved whole, exactly as without a threshold;
// with the limit at its overlap, by blocks.
TEST(BlockSelection, TheOverlapLimitKeepsDenselyCoupledProgramsWhole) {
  const auto [pc, truth] = quadGrid(16);
  const SelectionProgram sp = partialProgram(pc, 4);
  const SelectionResult w = solveSelection(sp, pc, whole());
  SelectionSolveOptions o = inBlocksOf(40);
  o.maxBlockOverlap = 2.5;
  const SelectionResult r = solveSelection(sp, pc, o);
  EXPECT_EQ(r.blocks, 0);
  EXPECT_GT(r.blockOverlap, 2.5);
  EXPECT_EQ(w.blockOverlap, 0);  // not measured below the threshold
  EXPECT_EQ(r.selected, w.selected);
  EXPECT_DOUBLE_EQ(r.objective, w.objective);
  EXPECT_EQ(r.iterations, w.iterations);
  o.maxBlockOverlap = r.blockOverlap;
  const SelectionResult b = solveSelection(sp, pc, o);
  EXPECT_GT(b.blocks, 0);
  EXPECT_DOUBLE_EQ(b.blockOverlap, r.blockOverlap);
  o.maxBlockOverlap = std::nextafter(r.blockOverlap, 0.0);
  EXPECT_EQ(solveSelection(sp, pc, o).blocks, 0);
  o.maxBlockOverlap = 0.99;  // every column is in some block's program: never
  EXPECT_EQ(solveSelection(sp, pc, o).blocks, 0);
  for (const double bad : {-1.0, std::nan(""), std::numeric_limits<double>::infinity()}) {
    o.maxBlockOverlap = bad;
    EXPECT_THROW((void)solveSelection(sp, pc, o), InvalidInputError) << bad;
  }
}

// A neighbourhood deep enough to hold the whole program makes each local re-solve a whole one.
TEST(LocalRounding, WithTheWholeProgramAsNeighbourhoodItIsTheWholeRounding) {
  const PatchCollection pc = competingFans();
  const SelectionProgram sp = partialProgram(pc, 6);
  SelectionSolveOptions local = whole(), global = whole();
  local.roundingHops = 100;
  global.localRounding = false;
  const SelectionResult a = solveSelection(sp, pc, local), b = solveSelection(sp, pc, global);
  ASSERT_FALSE(a.integral) << "the instance must need rounding to test it";
  EXPECT_EQ(a.rounding.size(), b.rounding.size());
  EXPECT_EQ(a.selected, b.selected);
  EXPECT_NEAR(a.finalObjective, b.finalObjective, 1e-9);
}

// One row deep, on several fractional fans beside a triangle lattice (valence 6, as the fans'
// η): integral, a packing, no better than the LP bound, and the lattice untouched.
TEST(LocalRounding, GivesAnIntegralPackingNoBetterThanTheBound) {
  auto [grid, truth] = triGrid(5);
  const PatchCollection pc = disjointUnion({competingFans(), grid, competingFans(), competingFans()});
  const SelectionProgram sp = partialProgram(pc, 6);
  SelectionSolveOptions o = whole();
  o.roundingHops = 1;
  const SelectionResult r = solveSelection(sp, pc, o);
  ASSERT_FALSE(r.integral);
  EXPECT_FALSE(r.rounding.empty());
  expectIntegralPacking(pc, r);
  EXPECT_GE(r.finalObjective, r.objective - 1e-9);
  std::set<int> gridSelected;
  const auto fans = static_cast<int>(competingFans().patches.size());
  for (const int p : r.selected) {
    if (p >= fans && p < fans + static_cast<int>(grid.patches.size())) gridSelected.insert(p - fans);
  }
  EXPECT_EQ(gridSelected, truth);
}

// Random scores on connected lattices make fractional relaxations whose rounding needs many
// steps, each re-solving a neighbourhood smaller than the program, so kept columns enter the
// row bounds. Whether rounded from the whole relaxation (one row deep) or from blocks of 40,
// every answer is feasible (the solver checks every row), an integral packing, and no better
// than the LP bound.
TEST(LocalRounding, RandomLatticesRoundToFeasibleIntegralPackings) {
  int rounded = 0;
  for (int seed = 0; seed < 6; ++seed) {
    std::mt19937 rng(static_cast<unsigned>(seed));
    std::uniform_real_distribution<double> score(0.2, 1.2);
    auto [pc, truth] = seed % 2 ? test::triGrid(8) : quadGrid(8);
    for (auto& p : pc.patches) p.score = score(rng);
    SelectionProgramOptions po;
    po.eta = seed % 2 ? 6 : 4;
    po.uniquenessFraction = 0.3;
    const SelectionProgram sp = buildSelectionProgram(pc, po);
    SelectionSolveOptions oneRow = whole();
    oneRow.roundingHops = 1;
    const SelectionResult w = solveSelection(sp, pc, oneRow);
    const SelectionResult b = solveSelection(sp, pc, inBlocksOf(40));
    for (const SelectionResult* r : {&w, &b}) {
      SCOPED_TRACE(r == &w ? "whole relaxation" : "blocks");
      expectIntegralPacking(pc, *r);
      EXPECT_GE(r->finalObjective, w.objective - 1e-7);
    }
    EXPECT_GT(b.blocks, 1);
    rounded += w.rounding.size() > 1 ? 1 : 0;
  }
  EXPECT_GE(rounded, 3) << "the instances must need rounding to test it";
}

}  // namespace
}  // namespace nrg
