#include "nrg/mesh/vertex_list_file.h"

#include "nrg/core/atomic_file.h"
#include "nrg/core/errors.h"

#include <charconv>
#include <sstream>

namespace nrg {

std::vector<int> parseVertexList(const std::string& text, const LoadedMesh& mesh, const std::string& source) {
  std::vector<int> meshVertexOf(static_cast<std::size_t>(mesh.inputVertexCount), -1);
  for (std::size_t v = 0; v < mesh.inputVertex.size(); ++v) {
    meshVertexOf[static_cast<std::size_t>(mesh.inputVertex[v])] = static_cast<int>(v);
  }
  std::vector<char> seen(meshVertexOf.size(), 0);
  std::vector<int> out;
  std::istringstream in(text);
  std::string line;
  int lineNo = 0;
  while (std::getline(in, line)) {
    ++lineNo;
    if (const auto hash = line.find('#'); hash != std::string::npos) line.erase(hash);
    std::istringstream tokens(line);
    std::string token;
    while (tokens >> token) {
      const std::string where = source + " line " + std::to_string(lineNo) + ": ";
      long long id = 0;
      const auto [end, ec] = std::from_chars(token.data(), token.data() + token.size(), id);
      if (ec != std::errc() || end != token.data() + token.size()) {
        throw InvalidInputError(where + "'" + token + "' is not a vertex id (a 0-based integer)");
      }
      if (id < 0 || id >= mesh.inputVertexCount) {
        throw InvalidInputError(where + "vertex " + token + " is not in the mesh (ids 0 to " +
                                std::to_string(mesh.inputVertexCount - 1) + ")");
      }
      const int v = meshVertexOf[static_cast<std::size_t>(id)];
      if (v < 0) throw InvalidInputError(where + "vertex " + token + " is used by no face (it was dropped)");
      if (seen[static_cast<std::size_t>(id)]) throw InvalidInputError(where + "vertex " + token + " is listed twice");
      seen[static_cast<std::size_t>(id)] = 1;
      out.push_back(v);
    }
  }
  if (out.empty()) throw InvalidInputError(source + ": no vertex ids");
  return out;
}

std::vector<int> readVertexList(const std::string& path, const LoadedMesh& mesh) {
  return parseVertexList(readFileBytes(path), mesh, path);
}

}  // namespace nrg
