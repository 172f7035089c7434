// Every bad-input class gives its own error, shown with a tiny inline mesh; and what validation
// repairs (orientation, isolated vertices, polygons) comes back as warnings with a valid mesh.
#include "nrg/mesh/validation.h"
#include "nrg/core/errors.h"
#include "nrg/mesh/mesh_io.h"
#include "nrg/mesh/topology.h"
#include "test_support.h"

#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <numbers>

namespace nrg {
namespace {

using test::TempDir;

/// Writes `content` to a file called `name` and loads it; returns the error message, or "" when
/// loading succeeded. Checks that the error is of type E and names the file.
template <class E>
std::string loadError(const std::string& name, const std::string& content) {
  TempDir dir;
  const std::string path = dir.file(name);
  test::writeBytes(path, content);
  try {
    (void)loadMesh(path);
  } catch (const E& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(path), std::string::npos) << "message does not name the file: " << msg;
    return msg;
  } catch (const std::exception& e) {
    ADD_FAILURE() << "wrong exception type for " << name << ": " << e.what();
    return "wrong type";
  }
  ADD_FAILURE() << name << " loaded but should have failed";
  return "";
}

bool has(const std::string& haystack, const std::string& needle) {
  return haystack.find(needle) != std::string::npos;
}

const Finding* findCode(const ValidationReport& r, const std::string& code) {
  for (const auto& f : r.findings) {
    if (f.code == code) return &f;
  }
  return nullptr;
}

PolygonSoup soup(std::vector<std::array<double, 3>> pts, std::vector<std::vector<std::int64_t>> polys) {
  return {std::move(pts), std::move(polys)};
}

const std::string kSquareOff = "OFF\n4 2 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n3 0 1 2\n3 0 2 3\n";

std::string binaryPly(const std::vector<std::array<double, 3>>& pts, const std::vector<std::array<int, 3>>& tris) {
  std::string s = "ply\nformat binary_little_endian 1.0\nelement vertex " + std::to_string(pts.size()) +
                  "\nproperty float x\nproperty float y\nproperty float z\nelement face " +
                  std::to_string(tris.size()) + "\nproperty list uchar int vertex_indices\nend_header\n";
  for (const auto& p : pts) {
    for (double c : p) {
      const auto f = static_cast<float>(c);
      s.append(reinterpret_cast<const char*>(&f), 4);
    }
  }
  for (const auto& t : tris) {
    s.push_back(3);
    for (int id : t) s.append(reinterpret_cast<const char*>(&id), 4);
  }
  return s;
}

std::string binaryStl(const std::vector<std::array<std::array<float, 3>, 3>>& tris) {
  std::string s(80, ' ');
  const auto n = static_cast<std::uint32_t>(tris.size());
  s.append(reinterpret_cast<const char*>(&n), 4);
  for (const auto& t : tris) {
    const float normal[3] = {0, 0, 1};
    s.append(reinterpret_cast<const char*>(normal), 12);
    for (const auto& p : t) s.append(reinterpret_cast<const char*>(p.data()), 12);
    s.append(2, '\0');
  }
  return s;
}

// ------------------------------------------------------------------------------ file classes

TEST(Validation, EmptyFileInEveryFormat) {
  for (const char* name : {"a.off", "a.obj", "a.ply", "a.stl"}) {
    EXPECT_TRUE(has(loadError<InvalidInputError>(name, ""), "empty file")) << name;
    EXPECT_TRUE(has(loadError<InvalidInputError>(name, "  \n\t\n"), "empty file")) << name;
  }
}

TEST(Validation, TruncatedFileInEveryFormat) {
  EXPECT_TRUE(has(loadError<InvalidInputError>("a.off", kSquareOff.substr(0, 30)), "truncated file"));
  EXPECT_TRUE(
      has(loadError<InvalidInputError>("a.off", kSquareOff.substr(0, kSquareOff.size() - 3)), "truncated file"));
  EXPECT_TRUE(has(loadError<InvalidInputError>("a.off", "OFF\n4 2 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n3 0 1 2\n"),
                  "declares 2 faces"));
  EXPECT_TRUE(has(loadError<InvalidInputError>("a.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nf 1 2"), "truncated file"));
  EXPECT_TRUE(has(loadError<InvalidInputError>("a.obj", "v 0 0 0\nv 1 0 0\nv 1 1"), "truncated file"));
  const std::string ply = binaryPly({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}}, {{0, 1, 2}});
  EXPECT_TRUE(has(loadError<InvalidInputError>("a.ply", ply.substr(0, ply.size() - 5)), "truncated file"));
  EXPECT_TRUE(has(loadError<InvalidInputError>("a.ply", ply.substr(0, 40)), "truncated file"));
  EXPECT_TRUE(
      has(loadError<InvalidInputError>("a.ply",
                                       "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                                       "property float z\nelement face 1\nproperty list uchar int vertex_indices\n"
                                       "end_header\n0 0 0\n1 0 0\n"),
          "truncated file"));
  const std::string stl = binaryStl({{{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}}}, {{{0, 0, 0}, {1, 1, 0}, {0, 1, 0}}}});
  EXPECT_TRUE(has(loadError<InvalidInputError>("a.stl", stl.substr(0, stl.size() - 7)), "truncated file"));
  EXPECT_TRUE(has(loadError<InvalidInputError>("a.stl",
                                               "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\n"
                                               "vertex 1 0 0\nvertex 1 1 0\nendloop\nendfacet\n"),
                  "truncated file"));
}

