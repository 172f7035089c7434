#include "nrg/structure/structure_output.h"

#include "nrg/core/atomic_file.h"
#include "nrg/core/errors.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <sstream>

namespace nrg {

namespace {

std::string number(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", x);
  return buf;
}

const char* patternName(PatchPattern p) {
  return p == PatchPattern::Triangle ? "tri" : "quad";
}

}  // namespace

nlohmann::json smoothingSetting(int smoothing) {
  return smoothing < 0 ? nlohmann::json("auto") : nlohmann::json(smoothing);
}

nlohmann::json detectParameters(const DetectOptions& o, const std::string& meshName, const std::string& samplesFile) {
  const char* pattern = o.pattern == PatternChoice::Auto       ? "auto"
                        : o.pattern == PatternChoice::Triangle ? "tri"
                                                               : "quad";
  return {{"mesh", meshName},
          {"samples_file", samplesFile},
          {"pattern", pattern},
          {"mode", o.mode == SelectionMode::Partial ? "partial" : "complete"},
          {"max_distance_factor", o.maxDistanceFactor},
          {"max_iterations", o.maxIterations},
          {"smoothing", smoothingSetting(o.smoothing)},
          {"auto_smoothing_roughness", o.autoSmoothingRoughness},
          {"auto_smoothing_iterations", o.autoSmoothingIterations},
          {"auto_smoothing_residual", o.autoSmoothingResidual},
          {"auto_smoothing_max_iterations", o.autoSmoothingMaxIterations},
          {"initial_fraction", o.initialFraction},
          {"exact", o.solve.exact},
          {"lp_blocks_above", o.solve.decomposeAbove},
          {"max_block_overlap", o.solve.maxBlockOverlap},
          {"block_patches", o.solve.blockPatches},
          {"block_sweeps", o.solve.blockSweeps},
          {"local_rounding", o.solve.localRounding},
          {"rounding_batch", o.solve.roundingBatch},
          {"rounding_hops", o.solve.roundingHops},
          {"max_corner_deviation", o.patch.maxCornerDeviation},
          {"max_per_curve_side", o.patch.maxPerCurveSide},
          {"singular_corners", o.patch.singularCorners},
          {"max_per_singular_corner", o.patch.maxPerSingularCorner},
          {"singular_min_deviation", o.patch.singularMinDeviation},
          {"corner_scale", o.patch.cornerScale},
          {"lambda_v", o.program.lambdaV},
          {"lambda_c", o.program.lambdaC},
          {"forced_defects_free", o.program.forcedDefectsFree}};
}

nlohmann::json structureToJson(const StructureResult& r, const LoadedMesh& m, const nlohmann::json& parameters) {
  auto iv = [&](int v) { return m.inputVertex[static_cast<std::size_t>(v)]; };
  nlohmann::json j;
  j["mesh"] = {{"vertices", m.inputVertexCount}, {"faces", m.mesh.numFaces()}};
  j["pattern"] = r.pattern;
  nlohmann::json points = nlohmann::json::array();
  for (std::size_t i = 0; i < r.locationPoints.size(); ++i) {
    const Eigen::Vector3d x = m.mesh.position(r.locationPoints[i]);
    points.push_back({{"id", i}, {"vertex", iv(r.locationPoints[i])}, {"position", {x.x(), x.y(), x.z()}}});
  }
  j["location_points"] = std::move(points);
  nlohmann::json curves = nlohmann::json::array();
  for (std::size_t i = 0; i < r.curves.size(); ++i) {
    const StructureCurve& c = r.curves[i];
    nlohmann::json pts = nlohmann::json::array();
    for (const SurfacePoint& p : c.points) {
      const Eigen::Vector3d x = p.position(m.mesh);
      pts.push_back({x.x(), x.y(), x.z()});
    }
    curves.push_back({{"id", i},
                      {"ends", {iv(c.a), iv(c.b)}},
                      {"boundary", c.boundary},
                      {"length", c.length},
                      {"points", std::move(pts)}});
  }
  j["curves"] = std::move(curves);
  nlohmann::json patches = nlohmann::json::array();
  for (std::size_t i = 0; i < r.patches.size(); ++i) {
    const StructurePatch& p = r.patches[i];
    nlohmann::json corners = nlohmann::json::array();
    for (const int v : p.corners) corners.push_back(iv(v));
    patches.push_back({{"id", i},
                       {"pattern", patternName(p.pattern)},
                       {"corners", std::move(corners)},
                       {"curves", p.curves},
                       {"faces", inputFaceIds(m, p.faces)},
                       {"score", p.score},
                       {"area", p.area},
                       {"corner_angles", p.cornerAngles}});
  }
  j["patches"] = std::move(patches);
  nlohmann::json input = nlohmann::json::array(), active = nlohmann::json::array();
  for (const int v : r.inputSamples) input.push_back(iv(v));
  for (const int v : r.activeSamples) active.push_back(iv(v));
  j["samples"] = {{"input", std::move(input)}, {"active", std::move(active)}};
  j["lp"] = {{"variables", r.lp.variables},
             {"constraints", r.lp.constraints},
             {"objective", r.lp.objective},
             {"status", r.lp.status},
             {"integral", r.lp.integral},
             {"fractional", r.lp.fractional},
             {"seconds", r.lp.seconds},
             {"solves", r.lp.solves},
             {"exact", r.lp.exactRun},
             {"integrality_gap", r.lp.integralityGap},
             {"relaxation_seconds", r.lp.relaxationSeconds},
             {"rounding_steps", r.lp.roundingSteps},
             {"blocks", r.lp.blocks}};
  j["lp"]["block_splits"] = nlohmann::json::array();
  for (const auto& b : r.lp.blockSplits) {
    j["lp"]["block_splits"].push_back({{"round", b.round},
                                       {"pattern", patternName(b.pattern)},
                                       {"candidates", b.candidates},
                                       {"overlap", b.overlap},
                                       {"blocks", b.blocks}});
  }
  j["lp"]["programs"] = nlohmann::json::array();
  for (const auto& q : r.lp.programs) {
    j["lp"]["programs"].push_back({{"round", q.round},
                                   {"pattern", patternName(q.pattern)},
                                   {"candidates", q.candidates},
                                   {"variables", q.variables},
                                   {"constraints", q.constraints},
                                   {"objective", q.objective},
                                   {"integral", q.integral},
                                   {"fractional", q.fractional},
                                   {"rounding_steps", q.roundingSteps},
                                   {"selected", q.selected},
                                   {"kept", q.kept},
                                   {"seconds", q.seconds}});
  }
  j["iterations"] = r.iterations;
  j["converged"] = r.converged;
  j["regularity"] = r.regularity;
  j["smoothing"] = {
      {"roughness", r.roughness}, {"iterations", r.smoothingIterations}, {"smoothed_roughness", r.smoothedRoughness}};
  j["candidates"] = {{"patches", r.candidates}, {"curves", r.candidateCurves}};
  nlohmann::json timings = nlohmann::json::object();
  for (const auto& [stage, s] : r.timings) timings[stage] = s;
  j["timings"] = std::move(timings);
  nlohmann::json params = parameters;
  params["spacing"] = r.spacing;
  params["max_distance"] = r.maxDistance;
  j["parameters"] = std::move(params);
  return j;
}

void writeStructureFiles(const std::string& dir, const StructureResult& r, const LoadedMesh& m,
                         const nlohmann::json& parameters) {
  createOutputFolder(dir);
  const std::filesystem::path d(dir);
  writeTextFileAtomically((d / "structure.json").string(), structureToJson(r, m, parameters).dump(1) + "\n");

  // The mesh with faces coloured by patch (grey outside the structure).
  MeshWriteOptions wo;
  wo.faceColors.assign(static_cast<std::size_t>(m.mesh.numFaces()), Rgb{200, 200, 200});
  for (std::size_t i = 0; i < r.patches.size(); ++i) {
    for (const int f : r.patches[i].faces)
      wo.faceColors[static_cast<std::size_t>(f)] = labelColour(static_cast<int>(i));
  }
  wo.faceLabels = m.inputFace;  // the input face id of each face, so input ids map back to these faces
  wo.faceLabelName = "input_face";
  writeMesh((d / "structure.ply").string(), m.mesh, wo);

  // Curves as polylines: ASCII PLY with vertex and edge elements.
  std::ostringstream curves;
  std::size_t nv = 0, ne = 0;
  for (const auto& c : r.curves) {
    nv += c.points.size();
    ne += c.points.empty() ? 0 : c.points.size() - 1;
  }
  curves << "ply\nformat ascii 1.0\ncomment nrg curves: one polyline per structure curve\nelement vertex " << nv
         << "\nproperty double x\nproperty double y\nproperty double z\nelement edge " << ne
         << "\nproperty int vertex1\nproperty int vertex2\nproperty int curve\nend_header\n";
  for (const auto& c : r.curves) {
    for (const SurfacePoint& p : c.points) {
      const Eigen::Vector3d x = p.position(m.mesh);
      curves << number(x.x()) << ' ' << number(x.y()) << ' ' << number(x.z()) << '\n';
    }
  }
  std::size_t base = 0;
  for (std::size_t i = 0; i < r.curves.size(); ++i) {
    const std::size_t n = r.curves[i].points.size();
    for (std::size_t k = 0; k + 1 < n; ++k) curves << base + k << ' ' << base + k + 1 << ' ' << i << '\n';
    base += n;
  }
  writeTextFileAtomically((d / "curves.ply").string(), curves.str());

  // Samples: active ones red, the others grey (as in Fig. 6).
  std::vector<char> isActive(static_cast<std::size_t>(m.mesh.numVertices()), 0);
  for (const int v : r.activeSamples) isActive[static_cast<std::size_t>(v)] = 1;
  std::ostringstream samples;
  samples << "ply\nformat ascii 1.0\ncomment nrg samples: red = active in the last round of a kept pattern, grey = "
             "inactive\n"
          << "element vertex " << r.inputSamples.size()
          << "\nproperty double x\nproperty double y\nproperty double z\nproperty uchar red\nproperty uchar green\n"
             "property uchar blue\nproperty int input_vertex\nend_header\n";
  for (const int v : r.inputSamples) {
    const Eigen::Vector3d x = m.mesh.position(v);
    const bool a = isActive[static_cast<std::size_t>(v)] != 0;
    samples << number(x.x()) << ' ' << number(x.y()) << ' ' << number(x.z()) << ' ' << (a ? "220 30 30" : "150 150 150")
            << ' ' << m.inputVertex[static_cast<std::size_t>(v)] << '\n';
  }
  writeTextFileAtomically((d / "samples.ply").string(), samples.str());
}

}  // namespace nrg
