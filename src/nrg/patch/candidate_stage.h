// The whole candidate stage of Sec. 3.1 for one surface: d_s and d_max, the HKS descriptors of the
// samples (for the edge-consistency score of Sec. 4.1), the candidate curves, and the candidate
// patches of each requested pattern.
#pragma once

#include "nrg/mesh/mesh.h"
#include "nrg/patch/candidate_patches.h"

#include "nrg/spectral/heat_kernel_signature.h"

#include <Eigen/Core>
#include <vector>

namespace nrg {

/// Options of computeCandidates().
struct CandidateOptions {
  double spacing = 0;            ///< d_s (absolute); 0 estimates it from the samples (estimateSampleSpacing)
  double maxDistanceFactor = 3;  ///< d_max = this × d_s (the paper's 3)
  double maxDistance = 0;        ///< d_max (absolute); overrides the factor when > 0
  std::vector<PatchPattern> patterns = {PatchPattern::Triangle};  ///< one candidate set each
  /// Per-sample descriptors for s_edge (#samples × k). Empty: computed as the area-normalized HKS
  /// at the diffusion lengths `hksLengths` × d_s by `hksMethod`, unless `hks` is off.
  Eigen::MatrixXd sampleDescriptors;
  bool hks = true;                                   ///< compute HKS descriptors (else s_edge = 1)
  std::vector<double> hksLengths = {0.5, 1.0, 2.0};  ///< diffusion lengths sqrt(4t), relative to d_s
  HksMethod hksMethod = HksMethod::Contour;          ///< how the descriptors' HKS is computed
  int eigenpairs = 50;                               ///< eigenpairs of the HKS expansion (HksMethod::Eigen)
  CandidatePatchOptions patch;  ///< corner pruning, score, threads (its pattern and descriptors are set per run)
  int threads = 0;              ///< worker threads; 0 uses every core
  /// Optional (not owned): curves kept from earlier calls (see CandidateCurveCache; its d_max must
  /// be this call's).
  CandidateCurveCache* curveCache = nullptr;
};

/// Wall time of each step (seconds).
struct CandidateTimings {
  double spacing = 0, descriptors = 0, curves = 0, patches = 0, total = 0;
};

/// The candidate curves and patches of one surface.
struct CandidateResult {
  double spacing = 0;      ///< d_s used
  double maxDistance = 0;  ///< d_max used
  Eigen::MatrixXd sampleDescriptors;
  CandidateCurveSet curves;
  std::vector<CandidatePatchSet> patches;  ///< one per requested pattern, in order
  CandidateTimings timings;
};

/// Runs the candidate stage. Throws InvalidInputError for fewer than 3 samples, bad sample ids or
/// options, or when d_s cannot be estimated (no two samples near each other).
[[nodiscard]] CandidateResult computeCandidates(const Mesh& mesh, const std::vector<int>& samples,
                                                const CandidateOptions& options = {});

}  // namespace nrg