TEST(Validation, GarbageInEveryFormat) {
  std::string binary(512, '\0');
  for (std::size_t i = 0; i < binary.size(); ++i) binary[i] = static_cast<char>((i * 7919 + 13) % 256);
  for (const char* name : {"a.off", "a.obj", "a.ply", "a.stl"}) {
    EXPECT_TRUE(has(loadError<InvalidInputError>(name, "this is not a mesh, just words\n"), "not a valid mesh file"))
        << name;
    EXPECT_TRUE(has(loadError<InvalidInputError>(name, binary), "file")) << name;
  }
  EXPECT_TRUE(
      has(loadError<InvalidInputError>("a.off", "OFF\n4 2 0\n0 0 0\n1 zero 0\n1 1 0\n0 1 0\n3 0 1 2\n3 0 2 3\n"),
          "line 4"));
  EXPECT_TRUE(has(loadError<InvalidInputError>("a.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nf 1 2 x\n"), "line 4"));
  EXPECT_TRUE(has(loadError<InvalidInputError>("a.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty flot x\n"),
                  "unknown property type"));
  EXPECT_THROW((void)loadMesh("mesh.xyz"), InvalidInputError);
  // CGAL reads a colour for every COFF face after the first coloured one (a fuzzer crash).
  const std::string coff = "COFF\n4 2 0\n0 0 0 9\n1 0 0 9\n1 1 0 9\n0 1 0 9\n";
  EXPECT_TRUE(has(loadError<InvalidInputError>("a.off", coff + "3 0 1 2 1 2 3\n3 0 2 3\n"), "needs colour values"));
  EXPECT_EQ(parsePolygonSoup(coff + "3 0 1 2\n3 0 2 3 1 2 3\n", MeshFormat::Off, "a.off").polygons.size(), 2U);
  // A fractional colour makes CGAL scale all three by 255: 1.5 would overflow a byte.
  const std::string rgb = "COFF\n3 1 0\n0 0 0 1.5 0 0\n1 0 0 1 0 0\n0 1 0 1 0 0\n3 0 1 2\n";
  EXPECT_TRUE(has(loadError<InvalidInputError>("a.off", rgb), "neither three bytes"));
  const std::string fractions = "COFF\n3 1 0\n0 0 0 0.5 0 1\n1 0 0 1 0 0\n0 1 0 255 9 0\n3 0 1 2 0.2 0.4 0.6\n";
  EXPECT_EQ(parsePolygonSoup(fractions, MeshFormat::Off, "a.off").polygons.size(), 1U);
  EXPECT_TRUE(has(
      loadError<InvalidInputError>("a.off", "COFF\n3 1 0\n0 0 0 1 0 0\n1 0 0 1 0 0\n0 1 0 1 0 0\n3 0 1 2 9 0.5 0\n"),
      "neither three bytes"));
  // Stream extraction (CGAL) stops at "+-20", where std::from_chars after the '+' reads -20 (a fuzzer
  // crash: CGAL then read a colour past the values it had). One '+' is fine.
  const std::string signs = "COFF\n3 1 0\n0 0 +-20 5 0 0\n1 0 0 5 0 0\n0 1 0 5 0 0\n3 0 1 2\n";
  EXPECT_TRUE(has(loadError<InvalidInputError>("a.off", signs), "line 3"));
  EXPECT_TRUE(has(loadError<InvalidInputError>("a.obj", "v 0 0 +-1\nv 1 0 0\nv 1 1 0\nf 1 2 3\n"), "line 1"));
  EXPECT_EQ(parsePolygonSoup("OFF\n3 1 0\n0 0 +2\n1 0 0\n0 1 0\n+3 0 +1 2\n", MeshFormat::Off, "a.off").points[0][2],
            2);
}

