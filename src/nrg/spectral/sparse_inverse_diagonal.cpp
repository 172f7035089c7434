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

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <utility>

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
  Eigen::VectorXcd out;
  solveBatch<1>(&A, &out, 0);
  return out;
}

std::vector<Eigen::VectorXcd> SparseInverseDiagonal::inverseDiagonals(
    const std::vector<Eigen::SparseMatrix<Complex>>& As) const {
  std::vector<Eigen::VectorXcd> out(As.size());
  for (std::size_t b = 0; b < As.size();) {
    const std::size_t k = std::min<std::size_t>(kMaxBatch, As.size() - b);
    switch (k) {
      case 1: solveBatch<1>(&As[b], &out[b], b); break;
      case 2: solveBatch<2>(&As[b], &out[b], b); break;
      case 3: solveBatch<3>(&As[b], &out[b], b); break;
      default: solveBatch<4>(&As[b], &out[b], b); break;
    }
    b += k;
  }
  return out;
}

// K matrices of one pattern at once: the symbolic work (the tree reaches, the column scans and
// their filter) is shared, and every numeric array holds K values per entry, contiguous.
template <int K>
void SparseInverseDiagonal::solveBatch(const Eigen::SparseMatrix<Complex>* As, Eigen::VectorXcd* out,
                                       std::size_t offset) const {
  static_assert(K >= 1 && K <= kMaxBatch);
  constexpr auto k1 = static_cast<std::size_t>(K);
  for (int b = 0; b < K; ++b) {
    const auto& A = As[b];
    if (A.rows() != n_ || A.cols() != n_)
      throw InvalidInputError("sparse inverse diagonal: the matrix is " + std::to_string(A.rows()) + "×" +
                              std::to_string(A.cols()) + ", the analysed pattern " + std::to_string(n_) + "×" +
                              std::to_string(n_));
  }
  const auto n = static_cast<std::size_t>(n_);
  // The permuted upper triangle by columns, from A's lower triangle: A(r, c) with r ≥ c is the
  // entry (min, max) of the permuted matrix.
  const auto& A0 = As[0];
  std::vector<int> start(n + 1, 0);
  for (Eigen::Index c = 0; c < A0.outerSize(); ++c) {
    for (Eigen::SparseMatrix<Complex>::InnerIterator it(A0, c); it; ++it) {
      if (it.row() < c) continue;
      const int i = newOf_[static_cast<std::size_t>(it.row())], j = newOf_[static_cast<std::size_t>(c)];
      ++start[static_cast<std::size_t>(std::max(i, j)) + 1];
    }
  }
  for (std::size_t k = 0; k < n; ++k) start[k + 1] += start[k];
  std::vector<int> row(static_cast<std::size_t>(start[n])), fill(start.begin(), start.end() - 1);
  std::vector<Complex> val(row.size() * k1);
  for (Eigen::Index c = 0; c < A0.outerSize(); ++c) {
    std::array<Eigen::SparseMatrix<Complex>::InnerIterator, k1> its = [&]<std::size_t... B>(std::index_sequence<B...>) {
      return std::array<Eigen::SparseMatrix<Complex>::InnerIterator, k1>{
          Eigen::SparseMatrix<Complex>::InnerIterator(As[B], c)...};
    }
    (std::make_index_sequence<k1>{});
    for (; its[0]; ++its[0]) {
      for (std::size_t b = 1; b < k1; ++b) {
        if (!its[b] || its[b].row() != its[0].row())
          throw InvalidInputError(
              "sparse inverse diagonal: the matrices of one batch must share their sparsity pattern");
      }
      if (its[0].row() >= c) {
        const int i = newOf_[static_cast<std::size_t>(its[0].row())], j = newOf_[static_cast<std::size_t>(c)];
        const auto p = static_cast<std::size_t>(fill[static_cast<std::size_t>(std::max(i, j))]++);
        row[p] = std::min(i, j);
        for (std::size_t b = 0; b < k1; ++b) val[p * k1 + b] = its[b].value();
      }
      for (std::size_t b = 1; b < k1; ++b) ++its[b];
    }
    for (std::size_t b = 1; b < k1; ++b) {
      if (its[b])
        throw InvalidInputError("sparse inverse diagonal: the matrices of one batch must share their sparsity pattern");
    }
  }

  // Up-looking LDLᵀ: row k of L solves L(0:k, 0:k) D y = A(0:k, k) over the reach of A(:, k) in
  // the elimination tree. Rows enter each column of L in increasing order, so columns are sorted.
  const auto nnz = static_cast<std::size_t>(colStart_[n]);
  std::vector<int> Li(nnz);
  std::vector<Complex> Lx(nnz * k1), Dinv(n * k1), y(n * k1, Complex(0));
  std::vector<int> len(n, 0), flag(n, -1), stack(n);
  for (std::size_t k = 0; k < n; ++k) {
    flag[k] = static_cast<int>(k);
    std::size_t top = n;
    for (auto p = static_cast<std::size_t>(start[k]); p < static_cast<std::size_t>(start[k + 1]); ++p) {
      int i = row[p];
      for (std::size_t b = 0; b < k1; ++b) y[static_cast<std::size_t>(i) * k1 + b] += val[p * k1 + b];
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
    std::array<Complex, k1> d;
    for (std::size_t b = 0; b < k1; ++b) {
      d[b] = y[k * k1 + b];
      y[k * k1 + b] = 0;
    }
    for (; top < n; ++top) {
      const auto i = static_cast<std::size_t>(stack[top]);
      std::array<Complex, k1> yi;
      for (std::size_t b = 0; b < k1; ++b) {
        yi[b] = y[i * k1 + b];
        y[i * k1 + b] = 0;
      }
      const auto first = static_cast<std::size_t>(colStart_[i]), last = first + static_cast<std::size_t>(len[i]);
      if (last >= static_cast<std::size_t>(colStart_[i + 1]))
        throw InvalidInputError("sparse inverse diagonal: the matrix has entries outside the analysed pattern");
      for (std::size_t p = first; p < last; ++p) {
        Complex* yr = &y[static_cast<std::size_t>(Li[p]) * k1];
        const Complex* l = &Lx[p * k1];
        for (std::size_t b = 0; b < k1; ++b) yr[b] -= mul(l[b], yi[b]);
      }
      Li[last] = static_cast<int>(k);
      for (std::size_t b = 0; b < k1; ++b) {
        const Complex lki = mul(yi[b], Dinv[i * k1 + b]);
        d[b] -= mul(lki, yi[b]);
        Lx[last * k1 + b] = lki;
      }
      ++len[i];
    }
    for (std::size_t b = 0; b < k1; ++b) {
      if (!(std::abs(d[b]) > 0) || !std::isfinite(d[b].real()) || !std::isfinite(d[b].imag()))
        throw SolverError("sparse inverse diagonal: " +
                          (offset + b > 0 || K > 1 ? "in matrix " + std::to_string(offset + b) + ", " : std::string()) +
                          "pivot " + std::to_string(k) + " is " +
                          (std::isfinite(std::abs(d[b])) ? "zero" : "not finite") +
                          "; the matrix needs nonzero leading minors (a definite real or imaginary part)");
      Dinv[k * k1 + b] = Complex(1) / d[b];
    }
  }

  // Takahashi: for j from the last column, with S = the rows of L(:, j),
  //   Z(k, j) = −Σ_{m∈S} L(m, j) Z(k, m) for k ∈ S,   Z(j, j) = 1/D_j − Σ_{k∈S} L(k, j) Z(k, j).
  // Z(k, m) for k, m ∈ S lies in the pattern of L (S ∖ {≤ m} ⊆ rows of L(:, m)): the diagonal,
  // or column min(k, m) at row max(k, m).
  std::vector<Complex> Zx(nnz * k1), Zd(n * k1), acc(n * k1);
  std::vector<int> pos(n, -1);
  for (std::size_t jj = n; jj-- > 0;) {
    const auto first = static_cast<std::size_t>(colStart_[jj]), last = static_cast<std::size_t>(colStart_[jj + 1]);
    for (std::size_t p = first; p < last; ++p) {
      pos[static_cast<std::size_t>(Li[p])] = static_cast<int>(p - first);
      for (std::size_t b = 0; b < k1; ++b) acc[(p - first) * k1 + b] = 0;
    }
    for (std::size_t p = first; p < last; ++p) {
      const auto m = static_cast<std::size_t>(Li[p]);
      const Complex* lmj = &Lx[p * k1];
      Complex* am = &acc[(p - first) * k1];
      for (std::size_t b = 0; b < k1; ++b) am[b] -= mul(lmj[b], Zd[m * k1 + b]);
      for (auto q = static_cast<std::size_t>(colStart_[m]); q < static_cast<std::size_t>(colStart_[m + 1]); ++q) {
        const int r = pos[static_cast<std::size_t>(Li[q])];
        if (r < 0) continue;
        const Complex* zrm = &Zx[q * k1];
        Complex* ar = &acc[static_cast<std::size_t>(r) * k1];
        const Complex* lrj = &Lx[(first + static_cast<std::size_t>(r)) * k1];
        for (std::size_t b = 0; b < k1; ++b) {
          ar[b] -= mul(lmj[b], zrm[b]);
          am[b] -= mul(lrj[b], zrm[b]);
        }
      }
    }
    std::array<Complex, k1> zjj;
    for (std::size_t b = 0; b < k1; ++b) zjj[b] = Dinv[jj * k1 + b];
    for (std::size_t p = first; p < last; ++p) {
      for (std::size_t b = 0; b < k1; ++b) {
        Zx[p * k1 + b] = acc[(p - first) * k1 + b];
        zjj[b] -= mul(Lx[p * k1 + b], Zx[p * k1 + b]);
      }
      pos[static_cast<std::size_t>(Li[p])] = -1;
    }
    for (std::size_t b = 0; b < k1; ++b) Zd[jj * k1 + b] = zjj[b];
  }
  for (std::size_t b = 0; b < k1; ++b) {
    out[b].resize(n_);
    for (std::size_t v = 0; v < n; ++v)
      out[b][static_cast<Eigen::Index>(v)] = Zd[static_cast<std::size_t>(newOf_[v]) * k1 + b];
  }
}

}  // namespace nrg
