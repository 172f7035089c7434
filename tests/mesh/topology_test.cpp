// Euler characteristic, genus, boundary loops and components of the procedural shapes.
#include "nrg/mesh/topology.h"
#include "nrg/mesh/procedural_shapes.h"

#include <gtest/gtest.h>

namespace nrg {
namespace {

struct Expected {
  int chi, genus, boundaries, components;
};

void expectTopology(const Mesh& m, Expected e) {
  const Topology t = computeTopology(m);
  EXPECT_EQ(t.eulerCharacteristic, e.chi);
  EXPECT_EQ(t.genus, e.genus);
  EXPECT_EQ(static_cast<int>(t.boundaryLoops.size()), e.boundaries);
  EXPECT_EQ(t.components.count, e.components);
}

TEST(Topology, SpheresAreGenusZero) {
  for (int s = 0; s <= 3; ++s) {
    const Mesh m = makeIcosphere(s);
    EXPECT_EQ(m.numVertices(), 10 * (1 << (2 * s)) + 2);
    expectTopology(m, {2, 0, 0, 1});
  }
  expectTopology(makeUvSphere(5, 7), {2, 0, 0, 1});
}

TEST(Topology, TorusIsGenusOne) {
  expectTopology(makeTorus(20, 9), {0, 1, 0, 1});
}

TEST(Topology, CylinderHasTwoBoundaryLoops) {
  const Mesh m = makeCylinder(16, 4);
  expectTopology(m, {0, 0, 2, 1});
  for (const auto& loop : computeBoundaryLoops(m)) {
    EXPECT_EQ(loop.vertices.size(), 16u);
    for (std::size_t i = 0; i < loop.halfedges.size(); ++i) {
      EXPECT_EQ(m.tail(loop.halfedges[i]), loop.vertices[i]);
      EXPECT_EQ(m.next(loop.halfedges[i]), loop.halfedges[(i + 1) % loop.halfedges.size()]);
    }
  }
}

TEST(Topology, GridIsADisc) {
  const Mesh m = makeGrid(7, 3);
  expectTopology(m, {1, 0, 1, 1});
  const auto loops = computeBoundaryLoops(m);
  ASSERT_EQ(loops.size(), 1u);
  EXPECT_EQ(loops[0].vertices.size(), 2u * (7 + 3));
  EXPECT_EQ(loops[0].vertices.front(), 0);
}

TEST(Topology, GenusSurfacesHaveTheRequestedGenus) {
  for (int g = 0; g <= 4; ++g) {
    for (int res : {1, 3}) {
      SCOPED_TRACE("genus " + std::to_string(g) + " resolution " + std::to_string(res));
      expectTopology(makeGenusSurface(g, res), {2 - 2 * g, g, 0, 1});
    }
  }
}

TEST(Topology, ComponentsAreCountedAndLabelled) {
  // Two disjoint tori in one mesh.
  const Mesh a = makeTorus(8, 5), b = makeTorus(6, 4);
  Positions V(a.numVertices() + b.numVertices(), 3);
  V << a.V(), b.V();
  Faces F(a.numFaces() + b.numFaces(), 3);
  F << a.F(), (b.F().array() + a.numVertices()).matrix();
  const Mesh both(V, F);
  const Topology t = computeTopology(both);
  ASSERT_EQ(t.components.count, 2);
  EXPECT_EQ(t.genus, 2);
  EXPECT_EQ(t.eulerCharacteristic, 0);
  EXPECT_EQ(t.perComponent[0].faces, a.numFaces());
  EXPECT_EQ(t.perComponent[1].faces, b.numFaces());
  EXPECT_EQ(t.components.vertexComponent[0], 0);
  EXPECT_EQ(t.components.vertexComponent[a.numVertices()], 1);
}

TEST(Topology, BumpyTorusKeepsTheLattice) {
  const LatticeSurface s = makeBumpyTorus();
  expectTopology(s.mesh, {0, 1, 0, 1});
  EXPECT_EQ(static_cast<int>(s.bumpVertices.size()), s.rows * s.columns);
}

}  // namespace
}  // namespace nrg
