// Hand-made patch collections on planar lattices with known optima, for the LP tests and the
// LP benchmark.
#pragma once

#include "nrg/patch/patch_collection.h"

#include <algorithm>
#include <map>
#include <set>
#include <utility>
#include <vector>

namespace nrg::test {

/// Builds collections on an n × n lattice of samples in the plane. Each lattice square holds 4
/// cells (split by both diagonals: 0 bottom, 1 right, 2 top, 3 left).
class LatticeBuilder {
 public:
  explicit LatticeBuilder(int n) : n_(n) {
    for (int j = 0; j <= n; ++j) {
      for (int i = 0; i <= n; ++i) {
        pc.vertices.push_back({id(i, j), i == 0 || j == 0 || i == n || j == n});
      }
    }
    pc.numCells = 4 * n * n;
  }
  [[nodiscard]] int id(int i, int j) const { return j * (n_ + 1) + i; }
  [[nodiscard]] int cell(int i, int j, int k) const { return 4 * (j * n_ + i) + k; }
  [[nodiscard]] bool inside(int i, int j) const { return i >= 0 && j >= 0 && i < n_ && j < n_; }

  /// Adds a patch with corners in counter-clockwise order (inside on the left).
  int addPatch(const std::vector<std::pair<int, int>>& corners, std::vector<int> cells, double score) {
    PatchCollection::Patch p;
    for (const auto& [i, j] : corners) p.corners.push_back(id(i, j));
    for (std::size_t k = 0; k < corners.size(); ++k) {
      const auto [i0, j0] = corners[k];
      const auto [i1, j1] = corners[(k + 1) % corners.size()];
      const int c = curve(id(i0, j0), id(i1, j1), onBoundary(i0, j0, i1, j1));
      p.curves.emplace_back(c, pc.curves[static_cast<std::size_t>(c)].a == id(i0, j0) ? 1 : -1);
    }
    std::sort(cells.begin(), cells.end());
    p.cells = std::move(cells);
    p.score = score;
    pc.patches.push_back(p);
    return static_cast<int>(pc.patches.size()) - 1;
  }

  PatchCollection pc;

 private:
  [[nodiscard]] bool onBoundary(int i0, int j0, int i1, int j1) const {
    return (i0 == i1 && (i0 == 0 || i0 == n_)) || (j0 == j1 && (j0 == 0 || j0 == n_));
  }
  int curve(int u, int w, bool boundary) {
    const auto key = std::minmax(u, w);
    const auto it = curves_.find(key);
    if (it != curves_.end()) return it->second;
    pc.curves.push_back({key.first, key.second, boundary});
    const int c = static_cast<int>(pc.curves.size()) - 1;
    curves_.emplace(key, c);
    return c;
  }
  int n_;
  std::map<std::pair<int, int>, int> curves_;
};

/// The lattice quads (true, score 1) with sheared quads and half-square triangles as competitors.
inline std::pair<PatchCollection, std::set<int>> quadGrid(int n) {
  LatticeBuilder b(n);
  std::set<int> truth;
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      truth.insert(b.addPatch({{i, j}, {i + 1, j}, {i + 1, j + 1}, {i, j + 1}},
                              {b.cell(i, j, 0), b.cell(i, j, 1), b.cell(i, j, 2), b.cell(i, j, 3)}, 1.0));
      b.addPatch({{i, j}, {i + 1, j}, {i + 1, j + 1}}, {b.cell(i, j, 0), b.cell(i, j, 1)}, 0.4);
      b.addPatch({{i, j}, {i + 1, j + 1}, {i, j + 1}}, {b.cell(i, j, 2), b.cell(i, j, 3)}, 0.4);
      if (b.inside(i + 1, j)) {  // sheared: (i,j) (i+1,j) (i+2,j+1) (i+1,j+1)
        b.addPatch({{i, j}, {i + 1, j}, {i + 2, j + 1}, {i + 1, j + 1}},
                   {b.cell(i, j, 0), b.cell(i, j, 1), b.cell(i + 1, j, 2), b.cell(i + 1, j, 3)}, 0.3);
      }
    }
  }
  b.pc.buildIncidences();
  return {b.pc, truth};
}

