// The smallest eigenpairs of the Laplace–Beltrami operator, L φ = λ M φ, by Spectra's
// shift-and-invert Lanczos over a sparse Cholesky factorization.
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
};

/// The eigenpairs, with diagnostics.
struct Eigenbasis {
  Eigen::VectorXd values;   ///< k eigenvalues λ, ascending (units: 1 / mesh units²)
  Eigen::MatrixXd vectors;  ///< #V×k eigenfunctions, M-orthonormal: Φᵀ M Φ = I
  Eigen::VectorXd mass;     ///< #V vertex areas (the diagonal of M)
  bool converged = false;   ///< Spectra reported every requested pair converged
  int iterations = 0;       ///< Lanczos restarts used
  int operations = 0;       ///< solves with the factorization
  double seconds = 0;       ///< wall time of compute() (factorization excluded)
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
  /// [1, #V − 1] and SolverError when Spectra fails.
  [[nodiscard]] Eigenbasis compute(const EigenpairOptions& options = {}) const;

  [[nodiscard]] const Eigen::SparseMatrix<double>& L() const { return L_; }
  [[nodiscard]] const Eigen::SparseMatrix<double>& M() const { return M_; }
  /// Seconds spent building and factoring.
  [[nodiscard]] double setupSeconds() const { return setupSeconds_; }

 private:
  Eigen::SparseMatrix<double> L_, M_;
  Eigen::VectorXd mass_;
  double sigma_ = 0;
  std::unique_ptr<Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>>> factor_;
  double setupSeconds_ = 0;
};

/// The smallest eigenpairs of a mesh (builds a LaplaceEigensolver once).
[[nodiscard]] Eigenbasis computeEigenbasis(const Mesh& mesh, const EigenpairOptions& options = {});

}  // namespace nrg
