// The raw result of reading a mesh file: points and polygons, before any validation.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace nrg {

/// Points and polygons as a file holds them. Polygon corners index `points` (0-based) and may be
/// out of range, repeated or fewer than three: buildMesh() (validation.h) checks all of that.
struct PolygonSoup {
  std::vector<std::array<double, 3>> points;
  std::vector<std::vector<std::int64_t>> polygons;
};

/// The mesh file formats nrg reads (all four) and writes (OBJ, PLY, OFF).
enum class MeshFormat { Obj, Ply, Off, Stl };

/// Lower-case name of a format ("obj", "ply", "off", "stl").
[[nodiscard]] const char* formatName(MeshFormat format);

}  // namespace nrg
