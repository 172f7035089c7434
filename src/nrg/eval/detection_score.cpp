// The detection ratio of Huang, Guibas & Mitra 2014, Sec. 5 (Fig. 14), and patch precision and
// recall against a ground truth.
#include "nrg/eval/detection_score.h"

#include "nrg/core/errors.h"

#include <algorithm>
#include <map>
#include <set>
#include <tuple>

namespace nrg {

DetectionScore scoreDetection(const Mesh& mesh, const GroundTruth& truth, const std::vector<int>& detectedPoints,
                              const std::vector<std::vector<int>>& detectedPatches, const DetectionScoreOptions& o) {
  if (!(truth.spacing > 0)) throw InvalidInputError("detection score: the spacing must be positive");
  if (!(o.snapRadius > 0)) throw InvalidInputError("detection score: the snap radius must be positive");
  auto check = [&](int v) {
    if (v < 0 || v >= mesh.numVertices())
      throw InvalidInputError("detection score: vertex " + std::to_string(v) + " is not in the mesh");
  };
  for (const int v : truth.locationPoints) check(v);
  for (const int v : detectedPoints) check(v);
  for (const auto& p : truth.patches) std::for_each(p.begin(), p.end(), check);
  for (const auto& p : detectedPatches) std::for_each(p.begin(), p.end(), check);

  DetectionScore s;
  s.truth = static_cast<int>(truth.locationPoints.size());
  s.detected = static_cast<int>(detectedPoints.size());
  const double radius = o.snapRadius * truth.spacing;
  std::vector<std::tuple<double, int, int>> close;  // (distance, detected index, true index)
  for (std::size_t d = 0; d < detectedPoints.size(); ++d) {
    for (std::size_t t = 0; t < truth.locationPoints.size(); ++t) {
      const double dist = (mesh.position(detectedPoints[d]) - mesh.position(truth.locationPoints[t])).norm();
      if (dist <= radius) close.emplace_back(dist, static_cast<int>(d), static_cast<int>(t));
    }
  }
  std::sort(close.begin(), close.end());
  std::map<int, int> trueOf;  // detected vertex → matched true vertex
  std::set<int> usedDetected, usedTrue;
  for (const auto& [dist, d, t] : close) {
    if (usedDetected.count(d) || usedTrue.count(t)) continue;
    usedDetected.insert(d);
    usedTrue.insert(t);
    trueOf[detectedPoints[static_cast<std::size_t>(d)]] = truth.locationPoints[static_cast<std::size_t>(t)];
  }
  s.correct = static_cast<int>(usedDetected.size());
  s.incorrect = s.detected - s.correct;
  s.ratio = s.truth > 0 ? static_cast<double>(s.correct - s.incorrect) / s.truth : 0.0;

  std::set<std::vector<int>> trueSets;
  for (auto p : truth.patches) {
    std::sort(p.begin(), p.end());
    trueSets.insert(p);
  }
  std::set<std::vector<int>> matched;
  for (const auto& p : detectedPatches) {
    std::vector<int> mapped;
    for (const int c : p) {
      const auto it = trueOf.find(c);
      if (it == trueOf.end()) break;
      mapped.push_back(it->second);
    }
    if (mapped.size() != p.size()) continue;
    std::sort(mapped.begin(), mapped.end());
    if (trueSets.count(mapped)) matched.insert(mapped);
  }
  s.truePatches = static_cast<int>(truth.patches.size());
  s.detectedPatches = static_cast<int>(detectedPatches.size());
  s.matchedPatches = static_cast<int>(matched.size());
  s.patchPrecision = s.detectedPatches > 0 ? static_cast<double>(s.matchedPatches) / s.detectedPatches : 0.0;
  s.patchRecall = s.truePatches > 0 ? static_cast<double>(s.matchedPatches) / s.truePatches : 0.0;
  return s;
}

}  // namespace nrg
