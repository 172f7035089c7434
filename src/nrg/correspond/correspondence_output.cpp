// Output files of the markerless correspondence (Huang, Guibas & Mitra 2014, Sec. 4.2).
#include "nrg/correspond/correspondence_output.h"

#include "nrg/core/atomic_file.h"
#include "nrg/core/errors.h"

#include <filesystem>
#include <sstream>

namespace nrg {

nlohmann::json correspondenceParameters(const CorrespondenceOptions& o, const std::string& sourceName,
                                        const std::string& targetName) {
  return {{"source", sourceName},
          {"target", targetName},
          {"mode", o.mode == SelectionMode::Complete ? "complete" : "partial"},
          {"scale", o.scale == CorrespondenceScale::Same ? "same" : "area"},
          {"samples", o.samples},
          {"target_density", o.targetDensity},
          {"iterations", o.iterations},
          {"resample", o.resample},
          {"max_distance_factor", o.maxDistance},
          {"hks_lengths", o.hksLengths},
          {"eigenpairs", o.eigenpairs},
          {"neighbours", o.hyper.neighbours},
          {"curve_tolerance", o.hyper.curveTolerance},
          {"max_per_triangle", o.hyper.maxPerTriangle},
          {"descriptor_weight", o.hyper.descriptorWeight},
          {"cell_spacing", o.hyper.cellSpacing},
          {"uniqueness_fraction", o.uniquenessFraction},
          {"uniqueness", o.uniqueness == UniquenessCells::SampleAndOverlaps ? "overlaps" : "sample"},
          {"rounding_batch", o.solve.roundingBatch},
          {"lp_method", lpMethodName(o.solve.method)},
          {"grow_batch", o.solve.growBatch},
          {"presolve_resolves", o.solve.presolveResolves},
          {"refine_radius", o.refineRadius},
          {"consensus_radius", o.consensusRadius},
          {"consensus_tolerance", o.consensusTolerance},
          {"consensus_relative_tolerance", o.consensusRelativeTolerance},
          {"prune_inconsistent", o.pruneInconsistent && o.consensusRadius > 0},
          {"component_consensus", o.pruneInconsistent && o.consensusRadius > 0 && o.componentConsensus},
          {"consensus_loosen_factor", o.consensusLoosenFactor},
          {"extend_map", o.extendMap},
          {"extension_radius", o.extension.radius},
          {"extension_fallback_radius", o.extension.fallbackRadius},
          {"extension_landmarks", o.extension.landmarks},
          {"extension_tolerance", o.extension.tolerance},
          {"extension_relative_tolerance", o.extension.relativeTolerance},
          {"multilaterate_structure", o.extension.placeCovered},
          {"sub_vertex", o.extension.subVertex}};
}

std::vector<int> inputVertexMap(const CorrespondenceResult& r, const LoadedMesh& s, const LoadedMesh& t,
                                bool extended) {
  std::vector<int> out(static_cast<std::size_t>(s.inputVertexCount), -1);
  for (std::size_t v = 0; v < r.map.size() && v < s.inputVertex.size(); ++v) {
    const MappedPoint& p = r.map[v];
    int& slot = out[static_cast<std::size_t>(s.inputVertex[v])];
    // A split non-manifold vertex keeps the image of its first copy.
    if ((p.covered || (extended && p.extended)) && p.vertex >= 0 && slot < 0)
      slot = t.inputVertex[static_cast<std::size_t>(p.vertex)];
  }
  return out;
}

nlohmann::json correspondenceToJson(const CorrespondenceResult& r, const LoadedMesh& s, const LoadedMesh& t,
                                    const nlohmann::json& parameters) {
  auto sv = [&](int v) { return s.inputVertex[static_cast<std::size_t>(v)]; };
  auto tv = [&](int v) { return t.inputVertex[static_cast<std::size_t>(v)]; };
  nlohmann::json j;
  j["source"] = {{"vertices", s.inputVertexCount}, {"faces", s.mesh.numFaces()}};
  j["target"] = {{"vertices", t.inputVertexCount}, {"faces", t.mesh.numFaces()}};
  nlohmann::json hv = nlohmann::json::array();
  for (const auto& [a, b] : r.matches) hv.push_back({sv(a), tv(b)});
  j["hyper_vertices"] = std::move(hv);
  nlohmann::json hp = nlohmann::json::array();
  for (const MatchedTriangle& m : r.triangles) {
    hp.push_back({{"source", {sv(m.source[0]), sv(m.source[1]), sv(m.source[2])}},
                  {"target", {tv(m.target[0]), tv(m.target[1]), tv(m.target[2])}},
                  {"score", m.score}});
  }
  j["hyper_patches"] = std::move(hp);
  j["coverage"] = {{"source", r.sourceCoverage}, {"target", r.targetCoverage}};
  int mapped = 0, extended = 0;
  for (const MappedPoint& p : r.map) {
    mapped += p.covered ? 1 : 0;
    extended += p.extended ? 1 : 0;
  }
  j["mapped"] = mapped;
  j["mapped_extended"] = mapped + extended;
  j["extension"] = {{"landmarks", r.extension.landmarks}, {"extended", r.extension.extended},
                    {"replaced", r.extension.replaced},   {"unreached", r.extension.unreached},
                    {"rejected", r.extension.rejected},   {"seconds", r.extension.seconds}};
  const auto cacheJson = [](const PairwiseDistanceCacheStats& c) {
    return nlohmann::json{{"queries", c.queries},
                          {"met", c.metQueries},
                          {"single_runs", c.singleRuns},
                          {"reused_vertices", c.reusedVertices}};
  };
  j["consensus_distances"] = {{"source", cacheJson(r.sourceDistances)}, {"target", cacheJson(r.targetDistances)}};
  j["spacing"] = r.spacing;
  nlohmann::json rounds = nlohmann::json::array();
  for (const CorrespondenceRound& c : r.rounds) {
    rounds.push_back({{"source_samples", c.sourceSamples},
                      {"target_samples", c.targetSamples},
                      {"hyper_vertices", c.hyperVertices},
                      {"hyper_curves", c.hyperCurves},
                      {"hyper_patches", c.hyperPatches},
                      {"selected", c.selected},
                      {"pruned", c.pruned},
                      {"consensus_loosened", c.consensusLoosened},
                      {"coverage", {{"source", c.sourceCoverage}, {"target", c.targetCoverage}}},
                      {"lp",
                       {{"status", c.lpStatus},
                        {"integral", c.lpIntegral},
                        {"fractional", c.lpFractional},
                        {"variables", c.lpVariables},
                        {"constraints", c.lpConstraints},
                        {"objective", c.lpObjective},
                        {"seconds", c.lpSeconds},
                        {"relaxation_seconds", c.lpRelaxationSeconds},
                        {"rounding_steps", c.lpRoundingSteps}}},
                      {"landmarks", {{"made", c.landmarks}, {"freed", c.landmarksDropped}}},
                      {"seconds", c.seconds}});
  }
  j["rounds"] = std::move(rounds);
  nlohmann::json timings = nlohmann::json::object();
  for (const auto& [stage, sec] : r.timings) timings[stage] = sec;
  j["timings"] = std::move(timings);
  j["parameters"] = parameters;
  return j;
}

namespace {

void writeColouredMesh(const std::string& path, const LoadedMesh& m, const std::vector<MatchedTriangle>& tris,
                       bool source) {
  MeshWriteOptions wo;
  wo.faceColors.assign(static_cast<std::size_t>(m.mesh.numFaces()), Rgb{200, 200, 200});
  for (std::size_t i = 0; i < tris.size(); ++i) {
    for (const int f : source ? tris[i].sourceFaces : tris[i].targetFaces) {
      wo.faceColors[static_cast<std::size_t>(f)] = labelColour(static_cast<int>(i));
    }
  }
  wo.faceLabels = m.inputFace;
  wo.faceLabelName = "input_face";
  writeMesh(path, m.mesh, wo);
}

}  // namespace

void writeCorrespondenceFiles(const std::string& dir, const CorrespondenceResult& r, const LoadedMesh& s,
                              const LoadedMesh& t, const nlohmann::json& parameters) {
  createOutputFolder(dir);
  const std::filesystem::path d(dir);
  writeTextFileAtomically((d / "correspondence.json").string(),
                          correspondenceToJson(r, s, t, parameters).dump(1) + "\n");
  for (const bool extended : {false, true}) {
    std::ostringstream map;
    for (const int v : inputVertexMap(r, s, t, extended)) map << v << '\n';
    writeTextFileAtomically((d / (extended ? "map_extended.txt" : "map.txt")).string(), map.str());
  }
  writeColouredMesh((d / "source.ply").string(), s, r.triangles, true);
  writeColouredMesh((d / "target.ply").string(), t, r.triangles, false);
}

}  // namespace nrg
