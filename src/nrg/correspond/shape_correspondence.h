// Markerless correspondence between two surfaces by hyper NRG-subdivision extraction (Huang,
// Guibas & Mitra 2014, Sec. 4.2): samples on both shapes, the hyper-patch collection, the patch
// selection LP with the vertex term off, then rounds of geometric optimization and re-sampling
// until the extracted structure stops growing; finally a dense map by geodesic multilateration from
// the structure's hyper-vertices, inside the matched triangles (starting from their map) and
// outside them.
#pragma once

#include "nrg/correspond/hyper_patch_collection.h"
#include "nrg/correspond/map_extension.h"
#include "nrg/correspond/patch_map.h"
#include "nrg/geodesic/pairwise_distance_cache.h"
#include "nrg/lp/patch_selection_program.h"
#include "nrg/lp/patch_selection_solver.h"
#include "nrg/mesh/mesh.h"

#include <Eigen/Core>

#include <array>
#include <map>
#include <string>
#include <vector>

namespace nrg {

/// Per-vertex descriptors for pairing samples across shapes: the logarithm of the HKS at the
/// given diffusion lengths sqrt(4t), from `eigenpairs` Laplace–Beltrami eigenpairs
/// (#V × lengths). With `unit` ≤ 0 the lengths are relative to sqrt(surface area) and the HKS is
/// area-normalized: invariant to rigid motion and uniform scale. With `unit` > 0 (mesh units) the
/// lengths are relative to it and the HKS is not normalized, for shapes in the same units whose
/// areas differ (a part against the whole). Nearly invariant to isometric bending either way.
/// Throws InvalidInputError for bad lengths or counts.
[[nodiscard]] Eigen::MatrixXd computeShapeDescriptors(const Mesh& mesh, const std::vector<double>& lengths,
                                                      int eigenpairs, double unit = 0);

/// How computeShapeCorrespondence() relates the sizes of the two shapes.
enum class CorrespondenceScale {
  /// Each shape's lengths count relative to sqrt(its area): complete shapes of any size.
  Area,
  /// Both shapes are in the same units (a cropped or partial scan against the whole, where the
  /// area ratio says nothing about the scale).
  Same,
};

/// Options of computeShapeCorrespondence().
struct CorrespondenceOptions {
  /// Complete (eq. 11 with |H_P(f1)| = |H_P(f2)| = 1: the structure must cover both closed
  /// surfaces) or Partial (eq. 14, ≤ 1 on uniform face samples of both).
  SelectionMode mode = SelectionMode::Partial;
  CorrespondenceScale scale = CorrespondenceScale::Area;  ///< how the shapes' sizes relate
  /// Initial farthest-point samples per shape (with Same scale: on the source, and on the
  /// target in proportion to its area).
  int samples = 200;
  /// Target samples per source sample (≥ 1; with Same scale also times the area ratio). The
  /// target's candidate curves keep the source's d_s and d_max (scaled), so its triangles match
  /// the source's in size while their corners can sit nearer the true images: on a remeshed
  /// copy 2 cut the mean error about threefold against 1.
  double targetDensity = 2.0;
  /// Rounds of extraction at most (1: no geometric optimization); the paper runs 2–4. With the
  /// consensus test a fourth round still grew wolf0 → wolf1 (mean error 0.031 → 0.024).
  int iterations = 4;
  double resample = 0.05;    ///< each later round has this fraction more samples (the paper's 5%)
  double maxDistance = 2.5;  ///< d_max of the candidate curves, relative to each shape's d_s
  /// HKS diffusion lengths of the descriptors, relative to sqrt(area).
  std::vector<double> hksLengths = {0.2, 0.3, 0.4, 0.6, 0.8};
  int eigenpairs = 100;     ///< Laplace–Beltrami eigenpairs of the descriptors
  HyperPatchOptions hyper;  ///< hyper-vertex, hyper-curve and weight options
  /// Partial mode: fraction of each shape's covered cells with a uniqueness row (eq. 14's F*; the
  /// cells are sampled faces, see HyperPatchOptions::cellSpacing).
  double uniquenessFraction = 1.0;
  /// Partial mode: which faces get uniqueness rows (see UniquenessCells).
  UniquenessCells uniqueness = UniquenessCells::Sample;
  /// LP method, rounding, exact certificate. The hyper-patch programs keep whole re-solves in the
  /// rounding: local re-solves one at a time moved 2 of 34 matches of a renumbered copy off their
  /// images (ShapeCorrespondence.RecoversAMovedRenumberedCopy). They fix 64 patches per re-solve:
  /// with pruneInconsistent, on the whole of Table I, 64 gave TOSCA 0.052 / 74.7 % under 0.25 and
  /// SCAPE 0.118 / 67.8 %; without it, 64 gave 0.117 / 75.2 % and 0.159 / 70.8 %, 32 gave 0.113 /
  /// 76.4 % and 0.194 / 65.3 % (all with the dual simplex and drawn batches). The relaxation is
  /// Clp's Idiot crash and primal simplex (LpMethod::Idiot): the first round's program, most of a
  /// pair's time, solves 3.5–7× faster than by the dual simplex, and up to 2.3× faster than by Clp's
  /// automatic choice (Table I: TOSCA 30.6 s per pair against 32.6, SCAPE 30.4 against 34.7, 18 of
  /// the 26 maps unchanged and the others slightly better). The batches grow (growBatch): wolf0 →
  /// wolf1's first rounding takes 4 re-solves instead of 11 (the pair 18 s instead of 34), SCAPE
  /// mesh000 → mesh037's 3 instead of 16 (43 s instead of 101); on Table I, TOSCA 0.057 / 74.7 %
  /// under 0.25 against 0.055 / 75.3 % with drawn batches, SCAPE 0.102 / 71.7 % against 0.117 /
  /// 69.4 %. The re-solves are presolved (presolveResolves): mesh000 → mesh037's rounding 6.5 s
  /// instead of 11.4, Table I at 26.5 s (TOSCA) and 23.5 s (SCAPE) per pair, 16 of the 26 maps
  /// unchanged, extended maps 0.062 / 94.7 % and 0.107 / 87.6 % under 0.25.
  SelectionSolveOptions solve = wholeRounding();

