// Mesh summaries for `nrg info`.
#include "nrg/mesh/mesh_summary.h"

#include "nrg/mesh/mesh_io.h"

#include <nlohmann/json.hpp>

#include <cstdio>
#include <sstream>

namespace nrg {

MeshSummary summarizeMesh(const Mesh& mesh, const ValidationReport& report) {
  MeshSummary s;
  s.source = report.source;
  s.valid = report.ok();
  s.findings = report.findings;
  const Topology t = computeTopology(mesh);
  s.vertices = mesh.numVertices();
  s.edges = mesh.numEdges();
  s.faces = mesh.numFaces();
  s.components = t.components.count;
  s.boundaryLoops = static_cast<int>(t.boundaryLoops.size());
  s.eulerCharacteristic = t.eulerCharacteristic;
  s.genus = t.genus;
  s.perComponent = t.perComponent;
  s.meanEdgeLength = meanEdgeLength(mesh);
  s.area = totalArea(mesh);
  s.bbox = boundingBox(mesh);
  return s;
}

MeshSummary summarizeInvalid(const ValidationReport& report) {
  MeshSummary s;
  s.source = report.source;
  s.valid = false;
  s.findings = report.findings;
  return s;
}

MeshSummary inspectMeshFile(const std::string& path, const MeshBuildOptions& options) {
  const MeshBuildResult built = buildMesh(readPolygonSoup(path), path, options);
  return built.mesh ? summarizeMesh(*built.mesh, built.report) : summarizeInvalid(built.report);
}

nlohmann::json toJson(const MeshSummary& s) {
  using nlohmann::json;
  json findings = json::array();
  for (const auto& f : s.findings) {
    findings.push_back({{"code", f.code},
                        {"severity", severityName(f.severity)},
                        {"message", f.message},
                        {"count", f.count},
                        {"elements", f.elements}});
  }
  json j = {{"source", s.source}, {"valid", s.valid}, {"findings", findings}};
  if (!s.valid) return j;
  json comps = json::array();
  for (const auto& c : s.perComponent) {
    comps.push_back({{"vertices", c.vertices},
                     {"edges", c.edges},
                     {"faces", c.faces},
                     {"boundary_loops", c.boundaryLoops},
                     {"euler_characteristic", c.eulerCharacteristic},
                     {"genus", c.genus}});
  }
  j["vertices"] = s.vertices;
  j["edges"] = s.edges;
  j["faces"] = s.faces;
  j["components"] = s.components;
  j["boundary_loops"] = s.boundaryLoops;
  j["euler_characteristic"] = s.eulerCharacteristic;
  j["genus"] = s.genus;
  j["mean_edge_length"] = s.meanEdgeLength;
  j["area"] = s.area;
  j["bbox"] = {{"min", {s.bbox.min.x(), s.bbox.min.y(), s.bbox.min.z()}},
               {"max", {s.bbox.max.x(), s.bbox.max.y(), s.bbox.max.z()}},
               {"diagonal", s.bbox.diagonal()}};
  j["per_component"] = comps;
  return j;
}

std::string formatSummary(const MeshSummary& s) {
  std::ostringstream o;
  char buf[256];
  o << s.source << (s.valid ? "" : ": INVALID") << '\n';
  if (s.valid) {
    o << "  vertices          " << s.vertices << '\n'
      << "  edges             " << s.edges << '\n'
      << "  faces             " << s.faces << '\n'
      << "  components        " << s.components << '\n'
      << "  boundary loops    " << s.boundaryLoops << '\n'
      << "  Euler char.       " << s.eulerCharacteristic << '\n'
      << "  genus             " << s.genus;
    if (s.components > 1) {
      o << "  (per component:";
      for (const auto& c : s.perComponent) o << ' ' << c.genus;
      o << ')';
    }
    o << '\n';
    std::snprintf(buf, sizeof buf, "  mean edge length  %.6g\n  area              %.6g\n", s.meanEdgeLength, s.area);
    o << buf;
    std::snprintf(buf, sizeof buf, "  bounding box      [%.6g, %.6g, %.6g] - [%.6g, %.6g, %.6g] (diagonal %.6g)\n",
                  s.bbox.min.x(), s.bbox.min.y(), s.bbox.min.z(), s.bbox.max.x(), s.bbox.max.y(), s.bbox.max.z(),
                  s.bbox.diagonal());
    o << buf;
  }
  if (s.findings.empty()) {
    o << "  findings          none\n";
  } else {
    o << "  findings\n";
    for (const auto& f : s.findings)
      o << "    [" << severityName(f.severity) << "] " << f.code << ": " << f.message << '\n';
  }
  return o.str();
}

}  // namespace nrg
