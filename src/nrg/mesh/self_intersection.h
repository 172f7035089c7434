// Self-intersection test of a triangle mesh, by CGAL's Polygon Mesh Processing.
#pragma once

#include "nrg/mesh/mesh.h"

#include <cstdint>

namespace nrg {

/// The number of pairs of faces that intersect other than in a shared vertex or edge (CGAL's
/// Polygon_mesh_processing::self_intersections, exact predicates). 0 for a mesh without
/// self-intersections.
[[nodiscard]] std::int64_t countSelfIntersections(const Positions& V, const Faces& F);

}  // namespace nrg
