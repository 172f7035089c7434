// CGAL's exact geodesics (Surface_mesh_shortest_path), the oracle of the geodesic tests and
// benchmarks. A test-only dependency: CGAL stays inside the .cpp.
#pragma once

#include "nrg/mesh/mesh.h"

#include <Eigen/Core>

namespace nrg::test {

/// Exact geodesic distance from vertex `source` to every vertex, by CGAL 5.5, propagated over
/// the whole mesh. Unreachable vertices (other components) get +inf.
Eigen::VectorXd cgalGeodesicDistances(const Mesh& mesh, int source);

}  // namespace nrg::test
