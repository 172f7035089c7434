// Write-then-read round trips for every format, STL input, colours, and atomic output.
#include "nrg/mesh/mesh_io.h"
#include "nrg/core/atomic_file.h"
#include "nrg/core/errors.h"
#include "nrg/mesh/mesh_file_check.h"
#include "nrg/mesh/procedural_shapes.h"
#include "test_support.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

namespace nrg {
namespace {

using test::TempDir;

Mesh jitteredTorus() {
  // Coordinates with full double precision, to check exact round trips.
  Mesh t = makeTorus(9, 7, 1.0, 0.3);
  Positions V = t.V();
  for (Eigen::Index i = 0; i < V.rows(); ++i) V.row(i) *= 1.0 + 1e-9 * static_cast<double>(i) / 3.0;
  return {V, t.F()};
}

std::size_t filesIn(const std::filesystem::path& dir) {
  return static_cast<std::size_t>(std::distance(std::filesystem::directory_iterator(dir), {}));
}

TEST(MeshIo, RoundTripEveryWrittenFormatExactly) {
  const Mesh m = jitteredTorus();
  TempDir dir;
  for (const char* name : {"t.obj", "t.off", "t.ply", "t_ascii.ply"}) {
    SCOPED_TRACE(name);
    MeshWriteOptions o;
    o.binary = std::string(name) != "t_ascii.ply";
    const std::string path = dir.file(name);
    writeMesh(path, m, o);
    const LoadedMesh back = loadMesh(path);
    ASSERT_EQ(back.mesh.numVertices(), m.numVertices());
    ASSERT_EQ(back.mesh.numFaces(), m.numFaces());
    EXPECT_EQ(back.mesh.V(), m.V());  // bit-exact
    EXPECT_EQ(back.mesh.F(), m.F());
    EXPECT_TRUE(back.report.findings.empty());
  }
  EXPECT_EQ(filesIn(dir.path()), 4u);  // no temporary files left behind
}

TEST(MeshIo, PlyColoursAreWritten) {
  const Mesh m = makeGrid(2, 1);
  MeshWriteOptions o;
  o.binary = false;
  o.vertexColors.assign(static_cast<std::size_t>(m.numVertices()), Rgb{10, 20, 30});
  o.faceColors.assign(static_cast<std::size_t>(m.numFaces()), Rgb{200, 100, 0});
  TempDir dir;
  writeMesh(dir.file("c.ply"), m, o);
  const std::string text = readFileBytes(dir.file("c.ply"));
  EXPECT_NE(text.find("property uchar red"), std::string::npos);
  EXPECT_NE(text.find(" 10 20 30\n"), std::string::npos);
  EXPECT_NE(text.find(" 200 100 0\n"), std::string::npos);
  EXPECT_EQ(loadMesh(dir.file("c.ply")).mesh.F(), m.F());
  o.binary = true;
  writeMesh(dir.file("cb.ply"), m, o);
  EXPECT_EQ(loadMesh(dir.file("cb.ply")).mesh.V(), m.V());
  // Wrong colour counts and colours in formats without them are refused.
  o.faceColors.pop_back();
  EXPECT_THROW(writeMesh(dir.file("bad.ply"), m, o), InvalidInputError);
  MeshWriteOptions objColours;
  objColours.vertexColors.assign(static_cast<std::size_t>(m.numVertices()), Rgb{});
  EXPECT_THROW(writeMesh(dir.file("bad.obj"), m, objColours), InvalidInputError);
  EXPECT_FALSE(std::filesystem::exists(dir.file("bad.ply")));
}

TEST(MeshIo, ReadsAsciiAndBinaryStl) {
  // A tetrahedron; STL repeats corners per facet and the reader merges them.
  const float p[4][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  const int tris[4][3] = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  std::ostringstream ascii;
  ascii << "solid tet\n";
  std::string binary(80, 'x');
  const std::uint32_t n = 4;
  binary.append(reinterpret_cast<const char*>(&n), 4);
  for (const auto& t : tris) {
    ascii << " facet normal 0 0 0\n  outer loop\n";
    const float zero[3] = {0, 0, 0};
    binary.append(reinterpret_cast<const char*>(zero), 12);
    for (int k = 0; k < 3; ++k) {
      ascii << "   vertex " << p[t[k]][0] << ' ' << p[t[k]][1] << ' ' << p[t[k]][2] << '\n';
      binary.append(reinterpret_cast<const char*>(p[t[k]]), 12);
    }
    ascii << "  endloop\n endfacet\n";
    binary.append(2, '\0');
  }
  ascii << "endsolid tet\n";
  TempDir dir;
  for (const auto& [name, bytes] : {std::pair{"a.stl", ascii.str()}, std::pair{"b.stl", binary}}) {
    SCOPED_TRACE(name);
    test::writeBytes(dir.file(name), bytes);
    const LoadedMesh m = loadMesh(dir.file(name));
    EXPECT_EQ(m.mesh.numVertices(), 4);
    EXPECT_EQ(m.mesh.numFaces(), 4);
    EXPECT_EQ(m.mesh.numEdges(), 6);
  }
}

TEST(MeshIo, ObjWithTexturesNormalsGroupsAndRelativeIds) {
  TempDir dir;
  test::writeBytes(dir.file("q.obj"),
                   "# comment\nmtllib m.mtl\no thing\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nvn 0 0 1\n"
                   "g side\nusemtl red\ns off\nf 1/1/1 2/1/1 3/1/1\nf -4//1 -2//1 -1//1\n");
  const LoadedMesh m = loadMesh(dir.file("q.obj"));
  EXPECT_EQ(m.mesh.numFaces(), 2);
  EXPECT_EQ(m.mesh.F()(1, 0), 0);
  EXPECT_EQ(m.mesh.F()(1, 1), 2);
  EXPECT_EQ(m.mesh.F()(1, 2), 3);
}

TEST(MeshIo, OffWithTextureCoordinatesReadsItsCoordinates) {
  // CGAL 5.5 reads STOFF texture coordinates at an uninitialised offset; nrg reads these files
  // as OFF, NOFF or COFF and drops the texture coordinates.
  const char* files[] = {
      "STOFF\n4 2 0\n0 0 0 0.1 0.2\n1 0 0 0.3 0.4\n1 2 0 0.5 0.6\n0 2 3 0.7 0.8\n3 0 1 2\n3 0 2 3\n",
      "# leading comment\nSTNOFF\n4 2 0\n0 0 0 0 0 1 0.1 0.2\n1 0 0 0 0 1 0.3 0.4\n1 2 0 0 0 1 0.5 0.6\n"
      "0 2 3 0 0 1 0.7 0.8\n3 0 1 2\n3 0 2 3\n",
      "STCOFF 4 2 0\n0 0 0 255 0 0 0.1 0.2\n1 0 0 0 255 0 0.3 0.4\n1 2 0 0 0 255 0.5 0.6\n"
      "0 2 3 9 9 9 0.7 0.8\n3 0 1 2\n3 0 2 3\n"};
  // Whether CGAL would have misread them depends on stack contents, so the rewrite is checked too.
  EXPECT_EQ(withoutOffTextureKeyword("STOFF\n3 1 0\n"), "OFF\n3 1 0\n");
  EXPECT_EQ(withoutOffTextureKeyword("# c\n  STNOFF 4 2 0\n"), "# c\n  NOFF 4 2 0\n");
  EXPECT_EQ(withoutOffTextureKeyword("STCOFF\n"), "STCOFF\n");
  EXPECT_EQ(withoutOffTextureKeyword("STCNOFF\n"), "STCNOFF\n");
  EXPECT_EQ(withoutOffTextureKeyword("OFF\n# STOFF\n"), "OFF\n# STOFF\n");
  const double expected[4][3] = {{0, 0, 0}, {1, 0, 0}, {1, 2, 0}, {0, 2, 3}};
  for (const char* text : files) {
    SCOPED_TRACE(text);
    const PolygonSoup soup = parsePolygonSoup(text, MeshFormat::Off, "t.off");
    ASSERT_EQ(soup.points.size(), 4U);
    for (std::size_t i = 0; i < 4; ++i) {
      for (std::size_t k = 0; k < 3; ++k) EXPECT_EQ(soup.points[i][k], expected[i][k]) << "vertex " << i;
    }
    ASSERT_EQ(soup.polygons.size(), 2U);
    EXPECT_EQ(soup.polygons[1], (std::vector<std::int64_t>{0, 2, 3}));
  }
}

TEST(MeshIo, ObjFaceCornersMaySitBetweenTabs) {
  // CGAL skips from a corner's id to the next space: it would read "f 1/1\t2/2\t3/3 4/4" as 1 4.
  const PolygonSoup soup =
      parsePolygonSoup("v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1/1\t2/2\t3/3 4/4\r\n", MeshFormat::Obj, "t.obj");
  ASSERT_EQ(soup.polygons.size(), 1U);
  EXPECT_EQ(soup.polygons[0], (std::vector<std::int64_t>{0, 1, 2, 3}));
  EXPECT_EQ(withObjSpaces("f 1\t2\v3\f4\r\nv"), "f 1 2 3 4 \nv");
  // A corner longer than the 256 characters it skips is refused.
  EXPECT_THROW((void)parsePolygonSoup("v 0 0 0\nv 1 0 0\nv 1 1 0\nf 1/" + std::string(300, '1') + " 2 3\n",
                                      MeshFormat::Obj, "t.obj"),
               InvalidInputError);
}

TEST(MeshIo, AtomicWritesLeaveNoPartialFile) {
  TempDir dir;
  const std::string path = dir.file("out.txt");
  EXPECT_THROW(writeFileAtomically(path,
                                   [](std::ostream& out) {
                                     out << "half";
                                     throw IoError("simulated failure");
                                   }),
               IoError);
  EXPECT_EQ(filesIn(dir.path()), 0u);
  writeTextFileAtomically(path, "first");
  EXPECT_THROW(writeFileAtomically(path, [](std::ostream&) { throw IoError("again"); }), IoError);
  EXPECT_EQ(readFileBytes(path), "first");  // the old file is untouched
  EXPECT_THROW(writeMesh(dir.file("missing/dir/m.obj"), makeGrid(1, 1)), IoError);
  EXPECT_THROW(writeMesh(dir.file("m.stl"), makeGrid(1, 1)), InvalidInputError);
  EXPECT_EQ(filesIn(dir.path()), 1u);
}

TEST(MeshIo, MissingFileAndFolderAreIoErrors) {
  EXPECT_THROW((void)loadMesh("/nonexistent/nowhere.obj"), IoError);
  TempDir dir;
  std::filesystem::create_directory(dir.file("d.obj"));
  EXPECT_THROW((void)loadMesh(dir.file("d.obj")), IoError);
}

TEST(MeshIo, FormatFromExtensionIsCaseInsensitive) {
  EXPECT_EQ(formatFromPath("a/b.OBJ"), MeshFormat::Obj);
  EXPECT_EQ(formatFromPath("x.Ply"), MeshFormat::Ply);
  EXPECT_EQ(formatFromPath("x.off"), MeshFormat::Off);
  EXPECT_EQ(formatFromPath("x.stl"), MeshFormat::Stl);
  EXPECT_THROW((void)formatFromPath("x.vtk"), InvalidInputError);
  EXPECT_THROW((void)formatFromPath("noext"), InvalidInputError);
}

}  // namespace
}  // namespace nrg
