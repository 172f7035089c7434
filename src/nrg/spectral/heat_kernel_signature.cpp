// Heat kernel signature by eigen-expansion (Sun, Ovsjanikov & Guibas, "A concise and provably
// informative multi-scale signature based on heat diffusion", SGP 2009).
#include "nrg/spectral/heat_kernel_signature.h"

#include "nrg/core/errors.h"
#include "nrg/spectral/heat_kernel_diagonal.h"
#include "nrg/spectral/laplacian.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace nrg {

Eigen::MatrixXd computeHks(const Eigenbasis& basis, const std::vector<double>& times, HksNormalization normalization) {
  const Eigen::MatrixXd sq = basis.vectors.array().square().matrix();
  Eigen::MatrixXd hks(basis.vectors.rows(), static_cast<Eigen::Index>(times.size()));
  const double area = basis.mass.sum();
  for (std::size_t j = 0; j < times.size(); ++j) {
    const double t = times[j];
    if (!(t > 0) || !std::isfinite(t)) throw InvalidInputError("HKS times must be positive, got " + std::to_string(t));
    const Eigen::VectorXd w = (-t * basis.values.array().max(0.0)).exp().matrix();
    hks.col(static_cast<Eigen::Index>(j)) = sq * w;
    if (normalization == HksNormalization::Area) hks.col(static_cast<Eigen::Index>(j)) *= area;
  }
  return hks;
}

double hksTailWeight(const Eigenbasis& basis, double time) {
  return basis.values.size() == 0 ? 1.0 : std::exp(-time * basis.values[basis.values.size() - 1]);
}

Eigen::MatrixXd computeMeshHks(const Mesh& mesh, const std::vector<double>& times, const HksOptions& o) {
  if (o.method == HksMethod::Eigen) {
    EigenpairOptions eo;
    eo.count = std::max(1, std::min(o.eigenpairs, mesh.numVertices() - 2));
    const Eigenbasis basis = computeEigenbasis(mesh, eo);
    if (!basis.converged) throw SolverError("HKS: the eigensolver did not converge");
    return computeHks(basis, times, o.normalization);
  }
  HeatKernelDiagonalOptions ho;
  ho.method = heatKernelDiagonalMethod(o.method);
  ho.threads = o.threads;
  HeatKernelDiagonal d = computeHeatKernelDiagonal(mesh, times, ho);
  if (!d.converged)
    throw SolverError("HKS: " + std::to_string(d.unconverged) + " vertices did not meet the Lanczos tolerance");
  if (o.normalization == HksNormalization::Area) d.values *= vertexAreas(mesh).sum();
  return d.values;
}

}  // namespace nrg
