// Mesh file input through CGAL 5.5's polygon-soup readers (the only CGAL include of the mesh
// module), guarded by checkMeshFile(); output by plain writers.
#include "nrg/mesh/mesh_io.h"

#include "nrg/core/atomic_file.h"
#include "nrg/core/errors.h"
#include "nrg/mesh/mesh_file_check.h"

#include <CGAL/IO/OBJ.h>
#include <CGAL/IO/OFF.h>
#include <CGAL/IO/PLY.h>
#include <CGAL/IO/STL.h>
#include <CGAL/Simple_cartesian.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <numeric>
#include <sstream>

namespace nrg {

const char* formatName(MeshFormat format) {
  switch (format) {
    case MeshFormat::Obj: return "obj";
    case MeshFormat::Ply: return "ply";
    case MeshFormat::Off: return "off";
    case MeshFormat::Stl: return "stl";
  }
  return "unknown";
}

MeshFormat formatFromPath(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext == ".obj") return MeshFormat::Obj;
  if (ext == ".ply") return MeshFormat::Ply;
  if (ext == ".off") return MeshFormat::Off;
  if (ext == ".stl") return MeshFormat::Stl;
  throw InvalidInputError(path + ": unknown mesh format '" + ext + "'; use .obj, .ply, .off or .stl");
}

namespace {

using Point = CGAL::Simple_cartesian<double>::Point_3;

std::string problemTitle(FileProblem p) {
  switch (p) {
    case FileProblem::Empty: return "empty file";
    case FileProblem::Truncated: return "truncated file";
    case FileProblem::Garbage: return "not a valid mesh file";
    case FileProblem::NonFiniteCoordinate: return "non-finite coordinate";
    case FileProblem::IndexOutOfRange: return "index out of range";
  }
  return "invalid file";
}

}  // namespace

PolygonSoup parsePolygonSoup(std::string_view bytes, MeshFormat format, const std::string& source) {
  const FileCheck check = checkMeshFile(bytes, format);
  if (check.problem) {
    throw InvalidInputError(source + ": " + problemTitle(*check.problem) + ": " + check.message);
  }

  std::istringstream in{format == MeshFormat::Off   ? withoutOffTextureKeyword(bytes)
                        : format == MeshFormat::Obj ? withObjSpaces(bytes)
                                                    : std::string(bytes),
                        std::ios::in | std::ios::binary};
  std::vector<Point> points;
  std::vector<std::vector<std::size_t>> polygons;
  bool ok = false;
  switch (format) {
    case MeshFormat::Off: ok = CGAL::IO::read_OFF(in, points, polygons, CGAL::parameters::verbose(false)); break;
    case MeshFormat::Obj: ok = CGAL::IO::read_OBJ(in, points, polygons, CGAL::parameters::verbose(false)); break;
    case MeshFormat::Ply: ok = CGAL::IO::read_PLY(in, points, polygons, CGAL::parameters::verbose(false)); break;
    case MeshFormat::Stl: ok = CGAL::IO::read_STL(in, points, polygons, CGAL::parameters::verbose(false)); break;
  }
  if (!ok) {
    throw InvalidInputError(source + ": not a valid mesh file: the " + formatName(format) +
                            " reader (CGAL) rejected it; check that the file is a " + formatName(format) + " mesh");
  }
  if (check.declaredVertices >= 0 && static_cast<std::int64_t>(points.size()) != check.declaredVertices) {
    throw InvalidInputError(source + ": not a valid mesh file: the reader found " + std::to_string(points.size()) +
                            " vertices where the file declares " + std::to_string(check.declaredVertices));
  }
  if (check.declaredFaces >= 0 && static_cast<std::int64_t>(polygons.size()) != check.declaredFaces) {
    throw InvalidInputError(source + ": not a valid mesh file: the reader found " + std::to_string(polygons.size()) +
                            " faces where the file declares " + std::to_string(check.declaredFaces));
  }

  PolygonSoup soup;
  soup.points.reserve(points.size());
  for (const auto& p : points) soup.points.push_back({p.x(), p.y(), p.z()});
  soup.polygons.reserve(polygons.size());
  for (const auto& poly : polygons) soup.polygons.emplace_back(poly.begin(), poly.end());
  return soup;
}

PolygonSoup readPolygonSoup(const std::string& path) {
  const MeshFormat format = formatFromPath(path);
  return parsePolygonSoup(readFileBytes(path), format, path);
}

