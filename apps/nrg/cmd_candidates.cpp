// `nrg candidates`: the candidate patch collection of Sec. 3.1 for given samples, as JSON.
#include "commands.h"

#include "nrg/core/atomic_file.h"
#include "nrg/core/errors.h"
#include "nrg/mesh/mesh_io.h"
#include "nrg/mesh/vertex_list_file.h"
#include "nrg/patch/candidate_stage.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdio>
#include <iostream>
#include <map>
#include <memory>

namespace nrg::cli {

namespace {

struct CandidatesSettings {
  std::string mesh, samples, out;
  bool splitNonManifold = false;  ///< --split-non-manifold
  PatchPattern pattern = PatchPattern::Triangle;
  double dmax = 0, spacing = 0;
  bool noHks = false;
  CandidateOptions options;
};

int runCandidates(CandidatesSettings s, const GlobalOptions& g) {
  const Console console(g);
  const LoadedMesh m = loadMesh(s.mesh, meshOptions(s.splitNonManifold));
  const std::vector<int> samples = readVertexList(s.samples, m);
  s.options.patterns = {s.pattern};
  s.options.maxDistance = s.dmax;
  s.options.spacing = s.spacing;
  s.options.hks = !s.noHks;
  console.progress("building candidate curves and patches ...");
  const CandidateResult r = computeCandidates(m.mesh, samples, s.options);
  console.endProgress();
  const CandidatePatchSet& set = r.patches.front();

  auto inputVertex = [&](int meshVertex) { return m.inputVertex[static_cast<std::size_t>(meshVertex)]; };
  nlohmann::json j;
  j["mesh"] = {{"path", s.mesh}, {"vertices", m.inputVertexCount}, {"faces", m.mesh.numFaces()}};
  j["pattern"] = s.pattern == PatchPattern::Triangle ? "tri" : "quad";
  j["samples"] = nlohmann::json::array();
  for (const int v : samples) j["samples"].push_back(inputVertex(v));
  j["parameters"] = {{"spacing", r.spacing},
                     {"max_distance", r.maxDistance},
                     {"max_corner_deviation", s.options.patch.maxCornerDeviation},
                     {"hks_edge_score", r.sampleDescriptors.size() > 0}};
  nlohmann::json curves = nlohmann::json::array();
  for (std::size_t c = 0; c < r.curves.curves.size(); ++c) {
    const CandidateCurve& cv = r.curves.curves[c];
    nlohmann::json pts = nlohmann::json::array();
    for (const SurfacePoint& p : cv.points) {
      const Eigen::Vector3d x = p.position(m.mesh);
      pts.push_back({x.x(), x.y(), x.z()});
    }
    curves.push_back(
        {{"id", c},
         {"ends",
          {inputVertex(samples[static_cast<std::size_t>(cv.a)]), inputVertex(samples[static_cast<std::size_t>(cv.b)])}},
         {"boundary", cv.boundary},
         {"length", cv.length},
         {"points", std::move(pts)}});
  }
  j["curves"] = std::move(curves);
  nlohmann::json patches = nlohmann::json::array();
  for (std::size_t q = 0; q < set.patches.size(); ++q) {
    const CandidatePatch& p = set.patches[q];
    nlohmann::json corners = nlohmann::json::array(), ids = nlohmann::json::array(), signs = nlohmann::json::array();
    for (const int c : p.corners) corners.push_back(inputVertex(samples[static_cast<std::size_t>(c)]));
    for (const auto& [c, sign] : p.curves) {
      ids.push_back(c);
      signs.push_back(sign);
    }
    patches.push_back(
        {{"id", q},
         {"corners", std::move(corners)},
         {"curves", std::move(ids)},
         {"signs", std::move(signs)},
         {"faces", inputFaceIds(m, p.faces)},
         {"area", p.area},
         {"corner_angles", p.cornerAngles},
         {"score", p.score},
         {"singular_corner",
          p.singularCorner >= 0
              ? nlohmann::json(inputVertex(
                    samples[static_cast<std::size_t>(p.corners[static_cast<std::size_t>(p.singularCorner)])]))
              : nlohmann::json(nullptr)},
         {"singular_score", p.singularScore}});
  }
  j["patches"] = std::move(patches);
  const auto& cs = r.curves.stats;
  const auto& ps = set.stats;
  j["stats"] = {{"samples", samples.size()},
                {"pairs_in_range", cs.pairsInRange},
                {"ties_dropped", cs.tiesDropped},
                {"boundary_too_long", cs.boundaryTooLong},
                {"interior_curves", cs.interiorCurves},
                {"boundary_curves", cs.boundaryCurves},
                {"propagations", cs.propagations},
                {"geodesic_windows", cs.windows},
                {"peak_run_bytes", cs.peakRunBytes},
                {"full_runs", cs.fullRuns},
                {"cycles", ps.cycles},
                {"pruned_by_angle", ps.prunedByAngle},
                {"crossing", ps.crossing},
                {"not_separating", ps.notSeparating},
                {"degenerate", ps.degenerate},
                {"empty_side", ps.emptySide},
                {"dominated", ps.dominated},
                {"candidates", ps.candidates},
                {"singular", ps.singular},
                {"timings",
                 {{"spacing", r.timings.spacing},
                  {"descriptors", r.timings.descriptors},
                  {"curves", r.timings.curves},
                  {"patches", r.timings.patches},
                  {"total", r.timings.total}}}};
  writeTextFileAtomically(s.out, j.dump() + "\n");
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "%zu samples, d_s = %.6g, d_max = %.6g: %lld curves (%lld ties dropped), %lld %s cycles, %lld "
                "candidates (%lld pruned by angle, %lld crossing, %lld not separating, %lld degenerate or empty, "
                "%lld out-scored on a curve side or singular corner; %lld singular) in %.2f s\n",
                samples.size(), r.spacing, r.maxDistance, static_cast<long long>(r.curves.curves.size()),
                static_cast<long long>(cs.tiesDropped), static_cast<long long>(ps.cycles),
                s.pattern == PatchPattern::Triangle ? "3-" : "4-", static_cast<long long>(ps.candidates),
                static_cast<long long>(ps.prunedByAngle), static_cast<long long>(ps.crossing),
                static_cast<long long>(ps.notSeparating), static_cast<long long>(ps.degenerate + ps.emptySide),
                static_cast<long long>(ps.dominated), static_cast<long long>(ps.singular), r.timings.total);
  std::cout << buf;
  console.note("wrote " + s.out);
  return kOk;
}

}  // namespace

