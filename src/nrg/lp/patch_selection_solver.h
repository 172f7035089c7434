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
  /// Clp's own choice from the program's shape (ClpSolve::automatic). On small programs and on
  /// bench_lp's lattices (more rows than columns) it takes the dual simplex's time; on the
  /// correspondence's hyper-patch programs (2.7 columns per row) it runs the Idiot crash (an
  /// approximate augmented-Lagrangian start) and the primal simplex, 3–4× faster to the same
  /// optimum (TOSCA wolf0 → wolf1's first program: 20,427 columns, 7,591 rows, 6.6 s against
  /// 18.7 s; SCAPE mesh000 → mesh037's, in Clp alone: 11.5 s against 43.9 s), and Table I's
  /// maps stay the same on 19 of its 26 pairs. It is no general win: on a planar lattice
  /// collection of 3 columns per row it took 8× the dual's time and ended at another optimal
  /// vertex, a fractional one (PatchSelection.AutomaticAndIdiotReachTheDualOptimum).
  Automatic,
  /// Clp's Idiot crash (an approximate start by a penalty method whose weight falls pass by
  /// pass) for 50 passes, from the starting weight Clp gives 50 or more, then the primal simplex:
  /// what Automatic does on the hyper-patch programs, without its choice of passes. On the first
  /// programs of eight Table I pairs (in Clp alone) it took 0.43–0.98× Automatic's time to the
  /// same optimum: SCAPE mesh000 → mesh037 5.9 s against 11.2 s, mesh005 → mesh059 5.7 against
  /// 13.1, TOSCA wolf0 → wolf1 5.4 against 6.6, cat0 → cat6 2.7 against 3.3. Fewer passes start
  /// from a lower weight and took 3–6× longer (40 passes: 34–40 s). Programs of fewer than
  /// 12,000 columns are solved as by Automatic, which was as fast or faster there (SCAPE mesh002
  /// → mesh055 with fewer samples: 6,498 columns 0.54 s against 0.70, 11,045 columns 1.75 s
  /// against 1.87, 15,630 columns 3.2 s against 2.6).
  Idiot,
};

/// LpMethod::Idiot runs its crash on programs of at least this many columns (below, Automatic).
inline constexpr int kIdiotMinColumns = 12000;

