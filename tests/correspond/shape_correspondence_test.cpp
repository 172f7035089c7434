// Markerless correspondence (Sec. 4.2): a shape against a moved, scaled and re-indexed copy of
// itself, where the truth is known, its mirror image, and a cropped copy.
#include "nrg/correspond/shape_correspondence.h"
#include "nrg/core/errors.h"
#include "nrg/mesh/geometry.h"
#include "nrg/mesh/mesh_io.h"
#include "nrg/mesh/procedural_shapes.h"
#include "nrg/mesh/topology.h"
#include "nrg/spectral/hks_samples.h"
#include "test_support.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <numeric>
#include <random>
#include <unordered_map>
#include <vector>

namespace nrg {
namespace {

/// Whether this is a sanitizer or debug build, where a real-mesh correspondence takes minutes.
#if defined(__SANITIZE_ADDRESS__) || !defined(NDEBUG)
constexpr bool kSlowBuild = true;  // GCC's -fsanitize=address, or no optimization
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr bool kSlowBuild = true;  // Clang's
#else
constexpr bool kSlowBuild = false;
#endif
#else
constexpr bool kSlowBuild = false;
#endif

/// A sphere with four bumps of different sizes at asymmetric places: no intrinsic symmetry, so
/// the correspondence to a copy of itself is unique.
Mesh asymmetricBlob(const Mesh& sphere = makeIcosphere(3)) {
  Positions V = sphere.V();
  const std::vector<Eigen::Vector3d> centres = {Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0, 1, 0.3).normalized(),
                                                Eigen::Vector3d(-0.5, 0.2, 1).normalized(),
                                                Eigen::Vector3d(0.1, -1, -0.6).normalized()};
  const std::vector<double> heights = {0.9, 0.6, 0.45, 0.3};
  const std::vector<double> widths = {0.35, 0.45, 0.3, 0.5};
  for (int v = 0; v < V.rows(); ++v) {
    const Eigen::Vector3d p = V.row(v).transpose().normalized();
    double r = 1;
    for (std::size_t k = 0; k < centres.size(); ++k) {
      const double d = std::acos(std::clamp(p.dot(centres[k]), -1.0, 1.0));
      r += heights[k] * std::exp(-d * d / (2 * widths[k] * widths[k]));
    }
    V.row(v) = (r * p).transpose();
  }
  return Mesh(V, sphere.F());
}

/// The copy: rotated, scaled by 1.7, translated, and with its vertices renumbered by `order`
/// (new vertex i is old vertex order[i]); `image[old]` is the new id.
struct Copy {
  Mesh mesh;
  std::vector<int> image;
};

Copy movedCopy(const Mesh& m, bool mirror, unsigned seed) {
  const int n = m.numVertices();
  std::vector<int> order(static_cast<std::size_t>(n));
  std::iota(order.begin(), order.end(), 0);
  std::mt19937 rng(seed);
  std::shuffle(order.begin(), order.end(), rng);
  Copy c;
  c.image.assign(static_cast<std::size_t>(n), -1);
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.9, Eigen::Vector3d(1, 2, -1).normalized()).toRotationMatrix();
  Positions V(n, 3);
  for (int i = 0; i < n; ++i) {
    Eigen::Vector3d p = m.V().row(order[static_cast<std::size_t>(i)]).transpose();
    if (mirror) p.x() = -p.x();
    V.row(i) = (1.7 * (R * p) + Eigen::Vector3d(3, -1, 2)).transpose();
    c.image[static_cast<std::size_t>(order[static_cast<std::size_t>(i)])] = i;
  }
  Faces F(m.numFaces(), 3);
  for (int f = 0; f < m.numFaces(); ++f) {
    for (int k = 0; k < 3; ++k) F(f, k) = c.image[static_cast<std::size_t>(m.F()(f, k))];
    if (mirror) std::swap(F(f, 1), F(f, 2));  // keep the outward orientation
  }
  c.mesh = Mesh(V, F);
  return c;
}

/// The map's error over the covered source vertices: Euclidean distance (a lower bound of the
/// geodesic one, and close to it at these sizes) from each image to `truth(v)`, relative to
/// sqrt(area) of the target.
struct MapError {
  double mean = 0;
  int covered = 0;
};

template <class Truth>
MapError mapError(const CorrespondenceResult& r, const Mesh& target, const Truth& truth) {
  const double scale = std::sqrt(totalArea(target));
  MapError e;
  double sum = 0;
  for (std::size_t v = 0; v < r.map.size(); ++v) {
    if (!r.map[v].covered) continue;
    ++e.covered;
    sum += (r.map[v].point.position(target) - truth(static_cast<int>(v))).norm() / scale;
  }
  e.mean = e.covered > 0 ? sum / e.covered : 0;
  return e;
}

CorrespondenceOptions smallOptions() {
  CorrespondenceOptions o;
  o.samples = 40;
  o.eigenpairs = 60;
  o.threads = 2;
  return o;
}

