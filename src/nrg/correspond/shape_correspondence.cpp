// Markerless correspondence by hyper NRG-subdivision extraction: Huang, Guibas & Mitra, "Near-
// Regular Structure Discovery Using Linear Programming", ACM TOG 2014, Sec. 4.2. Descriptors are
// the heat kernel signature (Sun, Ovsjanikov & Guibas 2009). The geometric optimization between
// rounds moves each matched target sample to the vertex whose geodesic distances to its matched
// neighbours best agree with the source's (a least-squares geodesic multilateration, which for
// near-isometric pairs plays the role of the paper's non-rigid registration), and carries the other
// covered source samples over by the dense map; both become landmarks of the next round's
// farthest-point sampling, unless their geodesic distances to the landmarks around them disagree
// between the shapes (a consensus test in the spirit of RANSAC's, Fischler & Bolles 1981).
#include "nrg/correspond/shape_correspondence.h"

#include "nrg/core/errors.h"
#include "nrg/core/parallel_for.h"
#include "nrg/correspond/sparse_field.h"
#include "nrg/geodesic/geodesic_batch.h"
#include "nrg/mesh/geometry.h"
#include "nrg/patch/candidate_stage.h"
#include "nrg/spectral/heat_kernel_signature.h"
#include "nrg/spectral/hks_samples.h"
#include "nrg/spectral/laplace_eigenpairs.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <unordered_map>

namespace nrg {

namespace {

using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

Eigen::MatrixXd rowsOf(const Eigen::MatrixXd& m, const std::vector<int>& rows) {
  Eigen::MatrixXd r(static_cast<Eigen::Index>(rows.size()), m.cols());
  for (std::size_t i = 0; i < rows.size(); ++i) r.row(static_cast<Eigen::Index>(i)) = m.row(rows[i]);
  return r;
}

const CandidatePatchSet& triangleSet(const CandidateResult& c) {
  return c.patches.front();  // computeCandidates ran with the Triangle pattern only
}

/// The boundary of a candidate triangle, read from corner `start` on.
TrianglePatchBoundary boundaryOf(const CandidateCurveSet& curves, const CandidatePatch& p, int start) {
  TrianglePatchBoundary b;
  b.faces = p.faces;
  for (int e = 0; e < 3; ++e) {
    const auto& [cid, sign] = p.curves[static_cast<std::size_t>((start + e) % 3)];
    std::vector<int> snapped = curves.curves[static_cast<std::size_t>(cid)].snapped;
    if (sign < 0) std::reverse(snapped.begin(), snapped.end());
    b.corners[static_cast<std::size_t>(e)] = static_cast<int>(b.loop.size());
    b.loop.insert(b.loop.end(), snapped.begin(), snapped.end() - 1);
  }
  return b;
}

double coveredAreaFraction(const Mesh& mesh, const Eigen::VectorXd& areas, const std::vector<char>& covered) {
  double a = 0;
  for (int f = 0; f < mesh.numFaces(); ++f) {
    if (covered[static_cast<std::size_t>(f)]) a += areas[f];
  }
  return a / areas.sum();
}

/// The consensus test's radius and tolerances are finite and ≥ 0.
bool consensusOptionsValid(const CorrespondenceOptions& o) {
  auto ok = [](double x) { return x >= 0 && std::isfinite(x); };
  return ok(o.consensusRadius) && ok(o.consensusTolerance) && ok(o.consensusRelativeTolerance);
}

}  // namespace

Eigen::MatrixXd computeShapeDescriptors(const Mesh& mesh, const std::vector<double>& lengths, int eigenpairs,
                                        double unit) {
  if (lengths.empty() || eigenpairs < 1) throw InvalidInputError("shape descriptors: need lengths and eigenpairs ≥ 1");
  for (const double l : lengths) {
    if (!(l > 0)) throw InvalidInputError("shape descriptors: diffusion lengths must be positive");
  }
  if (mesh.numVertices() < 4) throw InvalidInputError("shape descriptors: the mesh is too small");
  EigenpairOptions eo;
  eo.count = std::min(eigenpairs, mesh.numVertices() - 1);
  const Eigenbasis basis = computeEigenbasis(mesh, eo);
  const double scale = unit > 0 ? unit : std::sqrt(totalArea(mesh));
  std::vector<double> times;
  for (const double l : lengths) times.push_back(diffusionTime(l * scale));
  Eigen::MatrixXd hks = computeHks(basis, times, unit > 0 ? HksNormalization::None : HksNormalization::Area);
  return hks.array().max(1e-300).log().matrix();
}

namespace {

/// Per landmark, the landmarks within each shape's bound and their distances: SparseFields over
/// landmark indices (memory grows with the landmarks in reach, not with n²). The source's bound is
/// the consensus radius; the target's is far enough to tell a distance that grew past the
/// tolerance from one within it. Validates the inputs as consistentLandmarks() documents.
struct LandmarkReach {
  std::vector<SparseField> source, target;
  double radius = 0, tolerance = 0;  ///< the consensus radius and tolerance, source units
  double relativeTolerance = 0;      ///< the allowance for stretch (fraction)
  double scale = 1;                  ///< target lengths per source length

