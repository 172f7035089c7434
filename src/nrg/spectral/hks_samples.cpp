// HKS extrema by geodesic non-maximum suppression and saliency (Huang, Guibas & Mitra 2014,
// Sec. 4.1; HKS of Sun, Ovsjanikov & Guibas 2009), and geodesic farthest-point sampling
// (Eldar et al. 1997; Sec. 4.2 of the paper seeds it with HKS extrema).
#include "nrg/spectral/hks_samples.h"

#include "nrg/core/errors.h"
#include "nrg/geodesic/geodesic_batch.h"
#include "nrg/mesh/geometry.h"
#include "nrg/mesh/point_kd_tree.h"
#include "nrg/spectral/heat_kernel_diagonal.h"
#include "nrg/spectral/heat_kernel_signature.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numeric>

namespace nrg {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

/// Vertices that are extrema of f within geodesic radius r (strict, ties broken by id).
std::vector<int> geodesicExtrema(const Mesh& mesh, const Eigen::VectorXd& f, double r, bool maxima, int threads) {
  // Candidates: one-ring extrema (a geodesic-neighbourhood extremum is one of them).
  auto beats = [&](int a, int b) {  // a ranks above b
    const double fa = maxima ? f[a] : -f[a], fb = maxima ? f[b] : -f[b];
    return fa > fb || (fa == fb && a < b);
  };
  std::vector<int> candidates;
  for (int v = 0; v < mesh.numVertices(); ++v) {
    bool extremum = true;
    mesh.forEachOutgoing(v, [&](int h) {
      if (beats(mesh.head(h), v)) extremum = false;
    });
    if (extremum) candidates.push_back(v);
  }
  for (Eigen::Index v = 0; v < f.size(); ++v) {
    if (!std::isfinite(f[v])) throw SolverError("HKS samples: the HKS is not finite at vertex " + std::to_string(v));
  }
  // Each candidate's run stops at the first vertex within r that ranks above it.
  std::vector<int> byRank(static_cast<std::size_t>(mesh.numVertices()));
  std::iota(byRank.begin(), byRank.end(), 0);
  std::sort(byRank.begin(), byRank.end(), beats);
  std::vector<int> rank(byRank.size());
  for (std::size_t k = 0; k < byRank.size(); ++k) rank[static_cast<std::size_t>(byRank[k])] = static_cast<int>(k);
  std::vector<char> keep(candidates.size(), 1);
  GeodesicBatchOptions o;
  o.geodesic.maxDistance = r;
  o.geodesic.stopRank = &rank;
  o.threads = threads;
  runGeodesicBatch(
      mesh, candidates, o, [&](std::size_t i, const GeodesicPropagator& g) { keep[i] = g.stoppedEarly() ? 0 : 1; },
      [&](std::size_t i, ExactGeodesicOptions& go) {
        go.stopRankBelow = rank[static_cast<std::size_t>(candidates[i])];
      });
  std::vector<int> out;
  for (std::size_t i = 0; i < candidates.size(); ++i) {
    if (keep[i]) out.push_back(candidates[i]);
  }
  return out;
}

}  // namespace

double estimateSampleSpacing(const Mesh& mesh, const std::vector<int>& samples, double maxDistance, int threads) {
  if (samples.size() < 2) return 0;
  std::vector<char> isSample(static_cast<std::size_t>(mesh.numVertices()), 0);
  for (const int s : samples) isSample[static_cast<std::size_t>(s)] = 1;
  std::vector<double> nearest(samples.size(), kInf);
  GeodesicBatchOptions o;
  o.geodesic.maxDistance = maxDistance;
  o.geodesic.stopAtNearest = &isSample;  // each run stops at its nearest other sample
  o.threads = threads;
  runGeodesicBatch(mesh, samples, o, [&](std::size_t i, const GeodesicPropagator& g) {
    for (const int w : g.reachedVertices()) {
      if (w != samples[i] && isSample[static_cast<std::size_t>(w)]) nearest[i] = std::min(nearest[i], g.distance(w));
    }
  });
  double sum = 0;
  int n = 0;
  for (const double d : nearest) {
    if (d < kInf) {
      sum += d;
      ++n;
    }
  }
  return n ? sum / n : 0;
}

double estimateSampleSpacing(const Mesh& mesh, const std::vector<int>& samples, int threads) {
  if (samples.size() < 2) return 0;
  Positions P(static_cast<Eigen::Index>(samples.size()), 3);
  for (std::size_t i = 0; i < samples.size(); ++i) P.row(static_cast<Eigen::Index>(i)) = mesh.V().row(samples[i]);
  const detail::PositionCloud cloud{P};
  detail::PositionTree tree(3, cloud, nanoflann::KDTreeSingleIndexAdaptorParams(16));
  tree.buildIndex();
  std::vector<double> nearest;
  for (Eigen::Index i = 0; i < P.rows(); ++i) {
    std::size_t ids[2];
    double d2[2];
    const double q[3] = {P(i, 0), P(i, 1), P(i, 2)};
    const std::size_t found = tree.knnSearch(q, 2, ids, d2);
    if (found == 2) nearest.push_back(std::sqrt(d2[1]));
  }
  std::nth_element(nearest.begin(), nearest.begin() + static_cast<std::ptrdiff_t>(nearest.size() / 2), nearest.end());
  const double median = nearest[nearest.size() / 2];
  if (!(median > 0)) return 0;
  return estimateSampleSpacing(mesh, samples, 4 * median, threads);
}

