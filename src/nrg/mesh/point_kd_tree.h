// A nanoflann kd-tree over the rows of a #N×3 position matrix (internal to the library's .cpp
// files; nanoflann stays out of the public headers).
#pragma once

#include "nrg/mesh/mesh.h"

#include <nanoflann.hpp>

#include <cstddef>

namespace nrg::detail {

/// nanoflann's dataset adaptor for a Positions matrix, which must outlive it.
struct PositionCloud {
  const Positions& P;
  [[nodiscard]] std::size_t kdtree_get_point_count() const { return static_cast<std::size_t>(P.rows()); }
  [[nodiscard]] double kdtree_get_pt(std::size_t i, std::size_t d) const {
    return P(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(d));
  }
  template <class Box>
  bool kdtree_get_bbox(Box& /*box*/) const {
    return false;
  }
};

/// Euclidean (squared L2) kd-tree over a PositionCloud.
using PositionTree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, PositionCloud>,
                                                         PositionCloud, 3, std::size_t>;

}  // namespace nrg::detail
