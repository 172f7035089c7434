// The files `nrg texels` writes: texels.json, texels.ply (faces coloured by texel) and
// base_texel.ply.
#pragma once

#include "nrg/mesh/mesh_io.h"
#include "nrg/texel/texel_extraction.h"

#include <nlohmann/json.hpp>
#include <string>

namespace nrg {

/// texels.json: `mesh` {vertices, faces} (the counts of the input file), `texels` [{id, location_point, centre, faces,
/// transform (4×4, row-major rows), scale, icp_residual}], `reference`, `neighbours`, `spacing`, `sync_residual`,
/// `iterations`, `converged`, `base_texel` {vertices, faces}, `timings` and `parameters` (copied in as given). Vertex
/// and face ids are those of the input file as read (`loaded` maps them). The viewer reads `texels[].faces`.
[[nodiscard]] nlohmann::json texelsToJson(const TexelResult& result, const LoadedMesh& loaded,
                                          const nlohmann::json& parameters);

/// Writes texels.json, texels.ply and base_texel.ply into `dir` (created if missing), each
/// atomically. Throws IoError when the folder or a file cannot be written.
void writeTexelFiles(const std::string& dir, const TexelResult& result, const LoadedMesh& loaded,
                     const nlohmann::json& parameters);

/// The texels of a texelsToJson() object (ids mapped to `loaded`'s mesh), without the base texel;
/// `what` names the source in messages. Throws InvalidInputError when it is not one, or was made
/// on another mesh.
[[nodiscard]] TexelResult texelsFromJson(const nlohmann::json& json, const LoadedMesh& loaded, const std::string& what);

/// Reads back what writeTexelFiles() wrote into `dir` (texels.json and base_texel.ply) for the mesh
/// the texels were extracted from: the texels (ids mapped to `loaded`'s mesh), their transforms,
/// reference, neighbours, spacing, the base texel and the diagnostics. Throws IoError when a file
/// cannot be read, InvalidInputError when it is not nrg's or was made on another mesh.
[[nodiscard]] TexelResult readTexelFiles(const std::string& dir, const LoadedMesh& loaded);

}  // namespace nrg
