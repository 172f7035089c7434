// Dense correspondence between each texel and a base texel (the first step of structure-preserving
// editing, Sec. 5): the base texel is placed on the texel by its similarity T_i, registered onto the
// surface non-rigidly, and each vertex of the texel takes its closest point on the registered base.
#pragma once

#include "nrg/mesh/mesh.h"
#include "nrg/texel/texel_extraction.h"

#include <Eigen/Core>
#include <vector>

namespace nrg {

/// Options of computeTexelCorrespondence(). Lengths are relative to the texels' spacing.
struct TexelCorrespondenceOptions {
  int iterations = 12;  ///< non-rigid ICP iterations (each: closest points, then one linear solve)
  /// Weight of the smoothness term (the uniform graph Laplacian of the base texel's displacements)
  /// against the closest-point term at the first iteration; it falls geometrically to
  /// finalStiffness at the last, so the base first moves as a whole, then follows detail
  /// (dimensionless).
  double stiffness = 50;
  double finalStiffness = 1;  ///< see stiffness (dimensionless)
  /// A texel vertex farther than this from the registered base texel has no correspondence (it lies
  /// past the base texel's extent, e.g. in the planar border that the base texel was trimmed of).
  double maxDistance = 0.1;
  int threads = 0;  ///< worker threads over the texels; 0 uses every core
};

/// One texel's correspondence.
struct TexelCorrespondence {
  /// The texel's interior vertices: those whose incident faces all belong to this texel (the
  /// rest, on the borders between texels and on mesh boundaries, are not edited).
  std::vector<int> vertices;
  /// Per interior vertex: the base face its corresponding point lies in, −1 for none.
  std::vector<int> baseFace;
  /// Per interior vertex: barycentric coordinates in baseFace (zero when there is none).
  std::vector<Eigen::Vector3d> barycentric;
  Positions registeredBase;       ///< the base texel's vertices after registration, in mesh space
  double rigidResidual = 0;       ///< RMS distance of T_i(base) from the surface (mesh units)
  double registeredResidual = 0;  ///< the same after the non-rigid registration (mesh units)
  int matched = 0;                ///< interior vertices with a correspondence
};

/// The correspondences of every texel, in the order of TexelResult::texels.
struct TexelCorrespondenceResult {
  std::vector<TexelCorrespondence> texels;
  double seconds = 0;
};

/// For each texel i: places the base texel (baseV, baseF, in the reference texel's frame, as
/// TexelResult::baseV is) by texels[i].transform; registers it non-rigidly onto the surface
/// (point-to-point non-rigid ICP with a Laplacian smoothness term whose weight anneals, in the
/// spirit of Amberg, Romdhani & Vetter 2007, with per-vertex translations instead of affine
/// maps); then gives each interior vertex of the texel its closest point on the registered base.
/// Throws InvalidInputError for an empty or invalid base texel, texels whose faces are not in the
/// mesh, or bad options.
[[nodiscard]] TexelCorrespondenceResult computeTexelCorrespondence(const Mesh& mesh, const TexelResult& texels,
                                                                   const Positions& baseV, const Faces& baseF,
                                                                   const TexelCorrespondenceOptions& options = {});

}  // namespace nrg