TEST(Validation, PlyIntegerValuesAreWholeAndFitTheirType) {
  const std::string header =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nproperty uchar red\nelement face 1\n"
      "property list uchar int vertex_indices\nend_header\n";
  const std::string vertices = "0 0 0 9\n1 0 0 9\n0 1 0 9\n";
  EXPECT_EQ(parsePolygonSoup(header + vertices + "3 0 1 2\n", MeshFormat::Ply, "a.ply").polygons.size(), 1U);
  // CGAL would read "1.5" as 1 and then ".5" as the next value, and a uchar of 300 as 44.
  EXPECT_TRUE(has(loadError<InvalidInputError>("a.ply", header + vertices + "3 0 1.5 2\n"), "not a whole number"));
  EXPECT_TRUE(
      has(loadError<InvalidInputError>("a.ply", header + "0 0 0 9\n1 0 0 300\n0 1 0 9\n3 0 1 2\n"), "does not fit"));
  EXPECT_TRUE(has(loadError<InvalidInputError>("a.ply", header + vertices + "300 0 1 2\n"), "bad list length"));
  // A float beyond float's range is infinite.
  EXPECT_TRUE(
      has(loadError<InvalidInputError>("a.ply", header + "0 0 1e39 9\n1 0 0 9\n0 1 0 9\n3 0 1 2\n"), "non-finite"));
}

TEST(Validation, NonFiniteCoordinates) {
  // Too small to represent is 0 (as stream extraction reads it), not non-finite.
  EXPECT_EQ(parsePolygonSoup("v 0 0 1e-400\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", MeshFormat::Obj, "a.obj").points[0][2], 0);
  EXPECT_TRUE(has(loadError<InvalidInputError>("a.off", "OFF\n4 2 0\n0 0 0\n1 0 nan\n1 1 0\n0 1 0\n3 0 1 2\n3 0 2 3\n"),
                  "vertex 1"));
  EXPECT_TRUE(has(loadError<InvalidInputError>("a.obj", "v 0 0 0\nv 1 0 0\nv inf 1 0\nf 1 2 3\n"), "vertex 2"));
  EXPECT_TRUE(has(loadError<InvalidInputError>("a.obj", "v 0 0 0\nv 1 0 0\nv 1e999 1 0\nf 1 2 3\n"), "non-finite"));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(has(loadError<InvalidInputError>("a.ply", binaryPly({{0, 0, 0}, {1, 0, 0}, {1, nan, 0}}, {{0, 1, 2}})),
                  "vertex 2 has a non-finite coordinate"));
  EXPECT_TRUE(has(loadError<InvalidInputError>("a.stl",
                                               "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\n"
                                               "vertex 1 0 0\nvertex 1 -inf 0\nendloop\nendfacet\nendsolid x\n"),
                  "non-finite"));
  // The soup level catches what a parser might let through.
  const auto r = buildMesh(soup({{0, 0, 0}, {1, 0, 0}, {0, nan, 0}}, {{0, 1, 2}}), "inline");
  EXPECT_FALSE(r.mesh);
  ASSERT_NE(findCode(r.report, "non_finite_coordinate"), nullptr);
  EXPECT_EQ(findCode(r.report, "non_finite_coordinate")->elements, std::vector<std::int64_t>{2});
}

