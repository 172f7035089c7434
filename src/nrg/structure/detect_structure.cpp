// Near-regular structure detection (Huang, Guibas & Mitra 2014, Sec. 3 and 4.1): HKS samples
// (Sun, Ovsjanikov & Guibas 2009), candidate patches, the LP of eq. 11 / eq. 14 with the rounding
// of Sec. 3.4, the per-component choice of pattern (Fig. 9) and progressive refinement.
#include "nrg/structure/detect_structure.h"

#include "nrg/core/errors.h"
#include "nrg/core/parallel_for.h"
#include "nrg/geodesic/exact_geodesic.h"
#include "nrg/geodesic/geodesic_batch.h"
#include "nrg/mesh/taubin_smoothing.h"
#include "nrg/mesh/topology.h"
#include "nrg/patch/candidate_stage.h"
#include "nrg/spectral/heat_kernel_signature.h"
#include "nrg/spectral/laplace_eigenpairs.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <map>
#include <memory>
#include <numeric>
#include <optional>
#include <set>
#include <tuple>

namespace nrg {

namespace {

using Clock = std::chrono::steady_clock;

double since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

struct UnionFind {
  std::vector<int> parent;
  explicit UnionFind(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
  int find(int x) {
    while (parent[static_cast<std::size_t>(x)] != x)
      x = parent[static_cast<std::size_t>(x)] = parent[static_cast<std::size_t>(parent[static_cast<std::size_t>(x)])];
    return x;
  }
  void unite(int a, int b) { parent[static_cast<std::size_t>(find(a))] = find(b); }
};

// A selected patch: (pattern slot, index into that pattern's candidate set).
using Pick = std::pair<int, int>;

// Fig. 9: per connected component of the selections, the pattern with the larger Σ w_P · area_P,
// plus γ (SelectionProgramOptions::countWeight) times its corner shares for near ties, less λ_v
// times its valence defects (eq. 8) at inner points.
// Components of different patterns that overlap (a common face or corner) compete.
// Each pattern's patches index its own sample list (`samples`, mesh vertices): corners are
// compared as vertices.
std::vector<Pick> choosePerComponent(const Mesh& mesh, const std::vector<const CandidatePatchSet*>& sets,
                                     const std::vector<const std::vector<int>*>& samples,
                                     const std::vector<std::vector<int>>& selected, double gamma, double lambdaV,
                                     bool forcedDefectsFree) {
  std::vector<Pick> picks;
  for (std::size_t k = 0; k < selected.size(); ++k) {
    for (const int p : selected[k]) picks.emplace_back(static_cast<int>(k), p);
  }
  if (selected.size() < 2) return picks;
  auto patch = [&](const Pick& q) -> const CandidatePatch& {
    return sets[static_cast<std::size_t>(q.first)]->patches[static_cast<std::size_t>(q.second)];
  };
  UnionFind uf(picks.size());
  // Same pattern: patches sharing a corner form a component. Different patterns: overlapping
  // patches (a shared face or corner) join the same competition group.
  std::map<int, int> firstAtCorner[2], firstAtFace[2];
  for (std::size_t i = 0; i < picks.size(); ++i) {
    const int k = picks[i].first;
    for (const int index : patch(picks[i]).corners) {
      const int c = (*samples[static_cast<std::size_t>(k)])[static_cast<std::size_t>(index)];
      for (int kk = 0; kk < 2; ++kk) {
        const auto it = firstAtCorner[kk].find(c);
        if (it != firstAtCorner[kk].end()) uf.unite(static_cast<int>(i), it->second);
      }
      firstAtCorner[k].emplace(c, static_cast<int>(i));
    }
    for (const int f : patch(picks[i]).faces) {
      const auto it = firstAtFace[1 - k].find(f);
      if (it != firstAtFace[1 - k].end()) uf.unite(static_cast<int>(i), it->second);
      firstAtFace[k].emplace(f, static_cast<int>(i));
    }
  }
  // Per group and pattern: the regularity Σ w_P · area_P (regular area, so that two triangles do
  // not out-count the quad they split), what the near-tie term below needs, and the valences.
  struct Side {
    int patches = 0;
    double regularity = 0, area = 0;
    double shares = 0;             // Σ w_P · k_P / η_P
    std::map<int, int> valence;    // per distinct location point, its patches
    std::map<int, int> curveUses;  // per curve (of this pattern's set), its patches
    std::set<int> border;          // ends of a curve with a patch on one side only
    double eta = 6;
  };
  std::map<int, std::array<Side, 2>> groups;
  for (std::size_t i = 0; i < picks.size(); ++i) {
    const CandidatePatch& p = patch(picks[i]);
    const std::vector<int>& ids = *samples[static_cast<std::size_t>(picks[i].first)];
    Side& side = groups[uf.find(static_cast<int>(i))][static_cast<std::size_t>(picks[i].first)];
    ++side.patches;
    side.regularity += p.score * p.area;
    side.area += p.area;
    side.eta = p.corners.size() == 3 ? 6.0 : 4.0;
    side.shares += p.score * static_cast<double>(p.corners.size()) / side.eta;
    for (const int index : p.corners) ++side.valence[ids[static_cast<std::size_t>(index)]];
    for (const auto& [c, sign] : p.curves) ++side.curveUses[c];
  }
  for (std::size_t i = 0; i < picks.size(); ++i) {
    const CandidatePatch& p = patch(picks[i]);
    const std::vector<int>& ids = *samples[static_cast<std::size_t>(picks[i].first)];
    Side& side = groups[uf.find(static_cast<int>(i))][static_cast<std::size_t>(picks[i].first)];
    for (std::size_t j = 0; j < p.curves.size(); ++j) {
      if (side.curveUses[p.curves[j].first] > 1) continue;
      side.border.insert(ids[static_cast<std::size_t>(p.corners[j])]);
      side.border.insert(ids[static_cast<std::size_t>(p.corners[(j + 1) % p.corners.size()])]);
    }
  }
  // The vertex term of eq. 8 over a side's inner location points (those off its border and off
  // the mesh boundary): Σ |valence − η|. On a closed surface of χ > 0 up to ηχ units of deficit,
  // at most one per point, are free, as in the program (SelectionProgramOptions::forcedDefectsFree).
  const auto topology = cachedTopology(mesh);
  auto defects = [&](const Side& side) {
    double units = 0;
    std::map<int, int> freeLeft;  // per closed mesh component of χ > 0, its free units left
    for (const auto& [v, n] : side.valence) {
      if (side.border.count(v) > 0 || mesh.isBoundaryVertex(v)) continue;
      double d = std::abs(static_cast<double>(n) - side.eta);
      const int k = topology->components.vertexComponent[static_cast<std::size_t>(v)];
      const ComponentTopology& c = topology->perComponent[static_cast<std::size_t>(k)];
      if (forcedDefectsFree && n < side.eta && c.boundaryLoops == 0 && c.eulerCharacteristic > 0) {
        const auto it = freeLeft.emplace(k, static_cast<int>(side.eta) * c.eulerCharacteristic).first;
        if (it->second > 0) {
          --it->second;
          d -= 1;
        }
      }
      units += d;
    }
    return units;
  };
  // The finer lattice wins a near tie (as γ breaks it within a pattern's program): each pattern
  // gains γ × its corner shares, in units of the group's area per location point. A triangular
  // lattice is also a centred rectangular one whose right angles can score a little better over
  // the same area; the triangles use all the points, the rectangles half. Each pattern also pays
  // λ_v × its mean patch area per unit of valence defect at its inner points: the price the
  // program puts on a defect (eq. 8) against a patch's reward (PatchReward::ScoreTimesArea, in
  // which a patch of median area earns w_P). A quad lattice whose corners are displaced by
  // 0.2–0.3 spacings otherwise loses to triangles of about the same shape score that take in
  // extra elements around it (its quads split by their diagonals, distractors inside), whose
  // valences are irregular. The border of a partial structure is left out: its deficits are
  // the border's, which the program prices through the curve term, and charging them would
  // favour the pattern with the shorter border, not the more regular one. A lone pattern keeps
  // its group.
  std::map<int, int> winner;
  for (const auto& [g, sides] : groups) {
    if (sides[0].patches == 0 || sides[1].patches == 0) {
      winner[g] = sides[0].patches == 0 ? 1 : 0;
      continue;
    }
    const auto points = static_cast<double>(std::max(sides[0].valence.size(), sides[1].valence.size()));
    const double unit = std::max(sides[0].area, sides[1].area) / points;
    std::array<double, 2> r{};
    for (std::size_t k = 0; k < 2; ++k) {
      const Side& side = sides[k];
      r[k] = side.regularity + gamma * side.shares * unit -
             lambdaV * defects(side) * side.area / static_cast<double>(side.patches);
    }
    winner[g] = r[1] > r[0] ? 1 : 0;
  }
  std::vector<Pick> kept;
  for (std::size_t i = 0; i < picks.size(); ++i) {
    if (picks[i].first == winner[uf.find(static_cast<int>(i))]) kept.push_back(picks[i]);
  }
  return kept;
}

// Progressive refinement (Sec. 4.1) of one pattern's samples: `used` without those its structure
// covers (a vertex of a face in `insideFace` that is not a location point in `points`), plus the
// pool samples outside `used`, not covered, within geodesic distance `radius` of a location point;
// in pool order (`poolOrder`: per vertex, its index in the pool).
std::vector<int> refinedSamples(const Mesh& mesh, const std::vector<int>& pool, const std::vector<int>& poolOrder,
                                const std::vector<int>& used, const std::set<int>& points,
                                const std::vector<char>& insideFace, double radius, int threads) {
  auto covered = [&](int v) {
    if (points.count(v)) return false;
    bool in = false;
    mesh.forEachOutgoing(v, [&](int h) {
      in = in || (!mesh.isBoundaryHalfedge(h) && insideFace[static_cast<std::size_t>(mesh.face(h))]);
    });
    return in;
  };
  std::vector<int> next;
  for (const int v : used) {
    if (!covered(v)) next.push_back(v);
  }
  if (!points.empty()) {
    std::vector<char> wasActive(static_cast<std::size_t>(mesh.numVertices()), 0);
    for (const int v : used) wasActive[static_cast<std::size_t>(v)] = 1;
    std::vector<int> askers;  // pruned samples stay out: they were active
    for (const int v : pool) {
      if (!wasActive[static_cast<std::size_t>(v)] && !covered(v)) askers.push_back(v);
    }
    // Is a location point within the radius? One run per asking sample, in parallel, each
    // stopping at its nearest location point (geodesic distance is symmetric).
    std::vector<char> isPoint(static_cast<std::size_t>(mesh.numVertices()), 0);
    for (const int v : points) isPoint[static_cast<std::size_t>(v)] = 1;
    std::vector<char> near(askers.size(), 0);
    GeodesicBatchOptions bo;
    bo.geodesic.maxDistance = radius;
    bo.geodesic.stopAtNearest = &isPoint;
    bo.threads = threads;
    runGeodesicBatch(mesh, askers, bo, [&](std::size_t i, const GeodesicPropagator& g) {
      for (const int w : g.reachedVertices()) {
        if (isPoint[static_cast<std::size_t>(w)]) {
          near[i] = 1;
          return;
        }
      }
    });
    for (std::size_t i = 0; i < askers.size(); ++i) {
      if (near[i]) next.push_back(askers[i]);
    }
  }
  std::sort(next.begin(), next.end(), [&](int a, int b) {
    return poolOrder[static_cast<std::size_t>(a)] < poolOrder[static_cast<std::size_t>(b)];
  });
  return next;
}

}  // namespace

StructureResult detectStructure(const Mesh& input, const DetectOptions& o) {
  const auto start = Clock::now();
  if (o.maxIterations < 1) throw InvalidInputError("detection needs at least 1 iteration");
  if (!(o.initialFraction > 0 && o.initialFraction <= 1))
    throw InvalidInputError("the initial sample fraction must be in (0, 1]");
  if (o.spacing < 0 || o.maxDistance < 0 || !(o.maxDistanceFactor > 0) || !(o.neighbourFactor > 0)) {
    throw InvalidInputError("d_s, d_max and the neighbour factor must be positive (or 0 to estimate d_s and d_max)");
  }
  if (o.threads < 0) throw InvalidInputError("the thread count must be 0 (all cores) or positive");
  if (o.smoothing < -1) throw InvalidInputError("the smoothing iterations must be -1 (auto), 0 (off) or more");
  if (!(o.autoSmoothingRoughness > 0) || o.autoSmoothingIterations < 1 || !(o.autoSmoothingResidual >= 0) ||
      !std::isfinite(o.autoSmoothingResidual) || o.autoSmoothingMaxIterations < o.autoSmoothingIterations)
    throw InvalidInputError(
        "the automatic smoothing needs a positive roughness threshold and iteration count, a finite residual "
        "roughness ≥ 0, and at most as many iterations as its maximum");
  validateSelectionSolveOptions(o.solve);
  auto progress = [&](const std::string& s) {
    if (o.progress) o.progress(s);
  };
  StructureResult out;
  std::map<std::string, double> timing;
  std::vector<std::string> timingOrder;
  auto addTime = [&](const std::string& stage, double s) {
    if (!timing.count(stage)) timingOrder.push_back(stage);
    timing[stage] += s;
  };

  // The geometry every stage measures: the input, or its Taubin-smoothed copy (same ids).
  auto t = Clock::now();
  std::optional<Mesh> smoothed;
  out.roughness = meshRoughness(input);
  int pairs = o.smoothing >= 0 ? o.smoothing : out.roughness > o.autoSmoothingRoughness ? o.autoSmoothingIterations : 0;
  if (pairs > 0) {
    progress("smoothing the geometry");
    TaubinSmoothingOptions so;
    so.iterations = pairs;
    Positions V = computeTaubinSmoothing(input, so).V;
    out.smoothedRoughness = meshRoughness(input, V);
    if (o.smoothing < 0 && o.autoSmoothingResidual > 0 && out.smoothedRoughness > o.autoSmoothingResidual) {
      // The pairs compose: the umbrella operator depends on the connectivity alone.
      const double grow = std::pow(out.smoothedRoughness / o.autoSmoothingResidual, 3);
      const auto all = static_cast<int>(std::min<double>(o.autoSmoothingMaxIterations, std::round(pairs * grow)));
      if (all > pairs) {
        so.iterations = all - pairs;
        V = computeTaubinSmoothing(Mesh(V, input.F()), so).V;
        out.smoothedRoughness = meshRoughness(input, V);
        pairs = all;
      }
    }
    smoothed.emplace(std::move(V), input.F());
    out.smoothingIterations = pairs;
    addTime("smoothing", since(t));
  }
  const Mesh& mesh = smoothed ? *smoothed : input;

  // Samples.
  t = Clock::now();
  std::vector<int> pool;
  double spacing = o.spacing;
  if (o.samples.empty()) {
    progress("finding HKS samples");
    HksSampleOptions ho = o.hksSamples;
    if (ho.threads == 0) ho.threads = o.threads;
    if (o.spacing > 0 && ho.spacing == 0) ho.spacing = o.spacing;
    const HksSampleResult hs = computeHksSamples(mesh, ho);
    pool = hs.samples;
    if (spacing == 0) spacing = hs.spacing;
    if (pool.size() < 3) {
      throw InvalidInputError("no samples found: the HKS has " + std::to_string(pool.size()) +
                              " extrema at this scale; give samples or a different spacing");
    }
  } else {
    std::vector<char> seen(static_cast<std::size_t>(mesh.numVertices()), 0);
    for (const int v : o.samples) {
      if (v < 0 || v >= mesh.numVertices())
        throw InvalidInputError("sample vertex " + std::to_string(v) + " is not in the mesh");
      if (seen[static_cast<std::size_t>(v)])
        throw InvalidInputError("sample vertex " + std::to_string(v) + " is listed twice");
      seen[static_cast<std::size_t>(v)] = 1;
    }
    if (o.samples.size() < 3) throw InvalidInputError("detection needs at least 3 samples");
    pool = o.samples;
  }
  if (spacing == 0) spacing = estimateSampleSpacing(mesh, pool, o.threads);
  if (!(spacing > 0))
    throw InvalidInputError("cannot estimate the sample spacing d_s: no two samples are near each other");
  out.inputSamples = pool;
  out.spacing = spacing;
  out.maxDistance = o.maxDistance > 0 ? o.maxDistance : o.maxDistanceFactor * spacing;
  addTime("samples", since(t));

  // HKS descriptors of every vertex, once (edge consistency, Sec. 4.1).
  t = Clock::now();
  progress("computing HKS descriptors");
  std::vector<double> times;
  for (const double len : o.hksLengths) times.push_back(diffusionTime(len * spacing));
  const Eigen::MatrixXd hks =
      computeMeshHks(mesh, times, {o.hksMethod, o.eigenpairs, HksNormalization::Area, o.threads});
  addTime("descriptors", since(t));

  std::vector<PatchPattern> patterns;
  if (o.pattern != PatternChoice::Quad) patterns.push_back(PatchPattern::Triangle);
  if (o.pattern != PatternChoice::Triangle) patterns.push_back(PatchPattern::Quad);

  // Progressive refinement runs separately for each pattern (Sec. 4.1: "we run the detection
  // procedure separately on both candidate sets"): each chain prunes and adds samples for its own
  // structure, so that a lattice is not judged by the samples another pattern's structure left
  // it. The per-component choice (Fig. 9) compares the chains' final structures.
  const auto initial = static_cast<std::size_t>(std::ceil(o.initialFraction * static_cast<double>(pool.size())));
  const std::vector<int> firstActive(pool.begin(),
                                     pool.begin() + static_cast<std::ptrdiff_t>(std::max<std::size_t>(3, initial)));
  std::vector<int> poolOrder(static_cast<std::size_t>(mesh.numVertices()), -1);
  for (std::size_t i = 0; i < pool.size(); ++i) poolOrder[static_cast<std::size_t>(pool[i])] = static_cast<int>(i);
  struct Chain {
    PatchPattern pattern = PatchPattern::Triangle;
    std::vector<int> active;              // the samples of its next (or last) round
    std::vector<int> used;                // the samples of its last round's candidates
    std::set<std::vector<int>> previous;  // its last structure, as sorted corner lists
    bool running = true, converged = false;
    CandidateResult cand;         // of its last round
    std::vector<int> selected;    // its last round's selection (into cand.patches[0])
    SelectionResult result;       // its last program's result (of the last round with candidates)
    bool solved = false;          // it has a program (some candidates)
    std::size_t lastProgram = 0;  // its last record in lp.programs
    IntegerProgram program;       // its last program (keepPrograms)
  };
  std::vector<Chain> chains(patterns.size());
  for (std::size_t k = 0; k < patterns.size(); ++k) {
    chains[k].pattern = patterns[k];
    chains[k].active = firstActive;
  }
  // Every round draws its samples from the pool with the same d_max: a curve found in one round
  // or chain is reused in the others, and only samples not propagated before are propagated.
  CandidateCurveCache curveCache(mesh.numVertices(), pool);
  LpSummary lp;
  lp.status = "optimal";
  auto patternName = [](PatchPattern p) { return std::string(p == PatchPattern::Triangle ? "tri" : "quad"); };
  for (int round = 1; round <= o.maxIterations; ++round) {
    std::vector<std::size_t> running;
    for (std::size_t k = 0; k < chains.size(); ++k) {
      if (chains[k].running) running.push_back(k);
    }
    if (running.empty()) break;
    t = Clock::now();
    for (const std::size_t k : running) {
      Chain& ch = chains[k];
      progress("round " + std::to_string(round) + ": " + patternName(ch.pattern) + " candidates from " +
               std::to_string(ch.active.size()) + " samples");
      CandidateOptions co;
      co.spacing = spacing;
      co.maxDistance = out.maxDistance;
      co.patterns = {ch.pattern};
      co.sampleDescriptors.resize(static_cast<Eigen::Index>(ch.active.size()), hks.cols());
      for (std::size_t i = 0; i < ch.active.size(); ++i)
        co.sampleDescriptors.row(static_cast<Eigen::Index>(i)) = hks.row(ch.active[i]);
      co.patch = o.patch;
      co.threads = o.threads;
      co.curveCache = &curveCache;
      CandidateResult cand = computeCandidates(mesh, ch.active, co);
      if (cand.patches[0].patches.empty() && ch.solved) {
        ch.running = false;  // its new samples give nothing: it keeps its last structure
        continue;
      }
      ch.cand = std::move(cand);
      ch.used = ch.active;
    }
    addTime("candidates", since(t));
    running.erase(std::remove_if(running.begin(), running.end(), [&](std::size_t k) { return !chains[k].running; }),
                  running.end());
    if (running.empty()) break;
    out.iterations = round;

    t = Clock::now();
    progress("round " + std::to_string(round) + ": solving the LP");
    // The chains' programs are independent: solve them concurrently (Clp is single-threaded).
    const auto lpStart = Clock::now();
    detail::parallelFor(running.size(), o.threads, [&](std::size_t i) {
      Chain& ch = chains[running[i]];
      const CandidatePatchSet& set = ch.cand.patches[0];
      if (set.patches.empty()) return;
      const PatchCollection pc = makePatchCollection(mesh, ch.cand.curves, set);
      SelectionProgramOptions po = o.program;
      po.mode = o.mode;
      po.eta = ch.pattern == PatchPattern::Triangle ? 6.0 : 4.0;
      SelectionProgram sp = buildSelectionProgram(pc, po);
      ch.result = solveSelection(sp, pc, o.solve);
      if (o.keepPrograms) ch.program = std::move(sp.program);
    });
    lp.seconds += since(lpStart);
    for (const std::size_t k : running) {
      Chain& ch = chains[k];
      const auto candidates = ch.cand.patches[0].patches.size();
      ch.selected.clear();
      ch.solved = candidates > 0;
      if (!ch.solved) continue;  // no program
      const SelectionResult& sr = ch.result;
      if (sr.status != "optimal") lp.status = sr.status;
      lp.relaxationSeconds += sr.relaxationSeconds;
      lp.roundingSteps += static_cast<int>(sr.rounding.size());
      lp.blocks += sr.blocks;
      if (sr.blockOverlap > 0)
        lp.blockSplits.push_back({round, ch.pattern, static_cast<int>(candidates), sr.blockOverlap, sr.blocks});
      ++lp.solves;
      ch.selected = sr.exactRun && !sr.exactSelected.empty() ? sr.exactSelected : sr.selected;
      LpSummary::Program run;
      run.round = round;
      run.pattern = ch.pattern;
      run.candidates = static_cast<int>(candidates);
      run.variables = sr.variables;
      run.constraints = sr.constraints;
      run.objective = sr.objective;
      run.integral = sr.integral;
      run.fractional = sr.fractional;
      run.roundingSteps = static_cast<int>(sr.rounding.size());
      run.selected = static_cast<int>(ch.selected.size());
      run.seconds = sr.seconds + sr.exactSeconds;
      ch.lastProgram = lp.programs.size();
      lp.programs.push_back(run);
    }
    addTime("lp", since(t));
    // Only the first round can leave every pattern without a program: a later one keeps the last.
    if (o.mode == SelectionMode::Complete &&
        std::none_of(chains.begin(), chains.end(), [](const Chain& ch) { return ch.solved; }))
      throw SolverError(
          "complete mode (eq. 11) must cover the whole surface, but " + std::to_string(firstActive.size()) +
          " samples give no candidate patches (d_s = " + std::to_string(spacing) + "); try --mode partial");

    // Refinement, per chain: prune the samples its structure covers, add those near its vertices.
    t = Clock::now();
    for (const std::size_t k : running) {
      Chain& ch = chains[k];
      const CandidatePatchSet& set = ch.cand.patches[0];
      std::set<std::vector<int>> current;
      std::set<int> points;
      std::vector<char> insideFace(static_cast<std::size_t>(mesh.numFaces()), 0);
      std::set<int> curves;
      for (const int p : ch.selected) {
        const CandidatePatch& cp = set.patches[static_cast<std::size_t>(p)];
        std::vector<int> key;
        for (const int c : cp.corners) key.push_back(ch.used[static_cast<std::size_t>(c)]);
        points.insert(key.begin(), key.end());
        std::sort(key.begin(), key.end());
        current.insert(std::move(key));
        for (const int f : cp.faces) insideFace[static_cast<std::size_t>(f)] = 1;
        for (const auto& [c, sign] : cp.curves) curves.insert(c);
      }
      double mean = 0;  // the structure's mean curve length
      for (const int c : curves) mean += ch.cand.curves.curves[static_cast<std::size_t>(c)].length;
      if (!curves.empty()) mean /= static_cast<double>(curves.size());
      std::vector<int> next =
          refinedSamples(mesh, pool, poolOrder, ch.used, points, insideFace, o.neighbourFactor * mean, o.threads);
      const bool sameStructure = round > 1 && current == ch.previous;  // a chain runs rounds 1, 2, ...
      std::vector<int> a = ch.used, b = next;
      std::sort(a.begin(), a.end());
      std::sort(b.begin(), b.end());
      if (sameStructure || a == b || next.size() < 3) {
        ch.converged = sameStructure || a == b;
        ch.running = false;
      }
      ch.previous = std::move(current);
      if (ch.running) ch.active = std::move(next);
    }
    addTime("refinement", since(t));
  }

  // The structure: the chains' final selections, per component the better pattern (Fig. 9).
  t = Clock::now();
  std::vector<const CandidatePatchSet*> sets;
  std::vector<const std::vector<int>*> samplesOf;
  std::vector<std::vector<int>> selected;
  for (const Chain& ch : chains) {
    sets.push_back(&ch.cand.patches[0]);
    samplesOf.push_back(&ch.used);
    selected.push_back(ch.selected);
  }
  const std::vector<Pick> picks = choosePerComponent(mesh, sets, samplesOf, selected, o.program.countWeight,
                                                     o.program.lambdaV, o.program.forcedDefectsFree);
  // Chains share curves (the same cached geodesic between the same two samples): one entry each.
  using CurveKey = std::tuple<int, int, bool, double>;
  auto curveKey = [](int a, int b, const CandidateCurve& cc) {
    return CurveKey{std::min(a, b), std::max(a, b), cc.boundary, cc.length};
  };
  std::map<CurveKey, int> curveByEnds;
  std::set<int> points;
  bool hasTri = false, hasQuad = false;
  std::vector<int> keptPer(chains.size(), 0);
  for (const auto& [k, p] : picks) {
    const Chain& ch = chains[static_cast<std::size_t>(k)];
    ++keptPer[static_cast<std::size_t>(k)];
    const CandidatePatch& cp = ch.cand.patches[0].patches[static_cast<std::size_t>(p)];
    StructurePatch sp;
    sp.pattern = ch.pattern;
    (sp.pattern == PatchPattern::Triangle ? hasTri : hasQuad) = true;
    for (const int c : cp.corners) {
      sp.corners.push_back(ch.used[static_cast<std::size_t>(c)]);
      points.insert(sp.corners.back());
    }
    for (const auto& [c, sign] : cp.curves) {
      const CandidateCurve& cc = ch.cand.curves.curves[static_cast<std::size_t>(c)];
      const int a = ch.used[static_cast<std::size_t>(cc.a)], b = ch.used[static_cast<std::size_t>(cc.b)];
      const auto [e, inserted] = curveByEnds.emplace(curveKey(a, b, cc), static_cast<int>(out.curves.size()));
      if (inserted) out.curves.push_back({a, b, cc.boundary, cc.length, cc.points});
      sp.curves.push_back(e->second);
    }
    sp.faces = cp.faces;
    sp.score = cp.score;
    sp.area = cp.area;
    sp.cornerAngles = cp.cornerAngles;
    out.patches.push_back(std::move(sp));
  }
  out.locationPoints.assign(points.begin(), points.end());
  out.pattern = out.patches.empty() ? "none" : hasTri && hasQuad ? "mixed" : hasTri ? "tri" : "quad";
  out.regularity = 0;
  for (const auto& sp : out.patches) out.regularity += sp.score * sp.area;
  // The samples of the last rounds of the chains that kept patches (of every chain when none did),
  // and the figures of their last programs.
  const bool anyKept = std::any_of(keptPer.begin(), keptPer.end(), [](int n) { return n > 0; });
  std::set<int> activeSet;
  std::set<CurveKey> candidateCurves;
  out.converged = true;
  lp.integral = true;
  for (std::size_t k = 0; k < chains.size(); ++k) {
    Chain& ch = chains[k];
    out.converged = out.converged && ch.converged;
    if (!anyKept || keptPer[k] > 0) activeSet.insert(ch.used.begin(), ch.used.end());
    out.candidates += ch.cand.patches[0].patches.size();
    for (const CandidateCurve& cc : ch.cand.curves.curves) {
      candidateCurves.insert(
          curveKey(ch.used[static_cast<std::size_t>(cc.a)], ch.used[static_cast<std::size_t>(cc.b)], cc));
    }
    if (!ch.solved) continue;
    const SelectionResult& sr = ch.result;
    lp.programs[ch.lastProgram].kept = keptPer[k];
    lp.variables += sr.variables;
    lp.constraints += sr.constraints;
    lp.objective += sr.objective;
    lp.integral = lp.integral && sr.integral;
    lp.fractional += sr.fractional;
    if (sr.exactRun) {
      lp.exactRun = true;
      lp.integralityGap = std::max(lp.integralityGap, sr.integralityGap);
    }
    if (o.keepPrograms) out.programs.emplace_back(ch.pattern, std::move(ch.program));
  }
  out.candidateCurves = candidateCurves.size();
  out.activeSamples.assign(activeSet.begin(), activeSet.end());
  out.lp = std::move(lp);
  addTime("refinement", since(t));
  for (const auto& s : timingOrder) out.timings.emplace_back(s, timing[s]);
  out.timings.emplace_back("total", since(start));
  return out;
}

}  // namespace nrg