std::vector<int> farthestPointSamples(const Mesh& mesh, int count, const std::vector<int>& seeds) {
  if (count < 1 || count > mesh.numVertices()) {
    throw InvalidInputError("farthest-point sampling: the count must be in [1, " + std::to_string(mesh.numVertices()) +
                            "]");
  }
  std::vector<int> samples = seeds.empty() ? std::vector<int>{0} : seeds;
  for (const int s : samples) {
    if (s < 0 || s >= mesh.numVertices())
      throw InvalidInputError("farthest-point sampling: bad seed vertex " + std::to_string(s));
  }
  Eigen::VectorXd d = Eigen::VectorXd::Constant(mesh.numVertices(), kInf);
  GeodesicPropagator g(mesh);
  auto absorb = [&](int s, double bound) {
    ExactGeodesicOptions o;
    o.maxDistance = bound;
    g.propagate(s, o);
    for (const int w : g.reachedVertices()) d[w] = std::min(d[w], g.distance(w));
  };
  {  // all seeds in one multi-source propagation
    std::vector<SurfacePoint> sources;
    for (const int s : samples) sources.push_back(SurfacePoint::atVertex(s));
    g.propagate(sources, ExactGeodesicOptions{});
    for (const int w : g.reachedVertices()) d[w] = std::min(d[w], g.distance(w));
  }
  while (static_cast<int>(samples.size()) < count) {
    Eigen::Index far = 0;
    const double radius = d.maxCoeff(&far);
    if (!(radius > 0)) break;  // every vertex is a sample
    if (radius == kInf) {      // another component: seed it
      absorb(static_cast<int>(far), kInf);
    } else {
      absorb(static_cast<int>(far), radius);
    }
    samples.push_back(static_cast<int>(far));
  }
  samples.resize(std::min<std::size_t>(samples.size(), static_cast<std::size_t>(count)));
  return samples;
}

HksSampleResult computeHksSamples(const Mesh& mesh, const HksSampleOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  if (!(o.spacing >= 0) || !(o.hksLength > 0) || !(o.suppressionRadius > 0) || o.eigenpairs < 1 || o.refinements < 0) {
    throw InvalidInputError("HKS samples: need spacing ≥ 0, hksLength > 0, suppressionRadius > 0, eigenpairs ≥ 1");
  }
  HksSampleResult r;
  Eigenbasis basis;
  if (o.method == HksMethod::Eigen) {
    EigenpairOptions eo;
    eo.count = std::min(o.eigenpairs, mesh.numVertices() - 1);
    const LaplaceEigensolver solver(mesh);
    basis = solver.compute(eo);
    r.eigenConverged = basis.converged;
  } else {
    r.eigenConverged = true;  // no eigenpairs needed
  }
  double spacing = o.spacing > 0 ? o.spacing : 10 * meanEdgeLength(mesh);
  const int rounds = o.spacing > 0 ? 1 : o.refinements + 1;
  for (int round = 0; round < rounds; ++round) {
    r.hksTime = diffusionTime(o.hksLength * spacing);
    if (o.method == HksMethod::Eigen) {
      r.hks = computeHks(basis, {r.hksTime}).col(0);
      r.tailWeight = hksTailWeight(basis, r.hksTime);
    } else {
      HeatKernelDiagonalOptions ho;
      ho.method = heatKernelDiagonalMethod(o.method);
      ho.threads = o.threads;
      const HeatKernelDiagonal diagonal = computeHeatKernelDiagonal(mesh, {r.hksTime}, ho);
      r.hks = diagonal.values.col(0);
      r.eigenConverged = r.eigenConverged && diagonal.converged;
      r.tailWeight = 0;
    }
    std::vector<int> maxima = geodesicExtrema(mesh, r.hks, o.suppressionRadius * spacing, true, o.threads);
    r.isMinimum.assign(maxima.size(), 0);
    if (o.minima) {
      const std::vector<int> minima = geodesicExtrema(mesh, r.hks, o.suppressionRadius * spacing, false, o.threads);
      maxima.insert(maxima.end(), minima.begin(), minima.end());
      r.isMinimum.resize(maxima.size(), 1);
    }
    r.samples = maxima;
    // d_s from the samples, searching for each one's nearest sample within 2.5 times the guess.
    const double estimate = estimateSampleSpacing(mesh, r.samples, 2.5 * spacing, o.threads);
    r.spacing = estimate > 0 ? estimate : spacing;
    if (o.spacing == 0) spacing = r.spacing;
  }
  // Saliency (Sec. 4.1): the mean HKS difference to the one-ring.
  std::vector<double> sal(r.samples.size(), 0);
  for (std::size_t i = 0; i < r.samples.size(); ++i) {
    const int v = r.samples[i];
    double sum = 0;
    int n = 0;
    mesh.forEachOutgoing(v, [&](int h) {
      sum += std::abs(r.hks[v] - r.hks[mesh.head(h)]);
      ++n;
    });
    sal[i] = n ? sum / n : 0;
  }
  std::vector<std::size_t> order(r.samples.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return sal[a] > sal[b] || (sal[a] == sal[b] && r.samples[a] < r.samples[b]);
  });
  std::vector<int> samples;
  std::vector<double> saliency;
  std::vector<char> isMin;
  for (const std::size_t i : order) {
    samples.push_back(r.samples[i]);
    saliency.push_back(sal[i]);
    isMin.push_back(r.isMinimum[i]);
  }
  r.samples = std::move(samples);
  r.saliency = std::move(saliency);
  r.isMinimum = std::move(isMin);
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

}  // namespace nrg
