// Exact polyhedral geodesic distances and shortest paths by window propagation, with a distance
// bound (Chen & Han 1990, with the priority queue and window filtering of Xin & Wang 2009).
#pragma once

#include "nrg/core/radix_heap.h"
#include "nrg/geodesic/surface_point.h"
#include "nrg/mesh/mesh.h"

#include <Eigen/Core>

#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <utility>
#include <vector>

namespace nrg {

/// Options of an exact geodesic propagation.
struct ExactGeodesicOptions {
  /// Propagation stops at this distance (absolute, mesh units); farther vertices are unreachable
  /// (reported as +inf, never as a large number). Infinity propagates over the whole component.
  double maxDistance = std::numeric_limits<double>::infinity();
  /// Two geodesically distinct paths whose lengths differ by less than this are a tie (relative to
  /// the mean edge length). The paper assumes shortest geodesics are unique; ties flag where not.
  double tieTolerance = 1e-6;
  /// Two near-equal paths are a tie only when they are farther apart than this somewhere
  /// (Hausdorff distance, relative to the mean edge length). Closer ones pass a vertex on either
  /// side, as on meshes with mirror symmetries, and are the same curve for the patch stage.
  double tieSeparation = 0.5;
  /// Optional per-vertex mask (#V, not owned; must outlive the run). When set, the run stops as
  /// soon as the distance of the nearest masked vertex other than a source is final, and then
  /// behaves as if bounded at that distance: a nearest-neighbour query that costs what it covers.
  const std::vector<char>* stopAtNearest = nullptr;
  /// Optional per-vertex rank (#V, not owned; must outlive the run), with stopRankBelow: the run
  /// stops as soon as a vertex other than a source whose rank is below stopRankBelow is given a
  /// distance within maxDistance (the length of a path, so that vertex is certainly within the
  /// bound). stoppedEarly() then says so, and the distances are incomplete. This answers "does a
  /// better-ranked vertex lie within the bound?" (non-maximum suppression) at the cost of the
  /// part of the disc covered before the first one is met.
  const std::vector<int>* stopRank = nullptr;
  int stopRankBelow = 0;  ///< see stopRank
};

/// Counters and timing of one propagation.
struct GeodesicStats {
  std::int64_t windowsCreated = 0;     ///< windows that passed the filters and were queued
  std::int64_t windowsPropagated = 0;  ///< windows taken from the queue and propagated
  /// windows discarded as they were made: by Xin and Wang's filter, or wholly dominated on their edge
  std::int64_t windowsFiltered = 0;
  std::int64_t pseudoSources = 0;  ///< saddle or boundary vertices that emitted windows
  int verticesReached = 0;         ///< vertices with a finite distance within the bound
  double seconds = 0;              ///< wall time of the propagation
};

/// One end of a geodesic path.
struct PathEnd {
  /// Unit tangent of the path at this end, pointing along the path away from the end, in the
  /// tangent plane of the end (the vertex-normal plane for a vertex, the face plane otherwise).
  Eigen::Vector3d tangent = Eigen::Vector3d::Zero();
  /// For a vertex end: the intrinsic polar angle of the tangent, in radians in [0, angleSum),
  /// measured from the vertex's reference halfedge (Mesh::vertexHalfedge) in the rotation order
  /// of Mesh::forEachOutgoing, which is clockwise seen from the outward normal.
  /// Scale by 2π / angleSum to compare directions at a vertex with angle defect. -1 otherwise.
  double polarAngle = -1;
  /// For a vertex end: the sum of the corner angles at the vertex (2π where the surface is flat).
  double angleSum = 0;
};

/// A shortest geodesic, as surface points from the source to the target.
struct GeodesicPath {
  std::vector<SurfacePoint> points;  ///< source first, target last; interior points lie on edges or at vertices
  double length = 0;                 ///< equals the geodesic distance (mesh units)
  PathEnd source, target;            ///< tangents at both ends
  bool tie = false;                  ///< another, distinct path has nearly the same length
};

/// Exact geodesic distances from one or several sources, with a bound. Keeps its buffers across
/// runs, so a propagator per thread serves many sources. The per-mesh precomputation (edge
/// lengths, unfolded corners, vertex angle sums) is built by the mesh's first propagator and
/// kept with the mesh (Mesh::derived), so later propagators of that mesh, in any thread, start at
/// once (stanford-dragon-50k: 0.1 s for the first, 0.2 ms after). Not thread-safe; the mesh
/// must outlive it.
class GeodesicPropagator {
 public:
  /// Takes the per-mesh data from the mesh (building it on the mesh's first use) and sizes the buffers.
  explicit GeodesicPropagator(const Mesh& mesh);

