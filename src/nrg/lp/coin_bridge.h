// Internal: moving IntegerProgram data into COIN-OR's loaders. Include only from .cpp files.
#pragma once

#include "nrg/lp/integer_program.h"
#include "nrg/lp/patch_selection_solver.h"

#include <ClpSimplex.hpp>
#include <ClpSolve.hpp>
#include <CoinPackedMatrix.hpp>

#include <string>
#include <vector>

namespace nrg::coin {

/// ±infinity as COIN-OR spells it.
inline double toCoin(double x) {
  if (x == IntegerProgram::kInf) return COIN_DBL_MAX;
  if (x == -IntegerProgram::kInf) return -COIN_DBL_MAX;
  return x;
}

/// COIN-OR's infinities back to ±infinity.
inline double fromCoin(double x) {
  if (x >= COIN_DBL_MAX) return IntegerProgram::kInf;
  if (x <= -COIN_DBL_MAX) return -IntegerProgram::kInf;
  return x;
}

/// The program's data in the forms COIN-OR loaders take.
struct CoinData {
  CoinPackedMatrix matrix;
  std::vector<double> colLower, colUpper, rowLower, rowUpper;
  explicit CoinData(const IntegerProgram& p)
      : matrix(true, p.entryRow.data(), p.entryCol.data(), p.entryValue.data(), p.numEntries()) {
    matrix.setDimensions(p.numRows(), p.numCols());
    for (double x : p.colLower) colLower.push_back(toCoin(x));
    for (double x : p.colUpper) colUpper.push_back(toCoin(x));
    for (double x : p.rowLower) rowLower.push_back(toCoin(x));
    for (double x : p.rowUpper) rowUpper.push_back(toCoin(x));
  }
};

/// Loads the program into a Clp model, silenced.
inline void loadClp(ClpSimplex& model, const IntegerProgram& p) {
  const CoinData d(p);
  model.setLogLevel(0);
  model.loadProblem(d.matrix, d.colLower.data(), d.colUpper.data(), p.objective.data(), d.rowLower.data(),
                    d.rowUpper.data());
}

/// Runs the chosen method from scratch, with Clp's presolve; returns Clp's status (0 optimal,
/// 1 infeasible, 2 unbounded, ...).
inline int runClp(ClpSimplex& model, LpMethod method) {
  ClpSolve options;
  options.setPresolveType(ClpSolve::presolveOn);
  options.setSpecialOption(2, 1);  // no SIGINT handler: it is process-wide, and programs run concurrently
  if (method == LpMethod::Idiot && model.numberColumns() >= kIdiotMinColumns) {
    options.setSolveType(ClpSolve::usePrimal);
    options.setSpecialOption(1, 2, 50);  // the Idiot crash for 50 passes (see LpMethod::Idiot)
  } else {
    options.setSolveType(method == LpMethod::Barrier       ? ClpSolve::useBarrier
                         : method == LpMethod::DualSimplex ? ClpSolve::useDual
                                                           : ClpSolve::automatic);
  }
  model.initialSolve(options);
  return model.status();
}

/// Re-solves after a bound change, warm-started from the current basis (dual simplex).
inline int resolveClp(ClpSimplex& model) {
  model.dual();
  return model.status();
}

/// A readable name of Clp's status.
inline std::string clpStatusName(int status) {
  switch (status) {
    case 0: return "optimal";
    case 1: return "infeasible";
    case 2: return "unbounded";
    case 3: return "stopped at the iteration limit";
    default: return "failed (solver error)";
  }
}

}  // namespace nrg::coin
