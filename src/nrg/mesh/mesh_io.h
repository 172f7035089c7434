// Reading (OBJ, PLY, OFF, STL through CGAL's polygon-soup readers) and writing (OBJ, PLY, OFF) of
// triangle meshes, with validation and atomic output.
#pragma once

#include "nrg/mesh/mesh.h"
#include "nrg/mesh/polygon_soup.h"
#include "nrg/mesh/validation.h"

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace nrg {

/// The format implied by a file name's extension (case-insensitive). Throws InvalidInputError
/// for an unknown extension.
[[nodiscard]] MeshFormat formatFromPath(const std::string& path);

/// Parses mesh file contents into a polygon soup. `source` names the input in messages.
/// Throws InvalidInputError for an empty, truncated or garbage file, non-finite coordinates or
/// out-of-range ids, with the line or element concerned.
[[nodiscard]] PolygonSoup parsePolygonSoup(std::string_view bytes, MeshFormat format, const std::string& source);

/// Reads a mesh file into a polygon soup (format from the extension). Throws IoError when the
/// file cannot be read, and InvalidInputError as parsePolygonSoup().
[[nodiscard]] PolygonSoup readPolygonSoup(const std::string& path);

/// A validated mesh read from a file, with its report and the maps to the file's own ids.
struct LoadedMesh {
  Mesh mesh;
  ValidationReport report;
  std::vector<int> inputVertex;  ///< mesh vertex → vertex id in the file
  std::vector<int> inputFace;    ///< mesh face → face (polygon) id in the file
  int inputVertexCount = 0;      ///< vertices in the file, isolated ones included
};

/// Reads and validates a mesh file. Throws IoError, InvalidInputError or TopologyError (with every
/// error finding in the message) when the file cannot give a valid mesh.
[[nodiscard]] LoadedMesh loadMesh(const std::string& path, const MeshBuildOptions& options = {});

/// A LoadedMesh for a mesh made in code: identity id maps, an empty report naming `source`.
[[nodiscard]] LoadedMesh loadedFromMesh(Mesh mesh, const std::string& source);

/// The mesh vertex of the file's vertex `inputId`. Throws InvalidInputError, naming `what` (e.g.
/// "source vertex"), when the id is outside the file or names an isolated vertex (dropped when the
/// mesh was built).
[[nodiscard]] int meshVertexOf(const LoadedMesh& mesh, std::int64_t inputId, const std::string& what);

/// The file's face (polygon) ids of the given mesh faces, sorted and without repeats (a polygon
/// triangulated on reading covers several mesh faces).
[[nodiscard]] std::vector<int> inputFaceIds(const LoadedMesh& mesh, const std::vector<int>& faces);

/// An RGB colour, 0–255 per channel.
using Rgb = std::array<std::uint8_t, 3>;

/// A distinct colour for label i ≥ 0 (golden-ratio steps of hue, for patches, texels and the like).
[[nodiscard]] Rgb labelColour(int i);

/// Options of writeMesh().
struct MeshWriteOptions {
  std::vector<Rgb> vertexColors;  ///< empty, or one per vertex (PLY only)
  std::vector<Rgb> faceColors;    ///< empty, or one per face (PLY only)
  /// Empty, or one integer per face, written as the int face property faceLabelName (PLY only).
  std::vector<int> faceLabels;
  std::string faceLabelName = "label";  ///< PLY property name of faceLabels
  bool binary = true;                   ///< PLY: binary little-endian (true) or ASCII
};

/// Writes positions and triangles in the format of the path's extension (obj, ply, off),
/// atomically, with 17 significant digits so that doubles round-trip exactly. Throws IoError, or
/// InvalidInputError for an unsupported extension or colour arrays of the wrong size.
void writeMesh(const std::string& path, const Positions& V, const Faces& F, const MeshWriteOptions& options = {});

/// Writes a Mesh; see the overload above.
void writeMesh(const std::string& path, const Mesh& mesh, const MeshWriteOptions& options = {});

}  // namespace nrg
