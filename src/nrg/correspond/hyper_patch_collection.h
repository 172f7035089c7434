// The hyper-patch collection H̄ = (H̄_V, H̄_C, H̄_P) between two surfaces (Huang, Guibas & Mitra
// 2014, Sec. 4.2, Fig. 11): hyper-vertices pair samples of S and T that are near in descriptor
// space, hyper-curves pair candidate curves of similar length, and hyper-patches pair candidate
// triangles of S and T whose corners and orientations match. It fills the same abstract
// PatchCollection the LP stage solves for structure detection.
#pragma once

#include "nrg/mesh/mesh.h"
#include "nrg/patch/candidate_stage.h"
#include "nrg/patch/patch_collection.h"

#include <Eigen/Core>

#include <cstdint>
#include <vector>

namespace nrg {

/// Options of buildHyperPatchCollection().
struct HyperPatchOptions {
  /// Hyper-vertices per source sample: its nearest target samples in descriptor space (the
  /// paper's 20).
  int neighbours = 20;
  /// A hyper-curve ((v1, v2), (v1', v2')) needs |g_S(v1, v2) − g_T(v1', v2')/s| below this times
  /// the mean sample spacing of the two shapes (the paper's 2), s the target's scale.
  double curveTolerance = 2.0;
  /// Compare lengths with the target scaled to the source's area: s = sqrt(area_T / area_S)
  /// (else s = 1). The descriptors are scale-invariant, so the curves must be too.
  bool normalizeScale = true;
  /// σ of the hyper-patch weight (absolute, mesh units). 0 uses the paper's choice, half the
  /// largest hyper-curve deviation.
  double sigma = 0;
  /// Multiply the weight by the descriptor agreement exp(−max_k δ_k² / 2τ²) over the three
  /// hyper-vertices, δ_k their descriptor distance and τ the median δ of all hyper-vertices (the
  /// paper weighs candidates by HKS maps, Fig. 10). Without it a structure turned by a symmetry of
  /// the shape scores as high as the right one.
  bool descriptorWeight = true;
  /// Keep a hyper-patch only when it is among the this-many best weighted ones of its source
  /// triangle and of its target triangle (ties kept); 0 keeps all. Bounds the LP, which otherwise
  /// grows with the square of the neighbours.
  int maxPerTriangle = 6;
  /// The program's cells (where uniqueness holds, eq. 13's F*, the paper's "uniform face
  /// samples"): the faces whose centroids form a Poisson-disk sample of each shape with this
  /// radius, relative to its d_s; a hyper-patch covers the sampled faces inside its two
  /// triangles. 0 makes every face a cell. A few cells per triangle keep overlapping selections
  /// out with far fewer nonzeros than all faces, and make the program's size independent of the
  /// mesh resolution. On three SCAPE pairs (12,500 vertices) 0.25 took 87 s per pair against
  /// 302 s with every face, at a mean error of 0.180 against 0.203 (65 % against 64 % under
  /// 0.25); on three TOSCA wolf pairs (4,344 vertices) 0.038 against 0.034, 43 s against 58 s.
  /// 0.4 lets too much overlap through (the wolves: 0.064).
  double cellSpacing = 0.25;
};

/// A pair of samples (v, v'): indices into the source's and the target's candidate samples.
struct HyperVertex {
  int source = -1, target = -1;
};

/// A pair of candidate curves joining two hyper-vertices, oriented from the smaller hyper-vertex id.
struct HyperCurve {
  int a = -1, b = -1;     ///< hyper-vertex ids, a < b
  int sourceCurve = -1;   ///< candidate curve of S between the two source samples
  int targetCurve = -1;   ///< candidate curve of T between the two target samples
  double deviation = 0;   ///< d((c, c')) = |g_S − g_T| (mesh units)
  bool boundary = false;  ///< either curve runs along a mesh boundary
};

/// A pair of candidate triangles with matching corners and orientations.
struct HyperPatch {
  int sourcePatch = -1;  ///< index into the source's triangle candidates
  int targetPatch = -1;  ///< index into the target's triangle candidates
  /// The target corner that pairs with source corner 0: target corner (k + rotation) % 3 pairs
  /// with source corner k.
  int rotation = 0;
  int corners[3] = {-1, -1, -1};  ///< hyper-vertex ids in loop order (inside on the left on both shapes)
  /// w = exp(−max d² / 2σ²) over its three hyper-curves (times the descriptor agreement, see
  /// HyperPatchOptions::descriptorWeight)
  double score = 0;
};

/// Counters of the construction.
struct HyperPatchStats {
  std::int64_t pairsTried = 0;     ///< (source triangle, target triangle, rotation) with matching hyper-vertices
  std::int64_t curveRejected = 0;  ///< of those, a corner pair without a hyper-curve
  std::int64_t pruned = 0;         ///< of the rest, out-weighted on a triangle (maxPerTriangle)
  std::int64_t hyperPatches = 0;
  double seconds = 0;
};

/// The hyper-patch collection and the PatchCollection the LP sees. Its vertices are the
/// hyper-vertices (label = hyper-vertex id), its curves the hyper-curves, its cells the sampled
/// faces of S (see HyperPatchOptions::cellSpacing; ids [0, #cells_S)) followed by those of T
/// (ids #cells_S + c), in two uniqueness groups. With cellSpacing 0 the cells are the faces
/// themselves; with a positive one a triangle too thin to hold a sampled centroid has no cell on
/// that side, and so no uniqueness there.
struct HyperPatchCollection {
  std::vector<HyperVertex> vertices;
  std::vector<HyperCurve> curves;
  std::vector<HyperPatch> patches;
  PatchCollection collection;  ///< incidences built
  double sigma = 0;            ///< σ used (source units)
  double spacing = 0;          ///< the mean of the two shapes' d_s, in source units
  double scale = 1;            ///< target lengths per source length (see normalizeScale)
  HyperPatchStats stats;
};

/// Builds H̄ from the candidate stages of S and T (each with a Triangle pattern set first) and
/// per-sample descriptors (#samples × k on each shape, same k). Throws InvalidInputError when the
/// shapes have no triangle candidates or the descriptors do not match the samples.
/// `fixedTarget`, when not empty, has one entry per source sample: a target sample index that the
/// source sample pairs with alone (a landmark of an earlier round), or −1 for its descriptor
/// neighbours.
[[nodiscard]] HyperPatchCollection buildHyperPatchCollection(
    const Mesh& source, const CandidateResult& sourceCandidates, const Eigen::MatrixXd& sourceDescriptors,
    const Mesh& target, const CandidateResult& targetCandidates, const Eigen::MatrixXd& targetDescriptors,
    const HyperPatchOptions& options = {}, const std::vector<int>& fixedTarget = {});

}  // namespace nrg
