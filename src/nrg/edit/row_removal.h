// Fewer repetitions (Sec. 5, Fig. 2): one closed row of texels of a lattice on a cylinder or a
// torus is cut out and the gap closed, keeping the structure elsewhere.
#pragma once

#include "nrg/mesh/mesh.h"
#include "nrg/spectral/laplacian.h"
#include "nrg/texel/texel_extraction.h"

#include <string>
#include <utility>
#include <vector>

namespace nrg {

/// Options of removeTexelRow().
struct RowRemovalOptions {
  int throughPoint = -1;  ///< a location point on the row (Texel::locationPoint)
  int towardsPoint = -1;  ///< its neighbour along the row: the row's direction
  /// The row goes on through the neighbour that lies most nearly straight ahead; it must be within
  /// this cosine of straight ahead (0.7: about 45°), measured in each point's tangent plane.
  double straightness = 0.7;
  /// The lattice step across the row must map the row beyond each neighbour onto the neighbours
  /// to within this RMS distance (relative to the spacing), where that row exists; otherwise the
  /// structure does not repeat across the row and it is not removed.
  double maxStepMismatch = 0.1;
  LaplacianOptions laplacian;  ///< the operator of the seam's fairing and of the bending
};

/// The shortened surface with its diagnostics.
struct RowRemovalResult {
  Positions V;                    ///< the new surface's vertices
  Faces F;                        ///< and faces (the input's, less the cut, plus the seam)
  std::vector<int> vertexOrigin;  ///< new vertex → input vertex
  std::vector<int> row;           ///< the removed row's location points, in order around it
  /// How the gap was closed: "moved" (the row separated the surface, as around a cylinder: the
  /// smaller side moved rigidly by one lattice step) or "bent" (it did not, as around a torus: each
  /// point moved by the fraction of the step given by its harmonic position between the two cuts).
  std::string closure;
  double stepAngle = 0;   ///< the rotation of the lattice step across the row (radians)
  double stepScale = 1;   ///< its scale (1 on a cylinder or around a torus's tube)
  double stepLength = 0;  ///< its translation at the row's centroid (mesh units)
  int removedFaces = 0;   ///< faces cut out: the row's texels and one ring of faces around them
  int seamFaces = 0;      ///< faces of the new seam
  double seconds = 0;
};

/// Removes the closed row of texels through `throughPoint` towards `towardsPoint` and closes the
/// gap. The row is followed straight through the lattice (the neighbour most nearly opposite the
/// way back, at each point) until it closes; every texel of it needs neighbours on both sides.
/// The step across the row is the similarity that best maps the neighbours on the moved side onto
/// the row's points (Umeyama): a translation along a cylinder, a turn about a torus's axis for a
/// ring around its tube, a scaling about a point of the axis for a ring around the axis. The cut (the row's texel
/// regions and one ring of faces around them) leaves two border loops; after the closure they are joined by a strip of
/// triangles and the seam's vertices are solved for their original mean-curvature normals (Laplacian editing).
/// Supported: rows that close around a tube across which the structure repeats by one similarity
/// (rings around a cylinder, rings around a torus's tube). Throws InvalidInputError for bad points,
/// a row that does not close, a row with a side without neighbours, a structure that does not
/// repeat across the row (maxStepMismatch: e.g. a ring around a torus's axis), or a cut that does
/// not leave exactly two new border loops.
[[nodiscard]] RowRemovalResult removeTexelRow(const Mesh& mesh, const TexelResult& texels,
                                              const RowRemovalOptions& options);

}  // namespace nrg
