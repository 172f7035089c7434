// The heat kernel signature k_t(x, x) = Σ_i exp(−λ_i t) φ_i(x)² (Sun, Ovsjanikov & Guibas 2009).
#pragma once

#include "nrg/mesh/mesh.h"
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

/// How the HKS of a mesh is computed (computeMeshHks(), the samples, the edge score's descriptors).
enum class HksMethod {
  /// Heat kernel diagonal by a contour integral of resolvents and selected inversion
  /// (heat_kernel_diagonal.h): the full expansion's value to about 3e-4 at any t, for the cost of
  /// 6 sparse complex factorizations (0.3 s on 10k vertices, 1.6 s on 50k).
  Contour,
  /// Truncated eigen-expansion (eigenpairs below): inaccurate at small t when the tail weight
  /// exp(−λ_k t) is not small (reported in HksSampleResult::tailWeight): 200 pairs are 68% off at
  /// the sampling time of chinese-dragon-10k.
  Eigen,
  /// Heat kernel diagonal by the Lanczos Gauss rule per vertex (heat_kernel_diagonal.h): the full
  /// expansion's value to about 1e-4 at any t, at a cost per vertex that grows with the cube of
  /// sqrt(λ t) (about 9 s on 10k vertices at the sampling time; minutes on 50k).
  Lanczos,
  /// Heat kernel diagonal by Chebyshev probing (heat_kernel_diagonal.h): within 1% of the full
  /// expansion at any t, at a cost that grows with sqrt(λ_max t) and the number of probes.
  Probing,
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

/// Options of computeMeshHks().
struct HksOptions {
  HksMethod method = HksMethod::Contour;  ///< see HksMethod
  int eigenpairs = 200;                   ///< eigenpairs of the expansion (HksMethod::Eigen)
  HksNormalization normalization = HksNormalization::None;
  int threads = 0;  ///< worker threads of the heat kernel diagonal; 0 = all cores
};

/// The HKS of a mesh at each time (#V × #times) by `options.method`. Throws InvalidInputError for
/// a non-positive time, and SolverError when the solver misses its tolerance (the eigensolver,
/// or a vertex's Lanczos rule).
[[nodiscard]] Eigen::MatrixXd computeMeshHks(const Mesh& mesh, const std::vector<double>& times,
                                             const HksOptions& options = {});

}  // namespace nrg