  /// Propagates from the given sources (vertices, or points in faces; an edge point is taken as a
  /// point of an adjacent face). Throws InvalidInputError for an empty source list or bad ids.
  void propagate(const std::vector<SurfacePoint>& sources, const ExactGeodesicOptions& options = {});
  /// Propagates from one vertex.
  void propagate(int sourceVertex, const ExactGeodesicOptions& options = {});

  /// Geodesic distance of vertex v from the nearest source, +inf beyond the bound.
  [[nodiscard]] double distance(int v) const;
  /// Distances of all vertices (#V), +inf beyond the bound.
  [[nodiscard]] Eigen::VectorXd distances() const;
  /// Distance of any surface point, +inf beyond the bound.
  [[nodiscard]] double distance(const SurfacePoint& p) const;
  /// True when vertex v is reached by two distinct paths of nearly equal length that are farther
  /// apart than ExactGeodesicOptions::tieSeparation (this traces both paths).
  [[nodiscard]] bool hasTie(int v) const;
  /// The vertices within the bound, in increasing id order.
  [[nodiscard]] std::vector<int> reachedVertices() const;

  /// The shortest path to vertex v. Throws InvalidInputError when v is beyond the bound.
  [[nodiscard]] GeodesicPath pathTo(int v) const;
  /// The shortest path to a surface point. Throws InvalidInputError when it is beyond the bound.
  [[nodiscard]] GeodesicPath pathTo(const SurfacePoint& p) const;

  /// A finished run from one source vertex, detached from its propagator: its windows and the
  /// distances and parents of the vertices it reached. Path tracing and meet() need nothing else,
  /// so many runs can be kept at a few hundred kB each (a bounded run) and met pairwise later.
  class Tree;
  /// Detaches the last run. It must have had exactly one source, a vertex (else InvalidInputError).
  [[nodiscard]] Tree snapshot() const;
  /// The shortest path between the sources of two detached runs on this mesh, found where their
  /// distance fields meet: the minimum of d_a + d_b over the vertices and the edge points both runs
  /// reached, and the path joined from both halves. Exact when some point of the shortest path
  /// within half the longest edge of its midpoint's face from the midpoint is within both runs'
  /// bounds (the caller's guarantee: each bound ≥ d/2 + ℓ/2). Returns no path when the minimum is
  /// not below `options.maxDistance`. The tie flag is set when another meeting within
  /// `options.tieTolerance` lies on a path farther than `options.tieSeparation` from this one
  /// (both relative to the mean edge length). That is symmetric in a and b, and also catches
  /// near-equal paths that reach the far end from one side, which hasTie() there does not.
  [[nodiscard]] std::optional<GeodesicPath> meet(const Tree& a, const Tree& b,
                                                 const ExactGeodesicOptions& options) const;

  /// Counters of the last propagation.
  [[nodiscard]] const GeodesicStats& stats() const { return stats_; }
  /// The last run met a vertex ranked below ExactGeodesicOptions::stopRankBelow within its bound
  /// and stopped there (its distances are then incomplete).
  [[nodiscard]] bool stoppedEarly() const { return stoppedEarly_; }
  /// The mesh this propagator works on.
  [[nodiscard]] const Mesh& mesh() const { return mesh_; }
  /// Sum of the corner angles at each vertex (#V, radians).
  [[nodiscard]] const std::vector<double>& angleSums() const { return angleSum_; }
  /// The intrinsic polar angle at tail(h) of the direction of halfedge h, in [0, angleSum]
  /// (radians, clockwise seen from the outward normal: the convention of PathEnd::polarAngle). A boundary vertex's
  /// outgoing boundary halfedge is at 0 and its other boundary edge at the angle sum.
  [[nodiscard]] double polarAngle(int h) const { return edgePolar(h); }

