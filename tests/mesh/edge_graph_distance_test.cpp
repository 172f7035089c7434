// Edge-graph distances on a grid against the lengths of its shortest edge paths.
#include "nrg/mesh/edge_graph_distance.h"

#include "nrg/core/errors.h"
#include "nrg/mesh/procedural_shapes.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>

namespace nrg {
namespace {

constexpr int kCells = 8;
int gridId(int i, int j) {
  return j * (kCells + 1) + i;
}

// makeGrid splits each cell along the diagonal from (i, j) to (i + 1, j + 1), so the shortest
// edge path from (0, 0) to (i, j) takes min(i, j) diagonals and |i − j| axis edges.
TEST(EdgeGraphDistance, GridFromACornerFollowsTheDiagonals) {
  const Mesh m = makeGrid(kCells, kCells, 1.0, 1.0);
  std::vector<char> from(static_cast<std::size_t>(m.numVertices()), 0);
  from[static_cast<std::size_t>(gridId(0, 0))] = 1;
  const std::vector<double> d = edgeGraphDistances(m, from);
  const double h = 1.0 / kCells;
  for (int j = 0; j <= kCells; ++j) {
    for (int i = 0; i <= kCells; ++i) {
      const double expected = h * (std::sqrt(2.0) * std::min(i, j) + std::abs(i - j));
      EXPECT_NEAR(d[static_cast<std::size_t>(gridId(i, j))], expected, 1e-12) << i << "," << j;
    }
  }
}

TEST(EdgeGraphDistance, SeveralSourcesTakeTheNearest) {
  const Mesh m = makeGrid(kCells, kCells, 1.0, 1.0);
  std::vector<char> from(static_cast<std::size_t>(m.numVertices()), 0);
  for (int j = 0; j <= kCells; ++j) from[static_cast<std::size_t>(gridId(0, j))] = 1;       // the left side
  for (int j = 0; j <= kCells; ++j) from[static_cast<std::size_t>(gridId(kCells, j))] = 1;  // the right side
  const std::vector<double> d = edgeGraphDistances(m, from);
  for (int j = 0; j <= kCells; ++j) {
    for (int i = 0; i <= kCells; ++i)
      EXPECT_NEAR(d[static_cast<std::size_t>(gridId(i, j))], std::min(i, kCells - i) / double(kCells), 1e-12);
  }
}

// A wall of excluded vertices at i = 4, open only at the top row: walks from the left side reach
// the right half around its end, and a closed wall leaves the right half unreached.
TEST(EdgeGraphDistance, WalksStayWithinTheMask) {
  const Mesh m = makeGrid(kCells, kCells, 1.0, 1.0);
  const auto n = static_cast<std::size_t>(m.numVertices());
  std::vector<char> from(n, 0), within(n, 1);
  from[static_cast<std::size_t>(gridId(0, 0))] = 1;
  within[static_cast<std::size_t>(gridId(0, 0))] = 0;  // a source need not be in the mask
  for (int j = 0; j < kCells; ++j) within[static_cast<std::size_t>(gridId(4, j))] = 0;
  const std::vector<double> open = edgeGraphDistances(m, from, within);
  const std::vector<double> free = edgeGraphDistances(m, from);
  EXPECT_EQ(open[static_cast<std::size_t>(gridId(0, 0))], 0.0);
  for (int j = 0; j < kCells; ++j) EXPECT_TRUE(std::isinf(open[static_cast<std::size_t>(gridId(4, j))]));
  // (5, 0) lies past the wall: the walk goes up to row 8 and back down.
  const double h = 1.0 / kCells;
  const auto right = static_cast<std::size_t>(gridId(5, 0));
  EXPECT_NEAR(free[right], 5 * h, 1e-12);
  EXPECT_GT(open[right], free[right] + 10 * h);
  EXPECT_TRUE(std::isfinite(open[right]));
  for (std::size_t v = 0; v < n; ++v) {
    if (std::isfinite(open[v])) {
      EXPECT_GE(open[v], free[v] - 1e-12);
    }
  }
  within[static_cast<std::size_t>(gridId(4, kCells))] = 0;  // close the wall
  const std::vector<double> closed = edgeGraphDistances(m, from, within);
  for (int j = 0; j <= kCells; ++j) {
    for (int i = 4; i <= kCells; ++i) EXPECT_TRUE(std::isinf(closed[static_cast<std::size_t>(gridId(i, j))]));
    for (int i = 0; i < 4; ++i)
      EXPECT_EQ(closed[static_cast<std::size_t>(gridId(i, j))], free[static_cast<std::size_t>(gridId(i, j))]);
  }
}

TEST(EdgeGraphDistance, NoSourceReachesNothingAndBadFlagsAreRejected) {
  const Mesh m = makeGrid(3, 3, 1.0, 1.0);
  const auto n = static_cast<std::size_t>(m.numVertices());
  for (const double x : edgeGraphDistances(m, std::vector<char>(n, 0))) EXPECT_TRUE(std::isinf(x));
  EXPECT_THROW((void)edgeGraphDistances(m, std::vector<char>(n - 1, 1)), InvalidInputError);
  EXPECT_THROW((void)edgeGraphDistances(m, std::vector<char>(n, 1), std::vector<char>(n + 1, 1)), InvalidInputError);
}

}  // namespace
}  // namespace nrg
