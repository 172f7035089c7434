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

/// Calls visit(r) for every patch r that shares a curve or a corner with patch q (q itself
/// included, some more than once) until it returns true; returns whether one did.
template <class Visit>
bool anyNeighbour(const PatchCollection& pc, int q, Visit&& visit) {
  const auto& Q = pc.patches[static_cast<std::size_t>(q)];
  for (const auto& [c, s] : Q.curves) {
    for (const auto* side :
         {&pc.leftPatches[static_cast<std::size_t>(c)], &pc.rightPatches[static_cast<std::size_t>(c)]})
      if (std::any_of(side->begin(), side->end(), visit)) return true;
  }
  for (const int v : Q.corners) {
    const auto& A = pc.vertexPatches[static_cast<std::size_t>(v)];
    if (std::any_of(A.begin(), A.end(), visit)) return true;
  }
  return false;
}

/// True when patch q shares a curve or a corner with a patch whose value is at least 1 − tol.
inline bool nextToSelected(const PatchCollection& pc, const std::vector<double>& z, int q, double tol) {
  return anyNeighbour(pc, q, [&](int p) { return z[static_cast<std::size_t>(p)] >= 1 - tol; });
}

/// Adds q's cells to `used` unless q shares one with them; returns whether it did.
inline bool claimCells(const PatchCollection& pc, int q, std::set<int>& used) {
  const auto& cells = pc.patches[static_cast<std::size_t>(q)].cells;
  if (std::any_of(cells.begin(), cells.end(), [&](int c) { return used.count(c) > 0; })) return false;
  used.insert(cells.begin(), cells.end());
  return true;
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
    if (claimCells(pc, q, usedCells)) batch.push_back(q);
  }
  return batch;
}

/// The patches a rounding step fixes at 1, grown from `near` (the fractional patches next to the
/// selection) as the paper's single steps would on the values `z`: each next one is the best of
/// `near` and of the fractional patches (values strictly between tol and 1 − tol) next to the
/// batch so far, sharing no cell with the batch; up to `size` of them. The first is the paper's
/// single choice.
inline std::vector<int> grownRoundingBatch(const std::vector<int>& near, const PatchCollection& pc,
                                           const std::vector<double>& z, double tol, int size) {
  std::vector<char> offered(pc.patches.size(), 0);
  std::set<std::pair<double, int>> front;  // (−value, patch): best first, ties by id
  auto offer = [&](int q) {
    const double v = z[static_cast<std::size_t>(q)];
    if (v > tol && v < 1 - tol && !offered[static_cast<std::size_t>(q)]) {
      offered[static_cast<std::size_t>(q)] = 1;
      front.insert({-v, q});
    }
    return false;  // visit every neighbour
  };
  for (const int q : near) offer(q);
  std::vector<int> batch;
  std::set<int> usedCells;
  while (!front.empty() && static_cast<int>(batch.size()) < std::max(1, size)) {
    const int q = front.begin()->second;
    front.erase(front.begin());
    if (!claimCells(pc, q, usedCells)) continue;
    batch.push_back(q);
    anyNeighbour(pc, q, offer);
  }
  return batch;
}

}  // namespace nrg::detail
