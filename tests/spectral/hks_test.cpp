// Heat kernel signature: invariance to rigid motion and (normalized) scale, stability under a
// near-isometric bend, and the truncation error against a dense reference.
#include "nrg/core/errors.h"
#include "nrg/mesh/procedural_shapes.h"
#include "nrg/spectral/heat_kernel_diagonal.h"
#include "nrg/spectral/heat_kernel_signature.h"
#include "nrg/spectral/hks_samples.h"
#include "nrg/spectral/laplacian.h"

#include <gtest/gtest.h>
#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include <cmath>
#include <random>

namespace nrg {
namespace {

Mesh noisyTorus() {
  BumpyTorusOptions o;
  o.bumpsAround = 7;
  o.bumpsAcross = 4;
  o.samplesPerBump = 6;
  const Mesh t = makeBumpyTorus(o).mesh;
  Positions V = t.V();
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> u(-0.01, 0.01);
  for (Eigen::Index i = 0; i < V.rows(); ++i) V.row(i) += Eigen::RowVector3d(u(rng), u(rng), u(rng));
  return {V, t.F()};
}

/// Every eigenpair, by a dense generalized solve: the reference HKS (small meshes only).
Eigenbasis denseEigenbasis(const LaplaceEigensolver& solver) {
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> dense(solver.L().toDense(), solver.M().toDense());
  EXPECT_EQ(dense.info(), Eigen::Success);
  Eigenbasis full;
  full.values = dense.eigenvalues();
  full.vectors = dense.eigenvectors();
  full.mass = solver.M().diagonal();
  return full;
}

TEST(Hks, InvariantUnderRigidMotion) {
  const Mesh m = noisyTorus();
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  Positions V = m.V();
  for (Eigen::Index i = 0; i < V.rows(); ++i)
    V.row(i) = (R * V.row(i).transpose() + Eigen::Vector3d(3, -1, 2)).transpose();
  const Mesh moved(V, m.F());
  EigenpairOptions o;
  o.count = 60;
  const std::vector<double> t = {0.01, 0.05};
  const Eigen::MatrixXd a = computeHks(computeEigenbasis(m, o), t);
  const Eigen::MatrixXd b = computeHks(computeEigenbasis(moved, o), t);
  EXPECT_LT(((a - b).cwiseAbs().array() / a.array()).maxCoeff(), 1e-6);
}

TEST(Hks, NormalizedHksIsInvariantUnderUniformScaling) {
  const Mesh m = noisyTorus();
  const double s = 3.5;
  const Mesh big(Positions(m.V() * s), m.F());
  EigenpairOptions o;
  o.count = 60;
  // Times follow the mesh: the same diffusion length relative to the size.
  const Eigen::MatrixXd a = computeHks(computeEigenbasis(m, o), {diffusionTime(0.3)}, HksNormalization::Area);
  const Eigen::MatrixXd b = computeHks(computeEigenbasis(big, o), {diffusionTime(0.3 * s)}, HksNormalization::Area);
  EXPECT_LT(((a - b).cwiseAbs().array() / a.array()).maxCoeff(), 1e-6);
  const Eigen::MatrixXd raw = computeHks(computeEigenbasis(big, o), {diffusionTime(0.3 * s)});
  EXPECT_GT(((a - raw).cwiseAbs().array() / a.array()).maxCoeff(), 0.5) << "without normalization it changes";
}

TEST(Hks, StaysCloseUnderANearIsometricBend) {
  const Mesh straight = makeCylinder(24, 60, 0.25, 6.0);
  // Bend the axis (z) into a circular arc of radius 4.
  Positions V = straight.V();
  const double rho = 4.0;
  for (Eigen::Index i = 0; i < V.rows(); ++i) {
    const double x = V(i, 0), y = V(i, 1), z = V(i, 2);
    const double phi = z / rho;
    V(i, 0) = (rho + x) * std::cos(phi) - rho;
    V(i, 1) = y;
    V(i, 2) = (rho + x) * std::sin(phi);
  }
  const Mesh bent(V, straight.F());
  EigenpairOptions o;
  o.count = 80;
  const std::vector<double> t = {diffusionTime(0.8)};
  const Eigen::MatrixXd a = computeHks(computeEigenbasis(straight, o), t);
  const Eigen::MatrixXd b = computeHks(computeEigenbasis(bent, o), t);
  const double rel = ((a - b).cwiseAbs().array() / a.array()).mean();
  EXPECT_LT(rel, 0.05) << "mean relative change under the bend";
}

TEST(Hks, TruncationErrorAgainstADenseReference) {
  const Mesh m = noisyTorus();  // 1,008 vertices: a dense solve is cheap
  const LaplaceEigensolver solver(m);
  const Eigenbasis full = denseEigenbasis(solver);
  EigenpairOptions o;
  o.count = 150;
  const Eigenbasis part = solver.compute(o);
  EXPECT_LT((part.values - full.values.head(150)).cwiseAbs().maxCoeff(), 1e-6 * full.values[149]);
  // Where the tail weight exp(−λ_k t) is small the truncated HKS matches; at small t it cannot.
  for (const double t : {0.002, 0.02, 0.1}) {
    const Eigen::MatrixXd ref = computeHks(full, {t}), trunc = computeHks(part, {t});
    const double err = ((ref - trunc).cwiseAbs().array() / ref.array()).maxCoeff();
    if (hksTailWeight(part, t) < 1e-3) {
      EXPECT_LT(err, 0.01) << "t = " << t;
    } else {
      EXPECT_GT(err, 0.01) << "t = " << t << ": truncation visibly wrong, as the tail weight says";
    }
    RecordProperty("hks_truncation_error_t" + std::to_string(t), std::to_string(err));
  }
  EXPECT_THROW((void)computeHks(part, {0.0}), InvalidInputError);
}

}  // namespace
}  // namespace nrg

