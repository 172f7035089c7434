// Surface Voronoi regions by exact geodesic distance: the initial texels of Sec. 4.1.
#pragma once

#include "nrg/mesh/mesh.h"

#include <Eigen/Core>
#include <limits>
#include <vector>

namespace nrg {

/// Options of computeGeodesicVoronoi().
struct GeodesicVoronoiOptions {
  /// Regions end at this geodesic distance from their site (absolute, mesh units); farther
  /// vertices and faces belong to no region. Each site costs one propagation bounded by it.
  double maxDistance = std::numeric_limits<double>::infinity();
  int threads = 0;  ///< worker threads; 0 uses every core
};

/// The regions, as vertex and face labels.
struct GeodesicVoronoi {
  std::vector<int> vertexRegion;              ///< #V: index into the sites of the nearest one, -1 for none
  Eigen::VectorXd distance;                   ///< #V: geodesic distance to that site, +inf for none
  std::vector<int> faceRegion;                ///< #F: region of the face, -1 for none
  std::vector<std::vector<int>> regionFaces;  ///< per site: its faces, increasing
};

/// Geodesic Voronoi regions of the site vertices. A vertex goes to its nearest site (ties to the
/// lower site index); a face to the region whose site is nearest on average over its three
/// corners, among its corners' regions (so every face with a labelled corner has a region, and
/// regions are edge-connected). Throws InvalidInputError for bad or repeated site ids.
[[nodiscard]] GeodesicVoronoi computeGeodesicVoronoi(const Mesh& mesh, const std::vector<int>& sites,
                                                     const GeodesicVoronoiOptions& options = {});

}  // namespace nrg
