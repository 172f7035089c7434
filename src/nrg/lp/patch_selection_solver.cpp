// LP relaxation (COIN-OR Clp: dual simplex or barrier), the rounding procedure of Huang,
// Guibas & Mitra 2014 (Sec. 3.4), and exact branch and bound with COIN-OR Cbc.
#include "nrg/lp/patch_selection_solver.h"

#include "nrg/core/errors.h"
#include "nrg/lp/block_selection.h"
#include "nrg/lp/coin_bridge.h"
#include "nrg/lp/rounding_detail.h"

#include <CbcModel.hpp>
#include <OsiClpSolverInterface.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>

namespace nrg {

using coin::clpStatusName;
using coin::CoinData;
using coin::loadClp;
using coin::runClp;

const char* lpMethodName(LpMethod m) {
  switch (m) {
    case LpMethod::Barrier: return "barrier";
    case LpMethod::Automatic: return "automatic";
    case LpMethod::Idiot: return "idiot";
    case LpMethod::DualSimplex: break;
  }
  return "dual";
}

std::vector<double> solveLpRelaxation(const IntegerProgram& p, LpMethod method, double* objective) {
  ClpSimplex model;
  loadClp(model, p);
  const int status = runClp(model, method);
  if (status != 0) throw SolverError("the LP relaxation is " + clpStatusName(status));
  if (objective) *objective = model.objectiveValue();
  return {model.primalColumnSolution(), model.primalColumnSolution() + p.numCols()};
}

// ------------------------------------------------------------------------- patch selection

void validateSelectionSolveOptions(const SelectionSolveOptions& o) {
  if (o.roundingHops < 1 || o.blockPatches < 1 || o.blockSweeps < 1 || o.decomposeAbove < 0 || o.roundingBatch < 0 ||
      !(o.maxBlockOverlap >= 0) || !std::isfinite(o.maxBlockOverlap)) {
    throw InvalidInputError(
        "patch selection: rounding hops, block patches and block sweeps must be at least 1, and the decomposition "
        "threshold, the block overlap limit and the rounding batch at least 0");
  }
}

SelectionResult solveSelection(const SelectionProgram& sp, const PatchCollection& pc, const SelectionSolveOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  const IntegerProgram& ip = sp.program;
  const auto np = static_cast<int>(sp.patchColumn.size());
  if (np != static_cast<int>(pc.patches.size())) throw InvalidInputError("the program does not match the collection");
  validateSelectionSolveOptions(o);
  double overlap = 0;
  auto relaxStart = t0;  // after a rejected block split, its end
  if (!o.exact && detail::decomposesSelection(sp, o)) {
    if (auto blocks = detail::solveSelectionByBlocks(sp, pc, o, overlap)) return std::move(*blocks);
    relaxStart = std::chrono::steady_clock::now();
  }
  SelectionResult r;
  r.blockOverlap = overlap;
  r.variables = ip.numCols();
  r.constraints = ip.numRows();

  ClpSimplex model;
  loadClp(model, ip);
  int status = runClp(model, o.method);
  r.status = clpStatusName(status);
  if (status != 0) {
    throw SolverError("patch selection: the LP relaxation is " + r.status +
                      (status == 1 ? " (the candidate patches cannot satisfy the constraints; try partial mode)" : ""));
  }
  r.iterations = model.numberIterations();
  r.relaxationSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - relaxStart).count();
  r.objective = model.objectiveValue();
  auto patchValues = [&] {
    std::vector<double> z(static_cast<std::size_t>(np));
    const double* x = model.primalColumnSolution();
    for (int p = 0; p < np; ++p) z[static_cast<std::size_t>(p)] = x[sp.patchColumn[static_cast<std::size_t>(p)]];
    return z;
  };
  std::vector<double> z = patchValues();
  const double tol = o.integralityTolerance;
  r.fractional = detail::countFractional(z, tol);
  r.integral = r.fractional == 0;

