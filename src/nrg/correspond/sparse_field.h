// A bounded distance field stored sparsely, shared by the correspondence's consensus test and the
// map's extension.
#pragma once

#include <algorithm>
#include <limits>
#include <utility>
#include <vector>

namespace nrg {

/// A bounded distance field as (vertex or landmark index, distance) pairs sorted by index.
using SparseField = std::vector<std::pair<int, double>>;

/// The distance `f` holds for index v, or `missing` when it holds none.
[[nodiscard]] inline double lookup(const SparseField& f, int v,
                                   double missing = std::numeric_limits<double>::infinity()) {
  const auto it = std::lower_bound(f.begin(), f.end(), std::make_pair(v, -std::numeric_limits<double>::infinity()));
  return it != f.end() && it->first == v ? it->second : missing;
}

}  // namespace nrg