namespace nrg {
namespace {

// The largest relative difference between two HKS columns.
double maxRelative(const Eigen::VectorXd& x, const Eigen::VectorXd& ref) {
  return ((x - ref).cwiseAbs().array() / ref.array()).maxCoeff();
}

TEST(HeatKernelDiagonal, MatchesTheDenseReferenceAtSmallAndLargeTimes) {
  const Mesh m = noisyTorus();
  const LaplaceEigensolver solver(m);
  const Eigenbasis full = denseEigenbasis(solver);
  const std::vector<double> times = {0.0005, 0.002, 0.02, 0.1};
  const Eigen::MatrixXd ref = computeHks(full, times);
  HeatKernelDiagonalOptions lo;
  lo.method = HeatKernelDiagonalMethod::Lanczos;
  const HeatKernelDiagonal lanczos = computeHeatKernelDiagonal(m, times, lo);
  EXPECT_TRUE(lanczos.converged);
  EXPECT_EQ(lanczos.unconverged, 0);
  EXPECT_GT(lanczos.meanSteps, 2);
  const HeatKernelDiagonal contour = computeHeatKernelDiagonal(m, times);  // the default
  EXPECT_EQ(contour.resolvents, 6);
  EXPECT_GT(contour.factorNonZeros, m.numVertices());
  HeatKernelDiagonalOptions po;
  po.method = HeatKernelDiagonalMethod::ChebyshevProbing;
  const HeatKernelDiagonal probe = computeHeatKernelDiagonal(m, times, po);
  // Two computations of the Gershgorin bound of M⁻¹L: from the product (probing) and from row sums.
  EXPECT_NEAR(contour.lambdaMax, probe.lambdaMax, 1e-12 * probe.lambdaMax);
  for (std::size_t j = 0; j < times.size(); ++j) {
    const auto col = static_cast<Eigen::Index>(j);
    const double errL = maxRelative(lanczos.values.col(col), ref.col(col));
    const double errP = maxRelative(probe.values.col(col), ref.col(col));
    const double errC = maxRelative(contour.values.col(col), ref.col(col));
    EXPECT_LT(errC, 1e-4) << "t = " << times[j] << " (contour)";
    RecordProperty("contour_error_t" + std::to_string(times[j]), std::to_string(errC));
    EXPECT_LT(errL, 1e-3) << "t = " << times[j] << " (Lanczos, at most " << lanczos.maxSteps << " steps)";
    EXPECT_LT(errP, 0.01) << "t = " << times[j] << " (degree " << probe.info[j].degree << ", " << probe.info[j].probes
                          << " probes)";
    RecordProperty("lanczos_error_t" + std::to_string(times[j]), std::to_string(errL));
    RecordProperty("probe_error_t" + std::to_string(times[j]), std::to_string(errP));
  }
  // A tighter tolerance, or more contour nodes, tighten the answer.
  HeatKernelDiagonalOptions tight = lo;
  tight.quadratureTolerance = 1e-10;
  const HeatKernelDiagonal exact = computeHeatKernelDiagonal(m, times, tight);
  HeatKernelDiagonalOptions fine;
  fine.contourPairs = 12;
  const HeatKernelDiagonal contour12 = computeHeatKernelDiagonal(m, times, fine);
  // Odd pair counts, and one thread or three (other passes of the resolvents), give the same answer.
  for (const int pairs : {5, 7}) {
    HeatKernelDiagonalOptions odd;
    odd.contourPairs = pairs;
    const HeatKernelDiagonal a = computeHeatKernelDiagonal(m, times, odd);
    odd.threads = 1;
    const HeatKernelDiagonal one = computeHeatKernelDiagonal(m, times, odd);
    odd.threads = 3;
    const HeatKernelDiagonal three = computeHeatKernelDiagonal(m, times, odd);
    EXPECT_EQ(one.values, a.values) << pairs;
    EXPECT_EQ(three.values, a.values) << pairs;
    EXPECT_EQ(a.resolvents, pairs);
    for (std::size_t j = 0; j < times.size(); ++j) {
      const auto col = static_cast<Eigen::Index>(j);
      EXPECT_LT(maxRelative(a.values.col(col), ref.col(col)), pairs == 5 ? 1e-3 : 1e-5) << pairs << " t = " << times[j];
    }
  }
  for (std::size_t j = 0; j < times.size(); ++j) {
    const auto col = static_cast<Eigen::Index>(j);
    EXPECT_LT(maxRelative(exact.values.col(col), ref.col(col)), 1e-7) << "t = " << times[j];
    EXPECT_LT(maxRelative(contour12.values.col(col), ref.col(col)), 1e-9) << "t = " << times[j];
  }
}

// Obtuse and needle triangles and a boundary: a jittered grid, some of its vertices pushed almost
// onto a neighbour. Their huge local eigenvalues upset neither the Gauss rule nor the
// factorizations of the contour's resolvents (no pivoting).
TEST(HeatKernelDiagonal, ContourAndLanczosOnObtuseTrianglesWithBoundary) {
  const Mesh g = makeGrid(24, 24, 1.0, 1.0);
  Positions V = g.V();
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-0.3, 0.3);
  for (int j = 1; j < 24; ++j) {
    for (int i = 1; i < 24; ++i) {
      const int v = j * 25 + i;
      V(v, 0) += u(rng) / 24;
      V(v, 1) += u(rng) / 24;
      if ((i + 3 * j) % 17 == 0) V.row(v) = 0.97 * V.row(v + 1) + 0.03 * V.row(v);  // a needle
      V(v, 2) = 0.05 * std::sin(9 * V(v, 0)) * std::cos(7 * V(v, 1));
    }
  }
  const Mesh m(V, g.F());
  const Eigenbasis full = denseEigenbasis(LaplaceEigensolver(m));
  const std::vector<double> times = {1e-5, 1e-4, 1e-3};
  const Eigen::MatrixXd ref = computeHks(full, times);
  HeatKernelDiagonalOptions lo;
  lo.method = HeatKernelDiagonalMethod::Lanczos;
  const HeatKernelDiagonal lanczos = computeHeatKernelDiagonal(m, times, lo);
  EXPECT_TRUE(lanczos.converged);
  const HeatKernelDiagonal contour = computeHeatKernelDiagonal(m, times);
  for (std::size_t j = 0; j < times.size(); ++j) {
    const auto col = static_cast<Eigen::Index>(j);
    EXPECT_LT(maxRelative(lanczos.values.col(col), ref.col(col)), 1e-3) << "t = " << times[j];
    EXPECT_LT(maxRelative(contour.values.col(col), ref.col(col)), 1e-4) << "t = " << times[j] << " (contour)";
  }
}

// The HKS that the samples use by default (contour), and Lanczos's, at the sampling time against
// every eigenpair; and the HKS of the mesh-level entry with area normalization.
TEST(HeatKernelDiagonal, SamplesUseTheFullExpansionAtTheSamplingTime) {
  const Mesh m = noisyTorus();
  const Eigenbasis full = denseEigenbasis(LaplaceEigensolver(m));
  HksSampleOptions o;
  for (const HksMethod method : {HksMethod::Contour, HksMethod::Lanczos}) {
    o.method = method;
    const HksSampleResult r = computeHksSamples(m, o);
    ASSERT_GT(r.hksTime, 0);
    ASSERT_FALSE(r.samples.empty());
    EXPECT_TRUE(r.eigenConverged);
    const Eigen::MatrixXd ref = computeHks(full, {r.hksTime});
    const double err = maxRelative(r.hks, ref.col(0));
    EXPECT_LT(err, method == HksMethod::Contour ? 1e-4 : 0.01);
    RecordProperty(std::string("sampling_time_error_") + (method == HksMethod::Contour ? "contour" : "lanczos"),
                   std::to_string(err));
  }
  EXPECT_EQ(HksSampleOptions{}.method, HksMethod::Contour);
  const std::vector<double> times = {0.001, 0.01};
  const Eigen::MatrixXd area = computeMeshHks(m, times, {HksMethod::Contour, 0, HksNormalization::Area, 0});
  const Eigen::MatrixXd refArea = computeHks(full, times, HksNormalization::Area);
  for (Eigen::Index j = 0; j < 2; ++j) EXPECT_LT(maxRelative(area.col(j), refArea.col(j)), 1e-4);
  // The truncated expansion through the same entry is what computeHks gives.
  EigenpairOptions eo;
  eo.count = 40;
  const Eigen::MatrixXd eig = computeMeshHks(m, times, {HksMethod::Eigen, 40, HksNormalization::None, 0});
  EXPECT_LT(maxRelative(eig.col(1), computeHks(computeEigenbasis(m, eo), times).col(1)), 1e-8);
}

TEST(HeatKernelDiagonal, BadOptions) {
  const Mesh m = noisyTorus();
  HeatKernelDiagonalOptions o;
  EXPECT_THROW((void)computeHeatKernelDiagonal(m, {0.0}), InvalidInputError);
  EXPECT_THROW((void)computeHeatKernelDiagonal(m, {std::nan("")}), InvalidInputError);
  o.quadratureTolerance = 0;
  EXPECT_THROW((void)computeHeatKernelDiagonal(m, {0.01}, o), InvalidInputError);
  o = {};
  o.maxLanczosSteps = 0;
  EXPECT_THROW((void)computeHeatKernelDiagonal(m, {0.01}, o), InvalidInputError);
  o = {};
  o.threads = -1;
  EXPECT_THROW((void)computeHeatKernelDiagonal(m, {0.01}, o), InvalidInputError);
  for (const int pairs : {2, 13}) {
    o = {};
    o.contourPairs = pairs;
    EXPECT_THROW((void)computeHeatKernelDiagonal(m, {0.01}, o), InvalidInputError) << pairs << " contour pairs";
  }
  EXPECT_THROW((void)computeMeshHks(m, {-1.0}), InvalidInputError);
  // The contour at a large time: right up to its bound (the heat has spread: k_t = 1/area), then
  // refused rather than wrong.
  const double lambdaMax = computeHeatKernelDiagonal(m, {0.01}).lambdaMax;
  ASSERT_GT(lambdaMax, 0);
  const double area = vertexAreas(m).sum();
  const HeatKernelDiagonal spread = computeHeatKernelDiagonal(m, {0.9e12 / lambdaMax});
  EXPECT_LT((spread.values.array() * area - 1).abs().maxCoeff(), 1e-5);
  EXPECT_THROW((void)computeHeatKernelDiagonal(m, {1.1e12 / lambdaMax}), InvalidInputError);
  // A step bound too small to converge is reported, not hidden.
  o = {};
  o.method = HeatKernelDiagonalMethod::Lanczos;
  o.maxLanczosSteps = 2;
  const HeatKernelDiagonal capped = computeHeatKernelDiagonal(m, {0.002}, o);
  EXPECT_FALSE(capped.converged);
  EXPECT_GT(capped.unconverged, 0);
  EXPECT_EQ(capped.maxSteps, 2);
}

}  // namespace
}  // namespace nrg
