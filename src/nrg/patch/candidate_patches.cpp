// Candidate patch generation (Huang, Guibas & Mitra 2014, Sec. 3.1(b)-(d), Definition 2,
// Proposition 1) and the regularity score of Sec. 4.1.
#include "nrg/patch/candidate_patches.h"

#include "nrg/core/errors.h"
#include "nrg/mesh/topology.h"
#include "nrg/patch/curve_intersection.h"
#include "nrg/patch/loop_regions.h"

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <functional>
#include <memory>
#include <optional>

namespace nrg {

namespace {

constexpr double kTwoPi = 2 * std::numbers::pi;

enum class Outcome : char { Candidate, Crossing, NotSeparating, Degenerate, EmptySide };

// The direction data of a curve at one of its ends.
const PathEnd& endAt(const CandidateCurve& c, int sample) {
  return c.a == sample ? c.endA : c.endB;
}

// The unit chord from a curve's end to its point at `fraction` of its length from that end
// (the polyline's length is the curve's length).
Eigen::Vector3d chordAt(const Mesh& mesh, const CandidateCurve& c, bool fromA, double fraction) {
  const auto& pts = c.points;
  const std::size_t n = pts.size();
  auto at = [&](std::size_t k) { return pts[fromA ? k : n - 1 - k].position(mesh); };
  const Eigen::Vector3d origin = at(0);
  Eigen::Vector3d target = at(n - 1), p = origin;
  double remaining = fraction * c.length;
  for (std::size_t k = 1; k < n; ++k) {
    const Eigen::Vector3d q = at(k);
    const double len = (q - p).norm();
    if (len >= remaining) {
      target = len > 0 ? Eigen::Vector3d(p + remaining / len * (q - p)) : q;
      break;
    }
    remaining -= len;
    p = q;
  }
  const Eigen::Vector3d d = target - origin;
  return d.norm() > 0 ? Eigen::Vector3d(d.normalized()) : Eigen::Vector3d::Zero();
}

struct Corners {
  const Mesh& mesh;
  const CandidateCurveSet& set;
  std::vector<char> boundary;  // per sample
  // With a corner scale: the chord of each curve at its end a and at its end b.
  std::vector<std::array<Eigen::Vector3d, 2>> chords;

