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
  /// Keep a candidate only when, for every one of its curves, it is among the this-many best
  /// scored candidates on its side of that curve (left or right; ties kept). A patch that K others
  /// out-score on each of its curves is not part of a regular structure, and without this bound
  /// the LP grows with the cube of the curves per sample (100% distractors on a lattice give
  /// ~1,000 quads per sample). 0 keeps every candidate.
  int maxPerCurveSide = 4;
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
  double score = 0;  ///< w_P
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
  std::int64_t dominated = 0;      ///< out-scored on some curve side by maxPerCurveSide others
  std::int64_t candidates = 0;     ///< the rest: the candidate patches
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