LoadedMesh loadMesh(const std::string& path, const MeshBuildOptions& options) {
  MeshBuildResult built = buildMesh(readPolygonSoup(path), path, options);
  built.report.throwIfError();
  return {std::move(*built.mesh), std::move(built.report), std::move(built.inputVertex), std::move(built.inputFace),
          built.inputVertexCount};
}

Rgb labelColour(int i) {
  const double h = std::fmod(0.618033988749895 * i, 1.0) * 6;
  const double s = 0.65, v = 0.95, c = v * s, x = c * (1 - std::abs(std::fmod(h, 2) - 1)), mm = v - c;
  double r = 0, g = 0, b = 0;
  switch (static_cast<int>(h)) {
    case 0: r = c, g = x; break;
    case 1: r = x, g = c; break;
    case 2: g = c, b = x; break;
    case 3: g = x, b = c; break;
    case 4: r = x, b = c; break;
    default: r = c, b = x; break;
  }
  auto q = [&](double t) { return static_cast<std::uint8_t>(std::lround(255 * (t + mm))); };
  return {q(r), q(g), q(b)};
}

LoadedMesh loadedFromMesh(Mesh mesh, const std::string& source) {
  LoadedMesh m;
  m.inputVertex.resize(static_cast<std::size_t>(mesh.numVertices()));
  std::iota(m.inputVertex.begin(), m.inputVertex.end(), 0);
  m.inputFace.resize(static_cast<std::size_t>(mesh.numFaces()));
  std::iota(m.inputFace.begin(), m.inputFace.end(), 0);
  m.inputVertexCount = mesh.numVertices();
  m.report.source = source;
  m.mesh = std::move(mesh);
  return m;
}

int meshVertexOf(const LoadedMesh& mesh, std::int64_t inputId, const std::string& what) {
  if (inputId >= 0 && inputId < mesh.inputVertexCount) {
    // inputVertex is increasing (isolated vertices are skipped, the rest keep their order).
    const auto it = std::lower_bound(mesh.inputVertex.begin(), mesh.inputVertex.end(), inputId);
    if (it != mesh.inputVertex.end() && *it == inputId) return static_cast<int>(it - mesh.inputVertex.begin());
    throw InvalidInputError(what + " " + std::to_string(inputId) + " of " + mesh.report.source +
                            " is an isolated vertex (no face uses it, so it was dropped)");
  }
  throw InvalidInputError(what + " " + std::to_string(inputId) + " is not a vertex of " + mesh.report.source + " (" +
                          std::to_string(mesh.inputVertexCount) + " vertices, ids are 0-based)");
}

