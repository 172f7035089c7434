// The CGAL oracle: Xin & Wang's algorithm as implemented in CGAL's Surface_mesh_shortest_path.
#include "cgal_geodesic_oracle.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/Surface_mesh_shortest_path.h>

#include <limits>

namespace nrg::test {

Eigen::VectorXd cgalGeodesicDistances(const Mesh& mesh, int source) {
  using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
  using SurfaceMesh = CGAL::Surface_mesh<Kernel::Point_3>;
  using Traits = CGAL::Surface_mesh_shortest_path_traits<Kernel, SurfaceMesh>;
  using ShortestPath = CGAL::Surface_mesh_shortest_path<Traits>;
  SurfaceMesh sm;
  std::vector<SurfaceMesh::Vertex_index> vs;
  vs.reserve(static_cast<std::size_t>(mesh.numVertices()));
  for (int v = 0; v < mesh.numVertices(); ++v)
    vs.push_back(sm.add_vertex({mesh.V()(v, 0), mesh.V()(v, 1), mesh.V()(v, 2)}));
  for (int f = 0; f < mesh.numFaces(); ++f) {
    sm.add_face(vs[static_cast<std::size_t>(mesh.F()(f, 0))], vs[static_cast<std::size_t>(mesh.F()(f, 1))],
                vs[static_cast<std::size_t>(mesh.F()(f, 2))]);
  }
  ShortestPath sp(sm);
  sp.add_source_point(vs[static_cast<std::size_t>(source)]);
  sp.build_sequence_tree();
  Eigen::VectorXd d(mesh.numVertices());
  for (int v = 0; v < mesh.numVertices(); ++v) {
    const auto r = sp.shortest_distance_to_source_points(vs[static_cast<std::size_t>(v)]);
    d[v] = r.first < 0 ? std::numeric_limits<double>::infinity() : r.first;
  }
  return d;
}

}  // namespace nrg::test
