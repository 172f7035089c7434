// Base-texel replacement on a procedural lattice: the identity replacement, a taller bump carried
// to every instance with the rest of the surface fixed, a new base texel of another connectivity,
// the closest-point index against brute force, and bad inputs.
#include "nrg/edit/texel_replacement.h"
#include "nrg/core/errors.h"
#include "nrg/mesh/closest_point.h"
#include "nrg/mesh/procedural_shapes.h"

#include "test_support.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <random>
#include <set>
#include <utility>
#include <vector>

namespace nrg {
namespace {

using test::gridNeighbours;

struct Lattice {
  LatticeSurface s;
  TexelResult texels;
};

Lattice bumpLattice() {
  BumpyPlaneOptions po;
  po.rows = 3, po.columns = 4, po.samplesPerBump = 12;
  Lattice l{makeBumpyPlane(po), {}};
  l.texels = extractTexels(l.s.mesh, l.s.bumpVertices, gridNeighbours(po.rows, po.columns));
  return l;
}

// The highest base texel boundary vertex (the base texel is trimmed where the plane is flat).
double boundaryHeight(const TexelResult& t) {
  const Mesh base(t.baseV, t.baseF);
  double z0 = 0;
  for (int v = 0; v < base.numVertices(); ++v) {
    if (base.isBoundaryVertex(v)) z0 = std::max(z0, t.baseV(v, 2));
  }
  return z0;
}

// The base texel with its part above the boundary height twice as tall.
Positions tallerBump(const TexelResult& t) {
  const double z0 = boundaryHeight(t);
  Positions taller = t.baseV;
  for (Eigen::Index v = 0; v < taller.rows(); ++v) taller(v, 2) += std::max(0.0, taller(v, 2) - z0);
  return taller;
}

// Every triangle split into 4 at its edge midpoints: the same piecewise-linear surface.
std::pair<Positions, Faces> midpointSplit(const Positions& V, const Faces& F) {
  std::map<std::pair<int, int>, int> mid;
  std::vector<Eigen::RowVector3d> P;
  for (Eigen::Index v = 0; v < V.rows(); ++v) P.emplace_back(V.row(v));
  auto at = [&](int a, int b) {
    const std::pair<int, int> key{std::min(a, b), std::max(a, b)};
    const auto it = mid.find(key);
    if (it != mid.end()) return it->second;
    P.emplace_back(0.5 * (V.row(a) + V.row(b)));
    return mid[key] = static_cast<int>(P.size()) - 1;
  };
  Faces G(4 * F.rows(), 3);
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const int a = F(f, 0), b = F(f, 1), c = F(f, 2), ab = at(a, b), bc = at(b, c), ca = at(c, a);
    G.row(4 * f) << a, ab, ca;
    G.row(4 * f + 1) << ab, b, bc;
    G.row(4 * f + 2) << ca, bc, c;
    G.row(4 * f + 3) << ab, bc, ca;
  }
  Positions W(static_cast<Eigen::Index>(P.size()), 3);
  for (std::size_t i = 0; i < P.size(); ++i) W.row(static_cast<Eigen::Index>(i)) = P[i];
  return {W, G};
}

TEST(ClosestPoints, MatchBruteForce) {
  const Mesh m = makeTorus(24, 12);
  const TriangleClosestPoints index(m.V(), m.F());
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.6, 1.6);
  for (int k = 0; k < 300; ++k) {
    const Eigen::Vector3d q(u(rng), u(rng), 0.4 * u(rng));
    double best = 1e300;
    for (int f = 0; f < m.numFaces(); ++f) {
      const Eigen::Vector3d b =
          closestPointOnTriangle(q, m.position(m.F()(f, 0)), m.position(m.F()(f, 1)), m.position(m.F()(f, 2)));
      EXPECT_NEAR(b.sum(), 1.0, 1e-12);
      EXPECT_GE(b.minCoeff(), -1e-12);
      const Eigen::Vector3d p =
          b[0] * m.position(m.F()(f, 0)) + b[1] * m.position(m.F()(f, 1)) + b[2] * m.position(m.F()(f, 2));
      best = std::min(best, (p - q).norm());
    }
    const ClosestPoint c = index.query(q);
    EXPECT_NEAR(c.distance, best, 1e-12) << k;
    EXPECT_NEAR((c.point - q).norm(), c.distance, 1e-12);
  }
  EXPECT_THROW(TriangleClosestPoints(m.V(), Faces(0, 3)), InvalidInputError);
}

