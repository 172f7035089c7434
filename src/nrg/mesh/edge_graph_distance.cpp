// Multi-source Dijkstra (E. W. Dijkstra, "A note on two problems in connexion with graphs",
// Numerische Mathematik 1, 1959) over a mesh's edge graph.
#include "nrg/mesh/edge_graph_distance.h"

#include "nrg/core/errors.h"

#include <functional>
#include <limits>
#include <queue>
#include <string>
#include <utility>

namespace nrg {

std::vector<double> edgeGraphDistances(const Mesh& mesh, const std::vector<char>& from,
                                       const std::vector<char>& within) {
  const auto n = static_cast<std::size_t>(mesh.numVertices());
  if (from.size() != n || (!within.empty() && within.size() != n)) {
    throw InvalidInputError("edge-graph distances: need one flag per vertex (" + std::to_string(n) + "), got " +
                            std::to_string(from.size()) + " sources and " + std::to_string(within.size()) +
                            " walk flags");
  }
  std::vector<double> d(n, std::numeric_limits<double>::infinity());
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> queue;
  for (std::size_t v = 0; v < n; ++v) {
    if (!from[v]) continue;
    d[v] = 0;
    queue.emplace(0.0, static_cast<int>(v));
  }
  while (!queue.empty()) {
    const double dv = queue.top().first;  // not a structured binding: lambdas capture it in C++20 only
    const int v = queue.top().second;
    queue.pop();
    if (dv > d[static_cast<std::size_t>(v)]) continue;
    mesh.forEachOutgoing(v, [&](int h) {
      const int w = mesh.head(h);
      const auto wi = static_cast<std::size_t>(w);
      if (!within.empty() && !within[wi]) return;
      const double dw = dv + (mesh.position(w) - mesh.position(v)).norm();
      if (dw < d[wi]) {
        d[wi] = dw;
        queue.emplace(dw, w);
      }
    });
  }
  return d;
}

}  // namespace nrg
