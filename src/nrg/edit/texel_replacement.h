// Replacing the base texel of a structure (Sec. 5, "replace or modify"): the change from the old
// base texel to a new one is carried to every texel through its similarity T_i by Laplacian
// surface editing, so each instance keeps its own deformation.
#pragma once

#include "nrg/edit/texel_correspondence.h"
#include "nrg/mesh/mesh.h"
#include "nrg/spectral/laplacian.h"
#include "nrg/texel/texel_extraction.h"

#include <string>
#include <utility>
#include <vector>

namespace nrg {

/// Options of replaceBaseTexel().
struct TexelReplaceOptions {
  TexelCorrespondenceOptions correspondence;  ///< the dense texel-to-base correspondence
  LaplacianOptions laplacian;                 ///< the cotangent operator of the solve and of the base texels
  /// The displacement fades out towards each texel's border, over this fraction of the texel's
  /// depth (the largest distance along edges from its border to a vertex inside), so that a texel
  /// whose shape differs from the base texel's does not fold against its fixed border
  /// (dimensionless, in [0, 1]; 0 = no fading).
  double borderBlend = 0.25;
};

/// The edited surface with its diagnostics.
struct TexelReplaceResult {
  Positions V;                 ///< every vertex, same connectivity as the input; only texel interiors move
  int editedTexels = 0;        ///< texels with at least one vertex in correspondence with the base texel
  int freeVertices = 0;        ///< vertices solved for (the texels' interiors)
  int matchedVertices = 0;     ///< of those, vertices with a corresponding point on the base texel
  double maxDisplacement = 0;  ///< the largest move of a vertex (mesh units)
  double residual = 0;         ///< of the Laplacian solve (LaplacianEditResult::residual)
  TexelCorrespondenceResult correspondence;
  std::vector<std::pair<std::string, double>> timings;  ///< stage → seconds
};

/// Replaces the base texel (oldBaseV, baseF) of `texels` by (newBaseV, baseF), the same connectivity
/// with new positions, both in the reference texel's frame (as TexelResult::baseV). The change
/// d = new − old, interpolated at each texel vertex's corresponding point (see
/// computeTexelCorrespondence()), is mapped by T_i and turned by the least rotation that takes the
/// mapped base texel normal onto the vertex's own normal, so that a bent instance keeps its own
/// shape: a displacement D. The texels' interiors are then solved for the transferred Laplacian
/// coordinates L (x + D), with the texel borders and everything else fixed (Sorkine et al. 2004).
/// New = old reproduces the input. The change should vanish on the base texel's boundary: where it
/// does not, the surface steps at the edge of the base texel's extent. Throws InvalidInputError for
/// mismatched or invalid base texels (see computeTexelCorrespondence()).
[[nodiscard]] TexelReplaceResult replaceBaseTexel(const Mesh& mesh, const TexelResult& texels,
                                                  const Positions& oldBaseV, const Faces& baseF,
                                                  const Positions& newBaseV, const TexelReplaceOptions& options = {});

/// A new base texel of any connectivity (newV, newF, in the same frame as the old one), resampled at
/// the old base texel's vertices: each old vertex moves along the normal of the old base texel's
/// least-squares plane to the nearest point of the new mesh on that line, or, where the line misses
/// it, to the new mesh's closest point. The result has the old base texel's connectivity, for
/// replaceBaseTexel(). Throws InvalidInputError for an empty or invalid mesh.
[[nodiscard]] Positions resampleBaseTexel(const Positions& oldBaseV, const Faces& baseF, const Positions& newV,
                                          const Faces& newF);

}  // namespace nrg
