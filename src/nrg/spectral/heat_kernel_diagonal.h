// The heat kernel diagonal k_t(x, x) without truncating the eigen-expansion: Chebyshev
// polynomials of the heat operator exp(−t M⁻¹L), applied to probing vectors.
#pragma once

#include "nrg/mesh/mesh.h"
#include "nrg/spectral/laplacian.h"

#include <Eigen/Core>

#include <vector>

namespace nrg {

/// Options of computeHeatKernelDiagonal().
struct HeatKernelDiagonalOptions {
  /// Vertices probed together are at least this far apart (Euclidean), relative to the
  /// diffusion length sqrt(4t), or to the mean edge length when that is longer. Cross-talk
  /// between them is about exp(−separation²) each.
  double separation = 3.5;
  /// Chebyshev coefficients are kept while they exceed this, relative to the first (dimensionless).
  double tolerance = 1e-10;
  int maxDegree = 2000;   ///< a safety bound on the polynomial degree
  int blockColumns = 32;  ///< probing vectors handled per block (memory: #V × 3 × blockColumns doubles)
  int threads = 0;        ///< blocks run in parallel on this many threads; 0 = all cores
  LaplacianOptions laplacian;
};

/// Diagnostics of one time.
struct HeatKernelDiagonalInfo {
  double time = 0;
  int degree = 0;  ///< Chebyshev degree used
  int probes = 0;  ///< probing vectors (colours)
};

/// The result: #V × #times, k_t(x, x) in 1 / mesh units² (the same quantity as computeHks()
/// with every eigenpair).
struct HeatKernelDiagonal {
  Eigen::MatrixXd values;
  std::vector<HeatKernelDiagonalInfo> info;
  double lambdaMax = 0;  ///< the spectral bound used (Gershgorin on M⁻¹L)
  double seconds = 0;
};

/// k_t(x, x) for each time, by Chebyshev approximation of exp(−t M⁻¹L) (uniform accuracy over
/// the whole spectrum, so small t is as accurate as large t) applied to sums of vertex deltas
/// that are far apart. Throws InvalidInputError for non-positive times.
[[nodiscard]] HeatKernelDiagonal computeHeatKernelDiagonal(const Mesh& mesh, const std::vector<double>& times,
                                                           const HeatKernelDiagonalOptions& options = {});

}  // namespace nrg