TEST(ShapeCorrespondence, RecoversAMovedRenumberedCopy) {
  const Mesh source = asymmetricBlob();
  const Copy copy = movedCopy(source, false, 7);
  // Uniqueness on every face, and on a Poisson-disk sample of them (fewer rows, same answer).
  int constraints = 0;
  for (const double cells : {0.0, 0.3}) {
    SCOPED_TRACE(cells);
    CorrespondenceOptions o = smallOptions();
    o.hyper.cellSpacing = cells;
    const CorrespondenceResult r = computeShapeCorrespondence(source, copy.mesh, o);
    ASSERT_FALSE(r.rounds.empty());
    EXPECT_TRUE(r.rounds.back().lpIntegral);
    EXPECT_GT(r.sourceCoverage, 0.9);
    EXPECT_GT(r.targetCoverage, 0.9);
    ASSERT_EQ(r.map.size(), static_cast<std::size_t>(source.numVertices()));
    // Error: Euclidean distance (a lower bound of the geodesic one, and close to it at this size)
    // between the image and the truth, relative to sqrt(area) of the target.
    const double scale = std::sqrt(totalArea(copy.mesh));
    double sum = 0;
    int covered = 0, far = 0;
    for (int v = 0; v < source.numVertices(); ++v) {
      const MappedPoint& p = r.map[static_cast<std::size_t>(v)];
      if (!p.covered) continue;
      ++covered;
      const Eigen::Vector3d truth = copy.mesh.V().row(copy.image[static_cast<std::size_t>(v)]).transpose();
      const double e = (p.point.position(copy.mesh) - truth).norm() / scale;
      sum += e;
      if (e > 0.1) ++far;
    }
    ASSERT_GT(covered, 0);
    EXPECT_GE(covered, static_cast<int>(0.9 * source.numVertices()));
    EXPECT_LE(sum / covered, 0.02);
    EXPECT_EQ(far, 0);
    // Matched samples sit on or next to the true image: the landmarks of later rounds are placed
    // by geodesic multilateration from the matched neighbours, on vertices.
    int exact = 0;
    for (const auto& [s, t] : r.matches) {
      const int truth = copy.image[static_cast<std::size_t>(s)];
      exact += truth == t ? 1 : 0;
      EXPECT_LT((copy.mesh.V().row(t) - copy.mesh.V().row(truth)).norm(), 0.07 * scale) << s << " -> " << t;
    }
    // The first round's LP (83 fractional values at a degenerate optimum) rounds to whichever
    // optimal vertex Clp reaches, so this share moves with equivalent formulations of the same
    // program: 27/32 and 34/34 with two inequality rows per |·| term, 22/31 and 34/39 with one
    // split equality row (the SCAPE pair 000 → 001 gives the same map with either).
    EXPECT_GE(exact, static_cast<int>(0.7 * static_cast<double>(r.matches.size())));
    if (cells == 0) {
      constraints = r.rounds.front().lpConstraints;
    } else {
      EXPECT_LT(r.rounds.front().lpConstraints, constraints);
    }
  }
}

/// An L-shaped sheet (2 × 1 less a 0.6 × 0.45 corner) with four bumps of different sizes, flat
/// (`bend` = 0) or rolled onto a cylinder through `bend` radians: the flat part bends
/// isometrically and the bumps nearly so (their height is small against the radius). Same vertex
/// ids in every bend; no symmetry. `maxX` crops it to the faces whose flat centroid has x below.
struct Sheet {
  Mesh mesh;
  std::vector<int> gridVertex;  ///< per vertex, its id in the uncut grid
};

Sheet bumpySheet(double bend, double maxX = 3) {
  const Mesh grid = makeGrid(48, 24, 2.0, 1.0);
  const std::vector<Eigen::Vector2d> centres = {{0.4, 0.3}, {1.5, 0.65}, {0.9, 0.75}, {1.25, 0.2}};
  const std::vector<double> heights = {0.12, 0.08, 0.05, 0.1};
  const std::vector<double> widths = {0.12, 0.15, 0.09, 0.08};
  Positions V = grid.V();
  const double radius = bend > 0 ? 2.0 / bend : 0;
  for (int v = 0; v < V.rows(); ++v) {
    const Eigen::Vector2d q(V(v, 0), V(v, 1));
    double z = 0;
    for (std::size_t k = 0; k < centres.size(); ++k) {
      z += heights[k] * std::exp(-(q - centres[k]).squaredNorm() / (2 * widths[k] * widths[k]));
    }
    if (bend > 0) {
      const double angle = q.x() / radius;
      V.row(v) = Eigen::RowVector3d((radius + z) * std::sin(angle), q.y(), (radius + z) * std::cos(angle) - radius);
    } else {
      V(v, 2) = z;
    }
  }
  std::vector<int> kept;
  for (int f = 0; f < grid.numFaces(); ++f) {
    Eigen::RowVector3d c = Eigen::RowVector3d::Zero();
    for (int k = 0; k < 3; ++k) c += grid.V().row(grid.F()(f, k)) / 3;
    if (!(c.x() > 1.4 && c.y() > 0.55) && c.x() < maxX) kept.push_back(f);
  }
  Submesh sub = submeshOfFaces(Mesh(V, grid.F()), kept);
  return {Mesh(sub.V, sub.F), sub.vertex};
}

