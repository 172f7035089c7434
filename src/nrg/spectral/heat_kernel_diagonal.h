// The heat kernel diagonal k_t(x, x) without truncating the eigen-expansion: a contour integral of
// resolvents whose diagonals come from selected inversion, Gauss quadrature by Lanczos from each
// vertex, or Chebyshev polynomials of the heat operator exp(−t M⁻¹L) applied to probing vectors.
#pragma once

#include "nrg/mesh/mesh.h"
#include "nrg/spectral/heat_kernel_signature.h"
#include "nrg/spectral/laplacian.h"

#include <Eigen/Core>

#include <vector>

namespace nrg {

/// How computeHeatKernelDiagonal() evaluates k_t(x, x).
enum class HeatKernelDiagonalMethod {
  /// exp(−tλ) as the trapezoid rule of Cauchy's integral on a parabolic Hankel contour (Weideman
  /// & Trefethen 2007): a sum of `contourPairs` conjugate pairs of resolvents, so that
  /// k_t(x, x) = Σ_k Re(w_k [(z_k M + t L)⁻¹]_xx). The diagonal of each complex symmetric
  /// resolvent comes from a sparse LDLᵀ and selected inversion (SparseInverseDiagonal): the cost
  /// is that of `contourPairs` complex factorizations per time, whatever t, done up to four at
  /// a time in one walk of their shared pattern.
  Contour,
  /// Per vertex x, Lanczos on S = M^(−1/2) L M^(−1/2) started at the unit vector of x: its
  /// tridiagonal T_j gives the Gauss rule e_xᵀ exp(−tS) e_x ≈ e_1ᵀ exp(−tT_j) e_1 (Golub & Meurant),
  /// whose j-step Krylov space lives on the j-ring of x. Steps grow with sqrt(t λ) only where
  /// the spectral measure of x needs them, so small t costs a few rings per vertex.
  Lanczos,
  /// Chebyshev approximation of exp(−t M⁻¹L) on the whole spectrum, applied to sums of vertex
  /// deltas that are far apart (the cross-check of the Lanczos rule).
  ChebyshevProbing,
};

/// Options of computeHeatKernelDiagonal().
struct HeatKernelDiagonalOptions {
  HeatKernelDiagonalMethod method = HeatKernelDiagonalMethod::Contour;
  /// Contour: conjugate pairs of quadrature nodes, 3 to 12. The largest error of the rule for
  /// e^(−x) on x ≥ 0 is 4e-4 at 3, 2.2e-6 at 5, 3.5e-7 at 6, 8.8e-9 at 8 and 1.6e-12 at 12 (an
  /// absolute error per eigenmode, which decays like 1/x for large x).
  int contourPairs = 6;
  /// Lanczos: a vertex stops when one more step changes its Gauss rule by less than this,
  /// relative, at every time. The rule increases towards the exact value, and its remaining error
  /// is larger than the last change: at 1e-6 it was 1.1e-4 on chinese-dragon-10k at the sampling
  /// time, at 1e-8 it was 1e-6 (see the issue notes).
  double quadratureTolerance = 1e-6;
  int maxLanczosSteps = 400;  ///< Lanczos: a safety bound on the steps per vertex
  // Chebyshev probing:
  /// Vertices probed together are at least this far apart (Euclidean), relative to the
  /// diffusion length sqrt(4t), or to the mean edge length when that is longer. Cross-talk
  /// between them is about exp(−separation²) each.
  double separation = 3.5;
  /// Chebyshev coefficients are kept while they exceed this, relative to the first (dimensionless).
  double tolerance = 1e-10;
  int maxDegree = 2000;   ///< a safety bound on the polynomial degree
  int blockColumns = 32;  ///< probing vectors handled per block (memory: #V × 3 × blockColumns doubles)
  /// Resolvents (contour: in passes of up to four, and at least as many passes as threads),
  /// vertices (Lanczos) or blocks (probing) run in parallel on this many threads; 0 = all cores.
  int threads = 0;
  LaplacianOptions laplacian;
};

/// Diagnostics of one time.
struct HeatKernelDiagonalInfo {
  double time = 0;
  int degree = 0;  ///< Chebyshev degree used (probing)
  int probes = 0;  ///< probing vectors (colours) (probing)
};

/// The result: #V × #times, k_t(x, x) in 1 / mesh units² (the same quantity as computeHks()
/// with every eigenpair).
struct HeatKernelDiagonal {
  Eigen::MatrixXd values;
  std::vector<HeatKernelDiagonalInfo> info;
  double lambdaMax = 0;             ///< the spectral bound used (Gershgorin on M⁻¹L; contour and probing)
  int resolvents = 0;               ///< contour: complex factorizations per time
  Eigen::Index factorNonZeros = 0;  ///< contour: strictly lower nonzeros of each LDLᵀ factor
  int maxSteps = 0;                 ///< Lanczos: the most steps a vertex took
  double meanSteps = 0;             ///< Lanczos: steps per vertex
  /// Lanczos: vertices that reached maxLanczosSteps before the tolerance (0 when all converged).
  int unconverged = 0;
  bool converged = true;  ///< every vertex met its tolerance (Lanczos); always true for probing
  double seconds = 0;
};

/// k_t(x, x) for each time, the full eigen-expansion's value at any t (no truncation): by a
/// contour integral of resolvents (default), by the Lanczos Gauss rule per vertex, or by Chebyshev
/// probing. Throws InvalidInputError for non-positive times or bad options, and for a vertex of
/// zero area (its k_t is undefined), and, for the contour, for t λ_max > 1e12, where its
/// factorizations lose the answer (the heat has long spread over the surface: k_t ≈ 1/area).
[[nodiscard]] HeatKernelDiagonal computeHeatKernelDiagonal(const Mesh& mesh, const std::vector<double>& times,
                                                           const HeatKernelDiagonalOptions& options = {});

/// The heat kernel diagonal method behind an HKS method (Contour, Lanczos, Probing). Throws
/// InvalidInputError for HksMethod::Eigen, which has none.
[[nodiscard]] HeatKernelDiagonalMethod heatKernelDiagonalMethod(HksMethod method);

}  // namespace nrg