TEST(Validation, IndexOutOfRange) {
  EXPECT_TRUE(
      has(loadError<InvalidInputError>("a.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n1 1 0\n3 0 1 3\n"), "refers to vertex 3"));
  EXPECT_TRUE(has(loadError<InvalidInputError>("a.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nf 1 2 4\n"), "refers to vertex 4"));
  EXPECT_TRUE(has(loadError<InvalidInputError>("a.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nf 0 1 2\n"), "1-based"));
  EXPECT_TRUE(
      has(loadError<InvalidInputError>("a.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nf -1 -2 -4\n"), "index out of range"));
  EXPECT_TRUE(has(loadError<InvalidInputError>("a.ply", binaryPly({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}}, {{0, 1, 7}})),
                  "refers to vertex 7"));
  const auto r = buildMesh(soup({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, {{0, 1, 2}, {0, 2, -1}}), "inline");
  ASSERT_NE(findCode(r.report, "index_out_of_range"), nullptr);
  EXPECT_EQ(findCode(r.report, "index_out_of_range")->elements, std::vector<std::int64_t>{1});
}

// ------------------------------------------------------------------------------ soup classes

TEST(Validation, DegenerateFaces) {
  // Face 1 repeats a vertex; face 2 is collinear (zero area).
  const std::string off = "OFF\n5 3 0\n0 0 0\n1 0 0\n1 1 0\n2 0 0\n3 0 0\n3 0 1 2\n3 1 1 2\n3 1 3 4\n";
  const std::string msg = loadError<InvalidInputError>("a.off", off);
  EXPECT_TRUE(has(msg, "2 degenerate")) << msg;
  EXPECT_TRUE(has(msg, "(1, 2)")) << msg;
  EXPECT_TRUE(has(msg, "MeshLab")) << msg;
}

TEST(Validation, DuplicateFaces) {
  const std::string msg =
      loadError<InvalidInputError>("a.off", "OFF\n4 3 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n3 0 1 2\n3 0 2 3\n3 2 0 1\n");
  EXPECT_TRUE(has(msg, "duplicate faces (2)")) << msg;
  EXPECT_TRUE(has(msg, "repeats face 0")) << msg;
}

TEST(Validation, NonManifoldEdge) {
  const std::string msg =
      loadError<TopologyError>("a.off", "OFF\n5 3 0\n0 0 0\n1 0 0\n0 1 0\n0 -1 0\n0 0 1\n3 0 1 2\n3 1 0 3\n3 0 1 4\n");
  EXPECT_TRUE(has(msg, "non-manifold edges")) << msg;
  EXPECT_TRUE(has(msg, "edge (0, 1) is shared by 3 faces")) << msg;
}

TEST(Validation, NonManifoldVertex) {
  const std::string msg =
      loadError<TopologyError>("a.off", "OFF\n5 2 0\n0 0 0\n1 0 0\n1 1 0\n-1 0 0\n-1 -1 0\n3 0 1 2\n3 0 3 4\n");
  EXPECT_TRUE(has(msg, "non-manifold vertices")) << msg;
  EXPECT_TRUE(has(msg, "vertex 0 joins 2 separate fans")) << msg;
}