 private:
  struct Window {
    int h;          // interior halfedge; the window lies on its edge and propagates into face(h)
    double b0, b1;  // interval along h, from tail(h), in [0, length(h)]
    double sx, sy;  // pseudo-source, unfolded into the frame of h (tail at 0, head at (L,0), sy <= 0)
    double sigma;   // distance at the pseudo-source
    int parent;     // window this one came from, or -1 (emitted by a (pseudo-)source)
    int origin;     // emitting vertex (>= 0) or -(k + 1) for face-point source k
  };
  struct Parent {
    int window = -1;  // the window that set the distance, or -1
    int vertex = -1;  // else the (pseudo-)source vertex it came straight from, or -1
    int source = -1;  // else the face-point source index
  };
  struct Candidate {  // the best way to a surface point found by bestInFace()
    double distance;
    Parent parent;
  };

  struct LiveState;
  struct TreeState;
  /// One end of a meeting: a vertex the run reached, or the point where the meeting segment
  /// crosses the edge of a window of the run (edge parameter t from edgeVertices(edge).first).
  struct MeetingEnd {
    int vertex = -1, window = -1, edge = -1;
    double t = 0;
  };
  /// Two runs meet at a vertex (a.vertex == b.vertex), or on a straight segment inside a face from
  /// the first run's end to the second's.
  struct Meeting {
    double distance;
    MeetingEnd a, b;
  };
  /// The frame of halfedge h in that of halfedge 3f of its face f: its origin and x axis.
  [[nodiscard]] std::pair<Eigen::Vector2d, Eigen::Vector2d> faceFrameOf(int h) const;
  /// A point given in the frame of halfedge h, in the frame of halfedge 3f of its face f.
  [[nodiscard]] Eigen::Vector2d toFaceFrame(int h, const Eigen::Vector2d& p) const;
  /// The inverse of toFaceFrame().
  [[nodiscard]] Eigen::Vector2d fromFaceFrame(int h, const Eigen::Vector2d& p) const;
  [[nodiscard]] GeodesicPath joinAt(const Tree& a, const Tree& b, const Meeting& m) const;
  /// The points of the path from the source to `target`, back along the parents from `start`.
  template <class State>
  [[nodiscard]] std::vector<SurfacePoint> tracePoints(const State& state, const Parent& start,
                                                      const SurfacePoint& target) const;
  [[nodiscard]] GeodesicPath finishPath(std::vector<SurfacePoint> points, double length, bool tie) const;

  void reset();
  void touch(int v);
  template <class PolarFn>
  void offer(int v, double distance, const Parent& parent, PolarFn&& polarOfCandidate);
  void emitFromVertex(int v);
  void emitFromFacePoint(int k);
  void pushWindow(const Window& input);
  void propagateWindow(int id);
  [[nodiscard]] bool useless(const Window& w) const;
  [[nodiscard]] double windowKey(const Window& w) const;
  [[nodiscard]] double halfedgeLength(int h) const { return length_[mesh_.edge(h)]; }
  [[nodiscard]] double polarOf(int v, int f, const Eigen::Vector3d& d) const;
  /// The polar angle at v of the direction back along the path that parent p gives v.
  [[nodiscard]] double arrivalPolar(int v, const Parent& p) const;
  /// The polar angle at corner v of face(h) of the direction d, given in the 2D frame of h.
  [[nodiscard]] double polarInFrame(int h, int v, const Eigen::Vector2d& d) const;
  [[nodiscard]] double edgePolar(int h) const { return mesh_.isBoundaryHalfedge(h) ? 0.0 : polarAt_[h]; }
  [[nodiscard]] PathEnd vertexEnd(int v, const Eigen::Vector3d& toward) const;
  [[nodiscard]] GeodesicPath trace(const Parent& start, const SurfacePoint& target, double length, bool tie) const;
  void buildFaceIndex() const;
  [[nodiscard]] Candidate bestInFace(int f, const Eigen::Vector3d& q) const;

