// Incidences of the abstract patch collection (Huang et al. 2014, Sec. 3.2, Def. 8).
#include "nrg/patch/patch_collection.h"

#include "nrg/core/errors.h"

#include <algorithm>

namespace nrg {

void PatchCollection::buildIncidences() {
  const auto nv = static_cast<int>(vertices.size()), nc = static_cast<int>(curves.size());
  leftPatches.assign(curves.size(), {});
  rightPatches.assign(curves.size(), {});
  vertexPatches.assign(vertices.size(), {});
  vertexCurves.assign(vertices.size(), {});
  cellPatches.assign(static_cast<std::size_t>(std::max(numCells, 0)), {});
  for (std::size_t v = 0; v < vertices.size(); ++v) {
    if (vertices[v].closedSurface < -1 || vertices[v].closedSurface >= static_cast<int>(closedEuler.size()))
      throw InvalidInputError("patch collection: vertex " + std::to_string(v) + " names no closed surface");
  }
  for (int c = 0; c < nc; ++c) {
    const Curve& cu = curves[static_cast<std::size_t>(c)];
    if (cu.a < 0 || cu.a >= nv || cu.b < 0 || cu.b >= nv || cu.a == cu.b) {
      throw InvalidInputError("patch collection: curve " + std::to_string(c) + " has bad end vertices");
    }
    vertexCurves[static_cast<std::size_t>(cu.a)].push_back(c);
    vertexCurves[static_cast<std::size_t>(cu.b)].push_back(c);
  }
  for (std::size_t p = 0; p < patches.size(); ++p) {
    const Patch& P = patches[p];
    const int id = static_cast<int>(p);
    const std::string name = "patch collection: patch " + std::to_string(p);
    if (P.corners.size() < 3 || P.curves.size() != P.corners.size()) {
      throw InvalidInputError(name + " needs at least 3 corners and one curve per side");
    }
    for (std::size_t k = 0; k < P.corners.size(); ++k) {
      const int v = P.corners[k];
      if (v < 0 || v >= nv) throw InvalidInputError(name + " has a bad corner id");
      const auto [c, sign] = P.curves[k];
      if (c < 0 || c >= nc || (sign != 1 && sign != -1)) throw InvalidInputError(name + " has a bad curve id or sign");
      // Side k runs from corner k to corner k+1 along curve c.
      const Curve& cu = curves[static_cast<std::size_t>(c)];
      const int from = sign > 0 ? cu.a : cu.b, to = sign > 0 ? cu.b : cu.a;
      if (from != v || to != P.corners[(k + 1) % P.corners.size()]) {
        throw InvalidInputError(name + ": curve " + std::to_string(c) + " does not join corners " + std::to_string(k) +
                                " and " + std::to_string((k + 1) % P.corners.size()));
      }
      (sign > 0 ? leftPatches : rightPatches)[static_cast<std::size_t>(c)].push_back(id);
      vertexPatches[static_cast<std::size_t>(v)].push_back(id);
    }
    for (const int f : P.cells) {
      if (f < 0 || f >= numCells) throw InvalidInputError(name + " covers a bad cell id");
      cellPatches[static_cast<std::size_t>(f)].push_back(id);
    }
  }
  for (auto* lists : {&leftPatches, &rightPatches, &vertexPatches, &vertexCurves, &cellPatches}) {
    for (auto& l : *lists) {
      std::sort(l.begin(), l.end());
      l.erase(std::unique(l.begin(), l.end()), l.end());
    }
  }
  for (std::size_t g = 0; g < cellGroupStart.size(); ++g) {
    if (cellGroupStart[g] < 0 || cellGroupStart[g] > numCells || (g > 0 && cellGroupStart[g] < cellGroupStart[g - 1])) {
      throw InvalidInputError("patch collection: cell groups must be increasing starts within [0, numCells]");
    }
  }
}

}  // namespace nrg
