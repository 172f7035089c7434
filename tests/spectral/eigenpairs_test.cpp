// Laplace–Beltrami eigenpairs: the unit sphere's spectrum l(l+1), M-orthonormality, bad input.
#include "nrg/core/errors.h"
#include "nrg/mesh/procedural_shapes.h"
#include "nrg/spectral/laplace_eigenpairs.h"

#include <gtest/gtest.h>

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

TEST(Eigenpairs, BadCountsAreRefused) {
  const Mesh m = makeIcosphere(1);
  const LaplaceEigensolver solver(m);
  EigenpairOptions o;
  o.count = 0;
  EXPECT_THROW((void)solver.compute(o), InvalidInputError);
  o.count = m.numVertices();
  EXPECT_THROW((void)solver.compute(o), InvalidInputError);
}

}  // namespace
}  // namespace nrg
