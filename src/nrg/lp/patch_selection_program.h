// The integer programs that select patches from a candidate collection: the complete program of
// eq. 11 and the partial program of eq. 14 (Huang, Guibas & Mitra 2014, Sec. 3.3).
#pragma once

#include "nrg/lp/integer_program.h"
#include "nrg/patch/patch_collection.h"

#include <vector>

namespace nrg {

/// Which program to build.
enum class SelectionMode {
  Complete,  ///< eq. 11: curve equalities, uniqueness at one cell f_0 per cell group
  Partial,   ///< eq. 14: weighted curve penalties, uniqueness ≤ 1 on a uniform sample F* of cells
};

/// Which cells carry the partial program's uniqueness constraints Σ_{P ∋ f} z_P ≤ 1.
enum class UniquenessCells {
  /// The paper's eq. 13 only: a uniform sample F* of the covered cells.
  Sample,
  /// The sample plus, for every pair of overlapping candidates, the first cell they share. Then
  /// no two overlapping patches can both be selected (Prop. 3 holds for integral solutions),
  /// with far fewer rows than one per face.
  SampleAndOverlaps,
};

/// The reward of selecting a patch, the −cost of its z_P.
enum class PatchReward {
  /// The paper's w_P. Then k small patches earn k times one large one, so a distractor inside a
  /// true patch (splitting it) pays.
  Score,
  /// w_P · (area_P / Ā + γ) / (1 + γ), with Ā the median candidate area and γ = `countWeight`:
  /// mostly the regular area covered, so that distractors splitting a patch gain nothing; the
  /// small count term γ breaks the tie between a lattice and its coarser super-lattice (a 2×1
  /// quad of right angles) in favour of the finer one. A patch of median area earns w_P, so the
  /// vertex and curve terms keep their scale. Falls back to Score when no candidate has a
  /// positive area.
  ScoreTimesArea,
};

/// Options of buildSelectionProgram(). Defaults are the paper's, except `uniqueness` and `reward`.
struct SelectionProgramOptions {
  SelectionMode mode = SelectionMode::Partial;
  double lambdaV = 1.0;  ///< λ_v, weight of the vertex regularity term (0 turns the term and x_v off)
  double lambdaC = 0.5;  ///< λ_c, weight of the curve term (partial mode)
  double eta = 6.0;      ///< canonical valence η: 6 for triangular, 4 for quadrilateral patches
  /// Euler's formula forces Σ_v (η − valence(v)) = η χ on any tri or quad lattice that covers a
  /// closed surface of Euler characteristic χ: a sphere's triangles need 12 vertices of valence 5
  /// (χ = 2), a cube's quads 8 of valence 3. When true, the vertex term (eq. 8) pays nothing for
  /// up to η χ units of deficit on each closed surface with χ > 0 (PatchCollection::closedEuler),
  /// at most one per vertex: a lattice that covers the sphere with such defects then has
  /// λ_v R_v = 0, the condition of Corollary 2 (which is proved for eq. 11 without these units,
  /// so it motivates the change rather than guaranteeing integrality). A structure that covers
  /// only part of the surface has no forced defect; there the free units go to the deficits of
  /// its own border vertices, a bonus of at most η χ λ_v w_v for the whole structure. Defects
  /// of two units (an octahedron's valence-4 vertices) stay half charged. Surfaces of χ ≤ 0 (a
  /// torus needs no defect; genus g ≥ 2 needs η(2g − 2) units of excess, whose freedom would let
  /// patches through distractors in) and surfaces with boundary keep eq. 8. False gives eq. 8
  /// everywhere.
  bool forcedDefectsFree = true;
  /// Fraction of the cells in F* (eq. 13, partial mode): a uniform stride sample of the cells
  /// some patch covers, per cell group.
  double uniquenessFraction = 0.05;
  int sampleOffset = 0;  ///< offset of the stride sample (a seed, for reproducible variation)
  /// Cells with uniqueness rows in partial mode (complete mode always uses f_0 per cell group).
  UniquenessCells uniqueness = UniquenessCells::SampleAndOverlaps;
  PatchReward reward = PatchReward::ScoreTimesArea;  ///< the patch term of eq. 11 / eq. 14
  /// γ of PatchReward::ScoreTimesArea (≥ 0). Splitting a patch into k parts of score w' pays
  /// only when w' (1 + kγ) > w (1 + γ). detectStructure's choice between patterns breaks near
  /// ties with the same γ, whatever the reward.
  double countWeight = 0.05;
};

/// A built program and the meaning of its columns.
struct SelectionProgram {
  IntegerProgram program;
  SelectionMode mode = SelectionMode::Partial;
  std::vector<int> patchColumn;     ///< z_P column of each patch
  std::vector<double> patchReward;  ///< −cost of each z_P (see PatchReward)
  /// x_v column of each vertex, or -1 where the vertex term is absent (λ_v = 0, w_v = 0 or no
  /// incident patch: x_v would have no cost and no row it could violate)
  std::vector<int> vertexColumn;
  std::vector<double> vertexWeight;  ///< resolved w_v
  /// The forced-defect budget rows Σ u_v ≤ ηχ, one per closed surface with χ > 0
  /// (forcedDefectsFree). Each couples every vertex of its surface, so local programs (block
  /// relaxation, local rounding) take such a row with the units outside them kept at their values.
  std::vector<int> budgetRows;
  std::vector<double> curveWeight;  ///< resolved w_c (partial) or 1 (complete, interior curves)
  /// f_0 per group (complete) or F* (partial; a cell whose set of covering patches repeats an
  /// earlier row's is left out, as its row would add nothing)
  std::vector<int> uniquenessCells;
  /// Every pair of overlapping patches shares a uniqueness row (partial mode with
  /// UniquenessCells::SampleAndOverlaps, or with a row on every covered cell, as a uniqueness
  /// fraction of 1 gives), so no two of them can both be at 1.
  bool overlapsExcluded = false;
};

/// Builds eq. 11 or eq. 14 over a collection whose incidences are built. Each |·| term becomes an
/// auxiliary column t ≥ 0 with two rows t ≥ ±(…). Variables z_P, x_v are binary, relaxed to
/// [0, 1] by the LP solver. Throws InvalidInputError for bad options, an empty collection, or a
/// complete program whose cell groups no patch covers.
[[nodiscard]] SelectionProgram buildSelectionProgram(const PatchCollection& collection,
                                                     const SelectionProgramOptions& options = {});

}  // namespace nrg
