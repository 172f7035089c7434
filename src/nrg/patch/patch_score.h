// Regularity scores w_P of candidate patches (Sec. 4.1): shape and edge consistency. The score is
// pluggable ("any computable definition of regularity", Sec. 6); this is the paper's.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <functional>
#include <numbers>
#include <span>
#include <utility>
#include <vector>

namespace nrg {

struct CandidateCurveSet;

/// What a score function sees of one candidate patch (all in the patch's loop order, inside on
/// the left).
struct PatchScoreInput {
  std::span<const int> corners;                 ///< sample indices
  std::span<const std::pair<int, int>> curves;  ///< (curve id, sign); curve k joins corners k, k+1
  std::span<const double> cornerAngles;         ///< interior angles (radians, intrinsic, see below)
  std::span<const double> curveDistances;       ///< d(c) ∈ [0, 1] of each loop curve
  double area = 0;                              ///< inside area, mesh units²
  /// The interior angle at a singular point of the lattice the patch's surface needs (radians):
  /// 2π/(η − 1) on a closed surface of χ > 0, 2π/(η + 1) of χ < 0; 0 when it needs none. The
  /// candidate stage calls the score with 0, for w_P, and then with the angle, to rank singular
  /// candidates (CandidatePatchOptions::singularCorners).
  double singularAngle = 0;
};

/// A regularity score: larger is better, ≥ 0.
using PatchScoreFunction = std::function<double(const PatchScoreInput&)>;

/// Options of the paper's score.
struct RegularityScoreOptions {
  double sigma = std::numbers::pi / 4;  ///< σ of s_shape (radians)
};

/// The index of the corner whose angle deviates most from the regular angle α = π − 2π/n (the
/// first of equal ones); 0 for no corners.
[[nodiscard]] std::size_t farthestFromRegular(std::span<const double> cornerAngles);
/// s_shape = exp(−a_P² / 2σ²), a_P the largest deviation of a corner angle from the regular angle
/// α = π − 2π/n (π/3 for triangles, π/2 for quads). With a singular angle β > 0, one corner may
/// deviate from β instead (the corner of a singular point: a cube's 120° among quads), and a_P is
/// the smaller of the two maxima.
[[nodiscard]] double shapeScore(std::span<const double> cornerAngles, const RegularityScoreOptions& options = {},
                                double singularAngle = 0);
/// s_edge = min over the loop's curves of 1 − d(c) (1 for no curves).
[[nodiscard]] double edgeScore(std::span<const double> curveDistances);
/// w_P = s_shape · s_edge (Sec. 4.1), s_shape with the patch's singular angle.
[[nodiscard]] double regularityScore(const PatchScoreInput& patch, const RegularityScoreOptions& options = {});

/// d(c) for every curve: the relative difference of the samples' descriptors (#samples × k, e.g.
/// the HKS at k times) at the curve's ends, max_k |x_a,k − x_b,k| / max(|x_a,k|, |x_b,k|), in
/// [0, 1]. (A difference relative to the range over all samples would call the inner and outer
/// rows of a torus lattice dissimilar: their HKS differ by a few percent, which is the whole
/// range.) All zeros when the matrix is empty. Throws InvalidInputError on a row count that does
/// not match the samples.
[[nodiscard]] std::vector<double> curveDescriptorDistances(const CandidateCurveSet& curves,
                                                           const Eigen::MatrixXd& sampleDescriptors);

}  // namespace nrg
