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

/// The 2 × 1 sheet on an nx × ny grid.
Mesh flatSheet(int nx = 48, int ny = 24) {
  const Mesh grid = makeGrid(nx, ny, 2.0, 1.0);
  Positions V = grid.V();
  for (int v = 0; v < V.rows(); ++v) {
    const double dx = V(v, 0) - 0.7, dy = V(v, 1) - 0.4;
    V(v, 2) = 0.08 * std::exp(-(dx * dx + dy * dy) / (2 * 0.15 * 0.15));
  }
  return Mesh(V, grid.F());
}

/// A point of the flat sheet (with its bump height as z) on the rolled one.
Eigen::Vector3d rolled(const Eigen::Vector3d& p) {
  const double radius = 1.0;  // 2 radians over the sheet's length 2
  return {(radius + p.z()) * std::sin(p.x() / radius), p.y(), (radius + p.z()) * std::cos(p.x() / radius)};
}

BentCopy bentCopy(const Mesh& sheet, double maxX = 3) {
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
    V.row(i) = rolled(sub.V.row(old).transpose()).transpose();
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
  MapExtensionOptions keep;  // the covered images stay (PlacesCoveredVerticesAgain places them)
  keep.placeCovered = false;
  const MapExtensionStats stats = extendMap(sheet, copy.mesh, s.landmarks, kSpacing, 1.0, s.map, keep);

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
  EXPECT_EQ(stats.unreached + stats.rejected + stats.replaced, 0);
  // On a grid of step 0.042 the placement's nearest target vertex is most often the true one.
  EXPECT_LT(sum / stats.extended, 0.25 * kGridStep);
  EXPECT_LT(worst, 1.5 * kGridStep);

  // Without the second pass, the vertices out of reach stay unmatched.
  Structure first = leftHalf(sheet, copy);
  MapExtensionOptions o = keep;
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

TEST(MapExtension, PlacesCoveredVerticesAgain) {
  // The structure's images of its covered vertices sit one target vertex off their truth, as a
  // triangles' map pinned to misplaced corners would put them; its landmarks are on their truth.
  // Placed again, the covered vertices go back to their true images, and stay covered.
  const Mesh sheet = flatSheet();
  const BentCopy copy = bentCopy(sheet);
  Structure s = leftHalf(sheet, copy);
  std::vector<char> landmark(static_cast<std::size_t>(sheet.numVertices()), 0);
  for (const auto& [v, t] : s.landmarks) landmark[static_cast<std::size_t>(v)] = 1;
  int covered = 0, shifted = 0;
  for (int v = 0; v < sheet.numVertices(); ++v) {
    auto& m = s.map[static_cast<std::size_t>(v)];
    if (!m.covered) continue;
    ++covered;
    if (landmark[static_cast<std::size_t>(v)]) continue;
    m.vertex = copy.mesh.head(copy.mesh.vertexHalfedge(m.vertex));  // a neighbour of the truth
    m.point = SurfacePoint::atVertex(m.vertex);
    ++shifted;
  }
  ASSERT_GT(shifted, 0);
  const std::vector<MappedPoint> before = s.map;

  MapExtensionOptions o;
  o.placeUncovered = false;
  const MapExtensionStats stats = extendMap(sheet, copy.mesh, s.landmarks, kSpacing, 1.0, s.map, o);
  EXPECT_EQ(stats.replaced, covered);
  EXPECT_EQ(stats.extended + stats.unreached + stats.rejected, 0);
  int back = 0;
  double worst = 0;
  for (int v = 0; v < sheet.numVertices(); ++v) {
    const MappedPoint& m = s.map[static_cast<std::size_t>(v)];
    EXPECT_EQ(m.covered, before[static_cast<std::size_t>(v)].covered) << "vertex " << v;
    EXPECT_FALSE(m.extended) << "vertex " << v;
    if (!m.covered) continue;
    const int truth = copy.image[static_cast<std::size_t>(v)];
    back += landmark[static_cast<std::size_t>(v)] == 0 && m.vertex == truth ? 1 : 0;
    worst = std::max(worst, (m.point.position(copy.mesh) - copy.mesh.position(truth)).norm());
  }
  EXPECT_GT(back, 9 * shifted / 10);
  EXPECT_LT(worst, kGridStep);

  // Off, the covered images stay where they were.
  Structure again = s;
  again.map = before;
  o.placeCovered = false;
  const MapExtensionStats off = extendMap(sheet, copy.mesh, again.landmarks, kSpacing, 1.0, again.map, o);
  EXPECT_EQ(off.replaced + off.extended, 0);
  for (int v = 0; v < sheet.numVertices(); ++v) {
    EXPECT_EQ(again.map[static_cast<std::size_t>(v)].vertex, before[static_cast<std::size_t>(v)].vertex);
  }
}

TEST(MapExtension, SubVertexPlacementFindsPointsBetweenTheTargetsVertices) {
  // The target is the rolled sheet on a coarser grid (32 × 16, step 1/16 against the source's
  // 1/24), so two of every three source columns and rows have their true images between target
  // vertices. The landmarks sit where both grids have a vertex: every third source vertex in both
  // directions, every second target one.
  const Mesh sheet = flatSheet();
  const BentCopy copy = bentCopy(flatSheet(32, 16));
  std::vector<std::pair<int, int>> landmarks;
  for (int v = 0; v < sheet.numVertices(); ++v) {
    const int i = v % 49, j = v / 49;
    if (i % 3 == 0 && j % 3 == 0)
      landmarks.emplace_back(v, copy.image[static_cast<std::size_t>(2 * i / 3 + 33 * (2 * j / 3))]);
  }
  const double spacing = 3 * kGridStep;
  double mean[2] = {0, 0};
  for (const bool subVertex : {false, true}) {
    std::vector<MappedPoint> map(static_cast<std::size_t>(sheet.numVertices()));
    MapExtensionOptions o;
    o.subVertex = subVertex;
    const MapExtensionStats stats = extendMap(sheet, copy.mesh, landmarks, spacing, 1.0, map, o);
    ASSERT_EQ(stats.extended, sheet.numVertices());
    for (int v = 0; v < sheet.numVertices(); ++v) {
      const MappedPoint& m = map[static_cast<std::size_t>(v)];
      const Eigen::Vector3d truth = rolled(sheet.position(v));
      mean[subVertex ? 1 : 0] += (m.point.position(copy.mesh) - truth).norm() / sheet.numVertices();
      if (!subVertex) {
        EXPECT_EQ(m.point.kind, SurfacePoint::Kind::Vertex);
      }
    }
  }
  // Measured: 0.022 (about a third of the target's step) and 0.001.
  EXPECT_LT(mean[1], 0.2 * mean[0]);
  EXPECT_LT(mean[1], 0.05 * kGridStep);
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
  EXPECT_EQ(none.extended + none.replaced, 0);
  EXPECT_TRUE(std::none_of(s.map.begin(), s.map.end(), [](const MappedPoint& m) { return m.extended; }));
}

}  // namespace
}  // namespace nrg
