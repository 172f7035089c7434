// Whether two candidate curves meet away from their common ends: validity condition (i) of
// Definition 2 (Sec. 3.1(b)) for the loops built from them.
#pragma once

#include "nrg/geodesic/surface_point.h"
#include "nrg/mesh/mesh.h"

#include <Eigen/Core>
#include <vector>

namespace nrg {

/// Answers "do curves i and j share a point other than a common end?" for polylines of surface
/// points (vertex and edge points; consecutive points in a common face). Touching counts as
/// meeting, and so does running along a common stretch. Each query costs O(|i| + |j|) after an
/// O(total curve length) precomputation. Thread-safe for queries.
class CurveIntersectionTester {
 public:
  /// Splits every curve into per-face segments (the mesh is only read here).
  CurveIntersectionTester(const Mesh& mesh, const std::vector<std::vector<SurfacePoint>>& curves);
  /// True when curves i and j meet anywhere except at a mesh vertex that ends both.
  [[nodiscard]] bool meet(int i, int j) const;

 private:
  struct Segment {
    int face;              // the segment lies in this face (or on its boundary)
    Eigen::Vector2d p, q;  // ends, as barycentric coordinates (b1, b2) in the face
    int pv, qv;            // mesh vertex at each end, or -1
  };
  struct Curve {
    std::vector<Segment> segments;  // sorted by face
    std::vector<int> vertices;      // mesh vertices the curve passes through or ends at, sorted
    int first = -1, last = -1;      // end vertices (-1 when an end is not a vertex)
  };
  std::vector<Curve> curves_;
};

}  // namespace nrg