TEST(ShapeCorrespondence, FindsARemeshedCopy) {
  // The same blob on a cube-sphere triangulation, moved and scaled: the two sample sets are
  // independent, so hyper-vertices pair samples only near each other's true images.
  const Mesh source = asymmetricBlob();
  const Mesh remeshed = asymmetricBlob(makeCubeSphere(16));
  const Eigen::Matrix3d R = Eigen::AngleAxisd(-0.7, Eigen::Vector3d(0, 1, 1).normalized()).toRotationMatrix();
  const Eigen::Vector3d shift(1, 2, 3);
  Positions V = remeshed.V();
  for (int v = 0; v < V.rows(); ++v) V.row(v) = (1.3 * (R * V.row(v).transpose()) + shift).transpose();
  const Mesh target(V, remeshed.F());
  const auto truth = [&](int v) -> Eigen::Vector3d { return 1.3 * (R * source.V().row(v).transpose()) + shift; };
  const CorrespondenceResult r = computeShapeCorrespondence(source, target, smallOptions());
  EXPECT_GT(r.sourceCoverage, 0.9);
  const MapError e = mapError(r, target, truth);
  ASSERT_GT(e.covered, 0);
  EXPECT_GT(r.extension.replaced, 9 * e.covered / 10);
  EXPECT_LE(e.mean, 0.02);
  // The covered vertices' images through the matched triangles alone, whose corners are samples of
  // the target: measured 0.024 against 0.014.
  CorrespondenceOptions o = smallOptions();
  o.extension.placeCovered = false;
  const CorrespondenceResult pinned = computeShapeCorrespondence(source, target, o);
  EXPECT_EQ(pinned.extension.replaced, 0);
  const MapError ep = mapError(pinned, target, truth);
  EXPECT_LT(e.mean, 0.8 * ep.mean);
}

TEST(ShapeCorrespondence, FindsRemeshedCopiesAtOtherResolutions) {
  // The blob on cube-spheres of 12 and 18 cells per face. The first round's structure holds
  // triangles that agree with their neighbours but sit a sample or more off (a shift or a turn of
  // part of the structure). Kept as landmarks they stayed, and the mean error was 0.099 and 0.048;
  // the consensus test frees them for the next round to match again. The pruning (on by default,
  // see PruningKeepsTheRemeshedCopysMap) would take them out before the test sees them.
  CorrespondenceOptions o = smallOptions();
  o.pruneInconsistent = false;
  const Mesh source = asymmetricBlob();
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.6, Eigen::Vector3d(1, -1, 2).normalized()).toRotationMatrix();
  const Eigen::Vector3d shift(2, 1, -1);
  for (const int cells : {12, 18}) {
    SCOPED_TRACE(cells);
    const Mesh remeshed = asymmetricBlob(makeCubeSphere(cells));
    Positions V = remeshed.V();
    for (int v = 0; v < V.rows(); ++v) V.row(v) = (R * V.row(v).transpose() + shift).transpose();
    const Mesh target(V, remeshed.F());
    const CorrespondenceResult r = computeShapeCorrespondence(source, target, o);
    ASSERT_GE(r.rounds.size(), 2U);
    EXPECT_GT(r.rounds.front().landmarksDropped, 0);
    EXPECT_LT(r.rounds.front().landmarksDropped, r.rounds.front().landmarks / 2);
    EXPECT_GT(r.sourceCoverage, 0.9);
    const MapError e =
        mapError(r, target, [&](int v) -> Eigen::Vector3d { return R * source.V().row(v).transpose() + shift; });
    ASSERT_GT(e.covered, static_cast<int>(0.9 * source.numVertices()));
    EXPECT_LE(e.mean, 0.04);
  }
}

TEST(ShapeCorrespondence, ConsensusLoosensForAStretchedCopy) {
  // The blob remeshed and stretched by 1.35 along x: distances change by up to 35 %, beyond the
  // consensus's 10 %, so the pruning takes most of each round's selection and the rounds end
  // after the second (its structure covers less than the first's). Pruned again with twice the
  // tolerance, the second round covers more, and the rounds go on.
  const Mesh source = asymmetricBlob();
  Positions V = asymmetricBlob(makeCubeSphere(16)).V();
  for (int v = 0; v < V.rows(); ++v) V(v, 0) *= 1.35;
  const Mesh target(V, makeCubeSphere(16).F());
  const auto truth = [&](int v) -> Eigen::Vector3d {
    return {1.35 * source.V()(v, 0), source.V()(v, 1), source.V()(v, 2)};
  };
  CorrespondenceOptions o = smallOptions();
  o.consensusLoosenFactor = 1;
  const CorrespondenceResult fixed = computeShapeCorrespondence(source, target, o);
  ASSERT_EQ(fixed.rounds.size(), 2U);
  EXPECT_LT(fixed.rounds[1].selected - fixed.rounds[1].pruned, 0.4 * fixed.rounds[1].selected);
  EXPECT_LT(fixed.sourceCoverage, 0.2);
  for (const auto& round : fixed.rounds) EXPECT_FALSE(round.consensusLoosened);

  const CorrespondenceResult r = computeShapeCorrespondence(source, target, smallOptions());
  ASSERT_GE(r.rounds.size(), 3U);
  EXPECT_TRUE(r.rounds[1].consensusLoosened);
  int loosened = 0;
  for (const auto& round : r.rounds) loosened += round.consensusLoosened ? 1 : 0;
  EXPECT_EQ(loosened, 1);
  EXPECT_GT(r.sourceCoverage, 0.5);
  const MapError e = mapError(r, target, truth);
  ASSERT_GT(e.covered, source.numVertices() / 2);
  // Measured: 0.079 against 0.29 (the stretch is far from an isometry, which the distances assume).
  EXPECT_LE(e.mean, 0.1);
  EXPECT_LT(e.mean, 0.5 * mapError(fixed, target, truth).mean);
}

