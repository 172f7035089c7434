// Selected inversion of a sparse complex symmetric matrix:
// - LDLᵀ by the up-looking row algorithm over the elimination tree (Liu 1990, "The role of
//   elimination trees in sparse factorization"; Davis 2005, "Algorithm 849: a concise sparse
//   Cholesky factorization package"), here without conjugation and without pivoting;
// - the entries of Z = A⁻¹ on the pattern of L by the Takahashi equations (Takahashi, Fagan &
//   Chen 1973; Erisman & Tinney 1975): Z = D⁻¹L⁻¹ + (I − Lᵀ) Z, solved column by column from the
//   last, which only needs entries of Z inside the pattern of L.
// The ordering is Eigen's approximate minimum degree (Amestoy, Davis & Duff 1996).
#include "nrg/spectral/sparse_inverse_diagonal.h"

#include "nrg/core/errors.h"

#include <Eigen/OrderingMethods>

#include <cmath>
#include <string>

namespace nrg {

namespace {

using Complex = std::complex<double>;

// std::complex's operator* checks for NaN and inf (a library call under C99 Annex G rules); the
// factorization multiplies finite numbers only, so the plain formula is enough.
inline Complex mul(Complex a, Complex b) {
  return {a.real() * b.real() - a.imag() * b.imag(), a.real() * b.imag() + a.imag() * b.real()};
}

}  // namespace

SparseInverseDiagonal::SparseInverseDiagonal(const Eigen::SparseMatrix<double>& pattern) : n_(pattern.rows()) {
  if (pattern.rows() != pattern.cols())
    throw InvalidInputError("sparse inverse diagonal: the matrix must be square, got " +
                            std::to_string(pattern.rows()) + "×" + std::to_string(pattern.cols()));
  const auto n = static_cast<std::size_t>(n_);
  // Symmetrized pattern with unit values, so that AMD sees the graph of A + Aᵀ.
  Eigen::SparseMatrix<double> sym = pattern.cwiseAbs();
  Eigen::SparseMatrix<double> symT = sym.transpose();
  sym += symT;
  sym.makeCompressed();
  Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int> order;
  Eigen::AMDOrdering<int> amd;
  amd(sym, order);  // order.indices()[new] = old
  newOf_.assign(n, 0);
  for (std::size_t k = 0; k < n; ++k)
    newOf_[static_cast<std::size_t>(order.indices()[static_cast<Eigen::Index>(k)])] = static_cast<int>(k);

  // Elimination tree and column counts of L (Liu), from the strictly upper part of the permuted
  // matrix, column by column: the entry (i, k), i < k, adds k to the row pattern of every vertex
  // on the tree path from i up to the first one already marked for k.
  std::vector<std::vector<int>> upper(n);  // per permuted column k: permuted rows i < k
  for (Eigen::Index c = 0; c < sym.outerSize(); ++c) {
    for (Eigen::SparseMatrix<double>::InnerIterator it(sym, c); it; ++it) {
      const int i = newOf_[static_cast<std::size_t>(it.row())], k = newOf_[static_cast<std::size_t>(c)];
      if (i < k) upper[static_cast<std::size_t>(k)].push_back(i);
    }
  }
  parent_.assign(n, -1);
  std::vector<int> flag(n, -1), count(n, 0);
  for (std::size_t k = 0; k < n; ++k) {
    flag[k] = static_cast<int>(k);
    for (int i : upper[k]) {
      for (; flag[static_cast<std::size_t>(i)] != static_cast<int>(k); i = parent_[static_cast<std::size_t>(i)]) {
        if (parent_[static_cast<std::size_t>(i)] == -1) parent_[static_cast<std::size_t>(i)] = static_cast<int>(k);
        ++count[static_cast<std::size_t>(i)];
        flag[static_cast<std::size_t>(i)] = static_cast<int>(k);
      }
    }
  }
  colStart_.assign(n + 1, 0);
  for (std::size_t k = 0; k < n; ++k) colStart_[k + 1] = colStart_[k] + count[k];
}

Eigen::VectorXcd SparseInverseDiagonal::inverseDiagonal(const Eigen::SparseMatrix<Complex>& A) const {
  if (A.rows() != n_ || A.cols() != n_)
    throw InvalidInputError("sparse inverse diagonal: the matrix is " + std::to_string(A.rows()) + "×" +
                            std::to_string(A.cols()) + ", the analysed pattern " + std::to_string(n_) + "×" +
                            std::to_string(n_));
  const auto n = static_cast<std::size_t>(n_);
  // The permuted upper triangle by columns, from A's lower triangle: A(r, c) with r ≥ c is the
  // entry (min, max) of the permuted matrix.
  std::vector<int> start(n + 1, 0);
  for (Eigen::Index c = 0; c < A.outerSize(); ++c) {
    for (Eigen::SparseMatrix<Complex>::InnerIterator it(A, c); it; ++it) {
      if (it.row() < c) continue;
      const int i = newOf_[static_cast<std::size_t>(it.row())], j = newOf_[static_cast<std::size_t>(c)];
      ++start[static_cast<std::size_t>(std::max(i, j)) + 1];
    }
  }
  for (std::size_t k = 0; k < n; ++k) start[k + 1] += start[k];
  std::vector<int> row(static_cast<std::size_t>(start[n])), fill(start.begin(), start.end() - 1);
  std::vector<Complex> val(row.size());
  for (Eigen::Index c = 0; c < A.outerSize(); ++c) {
    for (Eigen::SparseMatrix<Complex>::InnerIterator it(A, c); it; ++it) {
      if (it.row() < c) continue;
      const int i = newOf_[static_cast<std::size_t>(it.row())], j = newOf_[static_cast<std::size_t>(c)];
      const auto p = static_cast<std::size_t>(fill[static_cast<std::size_t>(std::max(i, j))]++);
      row[p] = std::min(i, j);
      val[p] = it.value();
    }
  }

  // Up-looking LDLᵀ: row k of L solves L(0:k, 0:k) D y = A(0:k, k) over the reach of A(:, k) in
  // the elimination tree. Rows enter each column of L in increasing order, so columns are sorted.
  const auto nnz = static_cast<std::size_t>(colStart_[n]);
  std::vector<int> Li(nnz);
  std::vector<Complex> Lx(nnz), D(n), y(n, Complex(0));
  std::vector<int> len(n, 0), flag(n, -1), stack(n);
  for (std::size_t k = 0; k < n; ++k) {
    flag[k] = static_cast<int>(k);
    std::size_t top = n;
    for (auto p = static_cast<std::size_t>(start[k]); p < static_cast<std::size_t>(start[k + 1]); ++p) {
      int i = row[p];
      y[static_cast<std::size_t>(i)] += val[p];
      std::size_t depth = 0;
      for (; i >= 0 && flag[static_cast<std::size_t>(i)] != static_cast<int>(k);
           i = parent_[static_cast<std::size_t>(i)]) {
        stack[depth++] = i;
        flag[static_cast<std::size_t>(i)] = static_cast<int>(k);
      }
      if (i < 0)
        throw InvalidInputError("sparse inverse diagonal: the matrix has entries outside the analysed pattern");
      while (depth > 0) stack[--top] = stack[--depth];
    }
    Complex d = y[k];
    y[k] = 0;
    for (; top < n; ++top) {
      const auto i = static_cast<std::size_t>(stack[top]);
      const Complex yi = y[i];
      y[i] = 0;
      const auto first = static_cast<std::size_t>(colStart_[i]), last = first + static_cast<std::size_t>(len[i]);
      if (last >= static_cast<std::size_t>(colStart_[i + 1]))
        throw InvalidInputError("sparse inverse diagonal: the matrix has entries outside the analysed pattern");
      for (std::size_t p = first; p < last; ++p) y[static_cast<std::size_t>(Li[p])] -= mul(Lx[p], yi);
      const Complex lki = yi / D[i];
      d -= mul(lki, yi);
      Li[last] = static_cast<int>(k);
      Lx[last] = lki;
      ++len[i];
    }
    if (!(std::abs(d) > 0) || !std::isfinite(d.real()) || !std::isfinite(d.imag()))
      throw SolverError("sparse inverse diagonal: pivot " + std::to_string(k) + " is " +
                        (std::isfinite(std::abs(d)) ? "zero" : "not finite") +
                        "; the matrix needs nonzero leading minors (a definite real or imaginary part)");
    D[k] = d;
  }

  // Takahashi: for j from the last column, with S = the rows of L(:, j),
  //   Z(k, j) = −Σ_{m∈S} L(m, j) Z(k, m) for k ∈ S,   Z(j, j) = 1/D_j − Σ_{k∈S} L(k, j) Z(k, j).
  // Z(k, m) for k, m ∈ S lies in the pattern of L (S ∖ {≤ m} ⊆ rows of L(:, m)): the diagonal,
  // or column min(k, m) at row max(k, m).
  std::vector<Complex> Zx(nnz), Zd(n), acc(n);
  std::vector<int> pos(n, -1);
  for (std::size_t jj = n; jj-- > 0;) {
    const auto first = static_cast<std::size_t>(colStart_[jj]), last = static_cast<std::size_t>(colStart_[jj + 1]);
    for (std::size_t p = first; p < last; ++p) {
      pos[static_cast<std::size_t>(Li[p])] = static_cast<int>(p - first);
      acc[p - first] = 0;
    }
    for (std::size_t p = first; p < last; ++p) {
      const auto m = static_cast<std::size_t>(Li[p]);
      const Complex lmj = Lx[p];
      Complex& am = acc[p - first];
      am -= mul(lmj, Zd[m]);
      for (auto q = static_cast<std::size_t>(colStart_[m]); q < static_cast<std::size_t>(colStart_[m + 1]); ++q) {
        const int r = pos[static_cast<std::size_t>(Li[q])];
        if (r < 0) continue;
        const Complex zrm = Zx[q];
        acc[static_cast<std::size_t>(r)] -= mul(lmj, zrm);
        am -= mul(Lx[first + static_cast<std::size_t>(r)], zrm);
      }
    }
    Complex zjj = Complex(1) / D[jj];
    for (std::size_t p = first; p < last; ++p) {
      Zx[p] = acc[p - first];
      zjj -= mul(Lx[p], Zx[p]);
      pos[static_cast<std::size_t>(Li[p])] = -1;
    }
    Zd[jj] = zjj;
  }
  Eigen::VectorXcd out(n_);
  for (std::size_t v = 0; v < n; ++v) out[static_cast<Eigen::Index>(v)] = Zd[static_cast<std::size_t>(newOf_[v])];
  return out;
}

}  // namespace nrg
