// Taubin's λ|μ smoothing: a low-pass filter of the vertex positions that removes noise at the
// scale of a few edges without the shrinkage of Laplacian smoothing (Taubin 1995).
#pragma once

#include "nrg/mesh/mesh.h"

#include <vector>

namespace nrg {

/// The weights of the umbrella operator's average.
enum class SmoothingWeights {
  Uniform,  ///< every neighbour alike: robust to any triangle shape, but it evens out the edge lengths, moving vertices
            ///< along the surface
  Cotan,  ///< cot α + cot β of each edge (clamped at 0), normalized: exact on flat parts, so vertices move little along
          ///< the surface; needs triangles that are not degenerate (noise can make them so)
};

/// Options of computeTaubinSmoothing().
struct TaubinSmoothingOptions {
  SmoothingWeights weights = SmoothingWeights::Uniform;
  /// λ|μ step pairs. Each pair damps the umbrella Laplacian's frequency k (in [0, 2]) by
  /// (1 − λk)(1 − μk); a pair reaches about one edge further, so N pairs smooth over about √N
  /// mean edge lengths. 0 returns the positions unchanged.
  int iterations = 10;
  /// When > 0, stop before `iterations` once meshRoughness() of the result is at most this
  /// (checked after each pair).
  double targetRoughness = 0;
  /// The shrinking step λ, in (0, 1). Taubin's value.
  double lambda = 0.6307;
  /// The pass-band frequency k_PB = 1/λ + 1/μ, in (0, 1): frequencies below it are kept, which
  /// sets the inflating step μ = 1 / (k_PB − 1/λ) < −λ. Taubin's 0.1.
  double passBand = 0.1;
  /// Per vertex, 1 to keep it where it is, as the boundary vertices are kept (a region smoothed
  /// into fixed surroundings). Empty: only the boundary is kept. Else one entry per vertex.
  std::vector<char> fixed;
};

/// The roughness of a surface, a measure of per-vertex noise that smooth curvature does not
/// reach: at each interior vertex, d_v is the normal component of the umbrella vector (the
/// one-ring's mean minus the vertex, a curvature estimate); the roughness is the root mean square
/// of d_v minus its mean over the interior neighbours, divided by the mean edge length. Smooth
/// curvature, however strong, changes little from a vertex to the next; per-vertex normal noise
/// of standard deviation σ gives about σ/h. Measured: 0.002–0.075 on every mesh in
/// ../shared/data, at most 0.056 on the clean synthetic patterns and 0.18 on a coarse genus-2
/// surface with sharp creases, and 0.46–0.65 on the synthetic patterns with 1% noise. 0 for a
/// mesh without interior vertices.
[[nodiscard]] double meshRoughness(const Mesh& mesh);
[[nodiscard]] double meshRoughness(const Mesh& mesh, const Positions& V);

/// The smoothed positions with what the filter did.
struct TaubinSmoothingResult {
  Positions V;                  ///< #V×3, in the mesh's vertex order
  double maxDisplacement = 0;   ///< the largest distance a vertex moved (mesh units)
  double meanDisplacement = 0;  ///< the mean distance moved (mesh units)
  int iterations = 0;           ///< λ|μ pairs run
  double roughnessBefore = 0;   ///< meshRoughness() of the input (computed when targetRoughness > 0)
  double roughness = 0;         ///< meshRoughness() of the result (computed when targetRoughness > 0)
};

/// Smooths the positions by λ|μ steps of the umbrella operator (the weighted mean of the one-ring
/// minus the vertex). Boundary vertices stay fixed: a small loop (a one-face hole) smoothed as a
/// curve would collapse. The connectivity is untouched: a Mesh(result.V, mesh.F()) has the same
/// vertex, edge, halfedge and face ids. Throws InvalidInputError for a negative iteration count
/// or target roughness, λ outside (0, 1), k_PB outside (0, 1), a `fixed` mask of another size than
/// the vertex count, or a λ and k_PB whose pair gain (1 − 2λ)(1 − 2μ) at the highest frequency is
/// below −1 (the filter would diverge).
[[nodiscard]] TaubinSmoothingResult computeTaubinSmoothing(const Mesh& mesh,
                                                           const TaubinSmoothingOptions& options = {});

}  // namespace nrg
