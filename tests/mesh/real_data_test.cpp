// The real meshes of ../shared/data read with the expected counts and topology.
#include "nrg/mesh/mesh_io.h"
#include "nrg/mesh/topology.h"
#include "test_support.h"

#include <gtest/gtest.h>

#include <filesystem>

namespace nrg {
namespace {

struct RealMesh {
  const char* file;
  int vertices, faces, genus, boundaryLoops;
};

void PrintTo(const RealMesh& m, std::ostream* os) {
  *os << m.file;
}

class RealData : public ::testing::TestWithParam<RealMesh> {};

TEST_P(RealData, ReadsWithExpectedCounts) {
  const std::string dir = test::sharedDataDir();
  if (dir.empty()) GTEST_SKIP() << "the shared data folder " << NRG_DATA_DIR << " is absent; skipping real meshes";
  const RealMesh& r = GetParam();
  const std::string path = dir + "/" + r.file;
  if (!std::filesystem::exists(path)) GTEST_SKIP() << path << " is absent";
  const LoadedMesh m = loadMesh(path);
  EXPECT_EQ(m.mesh.numVertices(), r.vertices);
  EXPECT_EQ(m.mesh.numFaces(), r.faces);
  const Topology t = computeTopology(m.mesh);
  EXPECT_EQ(t.components.count, 1);
  EXPECT_EQ(t.genus, r.genus);
  EXPECT_EQ(static_cast<int>(t.boundaryLoops.size()), r.boundaryLoops);
  EXPECT_TRUE(m.report.ok());
}

// Counts from ../shared/data/README.md; genera from its descriptions (knot: 1, 3holes: 3,
// fertility: 4) and, for the others, from the Euler characteristic nrg and CGAL agree on.
INSTANTIATE_TEST_SUITE_P(
    SharedData, RealData,
    ::testing::Values(RealMesh{"chinese-dragon-10k.off", 10000, 19994, 0, 2},
                      RealMesh{"stanford-dragon-50k.off", 50000, 100000, 1, 0},
                      RealMesh{"gargoyle.off", 10002, 20000, 0, 0}, RealMesh{"bumpy-cube.obj", 19970, 39936, 0, 0},
                      RealMesh{"bumpy.off", 1250, 2496, 0, 0}, RealMesh{"knot1.off", 3200, 6400, 1, 0},
                      RealMesh{"3holes.off", 3596, 7200, 3, 0}, RealMesh{"fertility.off", 4494, 9000, 4, 0}),
    [](const auto& p) {
      std::string n = p.param.file;
      for (char& c : n) {
        if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
      }
      return n;
    });

}  // namespace
}  // namespace nrg
