// Internal: the pieces of the rounding of Sec. 3.4 that the whole-program and the block solvers
// share. Include only from .cpp files of src/nrg/lp.
#pragma once

#include "nrg/patch/patch_collection.h"

#include <algorithm>
#include <set>
#include <vector>

namespace nrg::detail {

/// Patch variables strictly between tol and 1 − tol.
inline int countFractional(const std::vector<double>& z, double tol) {
  return static_cast<int>(std::count_if(z.begin(), z.end(), [tol](double v) { return v > tol && v < 1 - tol; }));
}

/// True when patch q shares a curve or a corner with a patch whose value is at least 1 − tol.
inline bool nextToSelected(const PatchCollection& pc, const std::vector<double>& z, int q, double tol) {
  auto one = [&](int p) { return z[static_cast<std::size_t>(p)] >= 1 - tol; };
  const auto& Q = pc.patches[static_cast<std::size_t>(q)];
  for (const auto& [c, s] : Q.curves) {
    const auto& L = pc.leftPatches[static_cast<std::size_t>(c)];
    const auto& R = pc.rightPatches[static_cast<std::size_t>(c)];
    if (std::any_of(L.begin(), L.end(), one) || std::any_of(R.begin(), R.end(), one)) return true;
  }
  for (const int v : Q.corners) {
    const auto& A = pc.vertexPatches[static_cast<std::size_t>(v)];
    if (std::any_of(A.begin(), A.end(), one)) return true;
  }
  return false;
}

/// The patches a rounding step fixes at 1: from `pool`, taken by decreasing value (stable), up to
/// `size` of them that share no cell. The first is the paper's single choice.
inline std::vector<int> roundingBatch(std::vector<int> pool, const PatchCollection& pc, const std::vector<double>& z,
                                      int size) {
  std::stable_sort(pool.begin(), pool.end(),
                   [&](int a, int b) { return z[static_cast<std::size_t>(a)] > z[static_cast<std::size_t>(b)]; });
  std::vector<int> batch;
  std::set<int> usedCells;
  for (const int q : pool) {
    if (static_cast<int>(batch.size()) >= std::max(1, size)) break;
    const auto& cells = pc.patches[static_cast<std::size_t>(q)].cells;
    if (std::any_of(cells.begin(), cells.end(), [&](int c) { return usedCells.count(c) > 0; })) continue;
    usedCells.insert(cells.begin(), cells.end());
    batch.push_back(q);
  }
  return batch;
}

/// The patches a rounding step fixes at 1, grown from `near` (the fractional patches next to the
/// selection) as the paper's single steps would on the values `z`: each next one is the best of
/// `near` and of the fractional patches (`fractional`, per patch) next to the batch so far,
/// sharing no cell with the batch; up to `size` of them. The first is the paper's single choice.
inline std::vector<int> grownRoundingBatch(const std::vector<int>& near, const std::vector<char>& fractional,
                                           const PatchCollection& pc, const std::vector<double>& z, int size) {
  std::vector<char> offered(pc.patches.size(), 0);
  std::set<std::pair<double, int>> front;  // (−value, patch): best first, ties by id
  auto offer = [&](int q) {
    if (!fractional[static_cast<std::size_t>(q)] || offered[static_cast<std::size_t>(q)]) return;
    offered[static_cast<std::size_t>(q)] = 1;
    front.insert({-z[static_cast<std::size_t>(q)], q});
  };
  for (const int q : near) offer(q);
  std::vector<int> batch;
  std::set<int> usedCells;
  while (!front.empty() && static_cast<int>(batch.size()) < std::max(1, size)) {
    const int q = front.begin()->second;
    front.erase(front.begin());
    const auto& Q = pc.patches[static_cast<std::size_t>(q)];
    if (std::any_of(Q.cells.begin(), Q.cells.end(), [&](int c) { return usedCells.count(c) > 0; })) continue;
    usedCells.insert(Q.cells.begin(), Q.cells.end());
    batch.push_back(q);
    for (const auto& [c, s] : Q.curves) {
      for (const int r : pc.leftPatches[static_cast<std::size_t>(c)]) offer(r);
      for (const int r : pc.rightPatches[static_cast<std::size_t>(c)]) offer(r);
    }
    for (const int v : Q.corners) {
      for (const int r : pc.vertexPatches[static_cast<std::size_t>(v)]) offer(r);
    }
  }
  return batch;
}

}  // namespace nrg::detail
