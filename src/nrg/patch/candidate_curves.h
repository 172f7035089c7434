// Candidate curves C of Sec. 3.1(a): the shortest geodesic (Xin & Wang 2009) between every pair of
// samples closer than d_max, or the shorter way along the boundary when both samples lie on one
// boundary loop; with each curve's perturbation onto mesh edges (Sec. 3.1(c)).
#pragma once

#include "nrg/geodesic/exact_geodesic.h"
#include "nrg/mesh/mesh.h"

#include <Eigen/Core>
#include <cstdint>
#include <utility>
#include <vector>

namespace nrg {

/// Options of computeCandidateCurves().
struct CandidateCurveCache;

struct CandidateCurveOptions {
  /// d_max: the longest curve kept (absolute, mesh units; the paper uses 3 d_s). Required > 0.
  double maxDistance = 0;
  /// Two distinct shortest paths whose lengths differ by less than this are a tie and the pair is
  /// dropped (relative to the mean edge length; see ExactGeodesicOptions::tieTolerance).
  double tieTolerance = 1e-6;
  int threads = 0;  ///< worker threads of the geodesic propagations; 0 uses every core
  /// Find each pair's geodesic where the runs of both ends meet, each run bounded at d_max/2
  /// (computePairwiseGeodesics; with a cache, the first call then propagates the whole pool).
  /// False: one run to d_max per sample, the pair found from one end (the reference method).
  /// Both give the same curves up to paths of equal length within the tie separation; meeting
  /// in the middle also drops as ties the mirror-image pairs whose paths reach the far end from
  /// one side, which one run there does not see (GeodesicPropagator::meet).
  bool meetInTheMiddle = true;
  /// Optional (not owned): curves of earlier calls on the same mesh, reused where one end was
  /// propagated then; only vertices never propagated before are propagated (with meetInTheMiddle,
  /// all of the pool's at the first call). Every call on one cache must use the d_max and tie
  /// tolerance of its first.
  CandidateCurveCache* cache = nullptr;
};

/// One candidate curve between two samples.
struct CandidateCurve {
  int a = -1, b = -1;                ///< sample indices (into CandidateCurveSet::samples), a < b: oriented a → b
  bool boundary = false;             ///< runs along the mesh boundary (Sec. 3.1(a)(ii)); else a shortest geodesic
  double length = 0;                 ///< mesh units
  std::vector<SurfacePoint> points;  ///< the polyline from sample a to sample b
  PathEnd endA, endB;                ///< tangents and intrinsic polar angles at a and at b
  /// The perturbed curve c' (Sec. 3.1(c)): mesh vertices from a to b, consecutive ones joined by
  /// a mesh edge. Each edge point snaps to the nearer end of its edge (ties to the smaller id).
  std::vector<int> snapped;
};

/// What one propagated source found for one pool vertex within d_max.
struct CandidateCurveRecord {
  enum class Kind { Curve, Tie, TooLong } kind = Kind::Curve;  ///< a curve, a tie (dropped), a long boundary curve
  CandidateCurve curve;  ///< with a, b the mesh vertices of the source and the target (Kind::Curve)
};

/// Curves between the vertices of a sample pool, kept across calls of computeCandidateCurves()
/// whose samples are drawn from the pool (the rounds of progressive refinement, Sec. 4.1). A
/// propagated source records its result for every pool vertex within d_max that no earlier or
/// same-call source records, so each pair in range is found once, from one of its ends.
struct CandidateCurveCache {
  /// `pool`: every vertex that may be a sample in a later call. Throws InvalidInputError for a
  /// vertex outside the mesh.
  CandidateCurveCache(int numVertices, const std::vector<int>& pool);
  /// Records held, over all sources (one per pair in range with a propagated end).
  [[nodiscard]] std::size_t size() const;
  std::vector<char> inPool;      ///< #V
  std::vector<char> propagated;  ///< #V: sources already propagated
  /// #V: per source vertex, (target vertex, record) for the targets it recorded
  std::vector<std::vector<std::pair<int, CandidateCurveRecord>>> records;
  /// d_max and tie tolerance of the first call (0 before it); later calls must use the same.
  double maxDistance = 0, tieTolerance = 0;
};

/// Counters of the curve stage.
struct CandidateCurveStats {
  std::int64_t pairsInRange = 0;     ///< sample pairs with geodesic distance < d_max
  std::int64_t tiesDropped = 0;      ///< of those, pairs without a unique shortest geodesic (dropped)
  std::int64_t boundaryTooLong = 0;  ///< pairs on one boundary loop whose boundary curve is ≥ d_max
  std::int64_t interiorCurves = 0;
  std::int64_t boundaryCurves = 0;
  std::int64_t propagations = 0;  ///< geodesic propagations run (fewer than the samples with a cache)
  std::int64_t windows = 0;       ///< geodesic windows created, over all propagations
  /// Meeting in the middle: memory of the runs kept at once, at the peak (bytes).
  std::int64_t peakRunBytes = 0;
  /// Meeting in the middle gave way to one run to d_max per vertex (its memory budget).
  bool fullRuns = false;
  double seconds = 0;  ///< wall time, geodesics included
};

/// The candidate curves and the graph G = (V_s, C).
struct CandidateCurveSet {
  std::vector<int> samples;            ///< mesh vertex of each sample
  std::vector<CandidateCurve> curves;  ///< sorted by (a, b)
  /// Per sample: (other sample, curve id), sorted by the other sample.
  std::vector<std::vector<std::pair<int, int>>> adjacency;
  double maxDistance = 0;  ///< the d_max used
  CandidateCurveStats stats;
};

/// Computes the candidate curves between the given sample vertices (distinct, in range; else
/// InvalidInputError). The result does not depend on the thread count.
[[nodiscard]] CandidateCurveSet computeCandidateCurves(const Mesh& mesh, const std::vector<int>& samples,
                                                       const CandidateCurveOptions& options);

/// The perturbed curve of a polyline of surface points (Sec. 3.1(c)): vertex points stay, edge
/// points snap to the nearer end of their edge (the smaller vertex id at t = 0.5), repeats are
/// dropped. Face points are not allowed (InvalidInputError).
[[nodiscard]] std::vector<int> snapToMeshEdges(const Mesh& mesh, const std::vector<SurfacePoint>& points);

}  // namespace nrg
