// `nrg geodesic`: exact geodesic distances from a vertex (optionally bounded), or one path.
#include "commands.h"

#include "nrg/core/atomic_file.h"
#include "nrg/core/errors.h"
#include "nrg/geodesic/exact_geodesic.h"
#include "nrg/mesh/mesh_io.h"

#include <cmath>
#include <cstdio>
#include <iostream>
#include <limits>
#include <memory>
#include <sstream>

namespace nrg::cli {

namespace {

struct GeodesicSettings {
  std::string mesh;
  bool splitNonManifold = false;  ///< --split-non-manifold
  int source = -1;                ///< vertex id of the file as read
  double maxDistance = std::numeric_limits<double>::infinity();
  int pathTo = -1;  ///< print the path to this vertex instead of distances
  std::string out;  ///< write to this file instead of stdout
};

std::string number(double x) {
  if (std::isinf(x)) return "inf";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  return buf;
}

int runGeodesic(const GeodesicSettings& s, const GlobalOptions& g) {
  const Console console(g);
  const LoadedMesh m = loadMesh(s.mesh, meshOptions(s.splitNonManifold));
  for (const auto& f : m.report.findings) {
    if (f.severity == Severity::Warning) console.note("warning: " + s.mesh + ": " + f.message);
  }
  const int source = meshVertexOf(m, s.source, "source vertex");
  GeodesicPropagator prop(m.mesh);
  ExactGeodesicOptions o;
  o.maxDistance = s.maxDistance;
  console.progress("propagating from vertex " + std::to_string(s.source) + " ...");
  prop.propagate(source, o);
  console.endProgress();
  console.detail("windows: " + std::to_string(prop.stats().windowsCreated) + " created, " +
                 std::to_string(prop.stats().windowsPropagated) + " propagated; " +
                 std::to_string(prop.stats().seconds) + " s");
  std::ostringstream text;
  if (s.pathTo >= 0) {
    const int target = meshVertexOf(m, s.pathTo, "target vertex");
    const GeodesicPath path = prop.pathTo(target);
    text << "# geodesic path from vertex " << s.source << " to vertex " << s.pathTo << ", length "
         << number(path.length) << (path.tie ? " (a distinct path has nearly the same length)" : "") << '\n'
         << "# one point per line: v VERTEX x y z | e VERTEX_A VERTEX_B t x y z | f FACE b0 b1 b2 x y z\n";
    for (const SurfacePoint& p : path.points) {
      const Eigen::Vector3d x = p.position(m.mesh);
      switch (p.kind) {
        case SurfacePoint::Kind::Vertex: text << "v " << m.inputVertex[static_cast<std::size_t>(p.element)]; break;
        case SurfacePoint::Kind::Edge: {
          const auto [a, b] = m.mesh.edgeVertices(p.element);
          text << "e " << m.inputVertex[static_cast<std::size_t>(a)] << ' '
               << m.inputVertex[static_cast<std::size_t>(b)] << ' ' << number(p.t);
          break;
        }
        case SurfacePoint::Kind::Face:
          text << "f " << m.inputFace[static_cast<std::size_t>(p.element)] << ' ' << number(p.barycentric[0]) << ' '
               << number(p.barycentric[1]) << ' ' << number(p.barycentric[2]);
          break;
      }
      text << ' ' << number(x.x()) << ' ' << number(x.y()) << ' ' << number(x.z()) << '\n';
    }
  } else {
    // One line per vertex of the file as read; isolated (dropped) vertices are unreachable.
    std::vector<double> d(static_cast<std::size_t>(m.inputVertexCount), std::numeric_limits<double>::infinity());
    for (std::size_t v = 0; v < m.inputVertex.size(); ++v) {
      auto& dv = d[static_cast<std::size_t>(m.inputVertex[v])];  // copies of a split vertex: the nearest
      dv = std::min(dv, prop.distance(static_cast<int>(v)));
    }
    for (const double x : d) text << number(x) << '\n';
  }
  if (s.out.empty()) {
    std::cout << text.str();
  } else {
    writeTextFileAtomically(s.out, text.str());
    console.note("wrote " + s.out);
  }
  return kOk;
}

}  // namespace

void registerGeodesic(CLI::App& app, const GlobalOptions& global, Command* selected) {
  auto s = std::make_shared<GeodesicSettings>();
  CLI::App* sub = app.add_subcommand(
      "geodesic",
      "Exact geodesic distances from a vertex (one per vertex, 'inf' beyond the bound), or a shortest path");
  sub->add_option("MESH", s->mesh, "Mesh file (.obj, .ply, .off, .stl)")->required();
  addSplitNonManifoldOption(sub, s->splitNonManifold);
  sub->add_option("--source", s->source, "Source vertex id (0-based, as in the file)")
      ->required()
      ->check(nonNegativeNumber());
  sub->add_option("--max-distance", s->maxDistance,
                  "Stop at this geodesic distance (mesh units); farther vertices print 'inf'")
      ->check(positiveNumber());
  sub->add_option("--path-to", s->pathTo, "Print the shortest path to this vertex instead of the distances")
      ->check(nonNegativeNumber());
  sub->add_option("--out", s->out, "Write to this file (atomically) instead of stdout");
  sub->callback([s, &global, selected] { *selected = [s, &global] { return runGeodesic(*s, global); }; });
}

}  // namespace nrg::cli
