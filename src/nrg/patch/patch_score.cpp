// The regularity score of Huang, Guibas & Mitra 2014, Sec. 4.1, with the heat kernel signature
// of Sun, Ovsjanikov & Guibas 2009 as the edge-consistency descriptor.
#include "nrg/patch/patch_score.h"

#include "nrg/core/errors.h"
#include "nrg/patch/candidate_curves.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace nrg {

namespace {

double regularAngle(std::size_t corners) {
  return std::numbers::pi - 2 * std::numbers::pi / static_cast<double>(corners);
}

}  // namespace

std::size_t farthestFromRegular(std::span<const double> cornerAngles) {
  const double alpha = regularAngle(cornerAngles.size());
  std::size_t at = 0;
  for (std::size_t i = 1; i < cornerAngles.size(); ++i) {
    if (std::abs(cornerAngles[i] - alpha) > std::abs(cornerAngles[at] - alpha)) at = i;
  }
  return at;
}

double shapeScore(std::span<const double> cornerAngles, const RegularityScoreOptions& options, double singularAngle) {
  if (cornerAngles.empty()) return 0;
  const double alpha = regularAngle(cornerAngles.size());
  // A singular corner can only lower a_P in place of the worst corner; the others keep theirs.
  const std::size_t at = farthestFromRegular(cornerAngles);
  double worst = std::abs(cornerAngles[at] - alpha), others = 0;
  for (std::size_t i = 0; i < cornerAngles.size(); ++i) {
    if (i != at) others = std::max(others, std::abs(cornerAngles[i] - alpha));
  }
  if (singularAngle > 0) worst = std::min(worst, std::max(others, std::abs(cornerAngles[at] - singularAngle)));
  return std::exp(-worst * worst / (2 * options.sigma * options.sigma));
}

double edgeScore(std::span<const double> curveDistances) {
  double s = 1;
  for (const double d : curveDistances) s = std::min(s, 1 - d);
  return std::max(s, 0.0);
}

double regularityScore(const PatchScoreInput& patch, const RegularityScoreOptions& options) {
  return shapeScore(patch.cornerAngles, options, patch.singularAngle) * edgeScore(patch.curveDistances);
}

std::vector<double> curveDescriptorDistances(const CandidateCurveSet& curves, const Eigen::MatrixXd& descriptors) {
  std::vector<double> d(curves.curves.size(), 0.0);
  if (descriptors.size() == 0) return d;
  if (descriptors.rows() != static_cast<Eigen::Index>(curves.samples.size())) {
    throw InvalidInputError("the sample descriptors have " + std::to_string(descriptors.rows()) + " rows for " +
                            std::to_string(curves.samples.size()) + " samples");
  }
  for (std::size_t c = 0; c < d.size(); ++c) {
    const auto& cv = curves.curves[c];
    double worst = 0;
    for (Eigen::Index k = 0; k < descriptors.cols(); ++k) {
      const double x = descriptors(cv.a, k), y = descriptors(cv.b, k);
      const double scale = std::max(std::abs(x), std::abs(y));
      if (scale > 0) worst = std::max(worst, std::abs(x - y) / scale);
    }
    d[c] = std::min(worst, 1.0);
  }
  return d;
}

}  // namespace nrg
