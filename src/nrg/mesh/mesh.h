// A compact, array-based triangle mesh with halfedge connectivity derived from its faces.
#pragma once

#include <Eigen/Core>

#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <typeindex>
#include <typeinfo>
#include <vector>

namespace nrg {

/// #V×3 vertex positions, one row per vertex (row-major, so rows are contiguous).
using Positions = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;
/// #F×3 vertex ids, one row per triangle, counter-clockwise seen from the outside.
using Faces = Eigen::Matrix<int, Eigen::Dynamic, 3, Eigen::RowMajor>;

/// An oriented, manifold triangle mesh, possibly with boundary and several components.
///
/// Halfedges: the interior halfedge `3f + k` runs from `F(f,k)` to `F(f,(k+1)%3)`, so its face is
/// `h / 3`. Every boundary edge also has a boundary halfedge (ids from `3 #F` up, face -1) whose
/// `next` walks the boundary loop, so `twin` is always valid and one-ring iteration with
/// `next(twin(h))` visits every outgoing halfedge of a vertex, boundary ones included.
///
/// The constructor checks that the faces form an oriented 2-manifold and throws TopologyError
/// otherwise; use buildMesh() (validation.h) to get a full report and automatic orientation.
/// A Mesh is immutable after construction; algorithms take `const Mesh&`.
class Mesh {
 public:
  /// An empty mesh (no vertices, no faces).
  Mesh() = default;

  /// Builds connectivity from positions V (#V×3) and faces F (#F×3, ids in [0, #V)).
  /// Every vertex must be used by a face. Throws InvalidInputError for bad ids or isolated
  /// vertices and TopologyError for non-manifold edges, non-manifold vertices or inconsistent
  /// orientation.
  Mesh(Positions V, Faces F);

  /// Vertex positions, #V×3.
  [[nodiscard]] const Positions& V() const { return V_; }
  /// Triangles, #F×3.
  [[nodiscard]] const Faces& F() const { return F_; }
  /// The position of vertex v.
  [[nodiscard]] Eigen::Vector3d position(int v) const { return V_.row(v).transpose(); }

  [[nodiscard]] int numVertices() const { return static_cast<int>(V_.rows()); }
  [[nodiscard]] int numFaces() const { return static_cast<int>(F_.rows()); }
  [[nodiscard]] int numEdges() const { return static_cast<int>(edgeHalfedge_.size()); }
  /// Interior plus boundary halfedges.
  [[nodiscard]] int numHalfedges() const { return static_cast<int>(twin_.size()); }
  /// Number of interior halfedges, 3 #F.
  [[nodiscard]] int numInteriorHalfedges() const { return 3 * numFaces(); }

  /// The opposite halfedge.
  [[nodiscard]] int twin(int h) const { return twin_[h]; }
  /// The next halfedge around the same face (or the same boundary loop).
  [[nodiscard]] int next(int h) const { return next_[h]; }
  /// The previous halfedge around the same face (or the same boundary loop).
  [[nodiscard]] int prev(int h) const { return prev_[h]; }
  /// The vertex h leaves.
  [[nodiscard]] int tail(int h) const { return tail_[h]; }
  /// The vertex h points to.
  [[nodiscard]] int head(int h) const { return tail_[twin_[h]]; }
  /// The face of h, or -1 for a boundary halfedge.
  [[nodiscard]] int face(int h) const { return h < numInteriorHalfedges() ? h / 3 : -1; }
  /// The undirected edge of h.
  [[nodiscard]] int edge(int h) const { return edge_[h]; }
  /// True when h is a boundary halfedge (it has no face).
  [[nodiscard]] bool isBoundaryHalfedge(int h) const { return h >= numInteriorHalfedges(); }

  /// The first interior halfedge of face f (from F(f,0) to F(f,1)).
  [[nodiscard]] static int faceHalfedge(int f) { return 3 * f; }
  /// One halfedge of edge e; the interior one when e is a boundary edge.
  [[nodiscard]] int edgeHalfedge(int e) const { return edgeHalfedge_[e]; }
  /// An outgoing halfedge of v. For a boundary vertex it is the outgoing boundary halfedge, so a
  /// one-ring walk starts and ends at the boundary.
  [[nodiscard]] int vertexHalfedge(int v) const { return vertexHalfedge_[v]; }

  [[nodiscard]] bool isBoundaryVertex(int v) const { return isBoundaryHalfedge(vertexHalfedge_[v]); }
  [[nodiscard]] bool isBoundaryEdge(int e) const { return isBoundaryHalfedge(twin_[edgeHalfedge_[e]]); }
  /// The two end vertices of edge e.
  [[nodiscard]] std::pair<int, int> edgeVertices(int e) const {
    const int h = edgeHalfedge_[e];
    return {tail(h), head(h)};
  }

  /// Calls fn(h) for each halfedge leaving v, in rotation order (clockwise seen from the outward
  /// normal: face(h) lies between h and the halfedge before it), starting at vertexHalfedge(v).
  template <class Fn>
  void forEachOutgoing(int v, Fn&& fn) const {
    const int start = vertexHalfedge_[v];
    int h = start;
    do {
      fn(h);
      h = next_[twin_[h]];
    } while (h != start);
  }

  /// Number of edges at v.
  [[nodiscard]] int degree(int v) const;
  /// The one-ring neighbours of v, in rotation order starting at head(vertexHalfedge(v)).
  [[nodiscard]] std::vector<int> neighbors(int v) const;
  /// The halfedge from u to w, or -1 when they are not adjacent.
  [[nodiscard]] int findHalfedge(int u, int w) const;
  /// The edge between u and w, or -1 when they are not adjacent.
  [[nodiscard]] int findEdge(int u, int w) const;

  /// Data of type T that another module derives from this mesh alone (such as the geodesic
  /// propagator's edge lengths and unfolded corners): built by `make()` (returning a
  /// std::shared_ptr<const T>) on the first call and kept for the mesh's lifetime, so later
  /// callers share it. Copies of the mesh share these data too. Thread-safe: concurrent first
  /// calls build it once. `make()` runs under the mesh's lock, so it must be serial work that
  /// does not call derived() on this mesh (nor wait for parallel tasks that might).
  template <class T, class Make>
  [[nodiscard]] std::shared_ptr<const T> derived(Make&& make) const {
    if (!derived_) return std::shared_ptr<const T>(make());  // a moved-from mesh keeps nothing
    const std::lock_guard lock(derived_->mutex);
    std::shared_ptr<const void>& slot = derived_->data[std::type_index(typeid(T))];
    if (!slot) slot = std::shared_ptr<const T>(make());
    return std::static_pointer_cast<const T>(slot);
  }

 private:
  Positions V_;
  Faces F_;
  std::vector<int> twin_, next_, prev_, tail_, edge_;
  std::vector<int> edgeHalfedge_, vertexHalfedge_;
  struct Derived {
    std::mutex mutex;
    std::map<std::type_index, std::shared_ptr<const void>> data;
  };
  std::shared_ptr<Derived> derived_ = std::make_shared<Derived>();
};

}  // namespace nrg
