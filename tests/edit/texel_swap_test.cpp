// Disc parameterization (mean value coordinates through CGAL) and the swap of two structures'
// elements: each procedural lattice comes out with the other's bump profile, at its own scale.
#include "nrg/edit/texel_swap.h"
#include "nrg/core/errors.h"
#include "nrg/mesh/procedural_shapes.h"
#include "nrg/mesh/self_intersection.h"

#include "test_support.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <utility>
#include <vector>

namespace nrg {
namespace {

using test::gridNeighbours;

TEST(DiscParameterization, MapsADiscOntoTheUnitDiscWithoutFoldsAndRefusesOtherTopologies) {
  const Mesh g = makeGrid(12, 9, 1.5, 1.0);
  const ParameterPositions uv = parameterizeDisc(g.V(), g.F());
  for (int v = 0; v < g.numVertices(); ++v) {
    if (g.isBoundaryVertex(v)) {
      EXPECT_NEAR(uv.row(v).norm(), 1.0, 1e-9) << v;
    } else {
      EXPECT_LT(uv.row(v).norm(), 1.0 - 1e-6) << v;
    }
  }
  // Every triangle keeps one orientation (mean value coordinates are injective on a convex border).
  int positive = 0, negative = 0;
  for (int f = 0; f < g.numFaces(); ++f) {
    const Eigen::Vector2d a = uv.row(g.F()(f, 0)), b = uv.row(g.F()(f, 1)), c = uv.row(g.F()(f, 2));
    const double area = (b - a).x() * (c - a).y() - (b - a).y() * (c - a).x();
    (area > 0 ? positive : negative) += 1;
    EXPECT_GT(std::abs(area), 1e-9);
  }
  EXPECT_TRUE(positive == 0 || negative == 0) << positive << " vs " << negative;
  const Mesh torus = makeTorus(16, 8);
  EXPECT_THROW((void)parameterizeDisc(torus.V(), torus.F()), TopologyError);
  const Mesh tube = makeCylinder(12, 4, 1.0);
  EXPECT_THROW((void)parameterizeDisc(tube.V(), tube.F()), TopologyError);
}

struct Plane {
  BumpyPlaneOptions options;
  LatticeSurface s;
  TexelResult texels;
};

Plane plane(int rows, int cols, double spacing, double height, double width) {
  Plane p;
  p.options.rows = rows, p.options.columns = cols, p.options.samplesPerBump = 10;
  p.options.spacing = spacing, p.options.bumpHeight = height, p.options.bumpWidth = width;
  p.s = makeBumpyPlane(p.options);
  p.texels = extractTexels(p.s.mesh, p.s.bumpVertices, gridNeighbours(rows, cols));
  return p;
}

// The largest height error, within `radius` of their bump's foot (relative to the spacing), of the
// texel interiors against base + scale × (Gaussian of the given height and width, relative to the
// spacing, minus `offset`); and the error at the tops.
struct Profile {
  double base = 0, scale = 1, height = 0, width = 0, offset = 0;
  [[nodiscard]] double at(double r) const {
    return base + scale * (height * std::exp(-r * r / (2 * width * width)) - offset);
  }
};

std::pair<double, double> profileError(const Plane& p, const Positions& V, const TexelReplaceResult& r,
                                       const Profile& want, double radius) {
  std::set<int> inside;
  for (const TexelCorrespondence& c : r.correspondence.texels) inside.insert(c.vertices.begin(), c.vertices.end());
  const double s = p.options.spacing;
  double worst = 0, tops = 0;
  for (const int v : inside) {
    const Eigen::Vector2d x = p.s.mesh.V().row(v).head<2>();
    // The nearest lattice point (bump feet at ((j + ½) s, (i + ½) s)), in units of the spacing.
    const Eigen::Vector2d foot((std::floor(x.x() / s) + 0.5) * s, (std::floor(x.y() / s) + 0.5) * s);
    const double rho = (x - foot).norm() / s;
    if (rho <= radius) worst = std::max(worst, std::abs(V(v, 2) - want.at(rho)));
  }
  for (const int top : p.s.bumpVertices) tops = std::max(tops, std::abs(V(top, 2) - want.at(0)));
  return {worst, tops};
}

TEST(TexelSwap, EachLatticeGetsTheOthersBumpAtItsOwnScale) {
  // A: narrow tall bumps, spacing 1. B: wide low bumps, spacing 1.2 (height 0.12 of the spacing).
  const Plane a = plane(3, 4, 1.0, 0.25, 0.15), b = plane(3, 3, 1.2, 0.144, 0.25);
  const TexelSwapResult r = swapBaseTexels(a.s.mesh, a.texels, b.s.mesh, b.texels);
  EXPECT_EQ(r.a.editedTexels, 12);
  EXPECT_EQ(r.b.editedTexels, 9);
  // An element is its shape above the plane of its cell's border, in units of the spacing; B's
  // wide bumps raise its cell borders.
  const TexelElement ea = texelElement(a.s.mesh, a.texels), eb = texelElement(b.s.mesh, b.texels);
  EXPECT_NEAR(ea.origin.z(), 0.0, 0.002);
  EXPECT_GT(eb.origin.z(), 0.015);
  // Before: A has its own profile and not B's.
  const Profile aOwn{0, 1, 0.25, 0.15, 0}, aGetsB{ea.origin.z(), 1.0, 0.12, 0.25, eb.origin.z() / 1.2};
  const Profile bGetsA{eb.origin.z(), 1.2, 0.25, 0.15, ea.origin.z()};
  EXPECT_LT(profileError(a, a.s.mesh.V(), r.a, aOwn, 0.5).first, 1e-3);
  EXPECT_GT(profileError(a, a.s.mesh.V(), r.a, aGetsB, 0.5).second, 0.1);
  // After: A has B's profile (height 0.12 of the spacing, width 0.25) and B has A's, each at its
  // own spacing, away from the rim where the change tapers off.
  const auto [aErr, aTops] = profileError(a, r.a.V, r.a, aGetsB, 0.3);
  const auto [bErr, bTops] = profileError(b, r.b.V, r.b, bGetsA, 0.3);
  std::printf("swap: A profile error %.4f (tops %.4f), B %.4f (tops %.4f)\n", aErr, aTops, bErr, bTops);
  EXPECT_EQ(countSelfIntersections(r.a.V, a.s.mesh.F()), 0);
  EXPECT_EQ(countSelfIntersections(r.b.V, b.s.mesh.F()), 0);
  EXPECT_LT(aTops, 0.003);
  EXPECT_LT(bTops, 0.008);
  EXPECT_LT(aErr, 0.005);
  EXPECT_LT(bErr, 0.012);
}

TEST(TexelSwap, TheElementFrameFollowsTheLattice) {
  const Plane a = plane(3, 4, 1.0, 0.25, 0.15);
  const TexelElement e = texelElement(a.s.mesh, a.texels);
  EXPECT_NEAR(e.normal.z(), 1.0, 1e-6);
  EXPECT_NEAR(std::abs(e.e1.x()) + std::abs(e.e1.y()), 1.0, 1e-6);  // along a lattice axis
  EXPECT_NEAR(e.spacing, 1.0, 1e-9);
  EXPECT_NEAR(e.origin.z(), 0.0, 1e-3);
  // The turned parameter disc agrees with the frame: the rim's direction matches the tangent one.
  for (Eigen::Index v = 0; v < e.V.rows(); ++v) {
    const Eigen::Vector3d d = e.V.row(v).transpose() - e.origin;
    const Eigen::Vector2d t(d.dot(e.e1), d.dot(e.e2));
    if (e.uv.row(v).norm() > 0.99) {
      EXPECT_GT(t.normalized().dot(e.uv.row(v).normalized()), 0.9) << v;
    }
  }
}

}  // namespace
}  // namespace nrg
