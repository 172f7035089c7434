// Mean value coordinates disc parameterization (Floater 2003) by CGAL 5.5's
// Surface_mesh_parameterization, with an arc-length circular border.
#include "nrg/edit/disc_parameterization.h"

#include "nrg/core/errors.h"
#include "nrg/mesh/topology.h"

#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/Simple_cartesian.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/Surface_mesh_parameterization/Circular_border_parameterizer_3.h>
#include <CGAL/Surface_mesh_parameterization/Error_code.h>
#include <CGAL/Surface_mesh_parameterization/Mean_value_coordinates_parameterizer_3.h>
#include <CGAL/Surface_mesh_parameterization/parameterize.h>

#include <string>
#include <vector>

namespace nrg {

ParameterPositions parameterizeDisc(const Positions& V, const Faces& F) {
  using Kernel = CGAL::Simple_cartesian<double>;
  using SurfaceMesh = CGAL::Surface_mesh<Kernel::Point_3>;
  using VertexIndex = SurfaceMesh::Vertex_index;
  namespace SMP = CGAL::Surface_mesh_parameterization;

  const Mesh m(V, F);  // throws TopologyError for a non-manifold mesh
  const Topology t = computeTopology(m);
  const auto loops = t.boundaryLoops.size();
  if (loops != 1 || t.eulerCharacteristic != 1) {
    throw TopologyError("disc parameterization: the mesh has " + std::to_string(loops) +
                        " boundary loops and Euler characteristic " + std::to_string(t.eulerCharacteristic) +
                        "; a disc has 1 and 1");
  }
  SurfaceMesh sm;
  std::vector<VertexIndex> vid(static_cast<std::size_t>(V.rows()));
  for (Eigen::Index v = 0; v < V.rows(); ++v)
    vid[static_cast<std::size_t>(v)] = sm.add_vertex({V(v, 0), V(v, 1), V(v, 2)});
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    sm.add_face(vid[static_cast<std::size_t>(F(f, 0))], vid[static_cast<std::size_t>(F(f, 1))],
                vid[static_cast<std::size_t>(F(f, 2))]);
  }
  auto uv = sm.add_property_map<VertexIndex, Kernel::Point_2>("v:uv").first;
  const auto border = CGAL::Polygon_mesh_processing::longest_border(sm).first;
  using Border = SMP::Circular_border_arc_length_parameterizer_3<SurfaceMesh>;
  using Parameterizer = SMP::Mean_value_coordinates_parameterizer_3<SurfaceMesh, Border>;
  const SMP::Error_code err = SMP::parameterize(sm, Parameterizer(), border, uv);
  if (err != SMP::OK) {
    throw SolverError(std::string("disc parameterization: CGAL's mean value coordinates failed: ") +
                      SMP::get_error_message(err));
  }
  ParameterPositions out(V.rows(), 2);
  for (Eigen::Index v = 0; v < V.rows(); ++v) {
    const Kernel::Point_2 p = uv[vid[static_cast<std::size_t>(v)]];
    out(v, 0) = 2 * p.x() - 1;  // CGAL's circle is centred at (½, ½) with radius ½
    out(v, 1) = 2 * p.y() - 1;
  }
  return out;
}

}  // namespace nrg
