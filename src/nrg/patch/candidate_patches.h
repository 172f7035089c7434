// Candidate patches of Sec. 3.1(b)-(d) and their scores (Sec. 4.1): the simple 3- or 4-cycles of
// the curve graph that are valid (Definition 2), perturbed onto mesh edges and region-grown, with
// the inside on the left. The result fills the abstract PatchCollection the LP stage solves.
#pragma once

#include "nrg/mesh/mesh.h"
#include "nrg/patch/candidate_curves.h"
#include "nrg/patch/patch_collection.h"
#include "nrg/patch/patch_score.h"

#include <Eigen/Core>
#include <cstdint>
#include <numbers>
#include <utility>
#include <vector>

namespace nrg {

/// The patch shape: loops of 3 or of 4 curves.
enum class PatchPattern { Triangle = 3, Quad = 4 };

/// Options of computeCandidatePatches().
struct CandidatePatchOptions {
  PatchPattern pattern = PatchPattern::Triangle;  ///< 3-cycles or 4-cycles of the curve graph
  /// Cycles with a corner whose (unsigned) angle deviates from the regular angle α by more than
  /// this are not candidates (radians). It bounds the enumeration, which would otherwise grow with
  /// the cube of the number of curves per sample; its s_shape is exp(−(π/3)²/2σ²) = 0.41 at the
  /// default with σ = π/4. π or more keeps every cycle.
  double maxCornerDeviation = std::numbers::pi / 3;
  /// Where the corner angles look along each curve, as a fraction of its length in [0, 1]. 0 takes
  /// the geodesic's tangent at the corner (the paper's Sec. 4.1). f > 0 takes the chord from the
  /// corner to the curve's point at f × its length, so that roughness near the corner (normal
  /// noise, a sharp bump) does not turn the tangent; the angle is then the chords' angle in space,
  /// on the side of the loop's interior (a reflex corner stays reflex).
  double cornerScale = 0;
  /// Keep a (regular) candidate only when, for every one of its curves, it is among the this-many best
  /// scored candidates on its side of that curve (left or right; ties kept). A patch that K others
  /// out-score on each of its curves is not part of a regular structure, and without this bound
  /// the LP grows with the cube of the curves per sample (100% distractors on a lattice give
  /// ~1,000 quads per sample). 0 keeps every candidate.
  int maxPerCurveSide = 4;
  /// A lattice of n-gons on a closed surface of Euler characteristic χ ≠ 0 has singular points:
  /// its valences v satisfy Σ (η − v) = ηχ (η = 6 for triangles, 4 for quads), so a sphere's quad
  /// lattice has points of valence 3 (a cube's corners, 120° against the regular 90°) and a
  /// genus-2 surface's has points of valence 5 (72°). The patches at such a point rank below
  /// distractor patches on their curve sides and would not reach the LP. On, a candidate on such
  /// a component that scores higher with one corner against the singular angle β = 2π/(η − 1)
  /// (χ > 0) or 2π/(η + 1) (χ < 0) than with every corner against α (PatchScoreInput::
  /// singularAngle) is a singular candidate: it is ranked by that score among the singular
  /// candidates at the same corner (maxPerSingularCorner) instead of on its curve sides. Its
  /// score w_P, which the LP sees, stays the regular one. Off: the paper's pruning.
  bool singularCorners = true;
  /// Singular corners apply only where |β − α| exceeds this (radians): quads (30° on a sphere,
  /// 18° at χ < 0), not triangles (12°, 9°), whose corners at β the regular score already ranks
  /// near the regular ones (s_shape 0.89 at 12°), and where the singular pool only added
  /// candidates in the synthetic study.
  double singularMinDeviation = std::numbers::pi / 12;
  /// Keep a singular candidate only when it is among the this-many best singular candidates at its
  /// singular corner (ties kept). With maxPerCurveSide 0 every candidate is kept.
  int maxPerSingularCorner = 8;
  /// Per-sample descriptors for the edge-consistency term (#samples × k, e.g. the HKS); empty
  /// gives d(c) = 0, s_edge = 1.
  Eigen::MatrixXd sampleDescriptors;
  PatchScoreFunction score;             ///< the regularity score; empty uses regularityScore()
  RegularityScoreOptions scoreOptions;  ///< options of the default score
  int threads = 0;                      ///< worker threads; 0 uses every core
};

/// One candidate patch.
struct CandidatePatch {
  std::vector<int> corners;                 ///< sample indices in loop order, inside on the left
  std::vector<std::pair<int, int>> curves;  ///< (curve id, +1 if the loop runs it a → b); curve k joins corners k, k+1
  std::vector<int> faces;                   ///< the inside P°, mesh face ids, sorted
  double area = 0;                          ///< area of the inside, mesh units²
  /// Interior angle at each corner (radians): the counter-clockwise angle from the outgoing to the
  /// incoming curve, scaled by 2π / (angle sum) at an interior vertex so that angle defects do not
  /// bias it (unscaled at a boundary vertex, where a grid corner has a true 90°).
  std::vector<double> cornerAngles;
  double score = 0;  ///< w_P, every corner against α
  /// w_P with the singular corner against the singular angle (the rank of a singular candidate);
  /// 0 when singularCorner is −1.
  double singularScore = 0;
  /// The corner (index into `corners`) scored against the singular angle, the one farthest from α
  /// (CandidatePatchOptions::singularCorners); −1 when every corner is scored against α.
  int singularCorner = -1;
};

/// Counters of the patch stage. Every enumerated cycle ends in exactly one of the buckets after
/// `cycles`.
struct CandidatePatchStats {
  std::int64_t cycles = 0;         ///< simple cycles of the right length in G
  std::int64_t prunedByAngle = 0;  ///< a corner beyond maxCornerDeviation
  std::int64_t crossing = 0;       ///< two curves meet away from their common end (Definition 2(i))
  std::int64_t notSeparating = 0;  ///< the sides meet (Definition 2(ii)-(iii)), e.g. around a handle
  std::int64_t degenerate = 0;     ///< the perturbed loop collapses
  std::int64_t emptySide = 0;      ///< one side has no face
  std::int64_t dominated = 0;      ///< out-scored on some curve side by maxPerCurveSide others (a
                                   ///< singular candidate: at its corner by maxPerSingularCorner)
  std::int64_t candidates = 0;     ///< the rest: the candidate patches
  std::int64_t singular = 0;       ///< of the candidates, the singular ones (singularCorners)
  double seconds = 0;
};

/// The candidate patches of one pattern.
struct CandidatePatchSet {
  PatchPattern pattern = PatchPattern::Triangle;
  std::vector<CandidatePatch> patches;  ///< in enumeration order (by smallest corner, then the others)
  CandidatePatchStats stats;
};

/// Enumerates, validates and scores the candidate patches over the given curves. Deterministic
/// whatever the thread count.
[[nodiscard]] CandidatePatchSet computeCandidatePatches(const Mesh& mesh, const CandidateCurveSet& curves,
                                                        const CandidatePatchOptions& options = {});

/// The abstract collection the LP stage sees: one vertex per sample (label = mesh vertex), every
/// curve, every patch (cells = mesh faces), incidences built.
[[nodiscard]] PatchCollection makePatchCollection(const Mesh& mesh, const CandidateCurveSet& curves,
                                                  const CandidatePatchSet& patches);

}  // namespace nrg
