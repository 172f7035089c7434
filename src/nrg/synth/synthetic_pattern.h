// Synthetic near-regular patterns with ground truth: the surfaces of the robustness study of
// Huang, Guibas & Mitra 2014, Sec. 5 (Fig. 13–14).
#pragma once

#include "nrg/mesh/mesh.h"

#include <string>
#include <vector>

namespace nrg {

/// The lattice type of a synthetic pattern.
enum class SyntheticLattice { Tri, Quad };

/// Options of makeSyntheticPattern(). Lengths are relative to the pattern's spacing s (the mean
/// distance between neighbouring elements before they are moved).
struct SyntheticPatternOptions {
  /// Genus of the surface, 0 to 3: a sphere (an icosahedral tri lattice, or a cube's 3 × 3 quads
  /// per face), a thin torus (16 × 4 quads, or 13 × 4 staggered triangles, regular in its
  /// conformal coordinates), or 2 or 3 such tori in a row, joined where they face each other by a
  /// short tube in place of a face of each (the lattice is the torus's but at the tubes' corners).
  int genus = 1;
  SyntheticLattice lattice = SyntheticLattice::Quad;
  double extra = 0;     ///< (i) extra elements at random places, a fraction of the true ones (1 = 100%)
  double delta = 0;     ///< (ii) each element moved in a random direction by a distance in [0, delta] (× s)
  double minScale = 1;  ///< (iii) each element scaled by a random factor in [minScale, 1] (in (0, 1])
  double noise = 0;     ///< (iv) normal noise: standard deviation as a fraction of the bounding-box diagonal
  double crop = 0;      ///< (v) a contiguous fraction of the elements removed, in [0, 1)
  unsigned seed = 1;    ///< random seed; the same options and seed give the same surface
  int refinement = 12;  ///< mesh cells per lattice edge (≥ 4): the fine mesh's resolution
  /// Height of an element of scale 1 (× s). Steeper bumps bend the shortest geodesics between
  /// elements: on the torus the true quads' corners were off 90° by a median 18° and up to 50° at
  /// 0.25, against 12° and 27° at 0.1.
  double bumpHeight = 0.1;
  double bumpWidth = 0.18;  ///< Gaussian σ of an element of scale 1 (× s)
};

/// A synthetic surface with its ground truth. Vertex ids index `mesh`.
struct SyntheticPattern {
  Mesh mesh;
  int genus = 0;
  SyntheticLattice lattice = SyntheticLattice::Quad;
  double spacing = 0;  ///< s: the mean distance between neighbouring lattice points (mesh units)
  /// The true elements (after moving, and without the cropped ones): the ground-truth location
  /// points, as mesh vertices.
  std::vector<int> locationPoints;
  /// The ground-truth patches: the lattice faces whose corners all survived the crop, as corner
  /// vertex ids in loop order (3 or 4).
  std::vector<std::vector<int>> patches;
  std::vector<int> extraPoints;  ///< the vertices of the extra elements
  /// Every element's vertex, true and extra, in random order: the samples file.
  std::vector<int> samples;
  std::vector<double> scales;  ///< the scale of each element of `samples`, in its order
};

/// Builds a smooth surface of the given genus carrying a tri or quad lattice of Gaussian bumps,
/// then applies the modifications (i)–(v) of Sec. 5. Throws InvalidInputError for options out of
/// range.
[[nodiscard]] SyntheticPattern makeSyntheticPattern(const SyntheticPatternOptions& options = {});

/// "tri" or "quad".
[[nodiscard]] std::string latticeName(SyntheticLattice lattice);

}  // namespace nrg
