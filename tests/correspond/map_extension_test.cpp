// The map's extension outside the matched structure (geodesic multilateration from landmarks): on
// an isometric bend, where the truth is known, and against a target that lacks part of the source.
#include "nrg/correspond/map_extension.h"
#include "nrg/core/errors.h"
#include "nrg/mesh/procedural_shapes.h"
#include "nrg/mesh/topology.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <vector>

namespace nrg {
namespace {

constexpr double kGridStep = 2.0 / 48;      // the 2 × 1 sheet's grid step
constexpr double kSpacing = 4 * kGridStep;  // the landmarks' spacing: every fourth grid vertex

/// A 2 × 1 sheet with a bump, rolled onto a cylinder through 2 radians (an isometry but for the
/// bump's slight stretch), its vertices renumbered and, with `maxX` < 2, cropped to the faces of
/// flat centroid x below it. `image[v]` is the copy's id of sheet vertex v, or −1.
struct BentCopy {
  Mesh mesh;
  std::vector<int> image;
};

Mesh flatSheet() {
  const Mesh grid = makeGrid(48, 24, 2.0, 1.0);
  Positions V = grid.V();
  for (int v = 0; v < V.rows(); ++v) {
    const double dx = V(v, 0) - 0.7, dy = V(v, 1) - 0.4;
    V(v, 2) = 0.08 * std::exp(-(dx * dx + dy * dy) / (2 * 0.15 * 0.15));
  }
  return Mesh(V, grid.F());
}

BentCopy bentCopy(const Mesh& sheet, double maxX = 3) {
  const double radius = 1.0;  // 2 radians over the sheet's length 2
  std::vector<int> kept;
  for (int f = 0; f < sheet.numFaces(); ++f) {
    double cx = 0;
    for (int k = 0; k < 3; ++k) cx += sheet.V()(sheet.F()(f, k), 0) / 3;
    if (cx < maxX) kept.push_back(f);
  }
  const Submesh sub = submeshOfFaces(sheet, kept);
  const int n = static_cast<int>(sub.V.rows());
  std::vector<int> order(static_cast<std::size_t>(n));  // new vertex i is submesh vertex order[i]
  std::iota(order.begin(), order.end(), 0);
  std::mt19937 rng(11);
  std::shuffle(order.begin(), order.end(), rng);
  std::vector<int> renumber(static_cast<std::size_t>(n));
  Positions V(n, 3);
  for (int i = 0; i < n; ++i) {
    const int old = order[static_cast<std::size_t>(i)];
    renumber[static_cast<std::size_t>(old)] = i;
    const double x = sub.V(old, 0), y = sub.V(old, 1), z = sub.V(old, 2);
    V.row(i) = Eigen::RowVector3d((radius + z) * std::sin(x / radius), y, (radius + z) * std::cos(x / radius));
  }
  Faces F(sub.F.rows(), 3);
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    for (int k = 0; k < 3; ++k) F(f, k) = renumber[static_cast<std::size_t>(sub.F(f, k))];
  }
  BentCopy c{Mesh(V, F), std::vector<int>(static_cast<std::size_t>(sheet.numVertices()), -1)};
  for (int i = 0; i < n; ++i) {
    c.image[static_cast<std::size_t>(sub.vertex[static_cast<std::size_t>(i)])] = renumber[static_cast<std::size_t>(i)];
  }
  return c;
}

/// The sheet's vertices with x < 1.2 are covered by their true images; the landmarks are every
/// fourth grid vertex among them (in both directions), the last column at x = 7/6.
struct Structure {
  std::vector<MappedPoint> map;
  std::vector<std::pair<int, int>> landmarks;
};

Structure leftHalf(const Mesh& sheet, const BentCopy& copy) {
  Structure s;
  s.map.resize(static_cast<std::size_t>(sheet.numVertices()));
  for (int v = 0; v < sheet.numVertices(); ++v) {
    const int i = v % 49, j = v / 49;  // makeGrid's vertex order: row by row, 49 per row
    if (!(sheet.V()(v, 0) < 1.2 - 1e-9)) continue;
    auto& m = s.map[static_cast<std::size_t>(v)];
    m.covered = true;
    m.vertex = copy.image[static_cast<std::size_t>(v)];
    m.point = SurfacePoint::atVertex(m.vertex);
    if (i % 4 == 0 && j % 4 == 0) s.landmarks.emplace_back(v, m.vertex);
  }
  return s;
}

TEST(MapExtension, PlacesTheUncoveredHalfOfABentCopy) {
  const Mesh sheet = flatSheet();
  const BentCopy copy = bentCopy(sheet);
  ASSERT_DOUBLE_EQ(sheet.V()(50, 0), kGridStep);  // the grid's vertex order, as leftHalf() reads it
  Structure s = leftHalf(sheet, copy);
  const std::vector<MappedPoint> before = s.map;
  const MapExtensionStats stats = extendMap(sheet, copy.mesh, s.landmarks, kSpacing, 1.0, s.map);

  int uncovered = 0;
  double sum = 0, worst = 0;
  for (int v = 0; v < sheet.numVertices(); ++v) {
    const MappedPoint& m = s.map[static_cast<std::size_t>(v)];
    if (before[static_cast<std::size_t>(v)].covered) {
      EXPECT_TRUE(m.covered && !m.extended);
      EXPECT_EQ(m.vertex, before[static_cast<std::size_t>(v)].vertex);
      continue;
    }
    ++uncovered;
    if (!m.extended) continue;
    EXPECT_FALSE(m.covered);
    const double e =
        (copy.mesh.position(m.vertex) - copy.mesh.position(copy.image[static_cast<std::size_t>(v)])).norm();
    sum += e;
    worst = std::max(worst, e);
  }
  // Every vertex is placed: those beyond 4 spacings from 5 landmarks (x > 1.6) in the second pass.
  ASSERT_GT(stats.extended, 0);
  EXPECT_EQ(stats.extended, uncovered);
  EXPECT_EQ(stats.unreached + stats.rejected, 0);
  // On a grid of step 0.042 the placement is a target vertex: most are the true one.
  EXPECT_LT(sum / stats.extended, 0.25 * kGridStep);
  EXPECT_LT(worst, 1.5 * kGridStep);

  // Without the second pass, the vertices out of reach stay unmatched.
  Structure first = leftHalf(sheet, copy);
  MapExtensionOptions o;
  o.fallbackRadius = 0;
  const MapExtensionStats one = extendMap(sheet, copy.mesh, first.landmarks, kSpacing, 1.0, first.map, o);
  EXPECT_GT(one.unreached, 0);
  EXPECT_EQ(one.extended + one.unreached, uncovered);
  for (int v = 0; v < sheet.numVertices(); ++v) {
    const MappedPoint& m = first.map[static_cast<std::size_t>(v)];
    if (!m.covered && !m.extended) {
      EXPECT_GT(sheet.V()(v, 0), 1.6) << "vertex " << v;
    }
    if (m.extended) {
      EXPECT_EQ(m.vertex, s.map[static_cast<std::size_t>(v)].vertex) << "vertex " << v;  // as with the second pass
    }
  }
}

TEST(MapExtension, LeavesWhatTheTargetLacksUnmatched) {
  // The target ends at x = 1.5: the source beyond it has no image, and no placement there keeps
  // the distances to the landmarks.
  const Mesh sheet = flatSheet();
  const BentCopy copy = bentCopy(sheet, 1.5);
  Structure s = leftHalf(sheet, copy);
  const MapExtensionStats stats = extendMap(sheet, copy.mesh, s.landmarks, kSpacing, 1.0, s.map);
  int inside = 0, insidePlaced = 0, beyond = 0, beyondPlaced = 0;
  for (int v = 0; v < sheet.numVertices(); ++v) {
    const MappedPoint& m = s.map[static_cast<std::size_t>(v)];
    if (m.covered) continue;
    const double x = sheet.V()(v, 0);
    if (x < 1.4) {
      ++inside;
      insidePlaced += m.extended ? 1 : 0;
      if (m.extended) {
        const double e =
            (copy.mesh.position(m.vertex) - copy.mesh.position(copy.image[static_cast<std::size_t>(v)])).norm();
        EXPECT_LT(e, 1.5 * kGridStep) << "vertex " << v;
      }
    } else if (x > 1.5 + kSpacing) {
      ++beyond;
      beyondPlaced += m.extended ? 1 : 0;
    }
  }
  EXPECT_GT(stats.rejected, 0);
  EXPECT_EQ(insidePlaced, inside);
  ASSERT_GT(beyond, 0);
  EXPECT_EQ(beyondPlaced, 0);
}

TEST(MapExtension, RejectsBadInput) {
  const Mesh sheet = flatSheet();
  const BentCopy copy = bentCopy(sheet);
  Structure s = leftHalf(sheet, copy);
  std::vector<MappedPoint> shortMap(3);
  EXPECT_THROW((void)extendMap(sheet, copy.mesh, s.landmarks, kSpacing, 1.0, shortMap), InvalidInputError);
  auto bad = s.landmarks;
  bad.emplace_back(0, copy.mesh.numVertices());
  EXPECT_THROW((void)extendMap(sheet, copy.mesh, bad, kSpacing, 1.0, s.map), InvalidInputError);
  EXPECT_THROW((void)extendMap(sheet, copy.mesh, s.landmarks, 0.0, 1.0, s.map), InvalidInputError);
  EXPECT_THROW((void)extendMap(sheet, copy.mesh, s.landmarks, kSpacing, -1.0, s.map), InvalidInputError);
  MapExtensionOptions o;
  o.minLandmarks = 2;
  EXPECT_THROW((void)extendMap(sheet, copy.mesh, s.landmarks, kSpacing, 1.0, s.map, o), InvalidInputError);
  o = {};
  o.landmarks = 4;
  EXPECT_THROW((void)extendMap(sheet, copy.mesh, s.landmarks, kSpacing, 1.0, s.map, o), InvalidInputError);
  o = {};
  o.radius = std::nan("");
  EXPECT_THROW((void)extendMap(sheet, copy.mesh, s.landmarks, kSpacing, 1.0, s.map, o), InvalidInputError);
  o = {};
  o.fallbackRadius = -1;
  EXPECT_THROW((void)extendMap(sheet, copy.mesh, s.landmarks, kSpacing, 1.0, s.map, o), InvalidInputError);
  // Fewer than minLandmarks landmarks: nothing to place by, and nothing placed.
  const std::vector<std::pair<int, int>> four(s.landmarks.begin(), s.landmarks.begin() + 4);
  const MapExtensionStats none = extendMap(sheet, copy.mesh, four, kSpacing, 1.0, s.map);
  EXPECT_EQ(none.extended, 0);
  EXPECT_TRUE(std::none_of(s.map.begin(), s.map.end(), [](const MappedPoint& m) { return m.extended; }));
}

}  // namespace
}  // namespace nrg
