// Solving the patch-selection programs: the LP relaxation with COIN-OR Clp, the rounding of
// Sec. 3.4 when it is fractional, and an exact certificate by Cbc branch and bound.
#pragma once

#include "nrg/lp/patch_selection_program.h"

#include <string>
#include <vector>

namespace nrg {

/// The LP algorithm.
enum class LpMethod {
  DualSimplex,  ///< Clp's dual simplex (the default: fastest on these programs, see bench_lp)
  Barrier,      ///< Clp's interior point method with crossover
};

/// Options of solveSelection().
struct SelectionSolveOptions {
  LpMethod method = LpMethod::DualSimplex;
  double integralityTolerance = 1e-6;  ///< a value within this of 0 or 1 counts as integral
  bool round = true;                   ///< round a fractional solution (Sec. 3.4)
  int maxRoundingSteps = 100000;       ///< a safety bound on rounding steps
  /// Fractional patches fixed per rounding re-solve: the best one (the paper's step) plus others
  /// that share no cell with it, by decreasing value. 1 is the paper's procedure exactly; a batch
  /// that makes the program infeasible falls back to the single best.
  int roundingBatch = 32;
  bool exact = false;          ///< also solve the integer program with Cbc
  double exactTimeLimit = 60;  ///< seconds for Cbc
};

/// One rounding step: the patch fixed to 1 and the LP after re-solving.
struct RoundingStep {
  int patch = -1;        ///< the best fractional patch fixed at this step
  int batch = 1;         ///< patches fixed at this step (see SelectionSolveOptions::roundingBatch)
  double value = 0;      ///< its LP value before fixing
  double objective = 0;  ///< the objective after re-solving
  int fractional = 0;    ///< fractional patch variables after re-solving
};

/// The outcome, with the diagnostics users and tools read.
struct SelectionResult {
  std::vector<double> patchValue;  ///< z_P of the relaxation (after rounding, if it ran)
  std::vector<int> selected;       ///< patches with z_P = 1, increasing
  std::string status;              ///< "optimal" (or the Clp status of the failure)
  double objective = 0;            ///< of the first relaxation
  double finalObjective = 0;       ///< after rounding (equals objective when integral)
  int iterations = 0;              ///< simplex or barrier iterations of the first solve
  double seconds = 0;              ///< wall time of all LP solves
  double relaxationSeconds = 0;    ///< wall time of the first solve (the rest is rounding)
  int fractional = 0;              ///< fractional patch variables in the first relaxation
  bool integral = false;           ///< the first relaxation was integral (within tolerance)
  std::vector<RoundingStep> rounding;
  int variables = 0, constraints = 0;
  // Exact mode (Cbc):
  bool exactRun = false;
  std::string exactStatus;    ///< "optimal", "time limit", "infeasible"
  double exactObjective = 0;  ///< best integer objective found
  double exactBound = 0;      ///< Cbc's lower bound
  double integralityGap = 0;  ///< (integer optimum − LP bound) / max(1, |integer optimum|)
  double exactSeconds = 0;
  std::vector<int> exactSelected;  ///< patches of Cbc's best integer solution
};

/// Solves the relaxation (and rounds, and certifies, as asked). Throws SolverError when the
/// relaxation is infeasible or unbounded, or rounding reaches an infeasible program.
[[nodiscard]] SelectionResult solveSelection(const SelectionProgram& program, const PatchCollection& collection,
                                             const SelectionSolveOptions& options = {});

/// Solves a plain LP relaxation of any IntegerProgram with Clp; returns the column values.
/// Throws SolverError unless optimal. `objective` receives the optimum when non-null.
[[nodiscard]] std::vector<double> solveLpRelaxation(const IntegerProgram& program,
                                                    LpMethod method = LpMethod::DualSimplex,
                                                    double* objective = nullptr);

/// Lower-case name of a method ("dual", "barrier").
[[nodiscard]] const char* lpMethodName(LpMethod m);

}  // namespace nrg
