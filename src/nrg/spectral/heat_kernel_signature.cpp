// Heat kernel signature by eigen-expansion (Sun, Ovsjanikov & Guibas, "A concise and provably
// informative multi-scale signature based on heat diffusion", SGP 2009).
#include "nrg/spectral/heat_kernel_signature.h"

#include "nrg/core/errors.h"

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

}  // namespace nrg
