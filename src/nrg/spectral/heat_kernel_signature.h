// The heat kernel signature k_t(x, x) = Σ_i exp(−λ_i t) φ_i(x)² (Sun, Ovsjanikov & Guibas 2009).
#pragma once

#include "nrg/spectral/laplace_eigenpairs.h"

#include <Eigen/Core>

#include <vector>

namespace nrg {

/// How to normalize the HKS.
enum class HksNormalization {
  None,  ///< k_t(x, x) as is (units: 1 / mesh units²)
  /// k_t(x, x) times the total surface area (dimensionless). With times given through a length
  /// relative to the mesh (as nrg's defaults are), it is unchanged under uniform scaling.
  Area,
};

/// The diffusion time whose diffusion length sqrt(4t) equals `length` (mesh units): t = length²/4.
/// nrg states HKS time scales this way, as a length relative to the sample spacing d_s.
[[nodiscard]] inline double diffusionTime(double length) {
  return 0.25 * length * length;
}

/// The HKS at each vertex for each time, from a truncated eigenbasis: #V × #times.
/// Throws InvalidInputError for a non-positive time.
[[nodiscard]] Eigen::MatrixXd computeHks(const Eigenbasis& basis, const std::vector<double>& times,
                                         HksNormalization normalization = HksNormalization::None);

/// The truncation term exp(−λ_k t) of the last eigenpair used: a cheap indicator of whether k
/// eigenpairs resolve time t (small values mean the tail of the expansion is negligible).
[[nodiscard]] double hksTailWeight(const Eigenbasis& basis, double time);

}  // namespace nrg
