// Scores of a detected structure against a ground truth (Huang, Guibas & Mitra 2014, Sec. 5).
#pragma once

#include "nrg/mesh/mesh.h"

#include <vector>

namespace nrg {

/// The ground truth of a pattern: true elements and patches as mesh vertices.
struct GroundTruth {
  std::vector<int> locationPoints;
  std::vector<std::vector<int>> patches;  ///< corner vertices
  double spacing = 0;                     ///< s (mesh units)
};

/// Options of scoreDetection().
struct DetectionScoreOptions {
  /// A detected point counts for the closest true element within this distance (relative to s;
  /// the paper's 0.5). Distances are Euclidean.
  double snapRadius = 0.5;
};

/// How a detection compares with the truth.
struct DetectionScore {
  int truth = 0;      ///< true elements
  int detected = 0;   ///< detected location points
  int correct = 0;    ///< detected points matched one-to-one to a true element within the snap radius
  int incorrect = 0;  ///< the other detected points
  /// (correct − incorrect) / truth, the paper's detection ratio (1 is perfect; it can be negative).
  double ratio = 0;
  int truePatches = 0, detectedPatches = 0;
  int matchedPatches = 0;                      ///< detected patches whose corners match the corners of a true patch
  double patchPrecision = 0, patchRecall = 0;  ///< matched / detected, matched / true (0 when empty)
};

/// Matches detected location points to true elements (closest pairs first, one to one, within
/// the snap radius) and patches by their matched corner sets. Throws InvalidInputError for vertex
/// ids outside the mesh or a non-positive spacing.
[[nodiscard]] DetectionScore scoreDetection(const Mesh& mesh, const GroundTruth& truth,
                                            const std::vector<int>& detectedPoints,
                                            const std::vector<std::vector<int>>& detectedPatches,
                                            const DetectionScoreOptions& options = {});

}  // namespace nrg
