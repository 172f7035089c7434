// Halfedge connectivity invariants and the manifold checks of the Mesh constructor.
#include "nrg/mesh/mesh.h"
#include "nrg/core/errors.h"
#include "nrg/mesh/procedural_shapes.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <latch>
#include <memory>
#include <set>
#include <stdexcept>
#include <thread>

namespace nrg {
namespace {

Mesh fromRows(std::vector<std::array<double, 3>> pts, std::vector<std::array<int, 3>> tris) {
  Positions V(static_cast<Eigen::Index>(pts.size()), 3);
  for (std::size_t i = 0; i < pts.size(); ++i) V.row(static_cast<Eigen::Index>(i)) << pts[i][0], pts[i][1], pts[i][2];
  Faces F(static_cast<Eigen::Index>(tris.size()), 3);
  for (std::size_t i = 0; i < tris.size(); ++i)
    F.row(static_cast<Eigen::Index>(i)) << tris[i][0], tris[i][1], tris[i][2];
  return {V, F};
}

void expectConsistent(const Mesh& m) {
  const int nh = m.numHalfedges();
  int boundary = 0;
  for (int h = 0; h < nh; ++h) {
    ASSERT_EQ(m.twin(m.twin(h)), h);
    ASSERT_NE(m.twin(h), h);
    ASSERT_EQ(m.prev(m.next(h)), h);
    ASSERT_EQ(m.next(m.prev(h)), h);
    ASSERT_EQ(m.head(h), m.tail(m.next(h)));
    ASSERT_EQ(m.tail(m.twin(h)), m.head(h));
    ASSERT_EQ(m.edge(h), m.edge(m.twin(h)));
    ASSERT_FALSE(m.isBoundaryHalfedge(h) && m.isBoundaryHalfedge(m.twin(h)));
    if (m.isBoundaryHalfedge(h)) {
      ++boundary;
      ASSERT_EQ(m.face(h), -1);
    } else {
      ASSERT_EQ(m.face(h), h / 3);
      ASSERT_EQ(m.next(m.next(m.next(h))), h);
    }
  }
  ASSERT_EQ(nh, 3 * m.numFaces() + boundary);
  ASSERT_EQ(2 * m.numEdges(), nh);
  long degreeSum = 0;
  for (int v = 0; v < m.numVertices(); ++v) {
    degreeSum += m.degree(v);
    ASSERT_EQ(m.tail(m.vertexHalfedge(v)), v);
    for (int w : m.neighbors(v)) {
      const int h = m.findHalfedge(v, w);
      ASSERT_GE(h, 0);
      ASSERT_EQ(m.tail(h), v);
      ASSERT_EQ(m.head(h), w);
      ASSERT_EQ(m.findEdge(v, w), m.findEdge(w, v));
    }
  }
  EXPECT_EQ(degreeSum, 2L * m.numEdges());
  for (int e = 0; e < m.numEdges(); ++e) EXPECT_EQ(m.edge(m.edgeHalfedge(e)), e);
}

TEST(Mesh, ConnectivityInvariantsOnClosedAndOpenShapes) {
  expectConsistent(makeIcosphere(2));
  expectConsistent(makeTorus(12, 8));
  expectConsistent(makeGrid(5, 4));
  expectConsistent(makeCylinder(10, 3));
  expectConsistent(makeGenusSurface(2, 2));
  expectConsistent(makeUvSphere(6, 8));
}

TEST(Mesh, DerivedDataIsBuiltOnceAndSharedByCopies) {
  struct Edges {
    int count = 0;
  };
  struct Tag {
    int n = 0;
  };
  int builds = 0;
  auto edgesOf = [&builds](const Mesh& mesh) {
    return [&builds, &mesh] {
      ++builds;
      return std::make_shared<const Edges>(Edges{mesh.numEdges()});
    };
  };
  const Mesh m = makeIcosphere(1);
  const auto a = m.derived<Edges>(edgesOf(m));
  const auto b = m.derived<Edges>(edgesOf(m));
  EXPECT_EQ(builds, 1);
  EXPECT_EQ(a.get(), b.get());
  EXPECT_EQ(a->count, 120);
  const Mesh copy = m;  // NOLINT(performance-unnecessary-copy-initialization): copies share it
  EXPECT_EQ(copy.derived<Edges>(edgesOf(copy)).get(), a.get());
  EXPECT_EQ(builds, 1);
  // Another type has its own slot; another mesh its own data.
  EXPECT_EQ(m.derived<Tag>([] { return std::make_shared<const Tag>(Tag{7}); })->n, 7);
  const Mesh other = makeIcosphere(0);
  EXPECT_EQ(other.derived<Edges>(edgesOf(other))->count, 30);
  EXPECT_EQ(builds, 2);
  // A failed build leaves nothing behind; the next call builds.
  const Mesh third = makeTorus(6, 4);
  EXPECT_THROW((void)third.derived<Edges>([]() -> std::shared_ptr<const Edges> { throw std::runtime_error("no"); }),
               std::runtime_error);
  EXPECT_EQ(third.derived<Edges>(edgesOf(third))->count, 72);
  EXPECT_EQ(builds, 3);
  // A moved-from mesh builds without keeping (it holds no cache).
  Mesh moved = makeIcosphere(0);
  const Mesh taken = std::move(moved);
  EXPECT_EQ(taken.derived<Edges>(edgesOf(taken))->count, 30);
  // NOLINTNEXTLINE(bugprone-use-after-move,clang-analyzer-cplusplus.Move): intended
  EXPECT_EQ(moved.derived<Edges>(edgesOf(moved))->count, 0);
  EXPECT_EQ(builds, 5);
}

TEST(Mesh, DerivedDataIsBuiltOnceUnderConcurrentFirstUse) {
  struct Data {
    int value = 0;
  };
  const Mesh m = makeTorus(12, 8);
  std::atomic<int> builds{0};
  std::vector<const Data*> seen(8, nullptr);
  std::latch start(static_cast<std::ptrdiff_t>(seen.size()));
  std::vector<std::thread> threads;
  for (std::size_t i = 0; i < seen.size(); ++i) {
    threads.emplace_back([&, i] {
      start.arrive_and_wait();  // every thread asks at once
      const auto d = m.derived<Data>([&] {
        ++builds;
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
        return std::make_shared<const Data>(Data{42});
      });
      seen[i] = d.get();
    });
  }
  for (auto& t : threads) t.join();
  EXPECT_EQ(builds.load(), 1);
  for (const Data* d : seen) {
    ASSERT_EQ(d, seen.front());
    EXPECT_EQ(d->value, 42);
  }
}

TEST(Mesh, BoundaryVertexHalfedgeIsTheBoundaryOne) {
  const Mesh m = makeGrid(3, 3);
  int boundaryVertices = 0;
  for (int v = 0; v < m.numVertices(); ++v) {
    if (m.isBoundaryVertex(v)) {
      ++boundaryVertices;
      EXPECT_TRUE(m.isBoundaryHalfedge(m.vertexHalfedge(v)));
    }
  }
  EXPECT_EQ(boundaryVertices, 12);
  // The corner vertex 0 of a grid has neighbours 1, (nx+1) and the diagonal 5? No: the split is
  // along (i,j)-(i+1,j+1), so vertex 0 touches 1, 4 and 5.
  const auto n = m.neighbors(0);
  EXPECT_EQ(std::set<int>(n.begin(), n.end()), (std::set<int>{1, 4, 5}));
  EXPECT_EQ(m.findEdge(0, 6), -1);
}

TEST(Mesh, RejectsNonManifoldEdge) {
  // Three triangles on edge (0, 1).
  EXPECT_THROW(fromRows({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}}, {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}}),
               TopologyError);
}

TEST(Mesh, RejectsNonManifoldVertex) {
  // Two triangles touching only at vertex 0 (a bowtie).
  EXPECT_THROW(fromRows({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {-1, 0, 0}, {-1, -1, 0}}, {{0, 1, 2}, {0, 3, 4}}),
               TopologyError);
  // Two closed tetrahedra sharing one vertex.
  EXPECT_THROW(fromRows({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {-1, 0, 0}, {0, -1, 0}, {0, 0, -1}},
                        {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}, {0, 4, 5}, {0, 6, 4}, {0, 5, 6}, {4, 6, 5}}),
               TopologyError);
}

TEST(Mesh, RejectsInconsistentOrientationAndBadIds) {
  EXPECT_THROW(fromRows({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}}, {{0, 1, 2}, {1, 2, 3}}), TopologyError);
  EXPECT_THROW(fromRows({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, {{0, 1, 3}}), InvalidInputError);
  EXPECT_THROW(fromRows({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, {{0, 1, 1}}), InvalidInputError);
  EXPECT_THROW(fromRows({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {5, 5, 5}}, {{0, 1, 2}}), InvalidInputError);
}

}  // namespace
}  // namespace nrg