  [[nodiscard]] double chordAngle(int s, int c1, int c2) const {
    const auto& k1 = chords[static_cast<std::size_t>(c1)][set.curves[static_cast<std::size_t>(c1)].a == s ? 0 : 1];
    const auto& k2 = chords[static_cast<std::size_t>(c2)][set.curves[static_cast<std::size_t>(c2)].a == s ? 0 : 1];
    return std::acos(std::clamp(k1.dot(k2), -1.0, 1.0));
  }
  // The unsigned angle at sample s between curves c1 and c2 (both end at s), in [0, π].
  [[nodiscard]] double unsignedAngle(int s, int c1, int c2) const {
    if (!chords.empty()) return chordAngle(s, c1, c2);
    const PathEnd& e1 = endAt(set.curves[static_cast<std::size_t>(c1)], s);
    const PathEnd& e2 = endAt(set.curves[static_cast<std::size_t>(c2)], s);
    const double S = e1.angleSum;
    if (boundary[static_cast<std::size_t>(s)]) return std::abs(e1.polarAngle - e2.polarAngle);
    double t = std::fmod(e1.polarAngle - e2.polarAngle, S);
    if (t < 0) t += S;
    t *= kTwoPi / S;
    return std::min(t, kTwoPi - t);
  }
  // The interior angle at sample s of a loop arriving by curve `in` and leaving by curve `out`,
  // inside on the left: counter-clockwise from the outgoing to the incoming direction.
  [[nodiscard]] double interiorAngle(int s, int in, int out) const {
    const PathEnd& back = endAt(set.curves[static_cast<std::size_t>(in)], s);
    const PathEnd& fwd = endAt(set.curves[static_cast<std::size_t>(out)], s);
    const double S = back.angleSum;
    double t = 0;
    if (boundary[static_cast<std::size_t>(s)]) {
      t = std::abs(back.polarAngle - fwd.polarAngle);
    } else {
      t = std::fmod(fwd.polarAngle - back.polarAngle, S);  // polar angles run clockwise
      if (t < 0) t += S;
      t *= kTwoPi / S;
    }
    if (chords.empty()) return t;
    const double c = chordAngle(s, in, out);
    return t <= std::numbers::pi ? c : kTwoPi - c;
  }
};

int curveBetween(const CandidateCurveSet& set, int s, int t) {
  const auto& adj = set.adjacency[static_cast<std::size_t>(s)];
  const auto it = std::lower_bound(adj.begin(), adj.end(), std::make_pair(t, -1));
  return it != adj.end() && it->first == t ? it->second : -1;
}

}  // namespace

CandidatePatchSet computeCandidatePatches(const Mesh& mesh, const CandidateCurveSet& set,
                                          const CandidatePatchOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  if (options.threads < 0) throw InvalidInputError("the thread count must be 0 (all cores) or positive");
  if (!(options.maxCornerDeviation >= 0)) throw InvalidInputError("the corner deviation bound must be ≥ 0");
  if (options.maxPerCurveSide < 0)
    throw InvalidInputError("the candidates kept per curve side must be 0 (all) or more");
  if (options.maxPerSingularCorner < 1)
    throw InvalidInputError("the singular candidates kept per corner must be 1 or more");
  if (!(options.singularMinDeviation >= 0))
    throw InvalidInputError("the singular angle's least deviation from the regular angle must be ≥ 0");
  const int n = static_cast<int>(options.pattern);
  const double alpha = std::numbers::pi - kTwoPi / n;
  const int ns = static_cast<int>(set.samples.size());
  if (!(options.cornerScale >= 0 && options.cornerScale <= 1))
    throw InvalidInputError("the corner scale must be a fraction of the curve length in [0, 1]");
  Corners corners{mesh, set, std::vector<char>(static_cast<std::size_t>(ns)), {}};
  if (options.cornerScale > 0) {
    corners.chords.resize(set.curves.size());
    for (std::size_t c = 0; c < set.curves.size(); ++c) {
      corners.chords[c] = {chordAt(mesh, set.curves[c], true, options.cornerScale),
                           chordAt(mesh, set.curves[c], false, options.cornerScale)};
    }
  }
  for (int s = 0; s < ns; ++s)
    corners.boundary[static_cast<std::size_t>(s)] = mesh.isBoundaryVertex(set.samples[static_cast<std::size_t>(s)]);
  // Per sample, the corner angle of the singular points its closed component's lattice needs
  // (0: none, or too close to α to be told apart).
  std::vector<double> singularAngle(static_cast<std::size_t>(ns), 0.0);
  if (options.singularCorners) {
    const auto topology = cachedTopology(mesh);
    const double eta = n == 3 ? 6 : 4;
    for (int s = 0; s < ns; ++s) {
      const int v = set.samples[static_cast<std::size_t>(s)];
      const ComponentTopology& c = topology->perComponent[static_cast<std::size_t>(
          topology->components.vertexComponent[static_cast<std::size_t>(v)])];
      if (c.boundaryLoops > 0 || c.eulerCharacteristic == 0) continue;
      const double beta = kTwoPi / (c.eulerCharacteristic > 0 ? eta - 1 : eta + 1);
      if (std::abs(beta - alpha) > options.singularMinDeviation) singularAngle[static_cast<std::size_t>(s)] = beta;
    }
  }
  // With a rounding slack: at the default bound (α = π/3 for triangles), a corner whose two curves
  // leave in one direction (angle 0) deviates by exactly the bound, and π − 2π/3 rounds above π/3.
  auto angleOk = [&](int s, int c1, int c2) {
    return std::abs(corners.unsignedAngle(s, c1, c2) - alpha) <= options.maxCornerDeviation + 1e-12;
  };

  CandidatePatchSet out;
  out.pattern = options.pattern;
  // (b) Simple cycles of length n with the smallest sample first (and, for quads, the second
  // corner smaller than the last), so each cycle is listed once.
  std::vector<std::array<int, 4>> cycles;  // corner samples (quads use all 4)
  for (int a = 0; a < ns; ++a) {
    const auto& adjA = set.adjacency[static_cast<std::size_t>(a)];
    for (std::size_t i = 0; i < adjA.size(); ++i) {
      const auto [b, cab] = adjA[i];
      if (b < a) continue;
      for (std::size_t j = i + 1; j < adjA.size(); ++j) {
        const auto [d, cad] = adjA[j];
        if (n == 3) {
          const int cbd = curveBetween(set, b, d);
          if (cbd < 0) continue;
          ++out.stats.cycles;
          if (angleOk(a, cab, cad) && angleOk(b, cab, cbd) && angleOk(d, cbd, cad)) {
            cycles.push_back({a, b, d, -1});
          } else {
            ++out.stats.prunedByAngle;
          }
          continue;
        }
        const bool okA = angleOk(a, cab, cad);
        // Quads a-b-c-d: c a common neighbour of b and d, larger than a.
        const auto& adjB = set.adjacency[static_cast<std::size_t>(b)];
        const auto& adjD = set.adjacency[static_cast<std::size_t>(d)];
        auto pb = adjB.begin(), pd = adjD.begin();
        while (pb != adjB.end() && pd != adjD.end()) {
          if (pb->first < pd->first) {
            ++pb;
          } else if (pd->first < pb->first) {
            ++pd;
          } else {
            const int c = pb->first;
            if (c > a) {
              ++out.stats.cycles;
              if (okA && angleOk(b, cab, pb->second) && angleOk(c, pb->second, pd->second) &&
                  angleOk(d, pd->second, cad)) {
                cycles.push_back({a, b, c, d});
              } else {
                ++out.stats.prunedByAngle;
              }
            }
            ++pb;
            ++pd;
          }
        }
      }
    }
  }

  // (b)-(d) per cycle, in parallel: crossings, perturbation and region growing, orientation,
  // angles and the score.
  std::vector<std::vector<SurfacePoint>> polylines;
  polylines.reserve(set.curves.size());
  for (const auto& c : set.curves) polylines.push_back(c.points);
  const CurveIntersectionTester crossings(mesh, polylines);
  polylines.clear();
  const std::vector<double> distances = curveDescriptorDistances(set, options.sampleDescriptors);
  const PatchScoreFunction score = options.score ? options.score : [&](const PatchScoreInput& p) {
    return regularityScore(p, options.scoreOptions);
  };

  std::vector<std::optional<CandidatePatch>> results(cycles.size());
  std::vector<Outcome> outcome(cycles.size(), Outcome::Candidate);
  tbb::enumerable_thread_specific<std::optional<LoopRegionGrower>> growers;
  auto body = [&] {
    tbb::parallel_for(
        tbb::blocked_range<std::size_t>(0, cycles.size(), 64), [&](const tbb::blocked_range<std::size_t>& r) {
          auto& grower = growers.local();
          if (!grower) grower.emplace(mesh);
          std::vector<int> loop;
          for (std::size_t k = r.begin(); k != r.end(); ++k) {
            CandidatePatch p;
            p.corners.assign(cycles[k].begin(), cycles[k].begin() + n);
            for (int i = 0; i < n; ++i) {
              const int s = p.corners[static_cast<std::size_t>(i)],
                        t = p.corners[static_cast<std::size_t>((i + 1) % n)];
              const int c = curveBetween(set, s, t);
              p.curves.emplace_back(c, set.curves[static_cast<std::size_t>(c)].a == s ? 1 : -1);
            }
            bool crossed = false;
            for (int i = 0; i < n && !crossed; ++i) {
              for (int j = i + 1; j < n && !crossed; ++j) {
                crossed = crossings.meet(p.curves[static_cast<std::size_t>(i)].first,
                                         p.curves[static_cast<std::size_t>(j)].first);
              }
            }
            if (crossed) {
              outcome[k] = Outcome::Crossing;
              continue;
            }
            loop.clear();
            for (const auto& [c, sign] : p.curves) {
              const auto& sn = set.curves[static_cast<std::size_t>(c)].snapped;
              if (sign > 0) {
                loop.insert(loop.end(), sn.begin(), sn.end() - 1);
              } else {
                loop.insert(loop.end(), sn.rbegin(), sn.rend() - 1);
              }
            }
            LoopRegions regions = grower->grow(loop);
            switch (regions.status) {
              case LoopRegionStatus::Ok: break;
              case LoopRegionStatus::NotSeparating: outcome[k] = Outcome::NotSeparating; continue;
              case LoopRegionStatus::EmptySide: outcome[k] = Outcome::EmptySide; continue;
              case LoopRegionStatus::NotAdjacent:
              case LoopRegionStatus::Degenerate: outcome[k] = Outcome::Degenerate; continue;
            }
            if (!regions.insideIsLeft) {  // (d) orient the loop so that the inside is on its left
              std::reverse(p.corners.begin() + 1, p.corners.end());
              std::reverse(p.curves.begin(), p.curves.end());
              for (auto& cs : p.curves) cs.second = -cs.second;
            }
            p.faces = std::move(regions.inside);
            p.area = regions.insideArea;
            std::vector<double> d;
            for (int i = 0; i < n; ++i) {
              const int in = p.curves[static_cast<std::size_t>((i + n - 1) % n)].first;
              const int outCurve = p.curves[static_cast<std::size_t>(i)].first;
              p.cornerAngles.push_back(corners.interiorAngle(p.corners[static_cast<std::size_t>(i)], in, outCurve));
              d.push_back(distances[static_cast<std::size_t>(outCurve)]);
            }
            PatchScoreInput input{p.corners, p.curves, p.cornerAngles, d, p.area};
            p.score = score(input);
            input.singularAngle = singularAngle[static_cast<std::size_t>(p.corners[0])];
            if (input.singularAngle > 0) {
              const double singular = score(input);
              if (singular > p.score) {
                p.singularScore = singular;
                p.singularCorner = static_cast<int>(farthestFromRegular(p.cornerAngles));
              }
            }
            results[k] = std::move(p);
          }
        });
  };
  if (options.threads > 0) {
    tbb::task_arena arena(options.threads);
    arena.execute(body);
  } else {
    body();
  }
  for (std::size_t k = 0; k < cycles.size(); ++k) {
    switch (outcome[k]) {
      case Outcome::Candidate: out.patches.push_back(std::move(*results[k])); break;
      case Outcome::Crossing: ++out.stats.crossing; break;
      case Outcome::NotSeparating: ++out.stats.notSeparating; break;
      case Outcome::Degenerate: ++out.stats.degenerate; break;
      case Outcome::EmptySide: ++out.stats.emptySide; break;
    }
  }
  if (options.maxPerCurveSide > 0) {
    // Regular candidates: per curve side, the K-th best score among the regular ones; a candidate
    // below it on any of its curves goes. Singular candidates: per sample, the K_s-th best singular
    // score among those whose singular corner is there; a candidate below it at its corner goes.
    auto side = [](const std::pair<int, int>& cs) {
      return 2 * static_cast<std::size_t>(cs.first) + (cs.second > 0 ? 0 : 1);
    };
    auto corner = [](const CandidatePatch& p) {
      return static_cast<std::size_t>(p.corners[static_cast<std::size_t>(p.singularCorner)]);
    };
    std::vector<std::vector<double>> sideScores(2 * set.curves.size()), cornerScores(static_cast<std::size_t>(ns));
    for (const auto& p : out.patches) {
      if (p.singularCorner >= 0) {
        cornerScores[corner(p)].push_back(p.singularScore);
      } else {
        for (const auto& cs : p.curves) sideScores[side(cs)].push_back(p.score);
      }
    }
    auto thresholds = [](std::vector<std::vector<double>>& scores, int k) {  // ties kept
      const auto K = static_cast<std::size_t>(k);
      std::vector<double> t(scores.size(), -1);
      for (std::size_t i = 0; i < scores.size(); ++i) {
        auto& v = scores[i];
        if (v.size() <= K) continue;
        std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(K - 1), v.end(), std::greater<>());
        t[i] = v[K - 1];
      }
      return t;
    };
    const std::vector<double> sideThreshold = thresholds(sideScores, options.maxPerCurveSide);
    const std::vector<double> cornerThreshold = thresholds(cornerScores, options.maxPerSingularCorner);
    std::vector<CandidatePatch> kept;
    for (auto& p : out.patches) {
      const bool keep = p.singularCorner >= 0 ? p.singularScore >= cornerThreshold[corner(p)]
                                              : std::all_of(p.curves.begin(), p.curves.end(), [&](const auto& cs) {
                                                  return p.score >= sideThreshold[side(cs)];
                                                });
      if (keep) {
        kept.push_back(std::move(p));
      } else {
        ++out.stats.dominated;
      }
    }
    out.patches = std::move(kept);
  }
  out.stats.singular = std::count_if(out.patches.begin(), out.patches.end(),
                                     [](const CandidatePatch& p) { return p.singularCorner >= 0; });
  out.stats.candidates = static_cast<std::int64_t>(out.patches.size());
  out.stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

PatchCollection makePatchCollection(const Mesh& mesh, const CandidateCurveSet& curves,
                                    const CandidatePatchSet& patches) {
  PatchCollection pc;
  // Closed components, numbered in the order of their first sample. The topology is the mesh's,
  // computed once for all the rounds and patterns that build collections on it.
  const auto cached = cachedTopology(mesh);
  const Topology& topology = *cached;
  std::vector<int> closedSurface(topology.perComponent.size(), -1);
  for (const int v : curves.samples) {
    const int k = topology.components.vertexComponent[static_cast<std::size_t>(v)];
    int& surface = closedSurface[static_cast<std::size_t>(k)];
    const ComponentTopology& c = topology.perComponent[static_cast<std::size_t>(k)];
    if (surface < 0 && c.boundaryLoops == 0) {
      surface = static_cast<int>(pc.closedEuler.size());
      pc.closedEuler.push_back(c.eulerCharacteristic);
    }
    pc.vertices.push_back({v, mesh.isBoundaryVertex(v), surface});
  }
  for (const auto& c : curves.curves) pc.curves.push_back({c.a, c.b, c.boundary});
  for (const auto& p : patches.patches) {
    pc.patches.push_back({p.corners, p.curves, p.faces, p.area, p.score});
  }
  pc.numCells = mesh.numFaces();
  pc.buildIncidences();
  return pc;
}

}  // namespace nrg
