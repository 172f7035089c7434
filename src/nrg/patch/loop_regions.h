// Region growing for perturbed loops (Sec. 3.1(c)-(d)): the left and right face sets F_L, F_R of
// a closed trace of mesh edges, and the inside (the side with the smaller area).
#pragma once

#include "nrg/mesh/mesh.h"

#include <vector>

namespace nrg {

/// Outcome of growing the two sides of a perturbed loop.
enum class LoopRegionStatus {
  Ok,             ///< F_L and F_R are disjoint, cover the loop's component and are both non-empty
  NotAdjacent,    ///< two consecutive loop vertices are not joined by a mesh edge
  Degenerate,     ///< after cancelling edges run both ways, an edge is still run twice (or none is left)
  NotSeparating,  ///< the two sides meet: the loop does not separate the surface (Definition 2(ii)-(iii))
  EmptySide,      ///< one side has no face (Sec. 3.1(d): such loops are discarded)
};

/// The two sides of a perturbed loop.
struct LoopRegions {
  LoopRegionStatus status = LoopRegionStatus::Ok;
  std::vector<int> inside;   ///< faces of the smaller-area side, sorted (empty unless Ok)
  bool insideIsLeft = true;  ///< the inside is F_L of the loop as given (else reverse the loop)
  double insideArea = 0;     ///< mesh units²
  double outsideArea = 0;    ///< area of the other side (the rest of the loop's component)
};

/// Grows F_L and F_R of closed vertex loops with the loop's edges as barriers. Keeps its scratch
/// buffers, so one grower per thread serves many loops at a cost of about twice the inside's
/// size: both sides grow in lockstep and the growth stops when one side is closed.
class LoopRegionGrower {
 public:
  /// Precomputes face areas and components. The mesh must outlive the grower.
  explicit LoopRegionGrower(const Mesh& mesh);
  /// The sides of the closed loop v_0 v_1 … v_{n−1} (v_n = v_0). Consecutive repeats are skipped;
  /// an edge run in both directions cancels (the loop is taken as a 1-chain). F_L is seeded with
  /// the faces on the left of the remaining edges (the face of each halfedge), F_R with those on
  /// the right; each grows by breadth-first search across non-barrier edges (Proposition 1).
  [[nodiscard]] LoopRegions grow(const std::vector<int>& loop);

 private:
  const Mesh& mesh_;
  std::vector<double> faceArea_;
  std::vector<int> faceComponent_;
  std::vector<double> componentArea_;
  std::vector<int> componentFaces_;
  // Scratch.
  std::vector<int> coef_;  // per edge: net number of times the loop runs it along edgeHalfedge(e)
  std::vector<int> touchedEdges_;
  std::vector<unsigned> stamp_;  // per face: run stamp of the label
  std::vector<char> side_;       // per face: 1 = left, 2 = right (valid when stamp_ is current)
  unsigned run_ = 0;
  std::vector<int> queue_[2];
};

}  // namespace nrg
