// Self-intersections through CGAL 5.5's Polygon_mesh_processing::self_intersections (box
// intersection filtering, exact predicates).
#include "nrg/mesh/self_intersection.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Surface_mesh.h>

#include <iterator>
#include <utility>
#include <vector>

namespace nrg {

std::int64_t countSelfIntersections(const Positions& V, const Faces& F) {
  using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
  using SurfaceMesh = CGAL::Surface_mesh<Kernel::Point_3>;
  using FaceIndex = SurfaceMesh::Face_index;
  SurfaceMesh sm;
  std::vector<SurfaceMesh::Vertex_index> vid(static_cast<std::size_t>(V.rows()));
  for (Eigen::Index v = 0; v < V.rows(); ++v)
    vid[static_cast<std::size_t>(v)] = sm.add_vertex({V(v, 0), V(v, 1), V(v, 2)});
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    sm.add_face(vid[static_cast<std::size_t>(F(f, 0))], vid[static_cast<std::size_t>(F(f, 1))],
                vid[static_cast<std::size_t>(F(f, 2))]);
  }
  std::vector<std::pair<FaceIndex, FaceIndex>> pairs;
  CGAL::Polygon_mesh_processing::self_intersections(sm, std::back_inserter(pairs));
  return static_cast<std::int64_t>(pairs.size());
}

}  // namespace nrg