  // Rounding (Sec. 3.4): fix the largest fractional indicator next to the patches at 1, re-solve
  // (locally only in partial mode: there fixing a patch is feasible once its overlaps are at 0,
  // while complete mode's curve equalities have no deviation columns to absorb a local change).
  const bool local = o.localRounding && sp.mode == SelectionMode::Partial;
  bool roundedLocally = false;
  if (!r.integral && o.round && local) {
    std::vector<double> x(model.primalColumnSolution(), model.primalColumnSolution() + ip.numCols());
    detail::roundLocally(sp, pc, o, x, r);
    roundedLocally = true;
    r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  } else if (!r.integral && o.round) {
    std::vector<char> fixed(static_cast<std::size_t>(np), 0);
    const auto resolve = [&] { return o.presolveResolves ? runClp(model, o.method) : coin::resolveClp(model); };
    for (int step = 0; detail::countFractional(z, tol) > 0; ++step) {
      if (step >= o.maxRoundingSteps) throw SolverError("patch selection: rounding did not finish");
      // The fractional patches next to the selection (else anywhere). Up to roundingBatch of
      // them that share no cell are fixed together; the first is the paper's single choice, and
      // it alone is kept when the batch makes the program infeasible.
      std::vector<int> pool, near;
      for (int q = 0; q < np; ++q) {
        const double v = z[static_cast<std::size_t>(q)];
        if (!(v > tol && v < 1 - tol) || fixed[static_cast<std::size_t>(q)]) continue;
        pool.push_back(q);
        if (detail::nextToSelected(pc, z, q, tol)) near.push_back(q);
      }
      if (pool.empty()) break;
      const int batchSize = o.roundingBatch > 0 ? o.roundingBatch : 32;
      std::vector<int> batch;
      if (o.growBatch && !near.empty()) {
        batch = detail::grownRoundingBatch(near, pc, z, tol, batchSize);
      } else {
        batch = detail::roundingBatch(near.empty() ? pool : near, pc, z, batchSize);
      }
      const int best = batch.front();
      RoundingStep rs;
      rs.patch = best;
      rs.value = z[static_cast<std::size_t>(best)];
      // When every overlapping pair shares a uniqueness row, a patch at 1 forces the patches
      // overlapping it to 0 already; saying so with their bounds leaves the program as it is
      // and spares the dual simplex most of its work (2.2x faster rounding on a 5,662-patch
      // program).
      std::vector<int> zeroed;  // columns given upper bound 0 in this step
      auto zeroOverlaps = [&](int q) {
        if (!sp.overlapsExcluded) return;
        for (const int c : pc.patches[static_cast<std::size_t>(q)].cells) {
          for (const int other : pc.cellPatches[static_cast<std::size_t>(c)]) {
            const int col = sp.patchColumn[static_cast<std::size_t>(other)];
            if (other == q || fixed[static_cast<std::size_t>(other)] || !(model.getColUpper()[col] > 0)) continue;
            model.setColumnUpper(col, 0.0);
            zeroed.push_back(col);
          }
        }
      };
      for (const int q : batch) {
        fixed[static_cast<std::size_t>(q)] = 1;
        model.setColumnLower(sp.patchColumn[static_cast<std::size_t>(q)], 1.0);
      }
      for (const int q : batch) zeroOverlaps(q);
      status = resolve();
      if (status != 0 && batch.size() > 1) {
        for (std::size_t i = 1; i < batch.size(); ++i) {
          fixed[static_cast<std::size_t>(batch[i])] = 0;
          model.setColumnLower(sp.patchColumn[static_cast<std::size_t>(batch[i])], 0.0);
        }
        for (const int col : zeroed) model.setColumnUpper(col, 1.0);
        zeroed.clear();
        zeroOverlaps(batch[0]);
        status = resolve();
        rs.batch = 1;
      } else {
        rs.batch = static_cast<int>(batch.size());
      }
      if (status != 0) {
        throw SolverError("patch selection: after fixing patch " + std::to_string(best) + " to 1 (step " +
                          std::to_string(step + 1) + "), the LP is " + clpStatusName(status) +
                          "; rounding failed. Use the exact mode (Cbc) for this instance");
      }
      z = patchValues();
      rs.objective = model.objectiveValue();
      rs.fractional = detail::countFractional(z, tol);
      r.rounding.push_back(rs);
    }
  }
  if (!roundedLocally) {
    r.finalObjective = model.objectiveValue();
    r.patchValue = z;
    for (int p = 0; p < np; ++p) {
      if (z[static_cast<std::size_t>(p)] >= 1 - tol) r.selected.push_back(p);
    }
    r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }

  if (o.exact) {
    const auto t1 = std::chrono::steady_clock::now();
    const CoinData d(ip);
    OsiClpSolverInterface solver;
    solver.messageHandler()->setLogLevel(0);
    solver.loadProblem(d.matrix, d.colLower.data(), d.colUpper.data(), ip.objective.data(), d.rowLower.data(),
                       d.rowUpper.data());
    for (int c = 0; c < ip.numCols(); ++c) {
      if (ip.integer[static_cast<std::size_t>(c)]) solver.setInteger(c);
    }
    CbcModel cbc(solver);
    cbc.setLogLevel(0);
    cbc.messageHandler()->setLogLevel(0);
    cbc.setMaximumSeconds(o.exactTimeLimit);
    cbc.branchAndBound();
    r.exactRun = true;
    if (cbc.isProvenInfeasible()) {
      r.exactStatus = "infeasible";
    } else if (cbc.isProvenOptimal()) {
      r.exactStatus = "optimal";
    } else {
      r.exactStatus = "time limit";
    }
    r.exactBound = cbc.getBestPossibleObjValue();
    if (const double* best = cbc.bestSolution()) {
      r.exactObjective = cbc.getObjValue();
      for (int p = 0; p < np; ++p) {
        if (best[sp.patchColumn[static_cast<std::size_t>(p)]] > 0.5) r.exactSelected.push_back(p);
      }
      r.integralityGap = (r.exactObjective - r.objective) / std::max(1.0, std::abs(r.exactObjective));
    } else if (r.exactStatus != "infeasible") {
      r.exactStatus = "time limit (no integer solution)";
    }
    r.exactSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
  }
  return r;
}

}  // namespace nrg
