// Components, boundary loops and the Euler–Poincaré formula χ = 2 - 2g - b per component.
#include "nrg/mesh/topology.h"

#include "nrg/core/errors.h"

#include <algorithm>
#include <string>

namespace nrg {

Components computeComponents(const Mesh& mesh) {
  Components c;
  const int nv = mesh.numVertices();
  c.vertexComponent.assign(nv, -1);
  std::vector<int> stack;
  for (int seed = 0; seed < nv; ++seed) {
    if (c.vertexComponent[seed] != -1) continue;
    const int label = c.count++;
    c.vertexComponent[seed] = label;
    stack.push_back(seed);
    while (!stack.empty()) {
      const int v = stack.back();
      stack.pop_back();
      mesh.forEachOutgoing(v, [&](int h) {
        const int w = mesh.head(h);
        if (c.vertexComponent[w] == -1) {
          c.vertexComponent[w] = label;
          stack.push_back(w);
        }
      });
    }
  }
  c.faceComponent.resize(mesh.numFaces());
  for (int f = 0; f < mesh.numFaces(); ++f) c.faceComponent[f] = c.vertexComponent[mesh.F()(f, 0)];
  return c;
}

std::vector<BoundaryLoop> computeBoundaryLoops(const Mesh& mesh) {
  std::vector<BoundaryLoop> loops;
  std::vector<char> seen(mesh.numHalfedges(), 0);
  // Visit boundary vertices in id order so each loop starts at its smallest vertex.
  for (int v = 0; v < mesh.numVertices(); ++v) {
    const int start = mesh.vertexHalfedge(v);
    if (!mesh.isBoundaryHalfedge(start) || seen[start]) continue;
    BoundaryLoop loop;
    int h = start;
    do {
      seen[h] = 1;
      loop.halfedges.push_back(h);
      loop.vertices.push_back(mesh.tail(h));
      h = mesh.next(h);
    } while (h != start);
    loops.push_back(std::move(loop));
  }
  return loops;
}

Topology computeTopology(const Mesh& mesh) {
  Topology t;
  t.components = computeComponents(mesh);
  t.boundaryLoops = computeBoundaryLoops(mesh);
  t.perComponent.resize(t.components.count);
  for (int v = 0; v < mesh.numVertices(); ++v) ++t.perComponent[t.components.vertexComponent[v]].vertices;
  for (int f = 0; f < mesh.numFaces(); ++f) ++t.perComponent[t.components.faceComponent[f]].faces;
  for (int e = 0; e < mesh.numEdges(); ++e) {
    ++t.perComponent[t.components.vertexComponent[mesh.edgeVertices(e).first]].edges;
  }
  for (auto& loop : t.boundaryLoops) {
    loop.component = t.components.vertexComponent[loop.vertices.front()];
    ++t.perComponent[loop.component].boundaryLoops;
  }
  for (auto& c : t.perComponent) {
    c.eulerCharacteristic = c.vertices - c.edges + c.faces;
    c.genus = (2 - c.eulerCharacteristic - c.boundaryLoops) / 2;
    t.genus += c.genus;
  }
  t.eulerCharacteristic = mesh.numVertices() - mesh.numEdges() + mesh.numFaces();
  return t;
}

int Submesh::local(int v) const {
  const auto it = std::lower_bound(vertex.begin(), vertex.end(), v);
  return it != vertex.end() && *it == v ? static_cast<int>(it - vertex.begin()) : -1;
}

Submesh submeshOfFaces(const Mesh& mesh, const std::vector<int>& faces) {
  Submesh s;
  for (const int f : faces) {
    if (f < 0 || f >= mesh.numFaces()) {
      throw InvalidInputError("submesh: face " + std::to_string(f) + " is not in the mesh of " +
                              std::to_string(mesh.numFaces()) + " faces");
    }
    for (int k = 0; k < 3; ++k) s.vertex.push_back(mesh.F()(f, k));
  }
  std::sort(s.vertex.begin(), s.vertex.end());
  s.vertex.erase(std::unique(s.vertex.begin(), s.vertex.end()), s.vertex.end());
  s.V.resize(static_cast<Eigen::Index>(s.vertex.size()), 3);
  for (std::size_t i = 0; i < s.vertex.size(); ++i) s.V.row(static_cast<Eigen::Index>(i)) = mesh.V().row(s.vertex[i]);
  s.F.resize(static_cast<Eigen::Index>(faces.size()), 3);
  for (std::size_t i = 0; i < faces.size(); ++i) {
    for (int k = 0; k < 3; ++k) s.F(static_cast<Eigen::Index>(i), k) = s.local(mesh.F()(faces[i], k));
  }
  return s;
}

std::shared_ptr<const Topology> cachedTopology(const Mesh& mesh) {
  return mesh.derived<Topology>([&] { return std::make_shared<const Topology>(computeTopology(mesh)); });
}

}  // namespace nrg
