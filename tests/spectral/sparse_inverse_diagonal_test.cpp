// Selected inversion: the diagonal of the inverse of complex symmetric matrices against a dense
// LU, on a mesh resolvent and on a random pattern; bad inputs.
#include "nrg/spectral/sparse_inverse_diagonal.h"
#include "nrg/core/errors.h"
#include "nrg/mesh/procedural_shapes.h"
#include "nrg/spectral/laplacian.h"

#include <gtest/gtest.h>
#include <Eigen/LU>

#include <complex>
#include <random>

namespace nrg {
namespace {

using Complex = std::complex<double>;

double maxRelativeError(const Eigen::VectorXcd& x, const Eigen::MatrixXcd& dense) {
  const Eigen::VectorXcd ref = dense.partialPivLu().inverse().diagonal();
  return ((x - ref).cwiseAbs().array() / ref.cwiseAbs().array()).maxCoeff();
}

// z M + t L on a jittered grid with a boundary, for nodes left and right of the imaginary axis.
TEST(SparseInverseDiagonal, ResolventsOfAMeshLaplacianMatchADenseInverse) {
  const Mesh g = makeGrid(14, 11, 1.3, 1.0);
  Positions V = g.V();
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-0.02, 0.02);
  for (Eigen::Index i = 0; i < V.rows(); ++i) V.row(i) += Eigen::RowVector3d(u(rng), u(rng), 3 * u(rng));
  const Mesh m(V, g.F());
  const Eigen::SparseMatrix<double> L = cotanLaplacian(m), M = massMatrix(m);
  const SparseInverseDiagonal inverse(L);
  EXPECT_EQ(inverse.size(), m.numVertices());
  EXPECT_GE(inverse.factorNonZeros(), (L.nonZeros() - L.rows()) / 2);  // at least the lower triangle of L
  for (const Complex z : {Complex(2.1, 0.9), Complex(-8.0, 9.3), Complex(0.5, 1e-3)}) {
    const double t = 0.003;
    const Eigen::SparseMatrix<Complex> A = t * L.cast<Complex>() + z * M.cast<Complex>();
    const double err = maxRelativeError(inverse.inverseDiagonal(A), Eigen::MatrixXcd(A));
    EXPECT_LT(err, 1e-10) << "z = " << z;
  }
}

// A random sparse pattern, not a mesh: complex entries, a diagonal with a definite imaginary part.
TEST(SparseInverseDiagonal, RandomComplexSymmetricMatrix) {
  const int n = 80;
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> u(-1, 1);
  std::uniform_int_distribution<int> pick(0, n - 1);
  std::vector<Eigen::Triplet<Complex>> entries;
  for (int i = 0; i < n; ++i) entries.emplace_back(i, i, Complex(u(rng), 4 + u(rng)));
  for (int k = 0; k < 3 * n; ++k) {
    const int i = pick(rng), j = pick(rng);
    if (i == j) continue;
    const Complex a(u(rng), 0.3 * u(rng));
    entries.emplace_back(i, j, a);
    entries.emplace_back(j, i, a);
  }
  Eigen::SparseMatrix<Complex> A(n, n);
  A.setFromTriplets(entries.begin(), entries.end());
  const SparseInverseDiagonal inverse(A.real());
  EXPECT_LT(maxRelativeError(inverse.inverseDiagonal(A), Eigen::MatrixXcd(A)), 1e-10);
}

// Passes of several matrices (one to six: every batch width and a remainder) give each matrix's
// own answer, and refuse a batch whose patterns differ or one of whose matrices is singular.
TEST(SparseInverseDiagonal, BatchesGiveEachMatrixItsOwnDiagonal) {
  const Mesh m = makeGrid(9, 7, 1.0, 0.8);
  const Eigen::SparseMatrix<double> L = cotanLaplacian(m), M = massMatrix(m);
  const SparseInverseDiagonal inverse(L);
  std::vector<Eigen::SparseMatrix<Complex>> all;
  for (int k = 0; k < 6; ++k) {
    const Complex z(1.0 + 0.7 * k, 0.4 + 1.1 * k * k);
    all.push_back(0.01 * L.cast<Complex>() + z * M.cast<Complex>());
  }
  for (std::size_t count = 1; count <= all.size(); ++count) {
    const std::vector<Eigen::SparseMatrix<Complex>> batch(all.begin(),
                                                          all.begin() + static_cast<std::ptrdiff_t>(count));
    const std::vector<Eigen::VectorXcd> diagonals = inverse.inverseDiagonals(batch);
    ASSERT_EQ(diagonals.size(), count);
    for (std::size_t k = 0; k < count; ++k) {
      const Eigen::VectorXcd one = inverse.inverseDiagonal(batch[k]);
      EXPECT_LT((diagonals[k] - one).cwiseAbs().maxCoeff(), 1e-14 * one.cwiseAbs().maxCoeff()) << count << " " << k;
      EXPECT_LT(maxRelativeError(diagonals[k], Eigen::MatrixXcd(batch[k])), 1e-10) << count << " " << k;
    }
  }
  EXPECT_TRUE(inverse.inverseDiagonals({}).empty());
  std::vector<Eigen::SparseMatrix<Complex>> mixed(all.begin(), all.begin() + 3);
  // Vertex 0's row and column set to zero, kept in the pattern: a zero pivot in the middle of a pass.
  for (Eigen::Index c = 0; c < mixed[1].outerSize(); ++c) {
    for (Eigen::SparseMatrix<Complex>::InnerIterator it(mixed[1], c); it; ++it) {
      if (it.row() == 0 || c == 0) it.valueRef() = 0;
    }
  }
  EXPECT_THROW((void)inverse.inverseDiagonals(mixed), SolverError);
  std::vector<Eigen::SparseMatrix<Complex>> other(all.begin(), all.begin() + 2);
  other[1].prune(
      [](Eigen::Index r, Eigen::Index c, const Complex&) { return !(r == 1 && c == 0) && !(r == 0 && c == 1); });
  EXPECT_THROW((void)inverse.inverseDiagonals(other), InvalidInputError);
}

TEST(SparseInverseDiagonal, BadInputs) {
  EXPECT_THROW(SparseInverseDiagonal(Eigen::SparseMatrix<double>(3, 4)), InvalidInputError);
  // A 3-vertex path 0 - 1 - 2, then a matrix with the entry (0, 2) outside it.
  Eigen::SparseMatrix<double> path(3, 3);
  path.insert(0, 0) = 1;
  path.insert(1, 1) = 1;
  path.insert(2, 2) = 1;
  path.insert(0, 1) = path.insert(1, 0) = 0.5;
  path.insert(1, 2) = path.insert(2, 1) = 0.5;
  const SparseInverseDiagonal inverse(path);
  Eigen::SparseMatrix<Complex> extra = path.cast<Complex>();
  extra.insert(0, 2) = extra.insert(2, 0) = Complex(0.1, 0);
  EXPECT_THROW((void)inverse.inverseDiagonal(extra), InvalidInputError);
  EXPECT_THROW((void)inverse.inverseDiagonal(Eigen::SparseMatrix<Complex>(2, 2)), InvalidInputError);
  // A zero leading minor: no LDLᵀ without pivoting.
  Eigen::SparseMatrix<Complex> singular = path.cast<Complex>();
  singular.coeffRef(0, 0) = 0;
  singular.coeffRef(1, 1) = 0;
  singular.coeffRef(2, 2) = 0;
  singular.coeffRef(0, 1) = singular.coeffRef(1, 0) = 0;
  singular.coeffRef(1, 2) = singular.coeffRef(2, 1) = 0;
  EXPECT_THROW((void)inverse.inverseDiagonal(singular), SolverError);
}

}  // namespace
}  // namespace nrg
