// Cotangent Laplacian and mixed Voronoi mass: invariants and linear precision.
#include "nrg/spectral/laplacian.h"
#include "nrg/mesh/geometry.h"
#include "nrg/mesh/procedural_shapes.h"

#include <gtest/gtest.h>
#include <Eigen/SparseCore>

#include <random>

namespace nrg {
namespace {

Mesh jitteredGrid(int n, double jitter) {
  const Mesh g = makeGrid(n, n);
  Positions V = g.V();
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(-jitter / n, jitter / n);
  for (int v = 0; v < g.numVertices(); ++v) {
    if (!g.isBoundaryVertex(v)) {
      V(v, 0) += u(rng);
      V(v, 1) += u(rng);
    }
  }
  return {V, g.F()};
}

void expectInvariants(const Mesh& m) {
  const Eigen::SparseMatrix<double> L = cotanLaplacian(m);
  const Eigen::VectorXd ones = Eigen::VectorXd::Ones(m.numVertices());
  const double scale = L.diagonal().cwiseAbs().maxCoeff();
  EXPECT_LT((L * ones).cwiseAbs().maxCoeff(), 1e-12 * scale) << "L·1 = 0";
  const Eigen::SparseMatrix<double> LT = L.transpose();
  EXPECT_LT((L - LT).norm(), 1e-14 * L.norm()) << "L is symmetric";
  std::mt19937 rng(2);
  std::normal_distribution<double> g;
  for (int k = 0; k < 5; ++k) {
    Eigen::VectorXd x(m.numVertices());
    for (Eigen::Index i = 0; i < x.size(); ++i) x[i] = g(rng);
    EXPECT_GE(x.dot(L * x), -1e-10 * scale * x.squaredNorm()) << "L is positive semi-definite";
  }
  const Eigen::VectorXd a = vertexAreas(m);
  EXPECT_GT(a.minCoeff(), 0) << "M is positive";
  EXPECT_NEAR(a.sum(), totalArea(m), 1e-12 * totalArea(m)) << "the vertex areas sum to the surface area";
  EXPECT_TRUE(L.toDense().allFinite());
}

TEST(Laplacian, InvariantsOnRegularObtuseAndNeedleMeshes) {
  expectInvariants(makeIcosphere(3));
  expectInvariants(makeTorus(30, 12));
  expectInvariants(jitteredGrid(12, 0.45));          // many obtuse triangles
  expectInvariants(makeCylinder(64, 1, 1.0, 20.0));  // needles
}

TEST(Laplacian, LinearPrecisionOnAFlatMesh) {
  const Mesh m = jitteredGrid(10, 0.2);  // jittered, but no triangle flips over
  const Eigen::SparseMatrix<double> L = cotanLaplacian(m);
  for (int axis = 0; axis < 2; ++axis) {
    const Eigen::VectorXd f = m.V().col(axis);
    const Eigen::VectorXd Lf = L * f;
    for (int v = 0; v < m.numVertices(); ++v) {
      if (!m.isBoundaryVertex(v)) {
        EXPECT_NEAR(Lf[v], 0, 1e-12) << "vertex " << v;
      }
    }
  }
}

TEST(Laplacian, DegenerateTriangleStaysFinite) {
  // A triangle with an angle of about 1e-12 rad next to a regular one.
  Positions V(4, 3);
  V << 0, 0, 0, 1, 0, 0, 0.5, 1e-12, 0, 0.5, -1, 0;
  Faces F(2, 3);
  F << 0, 1, 2, 1, 0, 3;
  const Mesh m(V, F);
  const Eigen::MatrixXd L = cotanLaplacian(m).toDense();
  EXPECT_TRUE(L.allFinite());
  EXPECT_LE(L.cwiseAbs().maxCoeff(), LaplacianOptions{}.maxCotangent);
  EXPECT_GT(vertexAreas(m).minCoeff(), 0);
}

}  // namespace
}  // namespace nrg