  const Mesh& mesh_;
  // The per-mesh data, built once per mesh and shared by its propagators (Mesh::derived).
  struct Geometry;
  std::shared_ptr<const Geometry> geometry_;
  const std::vector<double>& length_;  // per edge
  const std::vector<double>& cx_;      // per interior halfedge: the opposite corner in its frame,
  const std::vector<double>& cy_;      // (cx, cy) with the halfedge along +x from the origin
  // Per interior halfedge h, at 3h + k: the direction angle in h's frame of the side leaving its
  // tail (k = 0, the tail's corner angle), its head (k = 1) and its third corner (k = 2).
  const std::vector<double>& frameAngle_;
  const std::vector<double>& angleSum_;  // per vertex
  const std::vector<double>& polarAt_;   // per interior halfedge: polar angle of its direction at its tail
  const std::vector<char>& pseudo_;      // per vertex: saddle or boundary (geodesics may bend there)
  double meanEdge_ = 0;

  // Per-run state (reset through touched_ so bounded runs cost what they reach).
  ExactGeodesicOptions options_;
  std::vector<SurfacePoint> sources_;
  std::vector<double> dist_;
  std::vector<Parent> parent_;
  std::vector<char> tie_, emitted_, isSource_, inTouched_;
  std::vector<Parent> tieParent_;  // per vertex with tie_: the other near-equal path
  std::vector<int> touched_;
  std::vector<Window> windows_;
  // A window as its edge sees it, in the frame of the edge's first halfedge: kept per edge in one
  // contiguous list, so that the dominance scans of pushWindow() read no Window.
  struct EdgeEntry {
    double lo, hi;       // interval (lo == hi once trimmed away)
    double sigma, a, p;  // distance sigma + sqrt((x - a)^2 + p)
    int id;              // window id
    int propagated;      // the window has been propagated: it is no longer trimmed
  };
  std::vector<int> entryIndex_;                      // per window: its place in its edge's list
  std::vector<std::vector<EdgeEntry>> edgeWindows_;  // per edge: its windows (both directions)
  std::vector<int> touchedEdges_;
  std::vector<int> overlapScratch_;  // pushWindow: the edge's entries that overlap the new window
  RadixHeap<int> queue_;             // by distance key: window id >= 0, vertex event -(v + 1)
  GeodesicStats stats_;
  double tolerance_ = 0;       // absolute slack of the filters (safe direction: keeps more windows)
  double stopBest_ = 0;        // with options_.stopAtNearest: the best distance of a masked vertex so far
  bool stoppedEarly_ = false;  // with options_.stopRank: a better-ranked vertex was met within the bound
  // Windows by the face they propagate into, built on the first point query after a run.
  mutable bool faceIndexBuilt_ = false;
  mutable std::vector<int> faceWindowStart_, faceWindowIds_;
};

class GeodesicPropagator::Tree {
 public:
  /// The source vertex (−1 for an empty tree).
  [[nodiscard]] int source() const { return source_; }
  /// Heap memory held (bytes).
  [[nodiscard]] std::size_t bytes() const;

 private:
  friend class GeodesicPropagator;
  int source_ = -1;
  std::vector<Window> windows_;  // every window of the run, by id
  // The faces that windows propagate into or that have a reached corner, increasing; per face,
  // the windows that propagate into it (ids, from faceStart_[k] to faceStart_[k + 1] in
  // faceWindows_) and the least distance these windows and the reached corners give in it.
  std::vector<int> faces_, faceStart_, faceWindows_;
  std::vector<double> faceLow_;
  [[nodiscard]] double distanceOf(int v) const;  // +inf when not reached
  std::vector<int> vertices_;                    // reached vertices, increasing
  std::vector<double> dist_;                     // per entry of vertices_
  std::vector<Parent> parent_;                   // per entry of vertices_
};

/// Distances (and tie flags) of one propagation, for callers that need no paths.
struct ExactGeodesicResult {
  Eigen::VectorXd distance;  ///< #V, +inf beyond the bound
  std::vector<char> tie;     ///< #V, 1 where two distinct paths nearly tie
  GeodesicStats stats;
};

/// Exact geodesic distances from the given sources (see GeodesicPropagator).
[[nodiscard]] ExactGeodesicResult computeExactGeodesic(const Mesh& mesh, const std::vector<SurfacePoint>& sources,
                                                       const ExactGeodesicOptions& options = {});

}  // namespace nrg