std::vector<int> inputFaceIds(const LoadedMesh& mesh, const std::vector<int>& faces) {
  std::vector<int> out;
  out.reserve(faces.size());
  for (const int f : faces) out.push_back(mesh.inputFace[static_cast<std::size_t>(f)]);
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

namespace {

void putNumber(std::ostream& out, double x) {
  char buf[32];
  const int n = std::snprintf(buf, sizeof buf, "%.17g", x);
  out.write(buf, n);
}

template <class T>
void putBinary(std::ostream& out, T value) {
  static_assert(std::endian::native == std::endian::little, "binary PLY output assumes a little-endian host");
  char buf[sizeof(T)];
  std::memcpy(buf, &value, sizeof(T));
  out.write(buf, sizeof(T));
}

void writeObj(std::ostream& out, const Positions& V, const Faces& F) {
  out << "# written by nrg\n";
  for (Eigen::Index v = 0; v < V.rows(); ++v) {
    out << "v ";
    putNumber(out, V(v, 0));
    out << ' ';
    putNumber(out, V(v, 1));
    out << ' ';
    putNumber(out, V(v, 2));
    out << '\n';
  }
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    out << "f " << F(f, 0) + 1 << ' ' << F(f, 1) + 1 << ' ' << F(f, 2) + 1 << '\n';
}

void writeOff(std::ostream& out, const Positions& V, const Faces& F) {
  out << "OFF\n" << V.rows() << ' ' << F.rows() << " 0\n";
  for (Eigen::Index v = 0; v < V.rows(); ++v) {
    putNumber(out, V(v, 0));
    out << ' ';
    putNumber(out, V(v, 1));
    out << ' ';
    putNumber(out, V(v, 2));
    out << '\n';
  }
  for (Eigen::Index f = 0; f < F.rows(); ++f) out << "3 " << F(f, 0) << ' ' << F(f, 1) << ' ' << F(f, 2) << '\n';
}

void writePly(std::ostream& out, const Positions& V, const Faces& F, const MeshWriteOptions& o) {
  const bool vc = !o.vertexColors.empty(), fc = !o.faceColors.empty(), fl = !o.faceLabels.empty();
  out << "ply\nformat " << (o.binary ? "binary_little_endian" : "ascii") << " 1.0\ncomment written by nrg\n";
  out << "element vertex " << V.rows() << "\nproperty double x\nproperty double y\nproperty double z\n";
  if (vc) out << "property uchar red\nproperty uchar green\nproperty uchar blue\n";
  out << "element face " << F.rows() << "\nproperty list uchar int vertex_indices\n";
  if (fc) out << "property uchar red\nproperty uchar green\nproperty uchar blue\n";
  if (fl) out << "property int " << o.faceLabelName << '\n';
  out << "end_header\n";
  for (Eigen::Index v = 0; v < V.rows(); ++v) {
    const auto c = vc ? o.vertexColors[static_cast<std::size_t>(v)] : Rgb{};
    if (o.binary) {
      for (int k = 0; k < 3; ++k) putBinary(out, V(v, k));
      if (vc) out.write(reinterpret_cast<const char*>(c.data()), 3);
    } else {
      putNumber(out, V(v, 0));
      out << ' ';
      putNumber(out, V(v, 1));
      out << ' ';
      putNumber(out, V(v, 2));
      if (vc) out << ' ' << int{c[0]} << ' ' << int{c[1]} << ' ' << int{c[2]};
      out << '\n';
    }
  }
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const auto c = fc ? o.faceColors[static_cast<std::size_t>(f)] : Rgb{};
    if (o.binary) {
      putBinary<std::uint8_t>(out, 3);
      for (int k = 0; k < 3; ++k) putBinary<std::int32_t>(out, F(f, k));
      if (fc) out.write(reinterpret_cast<const char*>(c.data()), 3);
      if (fl) putBinary<std::int32_t>(out, o.faceLabels[static_cast<std::size_t>(f)]);
    } else {
      out << "3 " << F(f, 0) << ' ' << F(f, 1) << ' ' << F(f, 2);
      if (fc) out << ' ' << int{c[0]} << ' ' << int{c[1]} << ' ' << int{c[2]};
      if (fl) out << ' ' << o.faceLabels[static_cast<std::size_t>(f)];
      out << '\n';
    }
  }
}

}  // namespace

void writeMesh(const std::string& path, const Positions& V, const Faces& F, const MeshWriteOptions& options) {
  const MeshFormat format = formatFromPath(path);
  if (format == MeshFormat::Stl) throw InvalidInputError(path + ": nrg writes .obj, .ply and .off, not .stl");
  if (!options.vertexColors.empty() && static_cast<Eigen::Index>(options.vertexColors.size()) != V.rows()) {
    throw InvalidInputError("writeMesh: " + std::to_string(options.vertexColors.size()) + " vertex colours for " +
                            std::to_string(V.rows()) + " vertices");
  }
  if (!options.faceColors.empty() && static_cast<Eigen::Index>(options.faceColors.size()) != F.rows()) {
    throw InvalidInputError("writeMesh: " + std::to_string(options.faceColors.size()) + " face colours for " +
                            std::to_string(F.rows()) + " faces");
  }
  if (!options.faceLabels.empty() && static_cast<Eigen::Index>(options.faceLabels.size()) != F.rows()) {
    throw InvalidInputError("writeMesh: " + std::to_string(options.faceLabels.size()) + " face labels for " +
                            std::to_string(F.rows()) + " faces");
  }
  const bool validName = !options.faceLabelName.empty() &&
                         std::all_of(options.faceLabelName.begin(), options.faceLabelName.end(),
                                     [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; });
  if (!options.faceLabels.empty() && !validName) {
    throw InvalidInputError("writeMesh: the face label property name '" + options.faceLabelName +
                            "' is not a PLY name (letters, digits, _)");
  }
  if (format != MeshFormat::Ply &&
      (!options.vertexColors.empty() || !options.faceColors.empty() || !options.faceLabels.empty())) {
    throw InvalidInputError(path + ": colours and face labels can only be written to .ply files");
  }
  writeFileAtomically(
      path,
      [&](std::ostream& out) {
        switch (format) {
          case MeshFormat::Obj: writeObj(out, V, F); break;
          case MeshFormat::Off: writeOff(out, V, F); break;
          case MeshFormat::Ply: writePly(out, V, F, options); break;
          case MeshFormat::Stl: break;
        }
      },
      format == MeshFormat::Ply && options.binary);
}

void writeMesh(const std::string& path, const Mesh& mesh, const MeshWriteOptions& options) {
  writeMesh(path, mesh.V(), mesh.F(), options);
}

}  // namespace nrg
