// Laplace–Beltrami eigenpairs: the unit sphere's spectrum l(l+1), M-orthonormality, bad input,
// and band-by-band computation against one band (clusters, boundary, several components).
#include "nrg/core/errors.h"
#include "nrg/mesh/procedural_shapes.h"
#include "nrg/spectral/laplace_eigenpairs.h"

#include <gtest/gtest.h>

#include <cmath>

namespace nrg {
namespace {

TEST(Eigenpairs, UnitSphereSpectrum) {
  const Mesh m = makeIcosphere(5);  // 10,242 vertices
  ASSERT_GE(m.numVertices(), 10000);
  const LaplaceEigensolver solver(m);
  EigenpairOptions o;
  o.count = 36;
  const Eigenbasis b = solver.compute(o);
  ASSERT_TRUE(b.converged);
  ASSERT_EQ(b.values.size(), 36);
  EXPECT_LT(std::abs(b.values[0]), 1e-8);
  int i = 1;
  for (int l = 1; l <= 5; ++l) {
    for (int k = 0; k < 2 * l + 1; ++k, ++i) {
      const double exact = l * (l + 1.0);
      EXPECT_NEAR(b.values[i], exact, 0.01 * exact) << "eigenvalue " << i << " (l = " << l << ")";
    }
  }
  for (int k = 1; k < 36; ++k) EXPECT_GE(b.values[k], b.values[k - 1]) << "ascending";
  const Eigen::MatrixXd G = b.vectors.transpose() * solver.M() * b.vectors;
  EXPECT_LT((G - Eigen::MatrixXd::Identity(36, 36)).cwiseAbs().maxCoeff(), 1e-8) << "M-orthonormal";
  const Eigen::MatrixXd R = solver.L() * b.vectors - solver.M() * b.vectors * b.values.asDiagonal();
  EXPECT_LT(R.cwiseAbs().maxCoeff(), 1e-6) << "residual of L φ = λ M φ";
}

/// Banded and one-band results agree: eigenvalues, HKS-type sums (invariant to rotations inside
/// a repeated eigenvalue's space), M-orthonormality and residuals.
void expectBandsMatchOneBand(const Mesh& m, int count, int bandSize, int minBands) {
  const LaplaceEigensolver solver(m);
  EigenpairOptions o;
  o.count = count;
  o.bandSize = 0;
  const Eigenbasis one = solver.compute(o);
  o.bandSize = bandSize;
  const Eigenbasis banded = solver.compute(o);
  ASSERT_TRUE(one.converged);
  ASSERT_TRUE(banded.converged);
  EXPECT_EQ(one.bands, 1);
  EXPECT_GE(banded.bands, minBands) << "the count should have been split into bands";
  ASSERT_EQ(banded.values.size(), count);
  ASSERT_EQ(banded.vectors.cols(), count);
  const double scale = one.values[count - 1];
  for (int i = 0; i < count; ++i) EXPECT_NEAR(banded.values[i], one.values[i], 1e-9 * scale) << "eigenvalue " << i;
  const Eigen::MatrixXd G = banded.vectors.transpose() * solver.M() * banded.vectors;
  EXPECT_LT((G - Eigen::MatrixXd::Identity(count, count)).cwiseAbs().maxCoeff(), 1e-6) << "M-orthonormal";
  const Eigen::MatrixXd R = solver.L() * banded.vectors - solver.M() * banded.vectors * banded.values.asDiagonal();
  EXPECT_LT(R.cwiseAbs().maxCoeff(), 1e-6 * scale) << "residual of L φ = λ M φ";
  const double t = 4.0 / scale;
  Eigen::VectorXd a = Eigen::VectorXd::Zero(m.numVertices()), b = a;
  for (int i = 0; i < count; ++i) {
    a += std::exp(-one.values[i] * t) * one.vectors.col(i).cwiseAbs2();
    b += std::exp(-banded.values[i] * t) * banded.vectors.col(i).cwiseAbs2();
  }
  EXPECT_LT((a - b).cwiseAbs().maxCoeff(), 1e-7 * a.cwiseAbs().maxCoeff()) << "Σ exp(−λt) φ²";
}

TEST(Eigenpairs, BandsOnTheSphereKeepRepeatedEigenvaluesWhole) {
  // l ≤ 9 gives 100 pairs in clusters of up to 19 copies, and the icosahedral symmetry makes some
  // copies exactly equal: Lanczos then misses copies inside a band (here three of l = 5), which only
  // the inertia count sees. The result must still be the one-band answer.
  const Mesh m = makeIcosphere(4);
  const LaplaceEigensolver solver(m);
  EigenpairOptions o;
  o.count = 100;
  o.bandSize = 20;
  const Eigenbasis b = solver.compute(o);
  ASSERT_TRUE(b.converged);
  int i = 0;
  for (int l = 0; l <= 9; ++l) {
    for (int k = 0; k < 2 * l + 1; ++k, ++i) {  // level 4 is coarse: 3.2% low at l = 9
      const double exact = l * (l + 1.0);
      EXPECT_NEAR(b.values[i], exact, 0.035 * exact + 1e-8) << "eigenvalue " << i << " (l = " << l << ")";
    }
  }
  // Break the symmetry: the clusters stay (near-equal copies) and the bands are stitched.
  Positions V = m.V();
  for (int v = 0; v < m.numVertices(); ++v) V.row(v) *= 1.0 + 1e-3 * std::sin(12.9898 * v);
  expectBandsMatchOneBand(Mesh(V, m.F()), 100, 20, 4);
}

TEST(Eigenpairs, BandsWithBoundaryAndSeveralComponents) {
  expectBandsMatchOneBand(makeGrid(60, 40), 120, 30, 4);
  expectBandsMatchOneBand(makeCylinder(48, 30), 90, 25, 3);
  // Two tori: every eigenvalue of one (and the zero eigenvalue) twice.
  const Mesh a = makeTorus(40, 16), b = makeTorus(40, 16, 1.0, 0.3);
  Positions V(a.numVertices() + b.numVertices(), 3);
  V << a.V(), (b.V().rowwise() + Eigen::RowVector3d(5, 0, 0));
  Faces F(a.numFaces() + b.numFaces(), 3);
  F << a.F(), (b.F().array() + a.numVertices()).matrix();
  expectBandsMatchOneBand(Mesh(V, F), 80, 20, 4);
}

TEST(Eigenpairs, BadCountsAreRefused) {
  const Mesh m = makeIcosphere(1);
  const LaplaceEigensolver solver(m);
  EigenpairOptions o;
  o.count = 0;
  EXPECT_THROW((void)solver.compute(o), InvalidInputError);
  o.count = m.numVertices();
  EXPECT_THROW((void)solver.compute(o), InvalidInputError);
  o.count = 10;
  o.bandSize = -1;
  EXPECT_THROW((void)solver.compute(o), InvalidInputError);
  o.bandSize = 50;
  o.threads = -2;
  EXPECT_THROW((void)solver.compute(o), InvalidInputError);
}

}  // namespace
}  // namespace nrg
