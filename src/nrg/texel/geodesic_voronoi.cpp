// Geodesic Voronoi regions from bounded exact propagations (Chen & Han 1990, Xin & Wang 2009),
// one per site: the initial texels of Huang, Guibas & Mitra 2014, Sec. 4.1.
#include "nrg/texel/geodesic_voronoi.h"

#include "nrg/core/errors.h"
#include "nrg/geodesic/geodesic_batch.h"

#include <algorithm>
#include <set>

namespace nrg {

GeodesicVoronoi computeGeodesicVoronoi(const Mesh& mesh, const std::vector<int>& sites,
                                       const GeodesicVoronoiOptions& o) {
  if (sites.empty()) throw InvalidInputError("geodesic Voronoi regions need at least one site");
  std::set<int> seen;
  for (const int s : sites) {
    if (s < 0 || s >= mesh.numVertices())
      throw InvalidInputError("Voronoi site " + std::to_string(s) + " is not a vertex");
    if (!seen.insert(s).second) throw InvalidInputError("Voronoi site " + std::to_string(s) + " is listed twice");
  }
  GeodesicBatchOptions bo;
  bo.geodesic.maxDistance = o.maxDistance;
  bo.threads = o.threads;
  std::vector<std::vector<std::pair<int, double>>> reached(sites.size());  // per site: (vertex, distance)
  runGeodesicBatch(mesh, sites, bo, [&](std::size_t k, const GeodesicPropagator& g) {
    for (const int v : g.reachedVertices()) reached[k].emplace_back(v, g.distance(v));
  });

  const int nv = mesh.numVertices();
  GeodesicVoronoi out;
  out.vertexRegion.assign(static_cast<std::size_t>(nv), -1);
  out.distance = Eigen::VectorXd::Constant(nv, std::numeric_limits<double>::infinity());
  for (std::size_t k = 0; k < reached.size(); ++k) {  // increasing k: a tie keeps the lower index
    for (const auto& [v, d] : reached[k]) {
      if (d < out.distance[v]) {
        out.distance[v] = d;
        out.vertexRegion[static_cast<std::size_t>(v)] = static_cast<int>(k);
      }
    }
  }
  // Distance of vertex v from site k, +inf when beyond the bound.
  auto distanceFrom = [&](int k, int v) {
    const auto& r = reached[static_cast<std::size_t>(k)];
    const auto it = std::lower_bound(r.begin(), r.end(), std::make_pair(v, -1.0));
    return it != r.end() && it->first == v ? it->second : std::numeric_limits<double>::infinity();
  };
  out.faceRegion.assign(static_cast<std::size_t>(mesh.numFaces()), -1);
  out.regionFaces.resize(sites.size());
  for (int f = 0; f < mesh.numFaces(); ++f) {
    int best = -1;
    double bestMean = std::numeric_limits<double>::infinity();
    for (int c = 0; c < 3; ++c) {
      const int k = out.vertexRegion[static_cast<std::size_t>(mesh.F()(f, c))];
      if (k < 0 || k == best) continue;
      double sum = 0;
      for (int c2 = 0; c2 < 3; ++c2) sum += distanceFrom(k, mesh.F()(f, c2));
      if (sum < bestMean || (sum == bestMean && k < best) || best < 0) {
        best = k;
        bestMean = sum;
      }
    }
    out.faceRegion[static_cast<std::size_t>(f)] = best;
    if (best >= 0) out.regionFaces[static_cast<std::size_t>(best)].push_back(f);
  }
  return out;
}

}  // namespace nrg