void registerCandidates(CLI::App& app, const GlobalOptions& global, Command* selected) {
  auto s = std::make_shared<CandidatesSettings>();
  CLI::App* sub = app.add_subcommand("candidates",
                                     "Candidate curves and patches for given samples (Sec. 3.1), with scores, as JSON");
  sub->add_option("MESH", s->mesh, "Mesh file (.obj, .ply, .off, .stl)")->required();
  addSplitNonManifoldOption(sub, s->splitNonManifold);
  sub->add_option("--samples", s->samples, "Samples file: one 0-based vertex id per line, '#' comments")->required();
  sub->add_option("--out", s->out, "Write the collection here (JSON), atomically")->required();
  sub->add_option("--pattern", s->pattern, "Patch shape: tri (3-cycles) or quad (4-cycles)")
      ->transform(CLI::CheckedTransformer(
          std::map<std::string, PatchPattern>{{"tri", PatchPattern::Triangle}, {"quad", PatchPattern::Quad}},
          CLI::ignore_case))
      ->option_text("tri|quad");
  sub->add_option("--dmax", s->dmax, "Longest candidate curve d_max (mesh units); default 3 d_s")
      ->check(positiveNumber());
  sub->add_option("--spacing", s->spacing, "Sample spacing d_s (mesh units); default: estimated from the samples")
      ->check(positiveNumber());
  sub->add_option("--max-angle-deviation", s->options.patch.maxCornerDeviation,
                  "Drop cycles with a corner farther than this from the regular angle (radians)")
      ->check(nonNegativeNumber());
  addCornerScaleOption(sub, s->options.patch.cornerScale);
  addMaxPerCurveSideOption(sub, s->options.patch.maxPerCurveSide);
  addSingularCornerOptions(sub, s->options.patch.singularCorners, s->options.patch.maxPerSingularCorner);
  sub->add_flag("--no-hks", s->noHks, "Skip the HKS edge-consistency score (s_edge = 1; no eigenpairs)");
  sub->callback([s, &global, selected] { *selected = [s, &global] { return runCandidates(*s, global); }; });
}

}  // namespace nrg::cli