TEST(ShapeCorrespondence, ConsensusFreesTheLandmarksThatDisagreeWithTheirNeighbours) {
  // The blob onto itself: 30 farthest-point landmarks on their own vertices, three of them sent
  // to the landmark farthest from them.
  const Mesh blob = asymmetricBlob();
  const std::vector<int> samples = farthestPointSamples(blob, 30);
  const double spacing = std::sqrt(totalArea(blob) / 30);
  std::vector<int> targets = samples;
  const std::vector<std::size_t> wrong = {0, 10, 20};
  for (const std::size_t k : wrong) {
    double far = 0;
    for (const int v : samples) {
      const double d = (blob.V().row(v) - blob.V().row(samples[k])).norm();
      if (d > far) far = d, targets[k] = v;
    }
  }
  const CorrespondenceOptions o;
  const std::vector<char> keep = consistentLandmarks(blob, samples, blob, targets, o, spacing);
  ASSERT_EQ(keep.size(), samples.size());
  for (std::size_t k = 0; k < keep.size(); ++k) {
    const bool planted = std::find(wrong.begin(), wrong.end(), k) != wrong.end();
    EXPECT_EQ(keep[k] != 0, !planted) << k;
  }
  // Lengths compared through the scale: the same landmarks on a copy twice the size.
  Positions doubled = 2 * blob.V();
  const Mesh big(doubled, blob.F());
  EXPECT_EQ(consistentLandmarks(blob, samples, big, targets, o, spacing, 2.0), keep);
  // Within a radius that holds fewer than 3 other landmarks, there is nothing to judge by.
  CorrespondenceOptions small = o;
  small.consensusRadius = 0.3;
  for (const char k : consistentLandmarks(blob, samples, blob, targets, small, spacing)) EXPECT_EQ(k, 1);
  // With distance caches (one per shape, as the pipeline keeps them across rounds), the same
  // verdicts; a second call with a landmark moved reuses the rest of the distances.
  PairwiseDistanceCache sourceCache(blob), targetCache(big);
  EXPECT_EQ(consistentLandmarks(blob, samples, big, targets, o, spacing, 2.0, &sourceCache, &targetCache), keep);
  std::vector<int> moved = targets;
  moved[0] = samples[0];  // the first planted landmark put right
  std::vector<char> fixedKeep = consistentLandmarks(blob, samples, big, moved, o, spacing, 2.0);
  EXPECT_EQ(fixedKeep[0], 1);
  EXPECT_EQ(consistentLandmarks(blob, samples, big, moved, o, spacing, 2.0, &sourceCache, &targetCache), fixedKeep);
  EXPECT_EQ(targetCache.stats().singleRuns, 1);
  EXPECT_EQ(sourceCache.stats().reusedVertices, static_cast<std::int64_t>(samples.size()));
  // Bad input.
  EXPECT_THROW((void)consistentLandmarks(blob, samples, big, targets, o, spacing, 2.0, &targetCache, &sourceCache),
               InvalidInputError);
  EXPECT_THROW((void)consistentLandmarks(blob, samples, blob, {1, 2}, o, spacing), InvalidInputError);
  std::vector<int> outside = targets;
  outside[3] = blob.numVertices();
  EXPECT_THROW((void)consistentLandmarks(blob, samples, blob, outside, o, spacing), InvalidInputError);
  EXPECT_THROW((void)consistentLandmarks(blob, samples, blob, targets, o, 0.0), InvalidInputError);
  EXPECT_THROW((void)consistentLandmarks(blob, samples, blob, targets, o, spacing, -1.0), InvalidInputError);
}

TEST(ShapeCorrespondence, ConsistentTrianglesDropThoseWithAMisplacedCorner) {
  // The blob onto itself: a triangle per farthest-point sample with its two nearest samples,
  // four neighbouring samples sent to the samples farthest from them.
  const Mesh blob = asymmetricBlob();
  const std::vector<int> samples = farthestPointSamples(blob, 30);
  const double spacing = std::sqrt(totalArea(blob) / 30);
  const auto position = [&](int v) -> Eigen::Vector3d { return blob.V().row(v).transpose(); };
  const auto nearest = [&](int v, int count) {
    std::vector<int> order = samples;
    std::sort(order.begin(), order.end(),
              [&](int a, int b) { return (position(a) - position(v)).norm() < (position(b) - position(v)).norm(); });
    return std::vector<int>(order.begin() + 1, order.begin() + 1 + count);
  };
  std::vector<int> wrong = nearest(samples[0], 3);
  wrong.push_back(samples[0]);
  std::unordered_map<int, int> image;
  for (const int v : samples) image[v] = v;
  for (const int v : wrong) {
    double far = 0;
    for (const int w : samples) {
      const double d = (position(w) - position(v)).norm();
      if (d > far) far = d, image[v] = w;
    }
  }
  std::vector<MatchedTriangle> triangles;
  std::vector<char> expected;
  for (const int v : samples) {
    const std::vector<int> nb = nearest(v, 2);
    MatchedTriangle m;
    m.source = {v, nb[0], nb[1]};
    bool clean = true;
    for (std::size_t k = 0; k < 3; ++k) {
      m.target[k] = image.at(m.source[k]);
      clean = clean && std::find(wrong.begin(), wrong.end(), m.source[k]) == wrong.end();
    }
    triangles.push_back(m);
    expected.push_back(clean ? 1 : 0);
  }
  ASSERT_GT(std::count(expected.begin(), expected.end(), 0), 3);
  const CorrespondenceOptions o;
  const std::vector<char> keep = consistentTriangles(blob, blob, triangles, o, spacing);
  EXPECT_EQ(keep, expected);
  // Lengths compared through the scale, and bad input.
  Positions doubled = 2 * blob.V();
  EXPECT_EQ(consistentTriangles(blob, Mesh(doubled, blob.F()), triangles, o, spacing, 2.0), expected);
  EXPECT_THROW((void)consistentTriangles(blob, blob, triangles, o, -1.0), InvalidInputError);
  triangles[5].target[1] = blob.numVertices();
  EXPECT_THROW((void)consistentTriangles(blob, blob, triangles, o, spacing), InvalidInputError);
}

