// texels.json, texels.ply and base_texel.ply (see texel_output.h).
#include "nrg/texel/texel_output.h"

#include "nrg/core/atomic_file.h"
#include "nrg/core/errors.h"

#include <cmath>
#include <filesystem>

namespace nrg {

nlohmann::json texelsToJson(const TexelResult& r, const LoadedMesh& m, const nlohmann::json& parameters) {
  nlohmann::json texels = nlohmann::json::array();
  for (std::size_t i = 0; i < r.texels.size(); ++i) {
    const Texel& x = r.texels[i];
    const Eigen::Matrix4d M = x.transform.matrix();
    nlohmann::json rows = nlohmann::json::array();
    for (int a = 0; a < 4; ++a) rows.push_back({M(a, 0), M(a, 1), M(a, 2), M(a, 3)});
    texels.push_back({{"id", i},
                      {"location_point", x.locationPoint},
                      {"centre", m.inputVertex[static_cast<std::size_t>(x.centre)]},
                      {"faces", inputFaceIds(m, x.faces)},
                      {"transform", std::move(rows)},
                      {"scale", x.transform.s},
                      {"scale_estimated", x.scaleEstimated},
                      {"aligned", x.aligned},
                      {"icp_residual", x.icpResidual}});
  }
  nlohmann::json neighbours = nlohmann::json::array();
  for (const auto& [a, b] : r.neighbours) neighbours.push_back({a, b});
  nlohmann::json timings = nlohmann::json::object();
  for (const auto& [stage, s] : r.timings) timings[stage] = s;
  return {{"texels", std::move(texels)},
          {"reference", r.reference},
          {"skipped_location_points", r.skippedLocationPoints},
          {"neighbours", std::move(neighbours)},
          {"spacing", r.spacing},
          {"sync_residual", r.syncResidual},
          {"rigid_pairs", r.rigidPairs},
          {"failed_pairs", r.failedPairs},
          {"outlier_pairs", r.outlierPairs},
          {"relief", r.relief},
          {"fitted_texels", r.fittedTexels},
          {"consistent", r.consistent},
          {"iterations", r.iterations},
          {"change", std::isfinite(r.change) ? nlohmann::json(r.change) : nlohmann::json(nullptr)},
          {"converged", r.converged},
          {"base_texel", {{"vertices", r.baseV.rows()}, {"faces", r.baseF.rows()}}},
          {"timings", std::move(timings)},
          {"parameters", parameters}};
}

void writeTexelFiles(const std::string& dir, const TexelResult& r, const LoadedMesh& m,
                     const nlohmann::json& parameters) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir)) {
    throw IoError(dir + ": cannot create the output folder (" + ec.message() + ")");
  }
  const std::filesystem::path d(dir);
  writeTextFileAtomically((d / "texels.json").string(), texelsToJson(r, m, parameters).dump(1) + "\n");
  MeshWriteOptions wo;
  wo.faceColors.assign(static_cast<std::size_t>(m.mesh.numFaces()), Rgb{200, 200, 200});
  wo.faceLabels.assign(static_cast<std::size_t>(m.mesh.numFaces()), -1);
  for (std::size_t i = 0; i < r.texels.size(); ++i) {
    for (const int f : r.texels[i].faces) {
      wo.faceColors[static_cast<std::size_t>(f)] = labelColour(static_cast<int>(i));
      wo.faceLabels[static_cast<std::size_t>(f)] = static_cast<int>(i);
    }
  }
  wo.faceLabelName = "texel";
  writeMesh((d / "texels.ply").string(), m.mesh, wo);
  writeMesh((d / "base_texel.ply").string(), r.baseV, r.baseF);
}

}  // namespace nrg
