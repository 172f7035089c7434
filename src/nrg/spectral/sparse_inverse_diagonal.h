// The diagonal of the inverse of a sparse complex symmetric matrix, by an LDLᵀ factorization and
// selected inversion (the Takahashi equations), for one sparsity pattern and many matrices.
#pragma once

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include <complex>
#include <vector>

namespace nrg {

/// The symbolic analysis of a symmetric sparsity pattern (a fill-reducing AMD ordering and the
/// elimination tree), kept for any number of complex symmetric matrices A = Aᵀ (transpose, not
/// conjugate transpose) of that pattern, whose inverse diagonal it then computes.
///
/// The factorization A = L D Lᵀ has no pivoting. It exists when every leading minor in the
/// ordering is nonzero; that holds when the imaginary (or the real) part of A is definite, as for
/// z M + t L with Im z ≠ 0, M diagonal positive and L real symmetric.
class SparseInverseDiagonal {
 public:
  /// Analyses the pattern of `pattern` (square; both triangles are read and symmetrized, the
  /// values are ignored). Throws InvalidInputError for a non-square matrix.
  explicit SparseInverseDiagonal(const Eigen::SparseMatrix<double>& pattern);

  /// diag(A⁻¹) (#rows). A must be symmetric with its nonzeros inside the analysed pattern (entries
  /// outside it throw InvalidInputError; only the lower triangle is read). Throws SolverError
  /// when a pivot is zero or not finite. Thread-safe: concurrent calls share only the analysis.
  [[nodiscard]] Eigen::VectorXcd inverseDiagonal(const Eigen::SparseMatrix<std::complex<double>>& A) const;

  /// diag(A_b⁻¹) for each A_b, as inverseDiagonal() does and bitwise equal to it, in passes of up
  /// to kMaxBatch matrices: one pass walks the pattern once for all of its matrices (1.5–2× faster
  /// per matrix at three, on stanford-dragon-50k), and holds, per matrix of the pass, 2 complex
  /// numbers per factor nonzero and a copy of the matrix's lower triangle. The matrices must
  /// share one stored sparsity pattern, entry for entry and in both triangles, explicit zeros
  /// included (else InvalidInputError). A zero pivot in any of them throws SolverError.
  [[nodiscard]] std::vector<Eigen::VectorXcd> inverseDiagonals(
      const std::vector<Eigen::SparseMatrix<std::complex<double>>>& As) const;

  static constexpr int kMaxBatch = 4;  ///< the most matrices inverseDiagonals() treats in one pass

  [[nodiscard]] Eigen::Index size() const { return n_; }
  /// Strictly lower nonzeros of the factor L (the memory of one factorization: 2 × this complex
  /// numbers, with the selected inverse).
  [[nodiscard]] Eigen::Index factorNonZeros() const { return colStart_.empty() ? 0 : colStart_.back(); }

 private:
  template <int K>
  void solveBatch(const Eigen::SparseMatrix<std::complex<double>>* As, Eigen::VectorXcd* out, std::size_t offset) const;

  Eigen::Index n_ = 0;
  std::vector<int> newOf_;     // per original index: its position in the elimination order
  std::vector<int> parent_;    // elimination tree, -1 at roots (new numbering)
  std::vector<int> colStart_;  // per column of L: the start of its entries (#n + 1)
};

}  // namespace nrg
