// The candidate stage (Huang, Guibas & Mitra 2014, Sec. 3.1 and 4.1) with HKS descriptors (Sun,
// Ovsjanikov & Guibas 2009).
#include "nrg/patch/candidate_stage.h"

#include "nrg/core/errors.h"
#include "nrg/spectral/heat_kernel_signature.h"
#include "nrg/spectral/hks_samples.h"

#include <chrono>
#include <cmath>

namespace nrg {

namespace {

double secondsSince(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

}  // namespace

CandidateResult computeCandidates(const Mesh& mesh, const std::vector<int>& samples, const CandidateOptions& o) {
  const auto start = std::chrono::steady_clock::now();
  if (samples.size() < 3) throw InvalidInputError("the candidate stage needs at least 3 samples");
  if (o.spacing < 0 || o.maxDistance < 0 || !(o.maxDistanceFactor > 0)) {
    throw InvalidInputError("d_s and d_max must be positive (or 0 to estimate them)");
  }
  if (o.patterns.empty()) throw InvalidInputError("no patch pattern requested");
  for (const int v : samples) {
    if (v < 0 || v >= mesh.numVertices())
      throw InvalidInputError("sample vertex " + std::to_string(v) + " is not in the mesh");
  }
  CandidateResult r;
  auto t = std::chrono::steady_clock::now();
  r.spacing = o.spacing > 0 ? o.spacing : estimateSampleSpacing(mesh, samples, o.threads);
  if (!(r.spacing > 0)) {
    throw InvalidInputError("cannot estimate the sample spacing d_s: no two samples are near each other; give it");
  }
  r.maxDistance = o.maxDistance > 0 ? o.maxDistance : o.maxDistanceFactor * r.spacing;
  r.timings.spacing = secondsSince(t);

  t = std::chrono::steady_clock::now();
  if (o.sampleDescriptors.size() > 0) {
    r.sampleDescriptors = o.sampleDescriptors;
  } else if (o.hks) {
    std::vector<double> times;
    for (const double len : o.hksLengths) times.push_back(diffusionTime(len * r.spacing));
    const Eigen::MatrixXd hks =
        computeMeshHks(mesh, times, {o.hksMethod, o.eigenpairs, HksNormalization::Area, o.threads});
    r.sampleDescriptors.resize(static_cast<Eigen::Index>(samples.size()), hks.cols());
    for (std::size_t i = 0; i < samples.size(); ++i)
      r.sampleDescriptors.row(static_cast<Eigen::Index>(i)) = hks.row(samples[i]);
  }
  r.timings.descriptors = secondsSince(t);

  t = std::chrono::steady_clock::now();
  CandidateCurveOptions co;
  co.maxDistance = r.maxDistance;
  co.threads = o.threads;
  co.cache = o.curveCache;
  r.curves = computeCandidateCurves(mesh, samples, co);
  r.timings.curves = secondsSince(t);

  t = std::chrono::steady_clock::now();
  for (const PatchPattern p : o.patterns) {
    CandidatePatchOptions po = o.patch;
    po.pattern = p;
    po.sampleDescriptors = r.sampleDescriptors;
    if (po.threads == 0) po.threads = o.threads;
    r.patches.push_back(computeCandidatePatches(mesh, r.curves, po));
  }
  r.timings.patches = secondsSince(t);
  r.timings.total = secondsSince(start);
  return r;
}

}  // namespace nrg
