// Vertex list files (samples files): one 0-based vertex id of a mesh file per line.
#pragma once

#include "nrg/mesh/mesh_io.h"

#include <string>
#include <vector>

namespace nrg {

/// Parses a vertex list: one 0-based vertex id of the mesh file as read per line; blank lines and
/// '#' comments (whole-line or trailing) are skipped. Returns the ids of the corresponding vertices
/// of `mesh.mesh`, in file order. Throws InvalidInputError, naming `source` and the line, for a
/// token that is not an integer, an id outside the file's vertices, an isolated vertex (dropped
/// when the mesh was built), an id listed twice, or a list without ids.
[[nodiscard]] std::vector<int> parseVertexList(const std::string& text, const LoadedMesh& mesh,
                                               const std::string& source = "vertex list");

/// Reads and parses a vertex list file (IoError when it cannot be read).
[[nodiscard]] std::vector<int> readVertexList(const std::string& path, const LoadedMesh& mesh);

}  // namespace nrg
