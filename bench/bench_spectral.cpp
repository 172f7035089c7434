// Eigenpairs plus HKS on stanford-dragon-50k: time, k, and the HKS error of k eigenpairs against
// a denser reference (2k eigenpairs), at a time the expansion resolves and at the default
// sampling time (where the truncation shows); and the banded solver against one band, in the
// same process (100 and 200 pairs). Then the HKS the samples use (the contour integral of
// resolvents, 6 pairs of nodes) at the sampling time against the same rule with 12 pairs (a
// 1.6e-12 rule), with 200 eigenpairs for comparison, on stanford-dragon-50k and chinese-dragon-10k;
// on the latter also the Lanczos Gauss rule, and the contour against it at a tight tolerance.
#include "nrg/mesh/mesh_io.h"
#include "nrg/spectral/heat_kernel_diagonal.h"
#include "nrg/spectral/heat_kernel_signature.h"
#include "nrg/spectral/hks_samples.h"
#include "nrg/spectral/laplace_eigenpairs.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>

int main(int argc, char** argv) {
  const std::string data = argc > 1 ? argv[1] : std::string(NRG_DATA_DIR);
  const std::string path = data + "/stanford-dragon-50k.off";
  if (!std::filesystem::exists(path)) {
    std::printf("%s is absent: nothing to benchmark\n", path.c_str());
    return 0;
  }
  const nrg::Mesh m = nrg::loadMesh(path).mesh;
  const nrg::LaplaceEigensolver solver(m);
  std::printf("setup (L, M, LDLT of L - sigma M): %.2f s\n", solver.setupSeconds());
  for (const int k : {50, 100}) {
    nrg::EigenpairOptions o;
    o.count = k;
    const nrg::Eigenbasis b = solver.compute(o);
    o.count = 2 * k;
    const nrg::Eigenbasis ref = solver.compute(o);
    const double tResolved = 7.0 / b.values[k - 1];
    const double tDefault = nrg::diffusionTime(0.5 * 0.0537);  // d_s of 1,700 even samples (bench_geodesic)
    for (const double t : {tResolved, tDefault}) {
      const Eigen::VectorXd h = nrg::computeHks(b, {t}).col(0), r = nrg::computeHks(ref, {t}).col(0);
      std::printf(
          "k = %3d: eigenpairs %.2f s (converged %d, %d solves), t = %.3g: max rel. HKS change vs %d pairs %.3g, "
          "tail weight %.3g\n",
          k, b.seconds, b.converged ? 1 : 0, b.operations, t, 2 * k,
          ((h - r).cwiseAbs().array() / r.array()).maxCoeff(), nrg::hksTailWeight(b, t));
    }
  }
  for (const int k : {100, 200}) {
    nrg::EigenpairOptions o;
    o.count = k;
    o.bandSize = 0;
    const nrg::Eigenbasis one = solver.compute(o);
    o.bandSize = nrg::EigenpairOptions{}.bandSize;
    const nrg::Eigenbasis banded = solver.compute(o);
    const double change = (banded.values - one.values).cwiseAbs().maxCoeff() / one.values[k - 1];
    std::printf("k = %3d: one band %.2f s, %d bands %.2f s: %.2fx faster, max eigenvalue change %.2g (relative)\n", k,
                one.seconds, banded.bands, banded.seconds, one.seconds / banded.seconds, change);
  }
  // The HKS in use: the samples' contour rule at their own sampling time.
  auto contourSection = [](const nrg::Mesh& mesh, const char* name) {
    const nrg::HksSampleResult samples = nrg::computeHksSamples(mesh);
    const double t = samples.hksTime;
    nrg::HeatKernelDiagonalOptions fine;
    fine.contourPairs = 12;
    const nrg::HeatKernelDiagonal ref = nrg::computeHeatKernelDiagonal(mesh, {t}, fine);
    const nrg::HeatKernelDiagonal rule = nrg::computeHeatKernelDiagonal(mesh, {t});
    auto err = [&](const Eigen::VectorXd& h) {
      return ((h - ref.values.col(0)).cwiseAbs().array() / ref.values.col(0).array()).maxCoeff();
    };
    nrg::EigenpairOptions o;
    o.count = 200;
    const nrg::Eigenbasis b = nrg::LaplaceEigensolver(mesh).compute(o);
    std::printf(
        "%s: samples (HKS by contour, 3 rounds, extrema, d_s) %.2f s; sampling t = %.4g (sqrt(4t) = %.3g)\n"
        "  contour, 6 pairs: %.2f s (LDLT factor %lld nonzeros), max rel. error %.3g against 12 pairs (%.2f s)\n"
        "  200 eigenpairs: %.2f s, max rel. error %.3g\n",
        name, samples.seconds, t, std::sqrt(4 * t), rule.seconds, static_cast<long long>(rule.factorNonZeros),
        err(rule.values.col(0)), ref.seconds, b.seconds, err(nrg::computeHks(b, {t}).col(0)));
    return t;
  };
  contourSection(m, "stanford-dragon-50k");
  const std::string small = data + "/chinese-dragon-10k.off";
  if (!std::filesystem::exists(small)) {
    std::printf("%s is absent: no Lanczos HKS run\n", small.c_str());
    return 0;
  }
  const nrg::Mesh c = nrg::loadMesh(small).mesh;
  const double t = contourSection(c, "chinese-dragon-10k");
  nrg::HeatKernelDiagonalOptions tight;
  tight.method = nrg::HeatKernelDiagonalMethod::Lanczos;
  tight.quadratureTolerance = 1e-8;
  const nrg::HeatKernelDiagonal ref = nrg::computeHeatKernelDiagonal(c, {t}, tight);
  nrg::HeatKernelDiagonalOptions lo;
  lo.method = nrg::HeatKernelDiagonalMethod::Lanczos;
  const nrg::HeatKernelDiagonal rule = nrg::computeHeatKernelDiagonal(c, {t}, lo);
  const nrg::HeatKernelDiagonal contour = nrg::computeHeatKernelDiagonal(c, {t});
  auto err = [&](const Eigen::VectorXd& h) {
    return ((h - ref.values.col(0)).cwiseAbs().array() / ref.values.col(0).array()).maxCoeff();
  };
  std::printf(
      "  Lanczos rule (tolerance 1e-6) %.2f s, %.1f steps per vertex (max %d), max rel. error %.3g against the rule "
      "at 1e-8 (%.2f s); the contour's against it %.3g\n",
      rule.seconds, rule.meanSteps, rule.maxSteps, err(rule.values.col(0)), ref.seconds, err(contour.values.col(0)));
  return 0;
}
