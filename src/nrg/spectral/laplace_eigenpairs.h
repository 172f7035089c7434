// The smallest eigenpairs of the Laplace–Beltrami operator, L φ = λ M φ, by Spectra's
// shift-and-invert Lanczos over a sparse LDLᵀ factorization, band by band for large counts.
#pragma once

#include "nrg/mesh/mesh.h"
#include "nrg/spectral/laplacian.h"

#include <Eigen/Core>
#include <Eigen/SparseCholesky>

#include <memory>

namespace nrg {

/// Options of LaplaceEigensolver::compute().
struct EigenpairOptions {
  int count = 100;          ///< number of eigenpairs k (the smallest eigenvalues)
  double tolerance = 1e-8;  ///< Spectra's relative convergence tolerance
  /// Krylov subspace size; 0 chooses max(2k' + 1, k' + 20) for the k' = k + max(8, k/4) pairs
  /// computed (the extra ones guard against missing a copy of a repeated eigenvalue).
  int lanczosVectors = 0;
  int maxIterations = 1000;  ///< restarts of the implicitly restarted Lanczos method
  /// Eigenpairs per spectral band. A count above 1.5 × this is computed as bands of about this
  /// many pairs around shifts placed by Weyl's law, run in parallel and stitched at spectral gaps
  /// (Vallet & Lévy 2008); the dense Lanczos work then grows linearly with the count, not
  /// quadratically. 0 computes every count in one band. lanczosVectors, when set, applies to each band.
  int bandSize = 50;
  int threads = 0;  ///< worker threads for the bands; 0 = all cores
};

/// The eigenpairs, with diagnostics.
struct Eigenbasis {
  Eigen::VectorXd values;   ///< k eigenvalues λ, ascending (units: 1 / mesh units²)
  Eigen::MatrixXd vectors;  ///< #V×k eigenfunctions, M-orthonormal: Φᵀ M Φ = I
  Eigen::VectorXd mass;     ///< #V vertex areas (the diagonal of M)
  bool converged = false;   ///< Spectra reported every requested pair converged
  int iterations = 0;       ///< Lanczos restarts used
  int operations = 0;       ///< solves with the factorizations
  /// Shift-and-invert runs stitched into the result: 1 for one band; with bands, the planned ones
  /// plus any filler between two that did not overlap. A banded result is checked against the
  /// inertia of each shifted matrix (the count of eigenvalues below its shift); when a check or a
  /// cut fails the count is recomputed in one band, and this is 1 (iterations and operations
  /// still count the bands tried).
  int bands = 1;
  double seconds = 0;  ///< wall time of compute() (factorization excluded)
};

/// Keeps L, M and the Cholesky factorization of L − σM (σ slightly below 0) so that several
/// eigenpair computations on one mesh pay for the factorization once.
class LaplaceEigensolver {
 public:
  /// Builds L and M and factors L − σM. Throws SolverError when the factorization fails.
  explicit LaplaceEigensolver(const Mesh& mesh, const LaplacianOptions& options = {});
  ~LaplaceEigensolver();
  LaplaceEigensolver(const LaplaceEigensolver&) = delete;
  LaplaceEigensolver& operator=(const LaplaceEigensolver&) = delete;

  /// The smallest `options.count` eigenpairs. Throws InvalidInputError for a count outside
  /// [1, #V − 1] or bad options, and SolverError when Spectra or a factorization fails.
  [[nodiscard]] Eigenbasis compute(const EigenpairOptions& options = {}) const;

  [[nodiscard]] const Eigen::SparseMatrix<double>& L() const { return L_; }
  [[nodiscard]] const Eigen::SparseMatrix<double>& M() const { return M_; }
  /// Seconds spent building and factoring.
  [[nodiscard]] double setupSeconds() const { return setupSeconds_; }

 private:
  Eigen::SparseMatrix<double> L_, M_;
  Eigen::VectorXd mass_;
  double area_ = 0;            ///< surface area (Weyl's law)
  double boundaryLength_ = 0;  ///< total boundary length (Weyl's law, Neumann term)
  double sigma_ = 0;
  std::unique_ptr<Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>>> factor_;
  double setupSeconds_ = 0;
};

/// The smallest eigenpairs of a mesh (builds a LaplaceEigensolver once).
[[nodiscard]] Eigenbasis computeEigenbasis(const Mesh& mesh, const EigenpairOptions& options = {});

}  // namespace nrg