/// Options of solveSelection().
struct SelectionSolveOptions {
  LpMethod method = LpMethod::DualSimplex;
  double integralityTolerance = 1e-6;  ///< a value within this of 0 or 1 counts as integral
  bool round = true;                   ///< round a fractional solution (Sec. 3.4)
  int maxRoundingSteps = 100000;       ///< a safety bound on rounding steps
  /// Fractional patches fixed per rounding re-solve: the best one (the paper's step) plus others
  /// that share no cell with it, by decreasing value; a batch that makes the program infeasible
  /// falls back to the single best. 0 (the default) is 1 with local re-solves, the paper's
  /// procedure, and 32 with whole ones, which are expensive. Larger batches save re-solves and
  /// lose objective (stanford-dragon-50k's first quad program, from the same relaxation: whole
  /// re-solves of 32 ended at −296.3, local ones of 1 at −295.1).
  int roundingBatch = 0;
  /// Whole re-solves only: a batch grows as the paper's sequence of single steps would on the
  /// current values, each next patch the best fractional one next to the selection or to the
  /// batch so far (sharing no cell with the batch), instead of being drawn from the patches next
  /// to the selection alone. Those overlap each other, which limited wolf0 → wolf1's first
  /// rounding to batches of 7–24 and 11 re-solves; grown, it takes 4.
  bool growBatch = false;
  /// Whole re-solves only: each rounding re-solve runs `method` again with Clp's presolve, which
  /// takes out the columns the step fixed (the batch at 1, its overlaps at 0) and what they
  /// decide, instead of the dual simplex warm-started on the whole program. Fixing a batch
  /// decides much of these programs: on the first programs of five Table I pairs (in Clp alone,
  /// 64 per batch) the three re-solves took 0.17–0.6× the warm dual's time (SCAPE mesh000 →
  /// mesh037 2.0 s against 11.9, TOSCA wolf0 → wolf1 5.7 against 9.3); the optimum of each
  /// re-solve is the same, and the vertex it ends at may differ.
  bool presolveResolves = false;
  /// Partial mode: after each rounding step, re-solve only the program of the fixed patches'
  /// neighbourhood (`roundingHops` rows deep; the other columns keep their values) instead of
  /// the whole one. Complete mode always re-solves the whole program: its curve equalities have
  /// no deviation columns, so a local re-solve could be infeasible where the whole one is not.
  bool localRounding = true;
  int roundingHops = 2;  ///< depth of a local re-solve, in rows crossed from the fixed patches (≥ 1)
  /// A partial program with more candidate patches than this is solved by overlapping blocks
  /// of `blockPatches` patches each (block coordinate descent, then local rounding; see
  /// SelectionResult::blocks), when those blocks are loosely coupled (`maxBlockOverlap`): its
  /// first relaxation is then a feasible point of the LP, not its optimum, and its rounding is
  /// local whatever `localRounding` says. 0 solves every program whole, and so does an `exact`
  /// run. Blocks win on large smeared programs (stanford-dragon-50k's first round: 13,092 and
  /// 7,722 candidates, 27–36 s of whole dual simplex for the quads, 3.5 s in 19 blocks).
  int decomposeAbove = 5000;
  /// Blocks are used only when their programs together hold at most this many times the
  /// program's columns (SelectionResult::blockOverlap; 0 = no limit; below 1, never, as every
  /// column is in some block's program). A block's program holds its own patches and the ring of
  /// patches sharing a row with them, so the ratio is about 1 + ring/own: it falls as blocks
  /// grow (`blockPatches`). With blocks of 400 it is 1.9–2.2 on the programs of the scanned
  /// meshes (stanford-dragon-50k's first round: 2.0 and 2.2; chinese-dragon-10k and gargoyle,
  /// measured with a lower `decomposeAbove`), and 2.8–5.9 on the tests' dense lattices with
  /// distractors, where a block's program is a third to a half of the whole, blocks cost
  /// several times the whole dual simplex (a torus: 2.7 s whole, 9 s of blocks) and their
  /// descent can stall. Clean lattices of 5,000–20,000 patches measure 1.5–1.6 and are split;
  /// their relaxation by blocks comes within 0.01% of the optimum, in about 1.5–2× the time.
  double maxBlockOverlap = 2.5;
  int blockPatches = 400;      ///< candidate patches of a block's own (it also frees their neighbours)
  int blockSweeps = 1;         ///< at most this many relaxation sweeps over the blocks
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
  /// 0 when the program was solved whole. Else the number of blocks it was solved by: then
  /// `objective` is the value the block sweeps reached (at or above the LP optimum, which was
  /// not computed), `iterations` sums the blocks' simplex iterations, and `status` "optimal"
  /// means every block's program was solved.
  int blocks = 0;
  int sweeps = 0;  ///< relaxation sweeps over the blocks run
  /// When decomposesSelection() held (more than `decomposeAbove` candidates, partial mode, not
  /// exact; else 0): Σ over the blocks of their free columns / the program's columns, which
  /// decided whether blocks were used (see SelectionSolveOptions::maxBlockOverlap). The time of
  /// measuring it counts in `seconds`, not in `relaxationSeconds`.
  double blockOverlap = 0;
  // Exact mode (Cbc):
  bool exactRun = false;
  std::string exactStatus;    ///< "optimal", "time limit", "infeasible"
  double exactObjective = 0;  ///< best integer objective found
  double exactBound = 0;      ///< Cbc's lower bound
  double integralityGap = 0;  ///< (integer optimum − LP bound) / max(1, |integer optimum|)
  double exactSeconds = 0;
  std::vector<int> exactSelected;  ///< patches of Cbc's best integer solution
};

/// Throws InvalidInputError when an option is out of range (solveSelection() checks this first;
/// callers that do much work before it can check at their own entry).
void validateSelectionSolveOptions(const SelectionSolveOptions& options);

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