TEST(TexelReplacement, TheSameBaseTexelReproducesTheInput) {
  const Lattice l = bumpLattice();
  const TexelReplaceResult r = replaceBaseTexel(l.s.mesh, l.texels, l.texels.baseV, l.texels.baseF, l.texels.baseV);
  EXPECT_EQ(r.editedTexels, static_cast<int>(l.texels.texels.size()));
  EXPECT_GT(r.freeVertices, 1000);
  EXPECT_LT(r.maxDisplacement, 1e-9);
  EXPECT_LT(r.residual, 1e-9);
}

TEST(TexelReplacement, ATallerBumpReachesEveryInstanceAndNothingElse) {
  const Lattice l = bumpLattice();
  const Mesh& m = l.s.mesh;
  // The base texel is in the reference texel's frame: the plane's own, z up. The part above its
  // boundary's height z0 twice as tall (an edit that vanishes on the boundary):
  const Positions taller = tallerBump(l.texels);
  const double z0 = boundaryHeight(l.texels);
  ASSERT_LT(z0, 0.03);
  const TexelReplaceResult r = replaceBaseTexel(m, l.texels, l.texels.baseV, l.texels.baseF, taller);
  ASSERT_EQ(r.editedTexels, 12);
  std::set<int> free;
  for (const TexelCorrespondence& c : r.correspondence.texels) {
    free.insert(c.vertices.begin(), c.vertices.end());
    EXPECT_LT(c.registeredResidual, 0.01) << "the base texel registers onto each bump";
  }
  // The surface outside the texels' interiors stays where it was, exactly.
  double outside = 0;
  for (int v = 0; v < m.numVertices(); ++v) {
    if (!free.count(v)) outside = std::max(outside, (r.V.row(v) - m.V().row(v)).norm());
  }
  EXPECT_LE(outside, 1e-9);
  // Every bump is now about twice as tall (0.25 → 0.5 − z0), and its top stays above its foot.
  for (std::size_t i = 0; i < l.s.bumpVertices.size(); ++i) {
    const int top = l.s.bumpVertices[i];
    EXPECT_NEAR(r.V(top, 2), 0.5 - z0, 0.005) << "bump " << i;
    EXPECT_LT((r.V.row(top).head<2>() - m.V().row(top).head<2>()).norm(), 1e-3) << "bump " << i;
  }
  // Across the whole surface, heights follow the edited profile z + max(0, z − z0).
  double worst = 0;
  for (int v = 0; v < m.numVertices(); ++v) {
    const double z = m.V()(v, 2);
    worst = std::max(worst, std::abs(r.V(v, 2) - (z + std::max(0.0, z - z0))));
  }
  EXPECT_LT(worst, 0.005);
}

TEST(TexelReplacement, ANewBaseTexelOfAnotherConnectivityIsResampled) {
  const Lattice l = bumpLattice();
  const Positions taller = tallerBump(l.texels);
  const auto [V, F] = midpointSplit(taller, l.texels.baseF);
  const Positions resampled = resampleBaseTexel(l.texels.baseV, l.texels.baseF, V, F);
  EXPECT_LT((resampled - taller).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(TexelReplacement, BadBaseTexelsAreRefused) {
  const Lattice l = bumpLattice();
  const Mesh& m = l.s.mesh;
  const Positions fewer = l.texels.baseV.topRows(l.texels.baseV.rows() - 1);
  EXPECT_THROW((void)replaceBaseTexel(m, l.texels, l.texels.baseV, l.texels.baseF, fewer), InvalidInputError);
  Positions nan = l.texels.baseV;
  nan(0, 0) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW((void)replaceBaseTexel(m, l.texels, l.texels.baseV, l.texels.baseF, nan), InvalidInputError);
  Faces bad = l.texels.baseF;
  bad(0, 0) = static_cast<int>(l.texels.baseV.rows());
  EXPECT_THROW((void)replaceBaseTexel(m, l.texels, l.texels.baseV, bad, l.texels.baseV), InvalidInputError);
  TexelCorrespondenceOptions o;
  o.iterations = 0;
  EXPECT_THROW((void)computeTexelCorrespondence(m, l.texels, l.texels.baseV, l.texels.baseF, o), InvalidInputError);
}

}  // namespace
}  // namespace nrg
