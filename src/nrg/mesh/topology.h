// Global topology of a Mesh: connected components, boundary loops, Euler characteristic, genus.
#pragma once

#include "nrg/mesh/mesh.h"

#include <memory>
#include <vector>

namespace nrg {

/// A closed loop of boundary halfedges. vertices[i] is the tail of halfedges[i].
struct BoundaryLoop {
  std::vector<int> halfedges;  ///< boundary halfedges in loop order
  std::vector<int> vertices;   ///< vertices in loop order (same length as halfedges)
  int component = -1;          ///< the connected component the loop belongs to
};

/// The connected components of a mesh (connected through edges).
struct Components {
  int count = 0;
  std::vector<int> vertexComponent;  ///< #V labels in [0, count)
  std::vector<int> faceComponent;    ///< #F labels in [0, count)
};

/// Topological summary of one connected component.
struct ComponentTopology {
  int vertices = 0, edges = 0, faces = 0;
  int boundaryLoops = 0;
  int eulerCharacteristic = 0;  ///< V - E + F
  int genus = 0;                ///< (2 - χ - b) / 2, for an orientable surface
};

/// Topological summary of a mesh.
struct Topology {
  Components components;
  std::vector<BoundaryLoop> boundaryLoops;
  std::vector<ComponentTopology> perComponent;
  int eulerCharacteristic = 0;  ///< V - E + F of the whole mesh
  int genus = 0;                ///< sum of the components' genera
};

/// Labels connected components; labels follow the smallest vertex id in each component.
[[nodiscard]] Components computeComponents(const Mesh& mesh);

/// All boundary loops, each starting at its smallest vertex id, ordered by that id.
[[nodiscard]] std::vector<BoundaryLoop> computeBoundaryLoops(const Mesh& mesh);

/// A set of a mesh's faces as a mesh of its own, with compact vertex ids.
struct Submesh {
  Positions V;              ///< the used vertices, in increasing order of their mesh ids
  Faces F;                  ///< the faces, in the order given, on the compact ids
  std::vector<int> vertex;  ///< submesh vertex → mesh vertex (increasing)
  /// The submesh vertex of mesh vertex v, or −1 when no face of the set uses it.
  [[nodiscard]] int local(int v) const;
};

/// The faces `faces` (mesh face ids) of `mesh` as a Submesh. Throws InvalidInputError for a face
/// id out of range.
[[nodiscard]] Submesh submeshOfFaces(const Mesh& mesh, const std::vector<int>& faces);

/// Components, boundary loops, Euler characteristic and genus, per component and in total.
[[nodiscard]] Topology computeTopology(const Mesh& mesh);
/// computeTopology(mesh), computed once per mesh and kept with it (Mesh::derived).
[[nodiscard]] std::shared_ptr<const Topology> cachedTopology(const Mesh& mesh);

}  // namespace nrg
