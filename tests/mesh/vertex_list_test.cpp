#include "nrg/mesh/vertex_list_file.h"

#include "nrg/core/errors.h"
#include "nrg/mesh/mesh_io.h"
#include "nrg/mesh/validation.h"

#include <gtest/gtest.h>

namespace nrg {
namespace {

// A file with 5 vertices of which vertex 2 is isolated: the mesh keeps 0, 1, 3, 4.
LoadedMesh squareWithAnIsolatedVertex() {
  const std::string off = "OFF\n5 2 0\n0 0 0\n1 0 0\n9 9 9\n1 1 0\n0 1 0\n3 0 1 3\n3 0 3 4\n";
  MeshBuildResult b = buildMesh(parsePolygonSoup(off, MeshFormat::Off, "x.off"), "x.off");
  return {std::move(*b.mesh), std::move(b.report), std::move(b.inputVertex), std::move(b.inputFace),
          b.inputVertexCount};
}

TEST(VertexList, ParsesIdsOfTheFileAsRead) {
  const LoadedMesh m = squareWithAnIsolatedVertex();
  ASSERT_EQ(m.mesh.numVertices(), 4);
  const std::vector<int> v = parseVertexList("# samples\n4\n\n  0 # the origin\n3 1\n", m);
  ASSERT_EQ(v.size(), 4U);
  for (std::size_t i = 0; i < v.size(); ++i)
    EXPECT_EQ(m.inputVertex[static_cast<std::size_t>(v[i])], std::vector<int>({4, 0, 3, 1})[i]);
}

TEST(VertexList, BadListsNameTheLine) {
  const LoadedMesh m = squareWithAnIsolatedVertex();
  auto message = [&](const std::string& text) {
    try {
      (void)parseVertexList(text, m, "s.txt");
    } catch (const InvalidInputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message("0\n1.5\n").find("s.txt line 2"), std::string::npos);
  EXPECT_NE(message("0\n7\n").find("not in the mesh"), std::string::npos);
  EXPECT_NE(message("-1\n").find("not in the mesh"), std::string::npos);
  EXPECT_NE(message("2\n").find("used by no face"), std::string::npos);
  EXPECT_NE(message("0\n0\n").find("twice"), std::string::npos);
  EXPECT_NE(message("# nothing\n").find("no vertex ids"), std::string::npos);
  EXPECT_THROW((void)readVertexList("/no/such/file.txt", m), IoError);
}

}  // namespace
}  // namespace nrg
