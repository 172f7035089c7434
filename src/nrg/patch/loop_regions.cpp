// Region growing of perturbed loops and Proposition 1 (Huang, Guibas & Mitra 2014, Sec. 3.1(c)-(d)
// and Appendix A.1).
#include "nrg/patch/loop_regions.h"

#include "nrg/mesh/geometry.h"

#include <algorithm>
#include <cstdlib>

namespace nrg {

LoopRegionGrower::LoopRegionGrower(const Mesh& mesh) : mesh_(mesh) {
  const Eigen::VectorXd areas = faceAreas(mesh);
  const int nf = mesh.numFaces();
  faceArea_.assign(areas.data(), areas.data() + nf);
  faceComponent_.assign(static_cast<std::size_t>(nf), -1);
  std::vector<int> stack;
  for (int f0 = 0; f0 < nf; ++f0) {
    if (faceComponent_[static_cast<std::size_t>(f0)] >= 0) continue;
    const int c = static_cast<int>(componentArea_.size());
    componentArea_.push_back(0);
    componentFaces_.push_back(0);
    faceComponent_[static_cast<std::size_t>(f0)] = c;
    stack.assign(1, f0);
    while (!stack.empty()) {
      const int f = stack.back();
      stack.pop_back();
      componentArea_.back() += faceArea_[static_cast<std::size_t>(f)];
      ++componentFaces_.back();
      for (int k = 0; k < 3; ++k) {
        const int g = mesh.face(mesh.twin(3 * f + k));
        if (g >= 0 && faceComponent_[static_cast<std::size_t>(g)] < 0) {
          faceComponent_[static_cast<std::size_t>(g)] = c;
          stack.push_back(g);
        }
      }
    }
  }
  coef_.assign(static_cast<std::size_t>(mesh.numEdges()), 0);
  stamp_.assign(static_cast<std::size_t>(nf), 0);
  side_.assign(static_cast<std::size_t>(nf), 0);
}

LoopRegions LoopRegionGrower::grow(const std::vector<int>& loop) {
  LoopRegions out;
  for (const int e : touchedEdges_) coef_[static_cast<std::size_t>(e)] = 0;
  touchedEdges_.clear();
  if (++run_ == 0) {  // stamp wrap-around: clear once every 2^32 runs
    std::fill(stamp_.begin(), stamp_.end(), 0U);
    run_ = 1;
  }
  const std::size_t n = loop.size();
  for (std::size_t i = 0; i < n; ++i) {
    const int u = loop[i], w = loop[(i + 1) % n];
    if (u == w) continue;
    const int h = mesh_.findHalfedge(u, w);
    if (h < 0) {
      out.status = LoopRegionStatus::NotAdjacent;
      return out;
    }
    const int e = mesh_.edge(h);
    if (coef_[static_cast<std::size_t>(e)] == 0) touchedEdges_.push_back(e);
    coef_[static_cast<std::size_t>(e)] += h == mesh_.edgeHalfedge(e) ? 1 : -1;
  }
  queue_[0].clear();
  queue_[1].clear();
  auto label = [&](int f, int s) {  // false on a conflict
    if (f < 0) return true;
    auto& st = stamp_[static_cast<std::size_t>(f)];
    if (st == run_) return side_[static_cast<std::size_t>(f)] == s;
    st = run_;
    side_[static_cast<std::size_t>(f)] = static_cast<char>(s);
    queue_[s - 1].push_back(f);
    return true;
  };
  bool any = false;
  for (const int e : touchedEdges_) {
    const int c = coef_[static_cast<std::size_t>(e)];
    if (c == 0) continue;
    if (std::abs(c) > 1) {
      out.status = LoopRegionStatus::Degenerate;
      return out;
    }
    any = true;
    const int h = c > 0 ? mesh_.edgeHalfedge(e) : mesh_.twin(mesh_.edgeHalfedge(e));  // along the loop
    if (!label(mesh_.face(h), 1) || !label(mesh_.face(mesh_.twin(h)), 2)) {
      out.status = LoopRegionStatus::NotSeparating;
      return out;
    }
  }
  if (!any) {
    out.status = LoopRegionStatus::Degenerate;
    return out;
  }
  const int seedFace = !queue_[0].empty() ? queue_[0].front() : queue_[1].front();
  const int component = faceComponent_[static_cast<std::size_t>(seedFace)];

  // Lockstep breadth-first growth; a side is closed when its queue is exhausted.
  std::size_t head[2] = {0, 0};
  auto step = [&](int s) {  // grows side s (0 left, 1 right) by one face; false on a conflict
    const int f = queue_[s][head[s]++];
    for (int k = 0; k < 3; ++k) {
      const int h = 3 * f + k;
      if (coef_[static_cast<std::size_t>(mesh_.edge(h))] != 0) continue;  // barrier
      if (!label(mesh_.face(mesh_.twin(h)), s + 1)) return false;
    }
    return true;
  };
  int closed = -1;
  while (closed < 0) {
    for (int s = 0; s < 2 && closed < 0; ++s) {
      if (head[s] == queue_[s].size()) {
        closed = s;
      } else if (!step(s)) {
        out.status = LoopRegionStatus::NotSeparating;
        return out;
      }
    }
  }
  double closedArea = 0;
  for (const int f : queue_[closed]) closedArea += faceArea_[static_cast<std::size_t>(f)];
  const double otherArea = componentArea_[static_cast<std::size_t>(component)] - closedArea;
  const int otherFaces = componentFaces_[static_cast<std::size_t>(component)] - static_cast<int>(queue_[closed].size());
  if (queue_[closed].empty() || otherFaces == 0) {
    out.status = LoopRegionStatus::EmptySide;
    return out;
  }
  int inside = closed;
  if (otherArea < closedArea) {  // the open side is the inside after all: finish growing it
    inside = 1 - closed;
    while (head[inside] < queue_[inside].size()) {
      if (!step(inside)) {
        out.status = LoopRegionStatus::NotSeparating;
        return out;
      }
    }
  }
  out.inside = queue_[inside];
  std::sort(out.inside.begin(), out.inside.end());
  out.insideIsLeft = inside == 0;
  out.insideArea = inside == closed ? closedArea : otherArea;
  out.outsideArea = inside == closed ? otherArea : closedArea;
  return out;
}

}  // namespace nrg
