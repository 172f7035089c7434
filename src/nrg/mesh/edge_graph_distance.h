// Shortest distances along the edges of a mesh (Dijkstra 1959) from a set of vertices.
#pragma once

#include "nrg/mesh/mesh.h"

#include <vector>

namespace nrg {

/// Distances along mesh edges (mesh units, summed Euclidean edge lengths) from every vertex with
/// `from[v]` set, which is 0 there; infinity where no walk reaches. They bound the geodesic
/// distances from above. With a non-empty `within` (one flag per vertex), walks enter only the
/// vertices with `within[w]` set (the sources need not be in it). Throws InvalidInputError when
/// `from`, or a non-empty `within`, does not hold one flag per vertex.
[[nodiscard]] std::vector<double> edgeGraphDistances(const Mesh& mesh, const std::vector<char>& from,
                                                     const std::vector<char>& within = {});

}  // namespace nrg