TEST(ShapeCorrespondence, ComponentConsensusDropsARegionMatchedToTheWrongPart) {
  // A sphere onto itself. Triangles over the samples above the equator (z > 0) map to
  // themselves; those below z = −0.5 map through a quarter turn about the axis: an isometry, so
  // they agree with each other and pass the local test, but their distances to the upper region
  // do not. The sphere is a UV sphere of 48 segments, so the turn maps vertices onto vertices.
  const Mesh sphere = makeUvSphere(40, 48);
  const std::vector<int> samples = farthestPointSamples(sphere, 200);
  const double spacing = std::sqrt(totalArea(sphere) / 200);
  const auto position = [&](int v) -> Eigen::Vector3d { return sphere.V().row(v).transpose(); };
  const auto nearestVertex = [&](const Eigen::Vector3d& p) {
    int best = 0;
    for (int v = 1; v < sphere.numVertices(); ++v)
      if ((position(v) - p).norm() < (position(best) - p).norm()) best = v;
    return best;
  };
  const Eigen::Matrix3d quarter = Eigen::AngleAxisd(std::acos(-1.0) / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  std::vector<std::vector<int>> regions(2);  // the upper half, then the turned cap
  for (const int v : samples) {
    if (position(v).z() > 0) regions[0].push_back(v);
    if (position(v).z() < -0.5) regions[1].push_back(v);
  }
  // Each region's triangles are consecutive triples along a nearest-neighbour path through its
  // samples, so that they form one component.
  std::vector<MatchedTriangle> triangles;
  std::vector<char> turnedTriangle;
  std::size_t upperCount = 0;
  for (std::size_t r = 0; r < regions.size(); ++r) {
    std::vector<int> path = {regions[r].front()};
    std::vector<int> left(regions[r].begin() + 1, regions[r].end());
    while (!left.empty()) {
      const auto next = std::min_element(left.begin(), left.end(), [&](int a, int b) {
        return (position(a) - position(path.back())).norm() < (position(b) - position(path.back())).norm();
      });
      path.push_back(*next);
      left.erase(next);
    }
    const bool turned = r == 1;
    if (!turned) upperCount += path.size();
    for (std::size_t i = 0; i + 2 < path.size(); ++i) {
      MatchedTriangle m;
      m.source = {path[i], path[i + 1], path[i + 2]};
      for (std::size_t k = 0; k < 3; ++k)
        m.target[k] = turned ? nearestVertex(quarter * position(m.source[k])) : m.source[k];
      triangles.push_back(m);
      turnedTriangle.push_back(turned ? 1 : 0);
    }
  }
  ASSERT_GE(2 * upperCount, 3 * regions[1].size());  // the anchored half outweighs the cap 1.5 to 1
  ASSERT_GT(regions[1].size(), 30U);
  CorrespondenceOptions o;
  o.componentConsensus = false;
  const std::vector<char> local = consistentTriangles(sphere, sphere, triangles, o, spacing);
  std::size_t turnedKept = 0, turnedAll = 0;
  for (std::size_t i = 0; i < triangles.size(); ++i) {
    if (turnedTriangle[i]) {
      ++turnedAll;
      turnedKept += local[i] ? 1U : 0U;
    } else {
      EXPECT_TRUE(local[i]) << i;
    }
  }
  EXPECT_GT(turnedKept, turnedAll / 2);  // the local test alone keeps most of the turned cap
  o.componentConsensus = true;
  const std::vector<char> keep = consistentTriangles(sphere, sphere, triangles, o, spacing);
  for (std::size_t i = 0; i < triangles.size(); ++i) EXPECT_EQ(keep[i] != 0, turnedTriangle[i] == 0) << i;
  // Through the scale on a copy twice the size, and with the regions out of each other's reach
  // (a radius of 1.2 d_s against the gap of 0.5 below the equator): the turned cap stays, there
  // being nothing to judge it by.
  Positions doubled = 2 * sphere.V();
  EXPECT_EQ(consistentTriangles(sphere, Mesh(doubled, sphere.F()), triangles, o, spacing, 2.0), keep);
  o.consensusRadius = 1.2;
  const std::vector<char> apart = consistentTriangles(sphere, sphere, triangles, o, spacing);
  for (std::size_t i = 0; i < triangles.size(); ++i) {
    if (turnedTriangle[i]) {
      EXPECT_TRUE(apart[i]) << i;
    }
  }
}

TEST(ShapeCorrespondence, PruningKeepsTheRemeshedCopysMap) {
  // The blob on a cube-sphere of 12 cells per face (see FindsRemeshedCopiesAtOtherResolutions):
  // the first round's misplaced triangles leave the structure (mean error 0.025).
  const Mesh source = asymmetricBlob();
  const Mesh target = asymmetricBlob(makeCubeSphere(12));
  CorrespondenceOptions o = smallOptions();
  o.pruneInconsistent = true;
  const CorrespondenceResult r = computeShapeCorrespondence(source, target, o);
  ASSERT_FALSE(r.rounds.empty());
  EXPECT_GT(r.rounds.front().pruned, 0);
  // 12 of round 1's 46 went, and the later rounds grew over the whole blob from the rest.
  EXPECT_LT(r.rounds.front().pruned, r.rounds.front().selected / 2);
  EXPECT_GE(r.rounds.size(), 2U);
  EXPECT_GT(r.sourceCoverage, 0.9);
  const MapError e = mapError(r, target, [&](int v) -> Eigen::Vector3d { return source.V().row(v).transpose(); });
  ASSERT_GT(e.covered, static_cast<int>(0.9 * source.numVertices()));
  EXPECT_LE(e.mean, 0.04);
}

TEST(ShapeCorrespondence, FindsABentCopy) {
  const Mesh flat = bumpySheet(0).mesh;
  const Mesh bent = bumpySheet(2.0).mesh;  // rolled through 115°
  const CorrespondenceResult r = computeShapeCorrespondence(flat, bent, smallOptions());
  ASSERT_FALSE(r.rounds.empty());
  for (const CorrespondenceRound& round : r.rounds) EXPECT_TRUE(round.lpIntegral) << round.lpFractional;
  EXPECT_GT(r.sourceCoverage, 0.8);
  const MapError e = mapError(r, bent, [&](int v) -> Eigen::Vector3d { return bent.V().row(v).transpose(); });
  ASSERT_GT(e.covered, 0);
  EXPECT_LE(e.mean, 0.02);
}

/// The faces of `mesh` outside the ball about its vertex of largest x that holds `fraction` of
/// the vertices, as a submesh (its `vertex` gives each kept vertex's id in `mesh`).
Submesh cropTip(const Mesh& mesh, double fraction) {
  Eigen::Index tip = 0;
  mesh.V().col(0).maxCoeff(&tip);
  std::vector<double> d(static_cast<std::size_t>(mesh.numVertices()));
  for (int v = 0; v < mesh.numVertices(); ++v)
    d[static_cast<std::size_t>(v)] = (mesh.V().row(v) - mesh.V().row(tip)).norm();
  const auto cut = static_cast<std::size_t>(fraction * static_cast<double>(d.size()));
  std::nth_element(d.begin(), d.begin() + static_cast<std::ptrdiff_t>(cut), d.end());
  const double radius = d[cut];
  std::vector<int> kept;
  for (int f = 0; f < mesh.numFaces(); ++f) {
    Eigen::RowVector3d c = Eigen::RowVector3d::Zero();
    for (int k = 0; k < 3; ++k) c += mesh.V().row(mesh.F()(f, k)) / 3;
    if ((c - mesh.V().row(tip)).norm() > radius) kept.push_back(f);
  }
  return submeshOfFaces(mesh, kept);
}

TEST(ShapeCorrespondence, PartialModeMapsTheCommonPartOfACroppedCopy) {
  // TOSCA's wolf0 against wolf1 (another pose, the same vertex ids) less the tip at its largest
  // x: 10 % of its vertices. The procedural blobs are no test of this: their heat kernel
  // signatures vary so little over the shape that a 2 % cut moves a vertex's true image to rank
  // 43 of 635 in descriptor space (wolf0 with 10 % cut: rank 4 of 3,935).
  if (kSlowBuild) GTEST_SKIP() << "about 25 s in Release and many times that under the sanitizers: Release only";
  const std::string dir = test::sharedDataDir();
  if (dir.empty()) GTEST_SKIP() << "../shared/data is absent: the TOSCA wolves are not here";
  const std::string tosca = dir + "/correspondence/tosca/";
  if (!std::filesystem::exists(tosca + "wolf0.off") || !std::filesystem::exists(tosca + "wolf1.off"))
    GTEST_SKIP() << tosca << " does not hold wolf0.off and wolf1.off";
  const Mesh source = loadMesh(tosca + "wolf0.off").mesh;
  const Mesh wolf1 = loadMesh(tosca + "wolf1.off").mesh;
  ASSERT_EQ(source.numVertices(), wolf1.numVertices());  // vertex i of one is vertex i of the other
  const Submesh cut = cropTip(wolf1, 0.1);
  const Mesh target(cut.V, cut.F);
  ASSERT_EQ(computeComponents(target).count, 1);
  ASSERT_LT(target.numVertices(), static_cast<int>(0.91 * wolf1.numVertices()));
  std::vector<int> inTarget(static_cast<std::size_t>(source.numVertices()), -1);
  for (std::size_t i = 0; i < cut.vertex.size(); ++i)
    inTarget[static_cast<std::size_t>(cut.vertex[i])] = static_cast<int>(i);

  CorrespondenceOptions o;
  o.mode = SelectionMode::Partial;
  o.scale = CorrespondenceScale::Same;
  o.threads = 2;
  const CorrespondenceResult r = computeShapeCorrespondence(source, target, o);
  ASSERT_EQ(r.map.size(), static_cast<std::size_t>(source.numVertices()));
  const double unit = std::sqrt(totalArea(target));
  int common = 0, mapped = 0, under = 0;
  double sum = 0;
  std::vector<int> outside;
  for (int v = 0; v < source.numVertices(); ++v) {
    const int t = inTarget[static_cast<std::size_t>(v)];
    if (t < 0) {
      outside.push_back(v);
      continue;
    }
    ++common;
    const MappedPoint& p = r.map[static_cast<std::size_t>(v)];
    if (!p.covered) continue;
    ++mapped;
    const double e = (p.point.position(target) - target.V().row(t).transpose()).norm() / unit;
    sum += e;
    under += e < 0.25 ? 1 : 0;
  }
  // wolf0 → cropped wolf1: 3,058 of 3,935 mapped, mean 0.033, all but 4 under 0.25.
  EXPECT_GT(mapped, static_cast<int>(0.65 * common));
  ASSERT_GT(mapped, 0);
  EXPECT_LE(sum / mapped, 0.05);
  EXPECT_GE(under, static_cast<int>(0.95 * mapped));
  // The cut-off tip stays unmatched, but for a band of the sampling's resolution along the cut
  // (103 of 409 vertices, all within 0.95 d_s of the common part; the tip reaches 3.7 d_s).
  int outsideMapped = 0, farMapped = 0;
  for (const int v : outside) {
    if (!r.map[static_cast<std::size_t>(v)].covered) continue;
    ++outsideMapped;
    double nearest = std::numeric_limits<double>::infinity();
    for (const int w : cut.vertex) nearest = std::min(nearest, (source.V().row(v) - source.V().row(w)).norm());
    farMapped += nearest > 1.5 * r.spacing ? 1 : 0;
  }
  EXPECT_LT(outsideMapped, static_cast<int>(outside.size()) / 2);
  EXPECT_EQ(farMapped, 0);
  // The extended map: the common part nearly all mapped; of the tip, only what lies near the cut.
  int commonExtended = 0, commonExtendedUnder = 0, tipExtended = 0, tipFar = 0;
  double tipReach = 0;
  for (int v = 0; v < source.numVertices(); ++v) {
    const MappedPoint& p = r.map[static_cast<std::size_t>(v)];
    if (!p.extended) continue;
    const int t = inTarget[static_cast<std::size_t>(v)];
    if (t >= 0) {
      ++commonExtended;
      commonExtendedUnder += (target.V().row(p.vertex) - target.V().row(t)).norm() / unit < 0.25 ? 1 : 0;
      continue;
    }
    ++tipExtended;
    double nearest = std::numeric_limits<double>::infinity();
    for (const int w : cut.vertex) nearest = std::min(nearest, (source.V().row(v) - source.V().row(w)).norm());
    tipReach = std::max(tipReach, nearest / r.spacing);
    tipFar += nearest > 1.5 * r.spacing ? 1 : 0;
  }
  // Measured: 841 common vertices extended (3,933 of 3,935 mapped), all under 0.25; 22 tip
  // vertices extended, all within 1.09 d_s of the common part.
  EXPECT_GE(mapped + commonExtended, static_cast<int>(0.98 * common));
  EXPECT_GE(commonExtendedUnder, static_cast<int>(0.95 * commonExtended));
  EXPECT_LT(outsideMapped + tipExtended, static_cast<int>(outside.size()) / 2);
  EXPECT_EQ(tipFar, 0) << "an extended tip vertex " << tipReach << " d_s from the common part";
}

/// Whether a source triangle and its matched target triangle face the same way (both outward, as
/// the blob and its copies are star-shaped about their centroids).
bool sameOrientation(const Mesh& S, const Mesh& T, const MatchedTriangle& m) {
  auto outward = [](const Mesh& M, const std::array<int, 3>& t) {
    const Eigen::Vector3d c = M.V().colwise().mean().transpose();
    const Eigen::Vector3d a = M.V().row(t[0]).transpose(), b = M.V().row(t[1]).transpose(),
                          d = M.V().row(t[2]).transpose();
    return (b - a).cross(d - a).dot((a + b + d) / 3 - c) > 0;
  };
  return outward(S, m.source) == outward(T, m.target);
}

TEST(ShapeCorrespondence, MirrorImageIsNotMatchedFlipped) {
  // The mirror copy has the same descriptors everywhere, and the reflection is an isometry onto
  // it, but one that reverses orientation: every hyper-patch it would make pairs a
  // counter-clockwise triangle with a clockwise one (Fig. 11), so none exists. What the program
  // selects instead are orientation-preserving, distorted triangles, and the map they give
  // agrees with the reflection almost nowhere.
  const Mesh source = asymmetricBlob();
  const Copy mirror = movedCopy(source, true, 11);
  CorrespondenceOptions o = smallOptions();
  o.iterations = 1;
  const CorrespondenceResult r = computeShapeCorrespondence(source, mirror.mesh, o);
  const CorrespondenceResult straight = computeShapeCorrespondence(source, movedCopy(source, false, 11).mesh, o);
  int reflected = 0;
  double score = 0;
  for (const MatchedTriangle& m : r.triangles) {
    EXPECT_TRUE(sameOrientation(source, mirror.mesh, m));
    bool all = true;
    for (int k = 0; k < 3; ++k)
      all = all && mirror.image[static_cast<std::size_t>(m.source[static_cast<std::size_t>(k)])] ==
                       m.target[static_cast<std::size_t>(k)];
    reflected += all ? 1 : 0;
    score += m.score;
  }
  EXPECT_EQ(reflected, 0);
  // The true copy's structure is a better one: more triangles of higher weight.
  double straightScore = 0;
  for (const MatchedTriangle& m : straight.triangles) straightScore += m.score;
  EXPECT_LT(score, 0.8 * straightScore);
  const double scale = std::sqrt(totalArea(mirror.mesh));
  int covered = 0, agree = 0;
  for (int v = 0; v < source.numVertices(); ++v) {
    const MappedPoint& p = r.map[static_cast<std::size_t>(v)];
    if (!p.covered) continue;
    ++covered;
    const Eigen::Vector3d truth = mirror.mesh.V().row(mirror.image[static_cast<std::size_t>(v)]).transpose();
    agree += (p.point.position(mirror.mesh) - truth).norm() < 0.02 * scale ? 1 : 0;
  }
  EXPECT_LT(agree, covered / 5 + 1);
}

TEST(ShapeDescriptors, InvariantToMotionAndScaleUnlessTheUnitIsFixed) {
  const Mesh m = asymmetricBlob(makeIcosphere(2));
  const Copy c = movedCopy(m, false, 3);  // rotated, scaled by 1.7, renumbered
  const std::vector<double> lengths = {0.2, 0.4, 0.8};
  const Eigen::MatrixXd a = computeShapeDescriptors(m, lengths, 40);
  const Eigen::MatrixXd b = computeShapeDescriptors(c.mesh, lengths, 40);
  ASSERT_EQ(a.rows(), m.numVertices());
  ASSERT_EQ(a.cols(), 3);
  double worst = 0, spread = 0;
  for (int v = 0; v < m.numVertices(); ++v) {
    worst = std::max(worst, (a.row(v) - b.row(c.image[static_cast<std::size_t>(v)])).cwiseAbs().maxCoeff());
    spread = std::max(spread, (a.row(v) - a.row(0)).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(worst, 1e-6);
  EXPECT_GT(spread, 1e-3);  // the descriptors do vary over the shape
  // With a fixed unit the same times apply to both, so the scaled copy differs.
  const double unit = std::sqrt(totalArea(m));
  const Eigen::MatrixXd fa = computeShapeDescriptors(m, lengths, 40, unit);
  const Eigen::MatrixXd fb = computeShapeDescriptors(c.mesh, lengths, 40, unit);
  EXPECT_GT((fa.row(0) - fb.row(c.image[0])).cwiseAbs().maxCoeff(), 0.1);
  EXPECT_THROW((void)computeShapeDescriptors(m, {}, 40), InvalidInputError);
  EXPECT_THROW((void)computeShapeDescriptors(m, {0.1, -1}, 40), InvalidInputError);
}

TEST(ShapeCorrespondence, RejectsBadOptions) {
  const Mesh m = makeIcosphere(2);
  CorrespondenceOptions o;
  o.samples = 2;
  EXPECT_THROW((void)computeShapeCorrespondence(m, m, o), InvalidInputError);
  o = CorrespondenceOptions{};
  o.iterations = 0;
  EXPECT_THROW((void)computeShapeCorrespondence(m, m, o), InvalidInputError);
  o = CorrespondenceOptions{};
  o.hksLengths = {};
  EXPECT_THROW((void)computeShapeCorrespondence(m, m, o), InvalidInputError);
  for (const double bad : {-1.0, std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
    o = CorrespondenceOptions{};
    o.consensusRadius = bad;
    EXPECT_THROW((void)computeShapeCorrespondence(m, m, o), InvalidInputError) << bad;
    o = CorrespondenceOptions{};
    o.consensusTolerance = bad;
    EXPECT_THROW((void)computeShapeCorrespondence(m, m, o), InvalidInputError) << bad;
    o = CorrespondenceOptions{};
    o.consensusRelativeTolerance = bad;
    EXPECT_THROW((void)computeShapeCorrespondence(m, m, o), InvalidInputError) << bad;
    o = CorrespondenceOptions{};
    o.hyper.cellSpacing = bad;
    EXPECT_THROW((void)computeShapeCorrespondence(m, m, o), InvalidInputError) << bad;
    o = CorrespondenceOptions{};
    o.consensusLoosenKept = bad;
    EXPECT_THROW((void)computeShapeCorrespondence(m, m, o), InvalidInputError) << bad;
    o = CorrespondenceOptions{};
    o.consensusLoosenCoverage = bad;
    EXPECT_THROW((void)computeShapeCorrespondence(m, m, o), InvalidInputError) << bad;
  }
  for (const double bad : {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
    o = CorrespondenceOptions{};
    o.consensusLoosenFactor = bad;
    EXPECT_THROW((void)computeShapeCorrespondence(m, m, o), InvalidInputError) << bad;
  }
  o = CorrespondenceOptions{};
  o.consensusLoosenKept = 1.5;
  EXPECT_THROW((void)computeShapeCorrespondence(m, m, o), InvalidInputError);
}

}  // namespace
}  // namespace nrg
