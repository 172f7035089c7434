// Synthetic patterns of the robustness study (Sec. 5): surfaces of genus 0-3 with tri and quad
// lattices, their ground truth, and the modifications (i)-(v).
#include "nrg/synth/synthetic_pattern.h"
#include "nrg/core/errors.h"
#include "nrg/mesh/geometry.h"
#include "nrg/mesh/topology.h"
#include "nrg/synth/synthetic_output.h"

#include "test_support.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <numbers>
#include <set>

namespace nrg {
namespace {

double distance(const Mesh& m, int a, int b) {
  return (m.position(a) - m.position(b)).norm();
}

// The torus's lattice is regular in the torus's conformal coordinates on a thin tube: every lattice
// edge's chord is within 35% of the spacing, and every corner (the angle between the chords to its
// two neighbours) within 15° of the regular angle. The former 12 × 6 lattice on a fat tube, regular
// in the tube angle, had inner edges at 0.56 s and corners 26° off.
TEST(SyntheticPattern, TheTorusLatticeIsNearRegular) {
  for (const SyntheticLattice lattice : {SyntheticLattice::Tri, SyntheticLattice::Quad}) {
    SyntheticPatternOptions o;
    o.genus = 1;
    o.lattice = lattice;
    o.refinement = 6;
    const SyntheticPattern p = makeSyntheticPattern(o);
    const double alpha = lattice == SyntheticLattice::Tri ? 60.0 : 90.0;
    double worstLength = 0, worstAngle = 0;
    for (const auto& f : p.patches) {
      const std::size_t n = f.size();
      for (std::size_t k = 0; k < n; ++k) {
        const Eigen::Vector3d c = p.mesh.position(f[k]);
        const Eigen::Vector3d a = p.mesh.position(f[(k + 1) % n]) - c, b = p.mesh.position(f[(k + n - 1) % n]) - c;
        worstLength = std::max(worstLength, std::abs(a.norm() / p.spacing - 1));
        const double angle =
            std::acos(std::clamp(a.dot(b) / (a.norm() * b.norm()), -1.0, 1.0)) * 180 / std::numbers::pi;
        worstAngle = std::max(worstAngle, std::abs(angle - alpha));
      }
    }
    EXPECT_LT(worstLength, 0.35) << (lattice == SyntheticLattice::Tri ? "tri" : "quad");
    EXPECT_LT(worstAngle, 15.0) << (lattice == SyntheticLattice::Tri ? "tri" : "quad");
    std::printf("torus %s: worst edge %.3f off the spacing, worst corner %.1f degrees off\n",
                lattice == SyntheticLattice::Tri ? "tri" : "quad", worstLength, worstAngle);
  }
}

// Genus 2 and 3 are tori in a row, joined where they face each other by a short tube in place of a
// face of each: the lattice is the torus's (valence 4 or 6 everywhere) but at the tubes' corners,
// whose valence grows by one (quads: 2 × 4 corners per tube) or two (triangles split from the
// tube's quads: 2 × 3), and the tube's edges are about the spacing long.
TEST(SyntheticPattern, TheChainsOfToriAreTheTorusLatticeButAtTheirJoins) {
  for (const int genus : {2, 3}) {
    for (const SyntheticLattice lattice : {SyntheticLattice::Tri, SyntheticLattice::Quad}) {
      SCOPED_TRACE(std::to_string(genus) + " " + latticeName(lattice));
      SyntheticPatternOptions o;
      o.genus = genus;
      o.lattice = lattice;
      o.refinement = 6;
      const SyntheticPattern p = makeSyntheticPattern(o);
      std::set<std::pair<int, int>> edges;
      for (const auto& f : p.patches) {
        for (std::size_t k = 0; k < f.size(); ++k) edges.insert(std::minmax(f[k], f[(k + 1) % f.size()]));
      }
      std::map<int, int> valence;
      for (const auto& [a, b] : edges) ++valence[a], ++valence[b];
      std::map<int, int> histogram;  // valence → vertices
      for (const auto& [v, n] : valence) ++histogram[n];
      const bool tri = lattice == SyntheticLattice::Tri;
      const int regular = tri ? 6 : 4, joined = tri ? 8 : 5, perJoin = tri ? 6 : 8;
      EXPECT_EQ(histogram.size(), 2u);
      EXPECT_EQ(histogram[joined], perJoin * (genus - 1));
      EXPECT_EQ(histogram[regular] + histogram[joined], static_cast<int>(p.locationPoints.size()));
      for (const auto& [a, b] : edges) {
        EXPECT_GT(distance(p.mesh, a, b), 0.75 * p.spacing);
        EXPECT_LT(distance(p.mesh, a, b), 1.65 * p.spacing);
      }
    }
  }
}

class EveryGenusAndLattice : public testing::TestWithParam<std::tuple<int, SyntheticLattice>> {};

TEST_P(EveryGenusAndLattice, HasTheGenusAndARegularLattice) {
  SyntheticPatternOptions o;
  o.genus = std::get<0>(GetParam());
  o.lattice = std::get<1>(GetParam());
  o.refinement = 6;
  const SyntheticPattern p = makeSyntheticPattern(o);
  const Topology t = computeTopology(p.mesh);
  EXPECT_EQ(t.components.count, 1);
  EXPECT_TRUE(t.boundaryLoops.empty());
  EXPECT_EQ(t.genus, o.genus);
  // Every element is a distinct vertex; every patch has 3 or 4 of them, per the lattice.
  const std::set<int> points(p.locationPoints.begin(), p.locationPoints.end());
  EXPECT_EQ(points.size(), p.locationPoints.size());
  EXPECT_FALSE(p.patches.empty());
  const std::size_t corners = o.lattice == SyntheticLattice::Tri ? 3 : 4;
  std::set<std::pair<int, int>> edges;
  for (const auto& f : p.patches) {
    ASSERT_EQ(f.size(), corners);
    for (std::size_t k = 0; k < f.size(); ++k) {
      EXPECT_TRUE(points.count(f[k]));
      edges.insert(std::minmax(f[k], f[(k + 1) % f.size()]));
    }
  }
  // The lattice closes up: on a closed surface every edge lies on two patches, so V - E + F = 2 - 2g.
  EXPECT_EQ(static_cast<int>(points.size()) - static_cast<int>(edges.size()) + static_cast<int>(p.patches.size()),
            2 - 2 * o.genus);
  // Near-regular: neighbouring elements are about the spacing apart.
  for (const auto& [a, b] : edges) {
    EXPECT_GT(distance(p.mesh, a, b), 0.4 * p.spacing);
    EXPECT_LT(distance(p.mesh, a, b), 1.8 * p.spacing);
  }
  EXPECT_EQ(p.samples.size(), p.locationPoints.size());
  EXPECT_TRUE(p.extraPoints.empty());
}

INSTANTIATE_TEST_SUITE_P(Synth, EveryGenusAndLattice,
                         testing::Combine(testing::Values(0, 1, 2, 3),
                                          testing::Values(SyntheticLattice::Tri, SyntheticLattice::Quad)));

TEST(SyntheticPattern, ModificationsDoWhatTheySay) {
  SyntheticPatternOptions base;
  base.genus = 1;
  base.refinement = 8;
  const SyntheticPattern clean = makeSyntheticPattern(base);
  // (i) extra elements, apart from the pattern and from each other; samples hold everything.
  SyntheticPatternOptions o = base;
  o.extra = 1.0;
  const SyntheticPattern extra = makeSyntheticPattern(o);
  EXPECT_EQ(extra.extraPoints.size(), extra.locationPoints.size());
  EXPECT_EQ(extra.samples.size(), 2 * extra.locationPoints.size());
  for (const int e : extra.extraPoints) {
    for (const int t : extra.locationPoints) EXPECT_GE(distance(clean.mesh, e, t), 0.3 * extra.spacing - 1e-12);
  }
  std::set<int> all(extra.locationPoints.begin(), extra.locationPoints.end());
  all.insert(extra.extraPoints.begin(), extra.extraPoints.end());
  EXPECT_EQ(std::set<int>(extra.samples.begin(), extra.samples.end()), all);
  // (ii) moved elements stay within δ s (plus a mesh cell) of their lattice point.
  o = base;
  o.delta = 0.3;
  const SyntheticPattern moved = makeSyntheticPattern(o);
  ASSERT_EQ(moved.locationPoints.size(), clean.locationPoints.size());
  double farthest = 0;
  int changed = 0;
  for (std::size_t k = 0; k < moved.locationPoints.size(); ++k) {
    const double d = distance(clean.mesh, moved.locationPoints[k], clean.locationPoints[k]);
    farthest = std::max(farthest, d);
    changed += moved.locationPoints[k] != clean.locationPoints[k] ? 1 : 0;
  }
  EXPECT_LE(farthest, 0.3 * moved.spacing + 2 * meanEdgeLength(clean.mesh));
  EXPECT_GT(changed, static_cast<int>(moved.locationPoints.size()) / 2);
  // (iii) scales in [S, 1].
  o = base;
  o.minScale = 0.5;
  const SyntheticPattern scaled = makeSyntheticPattern(o);
  for (const double s : scaled.scales) {
    EXPECT_GE(s, 0.5);
    EXPECT_LE(s, 1.0);
  }
  EXPECT_LT(*std::min_element(scaled.scales.begin(), scaled.scales.end()), 0.7);
  // (iv) noise moves the surface by about E × the diagonal.
  o = base;
  o.noise = 0.01;
  const SyntheticPattern noisy = makeSyntheticPattern(o);
  const double rms = std::sqrt((noisy.mesh.V() - clean.mesh.V()).rowwise().squaredNorm().mean());
  const double expected = 0.01 * boundingBox(clean.mesh).diagonal();
  EXPECT_NEAR(rms, expected, 0.1 * expected);
  // (v) a contiguous half is removed, with the patches that touch it.
  o = base;
  o.crop = 0.5;
  const SyntheticPattern cropped = makeSyntheticPattern(o);
  EXPECT_EQ(cropped.locationPoints.size(), clean.locationPoints.size() / 2);
  EXPECT_LT(cropped.patches.size(), clean.patches.size() / 2 + 1);
  EXPECT_GT(cropped.patches.size(), 0U);
  // The same options give the same surface.
  const SyntheticPattern again = makeSyntheticPattern(o);
  EXPECT_EQ(again.samples, cropped.samples);
  EXPECT_EQ((again.mesh.V() - cropped.mesh.V()).norm(), 0.0);
}

TEST(SyntheticPattern, WritesItsFilesAndRefusesBadOptions) {
  test::TempDir dir;
  SyntheticPatternOptions o;
  o.genus = 0;
  o.lattice = SyntheticLattice::Tri;
  o.extra = 0.5;
  o.refinement = 6;
  const SyntheticPattern p = makeSyntheticPattern(o);
  writeSyntheticPattern(dir.file("s"), p, o);
  const auto truth = nlohmann::json::parse(std::ifstream(dir.file("s/truth.json")));
  EXPECT_EQ(truth["location_points"].get<std::vector<int>>(), p.locationPoints);
  EXPECT_EQ(truth["patches"].get<std::vector<std::vector<int>>>(), p.patches);
  EXPECT_EQ(truth["pattern"], "tri");
  EXPECT_DOUBLE_EQ(truth["spacing"].get<double>(), p.spacing);
  EXPECT_TRUE(std::ifstream(dir.file("s/mesh.obj")).good());
  std::ifstream samples(dir.file("s/samples.txt"));
  std::string line;
  std::vector<int> ids;
  while (std::getline(samples, line)) {
    if (!line.empty() && line[0] != '#') ids.push_back(std::stoi(line));
  }
  EXPECT_EQ(ids, p.samples);
  for (auto bad : {SyntheticPatternOptions{.genus = 4}, SyntheticPatternOptions{.minScale = 0},
                   SyntheticPatternOptions{.crop = 1.0}, SyntheticPatternOptions{.refinement = 2}}) {
    EXPECT_THROW((void)makeSyntheticPattern(bad), InvalidInputError);
  }
}

}  // namespace
}  // namespace nrg
