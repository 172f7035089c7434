// The files `nrg correspond` writes: correspondence.json (hyper-vertices, hyper-patches, LP
// statistics per round, timings), map.txt (one target vertex per source vertex, or -1; other tools
// rely on its format), map_extended.txt (the same with the extension outside the structure) and
// source.ply / target.ply, whose matched triangles share a colour.
#pragma once

#include "nrg/correspond/shape_correspondence.h"
#include "nrg/mesh/mesh_io.h"

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace nrg {

/// The `parameters` object of correspondence.json: the inputs' names and the options that shape
/// the result.
[[nodiscard]] nlohmann::json correspondenceParameters(const CorrespondenceOptions& options,
                                                      const std::string& sourceName, const std::string& targetName);

/// The map in the files' vertex ids: for every vertex of the source file, the target file's
/// vertex nearest to its image, or −1 when it lies outside the extracted structure (or is a vertex
/// no face uses). With `extended`, vertices outside the structure that extendMap() placed give
/// their target vertex too. Size: source.inputVertexCount.
[[nodiscard]] std::vector<int> inputVertexMap(const CorrespondenceResult& result, const LoadedMesh& source,
                                              const LoadedMesh& target, bool extended = false);

/// correspondence.json: source and target (vertex and face counts), hyper_vertices ([source,
/// target] pairs), hyper_patches (source and target corners, score), coverage, mapped (count of
/// source vertices in the structure), mapped_extended (those with an image from the structure or
/// the extension), extension (its landmarks, extended, unreached and rejected counts, seconds),
/// spacing, rounds (samples, hyper-element counts, coverage, LP
/// status, integrality, size, objective, seconds), timings and parameters. Vertex ids are the
/// files'.
[[nodiscard]] nlohmann::json correspondenceToJson(const CorrespondenceResult& result, const LoadedMesh& source,
                                                  const LoadedMesh& target, const nlohmann::json& parameters);

/// Writes correspondence.json, map.txt, map_extended.txt, source.ply and target.ply into `dir`
/// (created if missing),
/// each atomically. Throws IoError when the folder or a file cannot be written.
void writeCorrespondenceFiles(const std::string& dir, const CorrespondenceResult& result, const LoadedMesh& source,
                              const LoadedMesh& target, const nlohmann::json& parameters);

}  // namespace nrg
