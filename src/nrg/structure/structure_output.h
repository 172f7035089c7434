// The files `nrg detect` writes: structure.json (keys other tools rely on), structure.ply (faces
// coloured by patch), curves.ply (polylines) and samples.ply (active and inactive samples).
#pragma once

#include "nrg/mesh/mesh_io.h"
#include "nrg/structure/detect_structure.h"

#include <nlohmann/json.hpp>

#include <string>

namespace nrg {

/// DetectOptions::smoothing as written in JSON: "auto" for −1, else the pair count.
[[nodiscard]] nlohmann::json smoothingSetting(int smoothing);

/// The `parameters` object of structure.json for a run of detectStructure() with these options:
/// the input's name, the samples file ("" for HKS samples or samples given otherwise), and the
/// options that shape the result. `nrg detect` and the Python module both write it.
[[nodiscard]] nlohmann::json detectParameters(const DetectOptions& options, const std::string& meshName,
                                              const std::string& samplesFile);

/// structure.json as described in the README: mesh, pattern, location_points, curves, patches,
/// samples, lp, iterations, timings, parameters. Vertex and face ids are those of the input file
/// as read (`loaded` maps them); `parameters` is copied in as given.
[[nodiscard]] nlohmann::json structureToJson(const StructureResult& result, const LoadedMesh& loaded,
                                             const nlohmann::json& parameters);

/// Writes structure.json, structure.ply, curves.ply and samples.ply into `dir` (created if
/// missing), each atomically. Throws IoError when the folder or a file cannot be written.
void writeStructureFiles(const std::string& dir, const StructureResult& result, const LoadedMesh& loaded,
                         const nlohmann::json& parameters);

}  // namespace nrg
