// Generalized symmetric eigenproblem L φ = λ M φ in shift-and-invert mode (Spectra 1.0,
// SymGEigsShiftSolver), with our own operator that solves with a SimplicialLDLT factorization
// of L − σM (Spectra's default wrapper would use a sparse LU).
#include "nrg/spectral/laplace_eigenpairs.h"

#include "nrg/core/errors.h"

#include <Spectra/MatOp/SparseSymMatProd.h>
#include <Spectra/SymGEigsShiftSolver.h>

#include <chrono>
#include <string>

namespace nrg {

namespace {

/// y = (L − σM)⁻¹ x with a prefactored matrix; the shift is fixed at factorization time.
class FactoredShiftInvert {
 public:
  using Scalar = double;
  FactoredShiftInvert(const Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>>& f, Eigen::Index n, int* count)
      : f_(f), n_(n), count_(count) {}
  [[nodiscard]] Eigen::Index rows() const { return n_; }
  [[nodiscard]] Eigen::Index cols() const { return n_; }
  void set_shift(double /*sigma*/) {}  // the factorization already holds the shift
  void perform_op(const double* x, double* y) const {
    Eigen::Map<const Eigen::VectorXd> in(x, n_);
    Eigen::Map<Eigen::VectorXd> out(y, n_);
    out = f_.solve(in);
    ++*count_;
  }

 private:
  const Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>>& f_;
  Eigen::Index n_;
  int* count_;
};

}  // namespace

LaplaceEigensolver::LaplaceEigensolver(const Mesh& mesh, const LaplacianOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  if (mesh.numVertices() < 3) throw InvalidInputError("the eigenproblem needs a mesh with at least 3 vertices");
  L_ = cotanLaplacian(mesh, options);
  mass_ = vertexAreas(mesh);
  M_ = massMatrix(mesh);
  // σ slightly below the zero eigenvalue makes L − σM positive definite.
  sigma_ = -1e-8 / mass_.mean();
  factor_ = std::make_unique<Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>>>();
  const Eigen::SparseMatrix<double> A = L_ - sigma_ * M_;
  factor_->compute(A);
  if (factor_->info() != Eigen::Success) {
    throw SolverError("the Cholesky factorization of the shifted Laplacian failed (a degenerate mesh?)");
  }
  setupSeconds_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

LaplaceEigensolver::~LaplaceEigensolver() = default;

Eigenbasis LaplaceEigensolver::compute(const EigenpairOptions& o) const {
  const auto t0 = std::chrono::steady_clock::now();
  const auto n = static_cast<int>(L_.rows());
  if (o.count < 1 || o.count >= n) {
    throw InvalidInputError("the eigenpair count must be in [1, " + std::to_string(n - 1) + "], got " +
                            std::to_string(o.count));
  }
  // Lanczos can miss a copy of a repeated eigenvalue at the end of the requested range (the
  // sphere's l(l+1) clusters), so a few extra pairs are computed and dropped.
  const int nev = std::min(n - 1, o.count + std::max(8, o.count / 4));
  int ncv = o.lanczosVectors > 0 ? o.lanczosVectors : std::max(2 * nev + 1, nev + 20);
  ncv = std::min(ncv, n);
  if (ncv <= nev) throw InvalidInputError("lanczosVectors must exceed the eigenpair count (plus a margin)");
  Eigenbasis basis;
  FactoredShiftInvert op(*factor_, n, &basis.operations);
  Spectra::SparseSymMatProd<double> bop(M_);
  Spectra::SymGEigsShiftSolver<FactoredShiftInvert, Spectra::SparseSymMatProd<double>, Spectra::GEigsMode::ShiftInvert>
      eigs(op, bop, nev, ncv, sigma_);
  eigs.init();
  const Eigen::Index found =
      eigs.compute(Spectra::SortRule::LargestMagn, o.maxIterations, o.tolerance, Spectra::SortRule::SmallestAlge);
  if (eigs.info() == Spectra::CompInfo::NumericalIssue) throw SolverError("the eigensolver hit a numerical issue");
  basis.converged = eigs.info() == Spectra::CompInfo::Successful && found == nev;
  basis.iterations = static_cast<int>(eigs.num_iterations());
  if (found < o.count) throw SolverError("the eigensolver found only " + std::to_string(found) + " eigenpairs");
  basis.values = eigs.eigenvalues().head(o.count);
  basis.vectors = eigs.eigenvectors().leftCols(o.count);
  basis.mass = mass_;
  // Fix each eigenvector's sign (largest-magnitude entry positive) so results are reproducible.
  for (Eigen::Index k = 0; k < basis.vectors.cols(); ++k) {
    Eigen::Index i = 0;
    basis.vectors.col(k).cwiseAbs().maxCoeff(&i);
    if (basis.vectors(i, k) < 0) basis.vectors.col(k) *= -1;
  }
  basis.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return basis;
}

Eigenbasis computeEigenbasis(const Mesh& mesh, const EigenpairOptions& options) {
  const LaplaceEigensolver solver(mesh);
  return solver.compute(options);
}

}  // namespace nrg
