// A dense map between two surfaces from matched geodesic triangles: each triangle's faces are
// mapped onto one reference triangle by mean value coordinates (Floater 2003) with the corners on
// its corners and the three curves on its sides by arc length, and a point of a source triangle goes
// to the point of the matched target triangle with the same reference coordinates.
#pragma once

#include "nrg/geodesic/surface_point.h"
#include "nrg/mesh/mesh.h"

#include <Eigen/Core>

#include <array>
#include <vector>

namespace nrg {

/// A disc of a mesh's faces bounded by a closed loop of mesh vertices with three corners.
struct TrianglePatchBoundary {
  std::vector<int> faces;      ///< the inside faces
  std::vector<int> loop;       ///< boundary vertices in order (inside on the left), no repeat of the first
  std::array<int, 3> corners;  ///< positions in `loop` of the three corners, increasing
};

/// A patch mapped onto the reference triangle (0, 0), (1, 0), (1/2, √3/2).
struct TriangleParameterization {
  std::vector<int> vertices;  ///< mesh vertex ids of the patch's faces, increasing
  Eigen::MatrixX2d uv;        ///< reference coordinates, one row per entry of `vertices`
  std::vector<int> faces;     ///< mesh face ids
};

/// Maps a patch onto the reference triangle: the loop's three sides go to the triangle's sides by
/// arc length, interior vertices by mean value coordinates (bijective for this convex boundary).
/// Throws InvalidInputError for a loop shorter than 3 or corners not in increasing order.
[[nodiscard]] TriangleParameterization parameterizeTrianglePatch(const Mesh& mesh, const TrianglePatchBoundary& patch);

/// A source point's image on the target.
struct MappedPoint {
  bool covered = false;   ///< the point lies in a matched triangle
  bool extended = false;  ///< not covered, but given an image by extendMap()
  SurfacePoint point;     ///< its image: a face point, or a vertex (extendMap() without MapExtensionOptions::subVertex)
  int vertex = -1;        ///< the target vertex nearest to the image (largest barycentric), or −1
};

/// For every vertex of the source patch, its image in the target patch with the same reference
/// coordinates (the target face containing them, or the nearest one for points on the border).
/// Source vertices are in `source.vertices` order.
[[nodiscard]] std::vector<MappedPoint> mapThroughReference(const TriangleParameterization& source, const Mesh& target,
                                                           const TriangleParameterization& targetPatch);

}  // namespace nrg