TEST(Validation, SplitsNonManifoldVerticesWhenAsked) {
  // Two triangles touching at vertex 0 only.
  const PolygonSoup bowtie = soup({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {-1, 0, 0}, {-1, -1, 0}}, {{0, 1, 2}, {0, 3, 4}});
  EXPECT_FALSE(buildMesh(bowtie, "bowtie").report.ok());
  MeshBuildOptions o;
  o.splitNonManifoldVertices = true;
  const MeshBuildResult r = buildMesh(bowtie, "bowtie", o);
  ASSERT_TRUE(r.report.ok()) << r.report.errorMessage();
  ASSERT_TRUE(r.mesh.has_value());
  EXPECT_EQ(r.mesh->numVertices(), 6);
  EXPECT_EQ(std::count(r.inputVertex.begin(), r.inputVertex.end(), 0), 2);
  EXPECT_EQ(computeComponents(*r.mesh).count, 2);
  bool warned = false;
  for (const Finding& f : r.report.findings) {
    if (f.code == "split_non_manifold_vertices") {
      warned = true;
      EXPECT_EQ(f.severity, Severity::Warning);
      EXPECT_EQ(f.count, 1);
    }
  }
  EXPECT_TRUE(warned);
  // Both copies sit where the input vertex is; faces use one copy each.
  for (int v = 0; v < r.mesh->numVertices(); ++v) {
    const auto& p = bowtie.points[static_cast<std::size_t>(r.inputVertex[static_cast<std::size_t>(v)])];
    EXPECT_EQ(r.mesh->V()(v, 0), p[0]);
    EXPECT_EQ(r.mesh->V()(v, 1), p[1]);
  }
}

TEST(Validation, NonOrientableMoebiusStrip) {
  const int n = 8;
  std::string off = "OFF\n" + std::to_string(2 * n) + " " + std::to_string(2 * n) + " 0\n";
  for (int i = 0; i < n; ++i) {
    const double u = 2 * std::numbers::pi * i / n;
    for (double s : {0.3, -0.3}) {
      off += std::to_string((1 + s * std::cos(u / 2)) * std::cos(u)) + " " +
             std::to_string((1 + s * std::cos(u / 2)) * std::sin(u)) + " " + std::to_string(s * std::sin(u / 2)) + "\n";
    }
  }
  auto t = [](int i) { return 2 * i; };
  auto b = [](int i) { return 2 * i + 1; };
  auto quad = [&](int p, int q, int r, int s) {
    off += "3 " + std::to_string(p) + " " + std::to_string(q) + " " + std::to_string(r) + "\n";
    off += "3 " + std::to_string(p) + " " + std::to_string(r) + " " + std::to_string(s) + "\n";
  };
  for (int i = 0; i + 1 < n; ++i) quad(t(i), b(i), b(i + 1), t(i + 1));
  quad(t(n - 1), b(n - 1), t(0), b(0));  // the half twist
  const std::string msg = loadError<TopologyError>("a.off", off);
  EXPECT_TRUE(has(msg, "non-orientable")) << msg;
}

TEST(Validation, InconsistentOrientationIsRepaired) {
  // An octahedron with three faces flipped.
  const std::vector<std::array<double, 3>> pts = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  std::vector<std::vector<std::int64_t>> tris = {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4},
                                                 {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};
  for (int f : {1, 4, 6}) std::swap(tris[f][1], tris[f][2]);
  const auto r = buildMesh(soup(pts, tris), "octahedron");
  ASSERT_TRUE(r.mesh);
  const Finding* f = findCode(r.report, "reoriented");
  ASSERT_NE(f, nullptr);
  EXPECT_EQ(f->count, 3);
  EXPECT_EQ(f->severity, Severity::Warning);
  EXPECT_EQ(computeTopology(*r.mesh).genus, 0);
  // The majority orientation (outward) is kept.
  for (int face = 0; face < 8; ++face) {
    const Eigen::Vector3d a = r.mesh->V().row(r.mesh->F()(face, 0)), b = r.mesh->V().row(r.mesh->F()(face, 1)),
                          c = r.mesh->V().row(r.mesh->F()(face, 2));
    EXPECT_GT((b - a).cross(c - a).dot(a + b + c), 0);
  }
  MeshBuildOptions strict;
  strict.orient = false;
  const auto s = buildMesh(soup(pts, tris), "octahedron", strict);
  EXPECT_FALSE(s.mesh);
  EXPECT_THROW(s.report.throwIfError(), TopologyError);
}