/// The triangulated lattice (true, score 1) with the other diagonal's triangles and the quads
/// as competitors.
inline std::pair<PatchCollection, std::set<int>> triGrid(int n) {
  LatticeBuilder b(n);
  std::set<int> truth;
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      truth.insert(b.addPatch({{i, j}, {i + 1, j}, {i + 1, j + 1}}, {b.cell(i, j, 0), b.cell(i, j, 1)}, 1.0));
      truth.insert(b.addPatch({{i, j}, {i + 1, j + 1}, {i, j + 1}}, {b.cell(i, j, 2), b.cell(i, j, 3)}, 1.0));
      b.addPatch({{i, j}, {i + 1, j}, {i, j + 1}}, {b.cell(i, j, 0), b.cell(i, j, 3)}, 0.5);
      b.addPatch({{i + 1, j}, {i + 1, j + 1}, {i, j + 1}}, {b.cell(i, j, 1), b.cell(i, j, 2)}, 0.5);
      b.addPatch({{i, j}, {i + 1, j}, {i + 1, j + 1}, {i, j + 1}},
                 {b.cell(i, j, 0), b.cell(i, j, 1), b.cell(i, j, 2), b.cell(i, j, 3)}, 0.6);
    }
  }
  b.pc.buildIncidences();
  return {b.pc, truth};
}

/// A disc around one interior vertex, tiled two ways: 5 sectors (valence 5) or 7 (valence 7),
/// each with the same total score. With η = 6 the LP mixes them half and half (valence 6 on
/// average, no vertex penalty): the appendix's case of competing vertex and patch terms.
inline PatchCollection competingFans() {
  PatchCollection pc;
  const int rim = 35;
  pc.vertices.push_back({0, false});  // the centre
  for (int i = 0; i < rim; ++i) pc.vertices.push_back({i + 1, true});
  pc.numCells = rim;  // the 35 sectors (centre, p_i, p_{i+1})
  std::map<std::pair<int, int>, int> curves;
  auto curve = [&](int u, int w) {
    const auto key = std::minmax(u, w);
    const auto it = curves.find(key);
    if (it != curves.end()) return it->second;
    const bool boundary = u != 0 && w != 0;
    pc.curves.push_back({key.first, key.second, boundary});
    curves.emplace(key, static_cast<int>(pc.curves.size()) - 1);
    return static_cast<int>(pc.curves.size()) - 1;
  };
  for (const int parts : {5, 7}) {
    const int span = rim / parts;
    for (int k = 0; k < parts; ++k) {
      PatchCollection::Patch p;
      p.corners.push_back(0);
      for (int i = k * span; i <= (k + 1) * span; ++i) p.corners.push_back(1 + i % rim);
      for (std::size_t s = 0; s < p.corners.size(); ++s) {
        const int u = p.corners[s], w = p.corners[(s + 1) % p.corners.size()];
        const int c = curve(u, w);
        p.curves.emplace_back(c, pc.curves[static_cast<std::size_t>(c)].a == u ? 1 : -1);
      }
      for (int i = k * span; i < (k + 1) * span; ++i) p.cells.push_back(i);
      p.score = 1.0 / parts;
      pc.patches.push_back(p);
    }
  }
  pc.buildIncidences();
  return pc;
}

/// The disjoint union of collections: ids of each part offset past the parts before it, and one
/// cell group per part when `separateGroups`, else one group for all.
inline PatchCollection disjointUnion(const std::vector<PatchCollection>& parts, bool separateGroups = false) {
  PatchCollection u;
  for (const PatchCollection& part : parts) {
    const auto v0 = static_cast<int>(u.vertices.size()), c0 = static_cast<int>(u.curves.size());
    const int f0 = u.numCells;
    if (separateGroups) u.cellGroupStart.push_back(f0);
    u.vertices.insert(u.vertices.end(), part.vertices.begin(), part.vertices.end());
    for (PatchCollection::Curve c : part.curves) {
      c.a += v0;
      c.b += v0;
      u.curves.push_back(c);
    }
    for (PatchCollection::Patch p : part.patches) {
      for (int& v : p.corners) v += v0;
      for (auto& [c, s] : p.curves) c += c0;
      for (int& f : p.cells) f += f0;
      u.patches.push_back(std::move(p));
    }
    u.numCells += part.numCells;
  }
  u.buildIncidences();
  return u;
}

}  // namespace nrg::test