  /// Landmark a's distance d to landmark b on the source agrees with theirs on the target.
  [[nodiscard]] bool agrees(std::size_t a, int b, double d) const {
    return std::abs(lookup(target[a], b) / scale - d) <= tolerance + relativeTolerance * d;
  }
};

LandmarkReach landmarkReach(const Mesh& S, const std::vector<int>& sourceVertices, const Mesh& T,
                            const std::vector<int>& targetVertices, const CorrespondenceOptions& o, double spacing,
                            double scale, PairwiseDistanceCache* sourceCache, PairwiseDistanceCache* targetCache) {
  const std::size_t n = sourceVertices.size();
  if (targetVertices.size() != n) throw InvalidInputError("consensus: the landmark lists differ in length");
  for (std::size_t k = 0; k < n; ++k) {
    if (sourceVertices[k] < 0 || sourceVertices[k] >= S.numVertices() || targetVertices[k] < 0 ||
        targetVertices[k] >= T.numVertices())
      throw InvalidInputError("consensus: landmark " + std::to_string(k) + " names a vertex outside its mesh");
  }
  if (!consensusOptionsValid(o) || !(spacing > 0) || !std::isfinite(spacing) || !(scale > 0) || !std::isfinite(scale))
    throw InvalidInputError("consensus: need a finite radius and tolerances ≥ 0, spacing > 0 and scale > 0");
  if ((sourceCache && &sourceCache->mesh() != &S) || (targetCache && &targetCache->mesh() != &T))
    throw InvalidInputError("consensus: a distance cache belongs to another mesh");
  LandmarkReach r;
  r.radius = o.consensusRadius * spacing;
  r.tolerance = o.consensusTolerance * spacing;
  r.relativeTolerance = o.consensusRelativeTolerance;
  r.scale = scale;
  r.source.resize(n);
  r.target.resize(n);
  // The distances come from the cache, or from pairwise geodesics (meeting in the middle).
  auto between = [&o](const Mesh& mesh, const std::vector<int>& vertices, double bound, PairwiseDistanceCache* cache,
                      std::vector<SparseField>& out) {
    std::vector<int> distinct(vertices);
    std::sort(distinct.begin(), distinct.end());
    distinct.erase(std::unique(distinct.begin(), distinct.end()), distinct.end());
    std::vector<std::vector<int>> at(distinct.size());  // distinct vertex → the landmarks on it
    for (std::size_t j = 0; j < vertices.size(); ++j) {
      const auto d = std::lower_bound(distinct.begin(), distinct.end(), vertices[j]) - distinct.begin();
      at[static_cast<std::size_t>(d)].push_back(static_cast<int>(j));
    }
    for (const auto& here : at) {
      for (const int i : here)
        for (const int j : here) out[static_cast<std::size_t>(i)].emplace_back(j, 0.0);
    }
    std::optional<PairwiseDistanceCache> own;
    if (!cache) {
      PairwiseDistanceCacheOptions co;
      co.threads = o.threads;
      cache = &own.emplace(mesh, co);
    }
    for (const VertexPairDistance& p : cache->distances(distinct, bound)) {
      for (const int i : at[static_cast<std::size_t>(p.a)])
        for (const int j : at[static_cast<std::size_t>(p.b)]) {
          out[static_cast<std::size_t>(i)].emplace_back(j, p.distance);
          out[static_cast<std::size_t>(j)].emplace_back(i, p.distance);
        }
    }
    for (auto& f : out) std::sort(f.begin(), f.end());
  };
  between(S, sourceVertices, r.radius * (1 + 1e-9), sourceCache, r.source);
  between(T, targetVertices, scale * ((1 + o.consensusRelativeTolerance) * r.radius + r.tolerance) * 1.01, targetCache,
          r.target);
  return r;
}

/// The local vote of consistentLandmarks() on landmarks with their reach computed.
std::vector<char> localVote(const LandmarkReach& r) {
  const std::size_t n = r.source.size();
  std::vector<int> nearAll(n, 0);
  for (std::size_t a = 0; a < n; ++a) {
    for (const auto& [b, d] : r.source[a]) nearAll[a] += static_cast<int>(a) != b && d <= r.radius ? 1 : 0;
  }
  std::vector<char> keep(n, 1);
  for (int pass = 0; pass < 2; ++pass) {
    std::vector<char> next(n, 1);
    for (std::size_t a = 0; a < n; ++a) {
      if (nearAll[a] < 3) continue;
      int near = 0, agree = 0;
      for (const auto& [b, d] : r.source[a]) {
        if (static_cast<int>(a) == b || !keep[static_cast<std::size_t>(b)] || !(d <= r.radius)) continue;
        ++near;
        agree += r.agrees(a, b, d) ? 1 : 0;
      }
      next[a] = near > 0 && 2 * agree >= near ? 1 : 0;
    }
    keep = std::move(next);
  }
  return keep;
}

}  // namespace

std::vector<char> consistentLandmarks(const Mesh& S, const std::vector<int>& sourceVertices, const Mesh& T,
                                      const std::vector<int>& targetVertices, const CorrespondenceOptions& o,
                                      double spacing, double scale, PairwiseDistanceCache* sourceCache,
                                      PairwiseDistanceCache* targetCache) {
  return localVote(landmarkReach(S, sourceVertices, T, targetVertices, o, spacing, scale, sourceCache, targetCache));
}

std::vector<char> consistentTriangles(const Mesh& S, const Mesh& T, const std::vector<MatchedTriangle>& triangles,
                                      const CorrespondenceOptions& o, double spacing, double scale,
                                      PairwiseDistanceCache* sourceCache, PairwiseDistanceCache* targetCache) {
  std::vector<std::pair<int, int>> pairs;  // the distinct corner pairs (source vertex, target vertex)
  for (const MatchedTriangle& m : triangles)
    for (std::size_t k = 0; k < 3; ++k) pairs.emplace_back(m.source[k], m.target[k]);
  std::sort(pairs.begin(), pairs.end());
  pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
  std::vector<int> sv, tv;
  for (const auto& [a, b] : pairs) sv.push_back(a), tv.push_back(b);
  std::vector<std::array<int, 3>> corner(triangles.size());  // per triangle, its corners' pair indices
  for (std::size_t i = 0; i < triangles.size(); ++i) {
    for (std::size_t k = 0; k < 3; ++k) {
      const auto it =
          std::lower_bound(pairs.begin(), pairs.end(), std::make_pair(triangles[i].source[k], triangles[i].target[k]));
      corner[i][k] = static_cast<int>(it - pairs.begin());
    }
  }
  const LandmarkReach reach = landmarkReach(S, sv, T, tv, o, spacing, scale, sourceCache, targetCache);
  const std::vector<char> pass = localVote(reach);
  std::vector<char> keep(triangles.size(), 1);
  for (std::size_t i = 0; i < triangles.size(); ++i) {
    for (const int c : corner[i])
      if (!pass[static_cast<std::size_t>(c)]) keep[i] = 0;
  }
  if (!o.componentConsensus) return keep;

  // The kept triangles' connected components, through shared corner pairs.
  std::vector<int> parent(pairs.size());
  for (std::size_t c = 0; c < parent.size(); ++c) parent[c] = static_cast<int>(c);
  const auto find = [&parent](int x) {
    while (parent[static_cast<std::size_t>(x)] != x) {
      parent[static_cast<std::size_t>(x)] = parent[static_cast<std::size_t>(parent[static_cast<std::size_t>(x)])];
      x = parent[static_cast<std::size_t>(x)];
    }
    return x;
  };
  std::vector<char> used(pairs.size(), 0);
  for (std::size_t i = 0; i < triangles.size(); ++i) {
    if (!keep[i]) continue;
    for (const int c : corner[i]) {
      used[static_cast<std::size_t>(c)] = 1;
      parent[static_cast<std::size_t>(find(c))] = find(corner[i][0]);
    }
  }
  std::vector<int> componentOf(pairs.size(), -1);  // per used corner pair, its component
  std::vector<int> sizes;                          // per component, its corner pairs
  {
    std::vector<int> index(pairs.size(), -1);  // per root, its component
    for (std::size_t c = 0; c < pairs.size(); ++c) {
      if (!used[c]) continue;
      int& k = index[static_cast<std::size_t>(find(static_cast<int>(c)))];
      if (k < 0) k = static_cast<int>(sizes.size()), sizes.push_back(0);
      componentOf[c] = k;
      ++sizes[static_cast<std::size_t>(k)];
    }
  }
  const std::size_t K = sizes.size();
  if (K < 2) return keep;
  // Per component, for each other in reach: the corner distances between them within the radius,
  // and how many agree.
  std::vector<std::map<int, std::pair<int, int>>> links(K);
  for (std::size_t a = 0; a < pairs.size(); ++a) {
    if (componentOf[a] < 0) continue;
    for (const auto& [b, d] : reach.source[a]) {
      const int kb = componentOf[static_cast<std::size_t>(b)];
      if (!(d <= reach.radius) || kb < 0 || kb == componentOf[a]) continue;
      auto& [n, ok] = links[static_cast<std::size_t>(componentOf[a])][kb];
      ++n;
      ok += reach.agrees(a, b, d) ? 1 : 0;
    }
  }
  // Grown from the largest component (1 anchored, 0 dropped, −1 undecided and kept): a component
  // joins the anchored ones when at least half of its distances to them within the radius agree
  // (at least 3 distances), and goes when fewer than a third do and the anchored ones hold at least
  // 1.5 times its corners: between two regions of about the same size that disagree, neither is
  // known to be the wrong one.
  std::vector<int> state(K, -1);
  const auto largest = static_cast<std::size_t>(std::max_element(sizes.begin(), sizes.end()) - sizes.begin());
  state[largest] = 1;
  int anchored = sizes[largest];
  for (bool changed = true; changed;) {
    changed = false;
    std::vector<int> next = state;
    int grown = anchored;
    for (std::size_t k = 0; k < K; ++k) {
      if (state[k] != -1) continue;
      int n = 0, ok = 0;
      for (const auto& [j, counts] : links[k]) {
        if (state[static_cast<std::size_t>(j)] != 1) continue;
        n += counts.first;
        ok += counts.second;
      }
      if (n < 3) continue;  // out of the anchored ones' reach, for now
      if (2 * ok >= n) {
        next[k] = 1;
        grown += sizes[k];
      } else if (3 * ok < n && 2 * anchored >= 3 * sizes[k]) {
        next[k] = 0;
      }
      changed = changed || next[k] != -1;
    }
    state = std::move(next);
    anchored = grown;
  }
  for (std::size_t i = 0; i < triangles.size(); ++i) {
    if (keep[i] && state[static_cast<std::size_t>(componentOf[static_cast<std::size_t>(corner[i][0])])] == 0)
      keep[i] = 0;
  }
  return keep;
}

CorrespondenceResult computeShapeCorrespondence(const Mesh& S, const Mesh& T, const CorrespondenceOptions& o) {
  const auto start = Clock::now();
  if (o.samples < 4 || o.iterations < 1 || !(o.resample >= 0) || !(o.maxDistance > 1) || !(o.refineRadius >= 0) ||
      !(o.uniquenessFraction > 0 && o.uniquenessFraction <= 1) || !(o.targetDensity >= 1) ||
      !consensusOptionsValid(o) || !std::isfinite(o.consensusLoosenFactor) ||
      !(o.consensusLoosenKept >= 0 && o.consensusLoosenKept <= 1) ||
      !(o.consensusLoosenCoverage >= 0 && o.consensusLoosenCoverage <= 1)) {
    throw InvalidInputError(
        "correspondence: need samples ≥ 4, iterations ≥ 1, resample ≥ 0, maxDistance > 1, refineRadius ≥ 0, "
        "uniquenessFraction in (0, 1], targetDensity ≥ 1, finite consensus radius and tolerances "
        "≥ 0, a finite consensus loosening factor, and its kept and coverage fractions in [0, 1]");
  }
  const Eigen::VectorXd areaS = faceAreas(S), areaT = faceAreas(T);
  const bool same = o.scale == CorrespondenceScale::Same;
  // Same units: the target's sample count follows its area, so both have the same spacing.
  const double areaRatio = same ? areaT.sum() / areaS.sum() : 1.0;
  const int samplesT = std::max(4, static_cast<int>(std::lround(o.targetDensity * areaRatio * o.samples)));
  const double lengthScale = same ? 1.0 : std::sqrt(areaT.sum() / areaS.sum());
  if (o.samples > S.numVertices() || samplesT > T.numVertices()) {
    throw InvalidInputError("correspondence: " + std::to_string(std::max(o.samples, samplesT)) +
                            " samples asked, more than a shape has vertices");
  }
  CorrespondenceResult r;
  auto t = Clock::now();
  const double unit = same ? std::sqrt(areaS.sum()) : 0.0;
  // The two shapes' descriptors, and below their samples, are computed side by side (each is
  // mostly serial: an eigensolve, a sequence of propagations).
  Eigen::MatrixXd DS, DT;
  detail::parallelInvoke(
      o.threads, [&] { DS = computeShapeDescriptors(S, o.hksLengths, o.eigenpairs, unit); },
      [&] { DT = computeShapeDescriptors(T, o.hksLengths, o.eigenpairs, unit); });
  r.timings["descriptors"] = secondsSince(t);

  // HKS-seeded farthest-point sampling: the first sample is the largest-scale HKS maximum.
  t = Clock::now();
  Eigen::Index seedS = 0, seedT = 0;
  DS.col(DS.cols() - 1).maxCoeff(&seedS);
  DT.col(DT.cols() - 1).maxCoeff(&seedT);
  std::vector<int> sS, sT;
  detail::parallelInvoke(
      o.threads, [&] { sS = farthestPointSamples(S, o.samples, {static_cast<int>(seedS)}); },
      [&] { sT = farthestPointSamples(T, samplesT, {static_cast<int>(seedT)}); });
  std::vector<int> fixed;  // per source sample: its landmark target sample, or −1
  r.timings["sampling"] = secondsSince(t);

  double bestCoverage = -1;
  CorrespondenceOptions oc = o;  // the consensus tolerances in use (consensusLoosenFactor can loosen them)
  bool loosened = false;
  // The consensus test's distances, kept across its calls: most landmarks repeat.
  PairwiseDistanceCacheOptions cacheOptions;
  cacheOptions.threads = o.threads;
  PairwiseDistanceCache sourceDistances(S, cacheOptions), targetDistances(T, cacheOptions);
  for (int round = 0; round < o.iterations; ++round) {
    const auto roundStart = Clock::now();
    CorrespondenceRound info;
    info.sourceSamples = static_cast<int>(sS.size());
    info.targetSamples = static_cast<int>(sT.size());

    t = Clock::now();
    CandidateOptions co;
    co.maxDistanceFactor = o.maxDistance;
    co.hks = false;
    co.threads = o.threads;
    co.sampleDescriptors = rowsOf(DS, sS);
    const CandidateResult cS = computeCandidates(S, sS, co);
    co.sampleDescriptors = rowsOf(DT, sT);
    // The target's curves and triangles are the source's size, whatever its sample density.
    co.spacing = cS.spacing * lengthScale;
    co.maxDistance = cS.maxDistance * lengthScale;
    const CandidateResult cT = computeCandidates(T, sT, co);
    r.timings["candidates"] += secondsSince(t);

    t = Clock::now();
    if (fixed.size() != sS.size()) fixed.assign(sS.size(), -1);
    HyperPatchOptions ho = o.hyper;
    ho.normalizeScale = !same;
    const HyperPatchCollection h = buildHyperPatchCollection(S, cS, rowsOf(DS, sS), T, cT, rowsOf(DT, sT), ho, fixed);
    r.timings["hyper_patches"] += secondsSince(t);
    info.hyperVertices = static_cast<int>(h.vertices.size());
    info.hyperCurves = static_cast<int>(h.curves.size());
    info.hyperPatches = static_cast<int>(h.patches.size());

    t = Clock::now();
    SelectionProgramOptions po;
    po.mode = o.mode;
    po.lambdaV = 0;  // vertex regularity is irrelevant for matching (Sec. 4.2)
    po.uniquenessFraction = o.uniquenessFraction;
    po.uniqueness = o.uniqueness;
    const SelectionProgram program = buildSelectionProgram(h.collection, po);
    const SelectionResult sol = solveSelection(program, h.collection, o.solve);
    r.timings["lp"] += secondsSince(t);
    info.lpStatus = sol.status;
    info.lpIntegral = sol.integral;
    info.lpFractional = sol.fractional;
    info.lpVariables = sol.variables;
    info.lpConstraints = sol.constraints;
    info.lpObjective = sol.objective;
    info.lpSeconds = sol.seconds;
    info.lpRelaxationSeconds = sol.relaxationSeconds;
    info.lpRoundingSteps = static_cast<int>(sol.rounding.size());
    info.selected = static_cast<int>(sol.selected.size());

    // The structure and its dense map.
    t = Clock::now();
    std::vector<char> covS(static_cast<std::size_t>(S.numFaces()), 0), covT(static_cast<std::size_t>(T.numFaces()), 0);
    std::vector<MatchedTriangle> tris;
    std::vector<std::pair<int, int>> matches;
    std::vector<MappedPoint> map(static_cast<std::size_t>(S.numVertices()));
    std::vector<std::vector<int>> structureNeighbours(h.vertices.size());  // hyper-vertex adjacency
    // A corner that disagrees with the distances around it takes its hyper-patches out of the
    // structure: a locally consistent region matched to the wrong part is not a result.
    std::vector<int> structure = sol.selected;
    if (o.pruneInconsistent && o.consensusRadius > 0) {
      const auto pruneStart = Clock::now();
      std::vector<MatchedTriangle> corners(structure.size());
      for (std::size_t i = 0; i < structure.size(); ++i) {
        const HyperPatch& hp = h.patches[static_cast<std::size_t>(structure[i])];
        for (std::size_t k = 0; k < 3; ++k) {
          const HyperVertex& hv = h.vertices[static_cast<std::size_t>(hp.corners[k])];
          corners[i].source[k] = sS[static_cast<std::size_t>(hv.source)];
          corners[i].target[k] = sT[static_cast<std::size_t>(hv.target)];
        }
      }
      const auto prune = [&](const CorrespondenceOptions& opts) {
        const std::vector<char> keep =
            consistentTriangles(S, T, corners, opts, h.spacing, h.scale, &sourceDistances, &targetDistances);
        std::vector<int> kept;
        for (std::size_t i = 0; i < structure.size(); ++i)
          if (keep[i]) kept.push_back(structure[i]);
        return kept;
      };
      const auto coverageOf = [&](const std::vector<int>& pids) {
        std::vector<char> cov(static_cast<std::size_t>(S.numFaces()), 0);
        for (const int pid : pids) {
          const HyperPatch& hp = h.patches[static_cast<std::size_t>(pid)];
          for (const int f : triangleSet(cS).patches[static_cast<std::size_t>(hp.sourcePatch)].faces)
            cov[static_cast<std::size_t>(f)] = 1;
        }
        return coveredAreaFraction(S, areaS, cov);
      };
      std::vector<int> kept = prune(oc);
      // A round that would end the rounds on a structure covering little of the source: the
      // shapes may stretch more than the tolerance allows (the consensus then takes most of the
      // selection), so the round is pruned again with a looser one, kept (with the rest of the
      // pair) when its structure covers more than the best round's.
      if (!loosened && o.consensusLoosenFactor > 1 &&
          static_cast<double>(kept.size()) < o.consensusLoosenKept * static_cast<double>(structure.size()) &&
          bestCoverage < o.consensusLoosenCoverage && coverageOf(kept) <= bestCoverage + 1e-9) {
        CorrespondenceOptions looser = oc;
        looser.consensusRelativeTolerance *= o.consensusLoosenFactor;
        std::vector<int> alt = prune(looser);
        if (coverageOf(alt) > bestCoverage + 1e-9) {
          kept = std::move(alt);
          oc = looser;
          loosened = true;
          info.consensusLoosened = true;
        }
      }
      info.pruned = static_cast<int>(structure.size() - kept.size());
      structure = std::move(kept);
      r.timings["consensus"] += secondsSince(pruneStart);
      t = Clock::now();  // the dense map's seconds start after the test's
    }
    for (const int pid : structure) {
      const HyperPatch& hp = h.patches[static_cast<std::size_t>(pid)];
      const CandidatePatch& ps = triangleSet(cS).patches[static_cast<std::size_t>(hp.sourcePatch)];
      const CandidatePatch& pt = triangleSet(cT).patches[static_cast<std::size_t>(hp.targetPatch)];
      MatchedTriangle m;
      m.score = hp.score;
      for (int k = 0; k < 3; ++k) {
        const HyperVertex& hv = h.vertices[static_cast<std::size_t>(hp.corners[k])];
        m.source[static_cast<std::size_t>(k)] = sS[static_cast<std::size_t>(hv.source)];
        m.target[static_cast<std::size_t>(k)] = sT[static_cast<std::size_t>(hv.target)];
        matches.emplace_back(m.source[static_cast<std::size_t>(k)], m.target[static_cast<std::size_t>(k)]);
        structureNeighbours[static_cast<std::size_t>(hp.corners[k])].push_back(hp.corners[(k + 1) % 3]);
        structureNeighbours[static_cast<std::size_t>(hp.corners[k])].push_back(hp.corners[(k + 2) % 3]);
      }
      m.sourceFaces = ps.faces;
      m.targetFaces = pt.faces;
      tris.push_back(m);
      for (const int f : ps.faces) covS[static_cast<std::size_t>(f)] = 1;
      for (const int f : pt.faces) covT[static_cast<std::size_t>(f)] = 1;
      const TriangleParameterization us = parameterizeTrianglePatch(S, boundaryOf(cS.curves, ps, 0));
      const TriangleParameterization ut = parameterizeTrianglePatch(T, boundaryOf(cT.curves, pt, hp.rotation));
      const std::vector<MappedPoint> images = mapThroughReference(us, T, ut);
      for (std::size_t i = 0; i < us.vertices.size(); ++i) {
        auto& slot = map[static_cast<std::size_t>(us.vertices[i])];
        if (!slot.covered) slot = images[i];
      }
    }
    std::sort(matches.begin(), matches.end());
    matches.erase(std::unique(matches.begin(), matches.end()), matches.end());
    info.sourceCoverage = coveredAreaFraction(S, areaS, covS);
    info.targetCoverage = coveredAreaFraction(T, areaT, covT);
    r.timings["dense_map"] += secondsSince(t);

    const bool grew = info.sourceCoverage > bestCoverage + 1e-9;
    if (grew) {
      bestCoverage = info.sourceCoverage;
      r.sourceSamples = sS;
      r.targetSamples = sT;
      r.matches = std::move(matches);
      r.triangles = std::move(tris);
      r.map = map;
      r.sourceCoverage = info.sourceCoverage;
      r.targetCoverage = info.targetCoverage;
      r.spacing = h.spacing;
    }
    info.seconds = secondsSince(roundStart);
    r.rounds.push_back(info);
    if (!grew || round + 1 == o.iterations) break;

    // Geometric optimization: matched target samples move to agree with the source's distances.
    t = Clock::now();
    std::vector<int> matchedHv;  // hyper-vertices of the structure
    for (std::size_t v = 0; v < h.vertices.size(); ++v) {
      if (!structureNeighbours[v].empty()) matchedHv.push_back(static_cast<int>(v));
    }
    std::vector<int> fieldSources;
    std::unordered_map<int, int> fieldOf;  // target sample → field index
    for (const int v : matchedHv) {
      const int ts = h.vertices[static_cast<std::size_t>(v)].target;
      if (fieldOf.emplace(ts, static_cast<int>(fieldSources.size())).second)
        fieldSources.push_back(sT[static_cast<std::size_t>(ts)]);
    }
    GeodesicBatchOptions go;
    go.geodesic.maxDistance = cT.maxDistance + (o.refineRadius + 1) * cT.spacing;
    go.threads = o.threads;
    std::vector<SparseField> fields(fieldSources.size());
    runGeodesicBatch(T, fieldSources, go, [&](std::size_t i, const GeodesicPropagator& g) {
      auto& f = fields[i];
      for (const int w : g.reachedVertices()) f.emplace_back(w, g.distance(w));
      std::sort(f.begin(), f.end());
    });
    std::unordered_map<int, int> landmarkOf;  // source sample → target vertex
    for (const int v : matchedHv) {
      const HyperVertex& hv = h.vertices[static_cast<std::size_t>(v)];
      auto nb = structureNeighbours[static_cast<std::size_t>(v)];
      std::sort(nb.begin(), nb.end());
      nb.erase(std::unique(nb.begin(), nb.end()), nb.end());
      std::vector<std::pair<const SparseField*, double>> terms;  // (field of the neighbour's image, g_S)
      for (const int u : nb) {
        const HyperVertex& hu = h.vertices[static_cast<std::size_t>(u)];
        const int c = [&] {
          const auto& adj = cS.curves.adjacency[static_cast<std::size_t>(hv.source)];
          const auto it = std::lower_bound(adj.begin(), adj.end(), std::make_pair(hu.source, -1));
          return it != adj.end() && it->first == hu.source ? it->second : -1;
        }();
        if (c < 0) continue;
        terms.emplace_back(&fields[static_cast<std::size_t>(fieldOf.at(hu.target))],
                           cS.curves.curves[static_cast<std::size_t>(c)].length);
      }
      const SparseField& own = fields[static_cast<std::size_t>(fieldOf.at(hv.target))];
      int best = sT[static_cast<std::size_t>(hv.target)];
      double bestCost = std::numeric_limits<double>::infinity();
      for (const auto& [w, dw] : own) {
        if (dw > o.refineRadius * cT.spacing) continue;
        double cost = 0;
        for (const auto& [field, len] : terms) {
          const double d = lookup(*field, w);
          cost += (d - h.scale * len) * (d - h.scale * len);
        }
        if (cost < bestCost || (cost == bestCost && w < best)) {
          bestCost = cost;
          best = w;
        }
      }
      landmarkOf[hv.source] = best;
    }
    // Covered source samples that are not corners follow the dense map.
    for (int i = 0; i < static_cast<int>(sS.size()); ++i) {
      const auto& m = map[static_cast<std::size_t>(sS[static_cast<std::size_t>(i)])];
      if (m.covered && !landmarkOf.count(i)) landmarkOf[i] = m.vertex;
    }
    // Consensus: landmarks that disagree with the distances around them are freed.
    r.rounds.back().landmarks = static_cast<int>(landmarkOf.size());
    double consensusSeconds = 0;
    if (o.consensusRadius > 0 && landmarkOf.size() >= 4) {
      const auto consensusStart = Clock::now();
      std::vector<int> ids, sourceVertices, targetVertices;
      for (const auto& entry : landmarkOf) ids.push_back(entry.first);
      std::sort(ids.begin(), ids.end());
      for (const int i : ids) {
        sourceVertices.push_back(sS[static_cast<std::size_t>(i)]);
        targetVertices.push_back(landmarkOf.at(i));
      }
      const std::vector<char> keep = consistentLandmarks(S, sourceVertices, T, targetVertices, oc, h.spacing, h.scale,
                                                         &sourceDistances, &targetDistances);
      int& dropped = r.rounds.back().landmarksDropped;
      for (std::size_t k = 0; k < ids.size(); ++k) {
        if (keep[k]) continue;
        landmarkOf.erase(ids[k]);
        ++dropped;
      }
      consensusSeconds = secondsSince(consensusStart);
      r.timings["consensus"] += consensusSeconds;
    }
    // The next round's samples: the landmarks first, then farthest points on both shapes.
    std::vector<int> nextT;
    std::unordered_map<int, int> indexOfT;
    std::vector<int> nextFixed(sS.size(), -1);
    for (int i = 0; i < static_cast<int>(sS.size()); ++i) {
      const auto it = landmarkOf.find(i);
      if (it == landmarkOf.end()) continue;
      const auto [pos, inserted] = indexOfT.emplace(it->second, static_cast<int>(nextT.size()));
      if (inserted) nextT.push_back(it->second);
      nextFixed[static_cast<std::size_t>(i)] = pos->second;
    }
    const auto grow = [&](std::size_t n) {
      return static_cast<int>(std::lround(static_cast<double>(n) * (1 + o.resample)));
    };
    const int countS = std::min(S.numVertices(), grow(sS.size()));
    // The target keeps its landmarks and gets targetDensity samples for each source sample that
    // has none; farthest-point sampling puts them into the gaps, the unmatched parts.
    const int unmatched = countS - static_cast<int>(landmarkOf.size());
    const int countT =
        std::min(T.numVertices(), static_cast<int>(nextT.size()) +
                                      static_cast<int>(std::lround(o.targetDensity * areaRatio * unmatched)));
    detail::parallelInvoke(
        o.threads, [&] { sS = farthestPointSamples(S, countS, sS); },
        [&] {
          sT = nextT.empty() ? farthestPointSamples(T, countT, {static_cast<int>(seedT)})
                             : farthestPointSamples(T, countT, nextT);
        });
    nextFixed.resize(sS.size(), -1);
    fixed = std::move(nextFixed);
    r.timings["geometric_optimization"] += secondsSince(t) - consensusSeconds;
  }
  r.sourceDistances = sourceDistances.stats();
  r.targetDistances = targetDistances.stats();
  if (o.extendMap || o.extension.placeCovered) {
    MapExtensionOptions eo = o.extension;
    eo.placeUncovered = o.extendMap;
    eo.threads = o.threads;
    r.extension = extendMap(S, T, r.matches, r.spacing, lengthScale, r.map, eo);
    r.timings["extension"] = r.extension.seconds;
  }
  r.timings["total"] = secondsSince(start);
  return r;
}

}  // namespace nrg
