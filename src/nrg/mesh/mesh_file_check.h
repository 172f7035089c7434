// A structural check of mesh file contents, run before the parser. It classifies a broken file
// (empty, truncated, garbage, non-finite coordinates, out-of-range indices) and names the line or
// element, which the parsers themselves cannot say. It also shields the parser from declared
// counts that the file cannot hold.
#pragma once

#include "nrg/mesh/polygon_soup.h"

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace nrg {

/// What is wrong with a file's contents.
enum class FileProblem { Empty, Truncated, Garbage, NonFiniteCoordinate, IndexOutOfRange };

/// The result of checkMeshFile().
struct FileCheck {
  std::optional<FileProblem> problem;  ///< empty when the structure is sound
  std::string message;                 ///< what and where (line or element), when problem is set
  std::int64_t declaredVertices = -1;  ///< vertex count the file declares or holds, -1 if unknown
  std::int64_t declaredFaces = -1;     ///< face count the file declares or holds, -1 if unknown
};

/// Checks the bytes of a mesh file of the given format without building anything.
[[nodiscard]] FileCheck checkMeshFile(std::string_view bytes, MeshFormat format);

/// The OFF text with the "ST" of an STOFF or STNOFF keyword taken out (an STC... keyword and any
/// other text are returned as they are). CGAL 5.5's OFF scanner reads texture coordinates at an
/// offset it sets only in coloured files, so without "C" it indexes with uninitialised values;
/// as OFF or NOFF it reads the same coordinates (and normals) and skips the rest of each vertex
/// line. For text that checkMeshFile() has passed: the first token after comments is the keyword.
[[nodiscard]] std::string withoutOffTextureKeyword(std::string_view bytes);

/// The OBJ text with every whitespace character but '\n' made a space. CGAL 5.5's OBJ reader
/// skips from a face corner's vertex id to the next space, so after "f 1\t2\t3 4" it would read
/// the corners 1 and 4.
[[nodiscard]] std::string withObjSpaces(std::string_view bytes);

/// Stable snake_case code of a problem ("empty_file", "truncated_file", ...).
[[nodiscard]] const char* problemCode(FileProblem problem);

}  // namespace nrg
