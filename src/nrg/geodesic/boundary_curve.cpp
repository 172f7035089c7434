// Boundary curves along boundary loops (Huang et al. 2014, Sec. 3.1(a)(ii)).
#include "nrg/geodesic/boundary_curve.h"

#include "nrg/core/errors.h"

#include <string>

namespace nrg {

BoundaryCurveFinder::BoundaryCurveFinder(const Mesh& mesh) : mesh_(mesh), loops_(computeBoundaryLoops(mesh)) {
  loopOf_.assign(static_cast<std::size_t>(mesh.numVertices()), -1);
  position_.assign(static_cast<std::size_t>(mesh.numVertices()), -1);
  arc_.resize(loops_.size());
  for (std::size_t l = 0; l < loops_.size(); ++l) {
    const auto& loop = loops_[l];
    auto& arc = arc_[l];
    arc.assign(loop.vertices.size() + 1, 0.0);
    for (std::size_t i = 0; i < loop.vertices.size(); ++i) {
      const int v = loop.vertices[i];
      loopOf_[static_cast<std::size_t>(v)] = static_cast<int>(l);
      position_[static_cast<std::size_t>(v)] = static_cast<int>(i);
      const int w = loop.vertices[(i + 1) % loop.vertices.size()];
      arc[i + 1] = arc[i] + (mesh.position(v) - mesh.position(w)).norm();
    }
  }
}

std::optional<BoundaryCurve> BoundaryCurveFinder::find(int a, int b) const {
  if (a < 0 || b < 0 || a >= mesh_.numVertices() || b >= mesh_.numVertices() || a == b) return std::nullopt;
  const int l = loopOf_[static_cast<std::size_t>(a)];
  if (l < 0 || l != loopOf_[static_cast<std::size_t>(b)]) return std::nullopt;
  const auto& loop = loops_[static_cast<std::size_t>(l)].vertices;
  const auto& arc = arc_[static_cast<std::size_t>(l)];
  const auto n = loop.size();
  const auto i = static_cast<std::size_t>(position_[static_cast<std::size_t>(a)]);
  const auto j = static_cast<std::size_t>(position_[static_cast<std::size_t>(b)]);
  const double total = arc[n];
  const double forward = j >= i ? arc[j] - arc[i] : total - (arc[i] - arc[j]);
  BoundaryCurve c;
  c.loop = l;
  if (forward <= total - forward) {
    c.length = forward;
    for (std::size_t k = i;; k = (k + 1) % n) {
      c.vertices.push_back(loop[k]);
      if (k == j) break;
    }
  } else {
    c.length = total - forward;
    for (std::size_t k = i;; k = (k + n - 1) % n) {
      c.vertices.push_back(loop[k]);
      if (k == j) break;
    }
  }
  return c;
}

BoundaryCurve computeBoundaryCurve(const Mesh& mesh, int a, int b) {
  const BoundaryCurveFinder finder(mesh);
  auto c = finder.find(a, b);
  if (!c) {
    throw InvalidInputError("vertices " + std::to_string(a) + " and " + std::to_string(b) +
                            " are not two distinct vertices of one boundary loop");
  }
  return *c;
}

}  // namespace nrg
