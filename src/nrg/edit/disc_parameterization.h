// Mean value coordinates parameterization of a disc onto the unit circle (Floater 2003), through
// CGAL's Surface_mesh_parameterization.
#pragma once

#include "nrg/mesh/mesh.h"

#include <Eigen/Core>

namespace nrg {

/// #V × 2 parameter positions.
using ParameterPositions = Eigen::Matrix<double, Eigen::Dynamic, 2, Eigen::RowMajor>;

/// The mean value coordinates map (Floater, "Mean value coordinates", CAGD 2003) of a triangle
/// mesh with the topology of a disc (one boundary loop, Euler characteristic 1) onto the unit disc:
/// the boundary goes to the unit circle by arc length, the interior by mean value weights. Throws
/// TopologyError when the mesh is not a disc and SolverError when CGAL's solver fails.
[[nodiscard]] ParameterPositions parameterizeDisc(const Positions& V, const Faces& F);

}  // namespace nrg
