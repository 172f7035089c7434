// Sample points for structure detection (Sec. 4.1): local maxima of the heat kernel signature
// by geodesic non-maximum suppression, with a saliency score and the spacing estimate d_s; and
// farthest-point sampling by exact geodesic distance (Sec. 4.2).
#pragma once

#include "nrg/mesh/mesh.h"
#include "nrg/spectral/heat_kernel_signature.h"

#include <Eigen/Core>

#include <vector>

namespace nrg {

/// Options of computeHksSamples().
struct HksSampleOptions {
  HksMethod method = HksMethod::Contour;  ///< see HksMethod
  /// Expected sample spacing d_s (absolute, mesh units). 0 starts from 10 × the mean edge length
  /// and re-estimates d_s from the samples `refinements` times.
  double spacing = 0;
  int refinements = 2;  ///< re-estimations of d_s (and the HKS time) when spacing = 0
  /// HKS time scale as a diffusion length sqrt(4t), relative to d_s (t = (hksLength·d_s)² / 4).
  double hksLength = 0.5;
  double suppressionRadius = 0.5;  ///< non-maximum suppression radius r, relative to d_s
  bool minima = false;             ///< also take local minima of the HKS
  int eigenpairs = 200;            ///< eigenpairs of the HKS expansion (HksMethod::Eigen)
  int threads = 0;                 ///< worker threads for the geodesic neighbourhoods; 0 = all
};

/// The samples, with their scores and diagnostics.
struct HksSampleResult {
  std::vector<int> samples;      ///< vertex ids, by decreasing saliency (ties by id)
  std::vector<double> saliency;  ///< per sample: mean |HKS difference| to its one-ring (Sec. 4.1)
  std::vector<char> isMinimum;   ///< per sample: 1 for a local minimum, 0 for a maximum
  double spacing = 0;            ///< d_s: mean geodesic distance from each sample to its closest other sample
  double hksTime = 0;            ///< the t used (mesh units²)
  double tailWeight = 1;         ///< exp(−λ_k t): near 0 when k eigenpairs resolve t (see issue notes)
  Eigen::VectorXd hks;           ///< #V, the HKS used
  /// The HKS solver met its tolerance: the eigensolver (Eigen) or every vertex's Gauss rule
  /// (Lanczos); always true for the contour and probing.
  bool eigenConverged = false;
  double seconds = 0;
};

/// HKS extrema as sample points. Throws InvalidInputError for bad options.
[[nodiscard]] HksSampleResult computeHksSamples(const Mesh& mesh, const HksSampleOptions& options = {});

/// d_s: the mean, over the samples, of the exact geodesic distance to the closest other sample
/// (searched within `maxDistance`, absolute; samples with none that close are left out). Returns
/// 0 when no sample has a neighbour in range.
[[nodiscard]] double estimateSampleSpacing(const Mesh& mesh, const std::vector<int>& samples, double maxDistance,
                                           int threads = 0);

/// d_s with the search radius chosen from the samples: four times the median Euclidean distance from a
/// sample to its nearest other sample (a lower bound of the geodesic one).
[[nodiscard]] double estimateSampleSpacing(const Mesh& mesh, const std::vector<int>& samples, int threads = 0);
/// Farthest-point sampling by exact geodesic distance: starts from `seeds` (or vertex 0 when
/// empty) and adds the vertex farthest from all samples until `count` samples exist. Each new
/// sample's propagation is bounded by the current covering radius, so it costs what it changes.
[[nodiscard]] std::vector<int> farthestPointSamples(const Mesh& mesh, int count, const std::vector<int>& seeds = {});

}  // namespace nrg
