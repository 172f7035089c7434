// Places source vertices on the target by geodesic multilateration from landmark pairs: each
// vertex goes to the target point whose geodesic distances to the landmarks' images best agree with
// its own distances to the landmarks. It extends a sparse correspondence outside the matched
// structure, and re-places the vertices inside it.
#pragma once

#include "nrg/correspond/patch_map.h"
#include "nrg/mesh/mesh.h"

#include <utility>
#include <vector>

namespace nrg {

/// Options of extendMap().
struct MapExtensionOptions {
  /// Landmarks within this geodesic distance of a vertex place it (relative to the spacing).
  double radius = 4.0;
  /// A second pass places the vertices the first left with fewer than minLandmarks landmarks
  /// within the radius, with the landmarks within this one (relative to the spacing; not above
  /// the radius: no second pass). The first pass's placements continue into it.
  double fallbackRadius = 8.0;
  /// The nearest landmarks within the radius that place a vertex (≥ minLandmarks). On the six
  /// Table I pairs of placeCovered, 12 lowered the extended map's mean error against 8 on all six
  /// (by 1–8 %); 20 lowered it further on four of them and raised it on two.
  int landmarks = 12;
  /// A vertex with fewer landmarks within the radius stays unmatched (≥ 3): with as few as the
  /// placement's two degrees of freedom and one more, a point the target lacks still fits.
  int minLandmarks = 5;
  /// A placement on the target's boundary (or next to it) is kept only when the root mean square of
  /// its distance residuals is at most tolerance × spacing plus relativeTolerance × the mean
  /// landmark distance (both in target lengths): a source part that the target lacks (cut off)
  /// ends up at the cut, where no placement agrees, and stays unmatched. Placements inside the
  /// target are kept whatever their residual: there the shapes differ by more than a bend.
  double tolerance = 0.5;
  double relativeTolerance = 0.05;  ///< see tolerance (fraction)
  /// Uncovered source vertices are placed (MappedPoint::extended). Off: only covered ones are
  /// (placeCovered), and the uncovered stay unmatched.
  bool placeUncovered = true;
  /// Covered source vertices are placed too. Their image from the structure (the matched
  /// triangles' map) starts their descent, and it stays when they are unreached or rejected; they
  /// stay MappedPoint::covered. The triangles' map pins each corner to a sample, and a sample can
  /// sit an edge or more from where the distances around it put it; the placement weighs `landmarks`
  /// landmarks at once. On six Table I pairs (TOSCA wolf0 → wolf1, centaur1 → centaur4, horse0 →
  /// horse10, SCAPE mesh000 → mesh037, mesh004 → mesh041, mesh006 → mesh057) the mean error of the
  /// extended map fell from 0.019–0.069 to 0.014–0.037 (with 8 landmarks and subVertex).
  bool placeCovered = true;
  /// A placement continues from its best target vertex into the faces around it, where each
  /// landmark's distance is interpolated linearly between the face's corners (least squares over
  /// the face): the image is a surface point. Off: a target vertex. On a remeshed copy (the blob
  /// of FindsARemeshedCopy at 12, 16 and 18 cells per cube face) the mean error fell from 0.018 /
  /// 0.019 / 0.023 to 0.013 / 0.017 / 0.021. On the six pairs above, whose shapes share their
  /// triangulation (so a true image is a vertex), it was lower on four (by 0.5–1.4 %), the same on
  /// one and higher on wolf0 → wolf1 (0.0142 against 0.0130).
  bool subVertex = true;
  int threads = 0;  ///< worker threads of the geodesic runs; 0 uses every core
};

/// Counts of an extension.
struct MapExtensionStats {
  /// Landmark pairs near enough to an uncovered vertex to be used (a source vertex given two
  /// targets is dropped).
  int landmarks = 0;
  int extended = 0;  ///< uncovered vertices given an image
  int replaced = 0;  ///< covered vertices given the placement's image instead of the structure's (placeCovered)
  /// Vertices to place with fewer than minLandmarks landmarks within either radius (covered ones
  /// keep the structure's image).
  int unreached = 0;
  /// Vertices whose best placement, on the target's boundary, failed the residual test (covered
  /// ones keep the structure's image).
  int rejected = 0;
  double seconds = 0;
};

/// Gives every source vertex that `map` leaves uncovered a target point (MappedPoint::extended;
/// options.placeUncovered), and every covered one a new image (options.placeCovered), by geodesic
/// multilateration: its `options.landmarks` nearest landmarks within `options.radius` spacings (in
/// a second pass, `options.fallbackRadius`), and the target point y minimizing Σ_k (g_T(y, t_k) −
/// scale · g_S(x, s_k))² over the landmark pairs (s_k, t_k). Vertices are placed in order of
/// their distance from the covered ones, each by descent over the target's one-rings from its own
/// image (covered) and those of its placed neighbours (or, with none, from the best vertex at the
/// right distance from its nearest landmark's image), so the placement continues the map; then,
/// with options.subVertex, into the faces around the vertex found. `map` has one entry per source
/// vertex. `spacing` is in source units and `scale` is target lengths per source length. Throws
/// InvalidInputError for a map of the wrong size, vertex ids outside their mesh, or bad options.
MapExtensionStats extendMap(const Mesh& source, const Mesh& target, const std::vector<std::pair<int, int>>& landmarks,
                            double spacing, double scale, std::vector<MappedPoint>& map,
                            const MapExtensionOptions& options = {});

}  // namespace nrg
