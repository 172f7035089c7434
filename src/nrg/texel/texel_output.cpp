// texels.json, texels.ply and base_texel.ply (see texel_output.h).
#include "nrg/texel/texel_output.h"

#include "nrg/core/atomic_file.h"
#include "nrg/core/errors.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <vector>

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
  return {{"mesh", {{"vertices", m.inputVertexCount}, {"faces", m.mesh.numFaces()}}},
          {"texels", std::move(texels)},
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
  createOutputFolder(dir);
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

TexelResult texelsFromJson(const nlohmann::json& j, const LoadedMesh& m, const std::string& jsonPath) {
  TexelResult r;
  try {
    if (j.contains("mesh")) {
      const auto& size = j.at("mesh");
      if (size.at("vertices").get<int>() != m.inputVertexCount || size.at("faces").get<int>() != m.mesh.numFaces()) {
        throw InvalidInputError(jsonPath + " was made on a mesh of " + size.dump() + ", not on this one (" +
                                std::to_string(m.inputVertexCount) + " vertices, " + std::to_string(m.mesh.numFaces()) +
                                " faces)");
      }
    }
    std::map<int, std::vector<int>> facesOf;  // input face → mesh faces
    for (std::size_t f = 0; f < m.inputFace.size(); ++f) facesOf[m.inputFace[f]].push_back(static_cast<int>(f));
    for (const auto& t : j.at("texels")) {
      Texel x;
      x.locationPoint = t.at("location_point").get<int>();
      x.centre = meshVertexOf(m, t.at("centre").get<std::int64_t>(), "texel centre");
      for (const auto& f : t.at("faces")) {
        const auto it = facesOf.find(f.get<int>());
        if (it == facesOf.end()) throw InvalidInputError(jsonPath + ": texel face " + f.dump() + " is not in the mesh");
        x.faces.insert(x.faces.end(), it->second.begin(), it->second.end());
      }
      std::sort(x.faces.begin(), x.faces.end());
      const auto& rows = t.at("transform");
      Eigen::Matrix4d M;
      for (int a = 0; a < 4; ++a) {
        for (int b = 0; b < 4; ++b)
          M(a, b) = rows.at(static_cast<std::size_t>(a)).at(static_cast<std::size_t>(b)).get<double>();
      }
      x.transform.s = std::cbrt(M.topLeftCorner<3, 3>().determinant());
      if (!(x.transform.s > 0) || !M.allFinite())
        throw InvalidInputError(jsonPath + ": a texel transform is not a similarity");
      x.transform.R = M.topLeftCorner<3, 3>() / x.transform.s;
      if ((x.transform.R.transpose() * x.transform.R - Eigen::Matrix3d::Identity()).norm() > 1e-6)
        throw InvalidInputError(jsonPath + ": a texel transform is not a similarity");
      x.transform.t = M.topRightCorner<3, 1>();
      x.scaleEstimated = t.value("scale_estimated", true);
      x.aligned = t.value("aligned", true);
      const auto residual = t.find("icp_residual");  // null when the alignment failed (NaN)
      x.icpResidual = residual != t.end() && residual->is_number() ? residual->get<double>() : std::nan("");
      r.texels.push_back(std::move(x));
    }
    r.reference = j.at("reference").get<int>();
    for (const auto& p : j.at("neighbours")) r.neighbours.emplace_back(p.at(0).get<int>(), p.at(1).get<int>());
    r.spacing = j.at("spacing").get<double>();
    r.skippedLocationPoints = j.value("skipped_location_points", 0);
    r.syncResidual = j.value("sync_residual", 0.0);
    r.outlierPairs = j.value("outlier_pairs", 0);
    r.failedPairs = j.value("failed_pairs", 0);
    r.rigidPairs = j.value("rigid_pairs", 0);
    r.relief = j.value("relief", 0.0);
    r.fittedTexels = j.value("fitted_texels", 0);
    r.consistent = j.value("consistent", false);
    r.iterations = j.value("iterations", 0);
    r.converged = j.value("converged", false);
  } catch (const nlohmann::json::exception& e) {
    throw InvalidInputError(jsonPath + ": not a texels.json of nrg texels (" + e.what() + ")");
  }
  if (!(r.spacing > 0)) throw InvalidInputError(jsonPath + ": the spacing is not positive");
  return r;
}

TexelResult readTexelFiles(const std::string& dir, const LoadedMesh& m) {
  const std::filesystem::path d(dir);
  const std::string jsonPath = (d / "texels.json").string(), basePath = (d / "base_texel.ply").string();
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(readFileBytes(jsonPath));
  } catch (const nlohmann::json::exception& e) {
    throw InvalidInputError(jsonPath + ": not a texels.json (" + e.what() + ")");
  }
  TexelResult r = texelsFromJson(j, m, jsonPath);
  const LoadedMesh base = loadMesh(basePath);
  r.baseV = base.mesh.V();
  r.baseF = base.mesh.F();
  return r;
}

}  // namespace nrg
