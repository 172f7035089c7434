// Halfedge connectivity from a face list (the array layout of geometry-central and PMP, with
// implicit interior halfedges 3f+k and explicit boundary halfedges).
#include "nrg/mesh/mesh.h"

#include "nrg/core/errors.h"

#include <algorithm>
#include <string>
#include <tuple>

namespace nrg {

namespace {

std::string faceString(const Faces& F, int f) {
  return "face " + std::to_string(f) + " (vertices " + std::to_string(F(f, 0)) + ", " + std::to_string(F(f, 1)) + ", " +
         std::to_string(F(f, 2)) + ")";
}

}  // namespace

Mesh::Mesh(Positions V, Faces F) : V_(std::move(V)), F_(std::move(F)) {
  const int nv = numVertices();
  const int nf = numFaces();
  const int ni = 3 * nf;

  for (int f = 0; f < nf; ++f) {
    for (int k = 0; k < 3; ++k) {
      if (F_(f, k) < 0 || F_(f, k) >= nv) {
        throw InvalidInputError(faceString(F_, f) + " refers to vertex " + std::to_string(F_(f, k)) + ", outside [0, " +
                                std::to_string(nv) + ")");
      }
    }
    if (F_(f, 0) == F_(f, 1) || F_(f, 1) == F_(f, 2) || F_(f, 2) == F_(f, 0)) {
      throw InvalidInputError(faceString(F_, f) + " repeats a vertex; remove degenerate faces");
    }
  }

  twin_.assign(ni, -1);
  next_.resize(ni);
  prev_.resize(ni);
  tail_.resize(ni);
  edge_.assign(ni, -1);
  for (int f = 0; f < nf; ++f) {
    for (int k = 0; k < 3; ++k) {
      const int h = 3 * f + k;
      tail_[h] = F_(f, k);
      next_[h] = 3 * f + (k + 1) % 3;
      prev_[h] = 3 * f + (k + 2) % 3;
    }
  }

  // Group the interior halfedges by undirected edge.
  struct Key {
    int lo, hi, h;
  };
  std::vector<Key> keys(ni);
  for (int h = 0; h < ni; ++h) {
    const int a = tail_[h];
    const int b = F_(h / 3, (h % 3 + 1) % 3);
    keys[h] = {std::min(a, b), std::max(a, b), h};
  }
  std::sort(keys.begin(), keys.end(),
            [](const Key& x, const Key& y) { return std::tie(x.lo, x.hi, x.h) < std::tie(y.lo, y.hi, y.h); });

  std::vector<int> boundaryInterior;  // interior halfedges without a twin, in edge order
  for (std::size_t i = 0; i < keys.size();) {
    std::size_t j = i;
    while (j < keys.size() && keys[j].lo == keys[i].lo && keys[j].hi == keys[i].hi) ++j;
    const int e = static_cast<int>(edgeHalfedge_.size());
    const std::string edgeName = "edge (" + std::to_string(keys[i].lo) + ", " + std::to_string(keys[i].hi) + ")";
    if (j - i > 2) {
      throw TopologyError(edgeName + " is shared by " + std::to_string(j - i) + " faces (non-manifold edge)");
    }
    const int h0 = keys[i].h;
    edge_[h0] = e;
    edgeHalfedge_.push_back(h0);
    if (j - i == 2) {
      const int h1 = keys[i + 1].h;
      if (tail_[h0] == tail_[h1]) {
        throw TopologyError(edgeName + " is traversed in the same direction by faces " + std::to_string(h0 / 3) +
                            " and " + std::to_string(h1 / 3) + " (inconsistent orientation)");
      }
      twin_[h0] = h1;
      twin_[h1] = h0;
      edge_[h1] = e;
    } else {
      boundaryInterior.push_back(h0);
    }
    i = j;
  }

  // Boundary halfedges: one per boundary edge, pointing the other way.
  const int nb = static_cast<int>(boundaryInterior.size());
  twin_.resize(ni + nb);
  next_.resize(ni + nb);
  prev_.resize(ni + nb);
  tail_.resize(ni + nb);
  edge_.resize(ni + nb);
  std::vector<int> outBoundary(nv, -1);
  for (int i = 0; i < nb; ++i) {
    const int h = boundaryInterior[i];
    const int b = ni + i;
    twin_[h] = b;
    twin_[b] = h;
    edge_[b] = edge_[h];
    tail_[b] = F_(h / 3, (h % 3 + 1) % 3);
    if (outBoundary[tail_[b]] != -1) {
      throw TopologyError("vertex " + std::to_string(tail_[b]) + " joins two boundary fans (non-manifold vertex)");
    }
    outBoundary[tail_[b]] = b;
  }
  for (int i = 0; i < nb; ++i) {
    const int b = ni + i;
    const int n = outBoundary[tail_[twin_[b]]];  // leaves the head of b
    next_[b] = n;
    prev_[n] = b;
  }

  // Vertex halfedges, and the manifold test: a vertex's outgoing halfedges form one orbit.
  std::vector<int> outCount(nv, 0);
  vertexHalfedge_.assign(nv, -1);
  for (int h = 0; h < ni; ++h) {
    ++outCount[tail_[h]];
    if (vertexHalfedge_[tail_[h]] == -1) vertexHalfedge_[tail_[h]] = h;
  }
  for (int v = 0; v < nv; ++v) {
    if (outBoundary[v] != -1) {
      vertexHalfedge_[v] = outBoundary[v];
      ++outCount[v];
    }
  }
  for (int v = 0; v < nv; ++v) {
    if (vertexHalfedge_[v] == -1) {
      throw InvalidInputError("vertex " + std::to_string(v) + " is used by no face (isolated vertex)");
    }
    int orbit = 0;
    forEachOutgoing(v, [&](int) { ++orbit; });
    if (orbit != outCount[v]) {
      throw TopologyError("vertex " + std::to_string(v) + " joins several fans of faces (non-manifold vertex)");
    }
  }
}

int Mesh::degree(int v) const {
  int d = 0;
  forEachOutgoing(v, [&](int) { ++d; });
  return d;
}

std::vector<int> Mesh::neighbors(int v) const {
  std::vector<int> out;
  forEachOutgoing(v, [&](int h) { out.push_back(head(h)); });
  return out;
}

int Mesh::findHalfedge(int u, int w) const {
  int found = -1;
  forEachOutgoing(u, [&](int h) {
    if (found == -1 && head(h) == w) found = h;
  });
  return found;
}

int Mesh::findEdge(int u, int w) const {
  const int h = findHalfedge(u, w);
  return h == -1 ? -1 : edge_[h];
}

}  // namespace nrg
