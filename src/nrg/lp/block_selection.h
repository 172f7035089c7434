// Internal: the local programs of solveSelection(): rounding with local re-solves, and the
// relaxation of a large partial program by overlapping blocks of its patches.
#pragma once

#include "nrg/lp/patch_selection_solver.h"

#include <optional>
#include <vector>

namespace nrg::detail {

/// True when solveSelection() may split this program into blocks: partial mode, more candidate
/// patches than `options.decomposeAbove` (> 0), and the all-zero point feasible. Whether it does
/// depends on the blocks' overlap, which solveSelectionByBlocks() measures.
[[nodiscard]] bool decomposesSelection(const SelectionProgram& program, const SelectionSolveOptions& options);

/// The rounding of Sec. 3.4 with local re-solves (SelectionSolveOptions::localRounding), from
/// `relaxation`, the whole program's column values. Fills `result`'s rounding steps, selection,
/// patch values and final objective. Throws SolverError when a re-solve fails.
void roundLocally(const SelectionProgram& program, const PatchCollection& collection,
                  const SelectionSolveOptions& options, const std::vector<double>& relaxation, SelectionResult& result);

/// The relaxation and rounding of eq. 14 by blocks (see SelectionSolveOptions::decomposeAbove).
/// The patches are split into blocks of about `options.blockPatches` by breadth-first growth
/// over the program's rows. A block's program frees its own patches, every patch sharing a row
/// with one of them, and the auxiliary columns of their rows; every other column keeps its
/// current value. Every iterate is feasible for the whole program.
///   1. Relaxation: starting from z = 0, each sweep solves the blocks in turn (block coordinate
///      descent); the objective never rises.
///   2. Rounding with local re-solves, as roundLocally().
/// Returns nullopt, having solved nothing, when the blocks' programs together hold more than
/// `options.maxBlockOverlap` times the program's columns; `overlap` receives that ratio.
/// Throws SolverError when a block's program fails.
[[nodiscard]] std::optional<SelectionResult> solveSelectionByBlocks(const SelectionProgram& program,
                                                                    const PatchCollection& collection,
                                                                    const SelectionSolveOptions& options,
                                                                    double& overlap);

}  // namespace nrg::detail
