// Output checks of the editing operations (Sec. 5): validation and self-intersections.
#include "nrg/edit/edit_check.h"

#include "nrg/mesh/polygon_soup.h"
#include "nrg/mesh/self_intersection.h"

namespace nrg {

EditCheck checkEditedSurface(const Mesh& input, const Positions& V, const std::string& name) {
  return checkEditedSurface(input, V, input.F(), name);
}

EditCheck checkEditedSurface(const Mesh& input, const Positions& V, const Faces& F, const std::string& name) {
  EditCheck c;
  PolygonSoup soup;
  soup.points.reserve(static_cast<std::size_t>(V.rows()));
  for (Eigen::Index v = 0; v < V.rows(); ++v) soup.points.push_back({V(v, 0), V(v, 1), V(v, 2)});
  for (Eigen::Index f = 0; f < F.rows(); ++f) soup.polygons.push_back({F(f, 0), F(f, 1), F(f, 2)});
  MeshBuildOptions o;
  o.orient = false;
  c.report = buildMesh(soup, name, o).report;
  c.inputIntersections = countSelfIntersections(input.V(), input.F());
  if (c.report.ok()) c.outputIntersections = countSelfIntersections(V, F);
  if (!c.report.ok()) {
    c.message = c.report.errorMessage();
  } else if (c.outputIntersections > c.inputIntersections) {
    c.message = name + ": the edit makes the surface intersect itself (" + std::to_string(c.outputIntersections) +
                " intersecting face pairs, the input had " + std::to_string(c.inputIntersections) +
                "); try a smaller change of the element";
  }
  c.ok = c.message.empty();
  return c;
}

}  // namespace nrg