TEST(Validation, IsolatedVerticesAreDroppedWithAWarning) {
  const auto r = buildMesh(soup({{9, 9, 9}, {0, 0, 0}, {1, 0, 0}, {7, 7, 7}, {0, 1, 0}}, {{1, 2, 4}}), "inline");
  ASSERT_TRUE(r.mesh);
  EXPECT_EQ(r.mesh->numVertices(), 3);
  const Finding* f = findCode(r.report, "isolated_vertices");
  ASSERT_NE(f, nullptr);
  EXPECT_EQ(f->severity, Severity::Warning);
  EXPECT_EQ(f->elements, (std::vector<std::int64_t>{0, 3}));
  EXPECT_EQ(r.inputVertex, (std::vector<int>{1, 2, 4}));
  EXPECT_EQ(r.mesh->F()(0, 0), 0);
  EXPECT_EQ(r.mesh->F()(0, 2), 2);
  MeshBuildOptions strict;
  strict.dropIsolatedVertices = false;
  EXPECT_FALSE(buildMesh(soup({{9, 9, 9}, {0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, {{1, 2, 3}}), "inline", strict).mesh);
}

TEST(Validation, SeveralComponentsAreKeptAndReported) {
  const auto r = buildMesh(
      soup({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {5, 0, 0}, {6, 0, 0}, {5, 1, 0}}, {{0, 1, 2}, {3, 4, 5}}), "inline");
  ASSERT_TRUE(r.mesh);
  const Finding* f = findCode(r.report, "components");
  ASSERT_NE(f, nullptr);
  EXPECT_EQ(f->count, 2);
  EXPECT_EQ(f->severity, Severity::Info);
  EXPECT_TRUE(r.report.ok());
}

TEST(Validation, PolygonsAreTriangulated) {
  // A non-convex L-shaped hexagon and a quad.
  const auto r =
      buildMesh(soup({{0, 0, 0}, {2, 0, 0}, {2, 1, 0}, {1, 1, 0}, {1, 2, 0}, {0, 2, 0}, {3, 0, 0}, {3, 1, 0}},
                     {{0, 1, 2, 3, 4, 5}, {1, 6, 7, 2}}),
                "inline");
  ASSERT_TRUE(r.mesh) << r.report.errorMessage();
  EXPECT_EQ(r.mesh->numFaces(), 4 + 2);
  EXPECT_EQ(r.inputFace, (std::vector<int>{0, 0, 0, 0, 1, 1}));
  double area = 0;
  for (int f = 0; f < r.mesh->numFaces(); ++f) {
    const Eigen::Vector3d a = r.mesh->V().row(r.mesh->F()(f, 0)), b = r.mesh->V().row(r.mesh->F()(f, 1)),
                          c = r.mesh->V().row(r.mesh->F()(f, 2));
    const double z = (b - a).cross(c - a).z();
    EXPECT_GT(z, 0) << "triangle " << f << " flipped";
    area += 0.5 * z;
  }
  EXPECT_NEAR(area, 3.0 + 1.0, 1e-12);
  ASSERT_NE(findCode(r.report, "polygons_triangulated"), nullptr);
}

TEST(Validation, TooFewCornersAndNoFaces) {
  EXPECT_NE(findCode(buildMesh(soup({{0, 0, 0}, {1, 0, 0}}, {{0, 1}}), "x").report, "too_few_corners"), nullptr);
  const auto r = buildMesh(soup({{0, 0, 0}}, {}), "x");
  EXPECT_FALSE(r.mesh);
  EXPECT_THROW(r.report.throwIfError(), InvalidInputError);
}

TEST(Validation, ErrorsAreAllReportedAtOnce) {
  // A degenerate face and a duplicate face in one file: both appear.
  const auto r = buildMesh(soup({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}}, {{0, 1, 1}, {0, 1, 2}, {1, 2, 0}}), "x");
  EXPECT_NE(findCode(r.report, "degenerate_face"), nullptr);
  EXPECT_NE(findCode(r.report, "duplicate_face"), nullptr);
}

}  // namespace
}  // namespace nrg