  static SelectionSolveOptions wholeRounding() {
    SelectionSolveOptions o;
    o.method = LpMethod::Idiot;
    o.growBatch = true;
    o.presolveResolves = true;
    o.localRounding = false;
    o.roundingBatch = 64;
    o.decomposeAbove = 0;  // blocks would round locally
    return o;
  }
  /// Geometric optimization: how far (relative to d_s) a matched target sample may move to agree
  /// with the geodesic distances to its matched neighbours.
  double refineRadius = 0.5;
  /// Consensus between rounds: a landmark (a matched source sample's target vertex) stays fixed
  /// in the next round only when its geodesic distances to at least half of the landmarks within
  /// this radius (relative to d_s) agree on both shapes; the others are freed and matched again.
  /// The test runs twice, the second time counting only the landmarks the first kept; a landmark
  /// with fewer than 3 landmarks within the radius is kept, and with fewer than 4 landmarks in
  /// all the test is skipped. A round's locally consistent but misplaced triangles would otherwise
  /// be fixed for good. 0 keeps every landmark. On the blob's remeshed copies at 12 and 18 cells
  /// per cube face (ShapeCorrespondence.FindsRemeshedCopiesAtOtherResolutions) the mean error was
  /// 0.099 and 0.048 without it; on three TOSCA wolf pairs 0.062 against 0.035 with it.
  double consensusRadius = 4.0;
  /// Consensus: two distances agree within this (relative to d_s) plus consensusRelativeTolerance
  /// times the distance. About the distance a landmark can sit from the true image on a vertex,
  /// twice.
  double consensusTolerance = 0.4;
  double consensusRelativeTolerance = 0.1;  ///< consensus: the allowance for non-isometric stretch (fraction)
  /// Each round's structure loses the hyper-patches with a corner that fails the consensus test
  /// (consistentTriangles(): its distances to the structure's other corners within
  /// consensusRadius disagree on the two shapes), before its coverage is measured and its map
  /// made, so it is this coverage that must grow for the rounds to go on; a source vertex no
  /// other triangle covers stays unmatched, and the next round matches it again. Off with
  /// consensusRadius 0; a structure with fewer than 4 corners is kept whole. A locally
  /// consistent region matched to the wrong part is otherwise part of the result: on Table I the
  /// mean error went from 0.117 to 0.052 (TOSCA) and from 0.159 to 0.118 (SCAPE), the fraction
  /// under 0.25 from 75.2 % to 74.7 % and from 70.8 % to 67.8 %, and the mapped fraction from
  /// 88.7 % to 77.0 % and from 88.6 % to 77.6 %.
  bool pruneInconsistent = true;
  /// The pruning also tests the structure's connected components (triangles that share a corner
  /// pair) against each other, after the local test: the largest anchors the structure, another
  /// joins it when at least half of its corners' distances to the anchored corners within
  /// consensusRadius agree on the two shapes (at least 3 such distances), and goes when fewer than
  /// a third agree and the anchored components hold at least 1.5 times its corners; the rest stay.
  /// A component matched to the wrong part agrees with itself, so the local test keeps it: SCAPE
  /// mesh005 → mesh059's legs, swapped left for right, gave 0.277 / 59.6 % under 0.25 (extended
  /// map), and 0.039 / 100 % with this test.
  bool componentConsensus = true;
  /// Shapes that stretch more than consensusRelativeTolerance allows: a round whose pruning keeps
  /// less than consensusLoosenKept of the LP's selection and would end the rounds (its structure
  /// covers no more of the source than the best round so far), while the best covers less than
  /// consensusLoosenCoverage of the source area, is pruned again with consensusRelativeTolerance ×
  /// this factor; when that covers more than the best round, the round is kept so and the pair
  /// goes on with the looser tolerance (for the pruning and the landmarks' consensus). Once per
  /// pair; ≤ 1 turns it off. On Table I it fires on two pairs, TOSCA cat0 → cat6 (its second
  /// round kept 55 of 172 hyper-patches; extended map 0.154 / 77.0 % under 0.25 → 0.059 / 96.8 %,
  /// with 8 extension landmarks) and cat3 → cat2 (its third, 55 of 175; 0.089 / 91.4 % → 0.079 /
  /// 90.7 %). Without the kept fraction's condition it fired on SCAPE mesh009 → mesh070 too (104 of
  /// 220 kept), whose structure then covered more, matched wrong (0.334 / 38.3 % → 0.456 / 24.1 %).
  double consensusLoosenFactor = 2.0;
  double consensusLoosenKept = 0.4;      ///< see consensusLoosenFactor (fraction of the selection)
  double consensusLoosenCoverage = 0.5;  ///< see consensusLoosenFactor (fraction of the source area)
  /// The dense map continues outside the final structure (extendMap(), from the structure's
  /// hyper-vertices as landmarks): those source vertices get a target point marked
  /// MappedPoint::extended, not covered. Off: they stay unmatched. It sets
  /// extension.placeUncovered.
  bool extendMap = true;
  /// The multilateration's radius, landmark count and residual test; with placeCovered (on) it
  /// also places the vertices inside the structure, from their image through the matched
  /// triangles.
  MapExtensionOptions extension;
  int threads = 0;  ///< worker threads; 0 uses every core
};

/// One extraction round.
struct CorrespondenceRound {
  int sourceSamples = 0, targetSamples = 0;
  int hyperVertices = 0, hyperCurves = 0, hyperPatches = 0;
  int selected = 0;           ///< hyper-patches the LP selected (the structure holds selected − pruned)
  double sourceCoverage = 0;  ///< fraction of the source area the structure covers
  double targetCoverage = 0;
  std::string lpStatus;
  bool lpIntegral = false;
  int lpFractional = 0;
  int lpVariables = 0, lpConstraints = 0;
  double lpObjective = 0;
  double lpSeconds = 0;            ///< all LP solves
  double lpRelaxationSeconds = 0;  ///< the first solve (the rest is rounding)
  int lpRoundingSteps = 0;
  /// Landmarks the round made for the next (matched source samples with a target vertex), before
  /// the consensus test, and those the test freed (the next round fixes the rest). Both 0 in the
  /// round that ends the loop; none freed with the test off or with fewer than 4 landmarks.
  int landmarks = 0, landmarksDropped = 0;
  int pruned = 0;                  ///< selected hyper-patches taken out of the structure (pruneInconsistent)
  bool consensusLoosened = false;  ///< this round loosened the consensus tolerance (consensusLoosenFactor)
  double seconds = 0;
};

/// A selected hyper-patch: a source triangle matched to a target triangle, corner by corner.
struct MatchedTriangle {
  std::array<int, 3> source{};                ///< source vertex ids (loop order, inside on the left)
  std::array<int, 3> target{};                ///< the matching target vertex ids, in the same order
  std::vector<int> sourceFaces, targetFaces;  ///< the faces the two triangles enclose
  double score = 0;                           ///< the hyper-patch weight w in [0, 1]
};

/// The correspondence, with its diagnostics.
struct CorrespondenceResult {
  std::vector<int> sourceSamples, targetSamples;  ///< of the last round (vertex ids)
  /// The hyper-vertices of the structure: (source vertex, target vertex), sorted.
  std::vector<std::pair<int, int>> matches;
  std::vector<MatchedTriangle> triangles;  ///< the structure's hyper-patches
  /// Per source vertex: its image (covered: in the structure; extended: by extendMap()), or neither.
  std::vector<MappedPoint> map;
  MapExtensionStats extension;                    ///< the extension's counts (all 0 when off)
  double sourceCoverage = 0, targetCoverage = 0;  ///< area fractions of the final structure
  double spacing = 0;                             ///< mean sample spacing d_s of the last round
  std::vector<CorrespondenceRound> rounds;
  /// The consensus test's distance caches over the pair (one per shape): queries, those met in
  /// the middle, vertices run alone, vertices reused.
  PairwiseDistanceCacheStats sourceDistances, targetDistances;
  std::map<std::string, double> timings;  ///< seconds per stage (the consensus test under "consensus")
};

/// The consensus test between rounds of computeShapeCorrespondence(): per landmark pair
/// (sourceVertices[k] on `source` ↦ targetVertices[k] on `target`), 1 when it keeps the geodesic
/// distances to the landmarks around it: |g_T(t_k, t_j) / scale − g_S(s_k, s_j)| ≤ τ + ρ g_S(s_k,
/// s_j) for at least half of the landmarks j with g_S(s_k, s_j) ≤ r, where r =
/// options.consensusRadius × spacing, τ = options.consensusTolerance × spacing and ρ =
/// options.consensusRelativeTolerance (spacing d_s in source units; scale: target lengths per
/// source length). A landmark with fewer than 3 landmarks within r is kept: there is too little to
/// judge it by. The test runs twice, the second time counting only the landmarks the first kept,
/// so that wrong ones around a right one do not outvote it; a landmark whose neighbours the first
/// pass all dropped goes too. The distances come from the caches when given (each on its mesh;
/// the pipeline keeps one per shape across rounds), else from fresh pairwise geodesics. Throws
/// InvalidInputError for lists of different lengths, vertex ids outside their mesh, bad options, or
/// a cache on another mesh.
[[nodiscard]] std::vector<char> consistentLandmarks(const Mesh& source, const std::vector<int>& sourceVertices,
                                                    const Mesh& target, const std::vector<int>& targetVertices,
                                                    const CorrespondenceOptions& options, double spacing,
                                                    double scale = 1, PairwiseDistanceCache* sourceCache = nullptr,
                                                    PairwiseDistanceCache* targetCache = nullptr);

/// Per matched triangle (source[k] on `source` ↦ target[k] on `target`, k = 0, 1, 2; the other
/// fields are not read), 1 when all three of its corner pairs pass consistentLandmarks() among the
/// triangles' distinct corner pairs (the same spacing and scale) and, with
/// options.componentConsensus, the connected piece of such triangles it belongs to is not dropped
/// by the test between pieces (see CorrespondenceOptions::componentConsensus). Throws
/// InvalidInputError as consistentLandmarks() does, whose caches these are.
[[nodiscard]] std::vector<char> consistentTriangles(const Mesh& source, const Mesh& target,
                                                    const std::vector<MatchedTriangle>& triangles,
                                                    const CorrespondenceOptions& options, double spacing,
                                                    double scale = 1, PairwiseDistanceCache* sourceCache = nullptr,
                                                    PairwiseDistanceCache* targetCache = nullptr);

/// Computes the correspondence from source to target. Both must be oriented manifolds (each
/// component is matched as part of one shape). Throws InvalidInputError for bad options or shapes
/// too small for the sample count, and SolverError when the program cannot be solved (e.g. a
/// complete structure does not exist among the candidates: try Partial).
[[nodiscard]] CorrespondenceResult computeShapeCorrespondence(const Mesh& source, const Mesh& target,
                                                              const CorrespondenceOptions& options = {});

}  // namespace nrg
