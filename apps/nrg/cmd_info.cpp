// `nrg info`: counts, topology, size and validation findings of a mesh file.
#include "commands.h"

#include "nrg/mesh/mesh_summary.h"
#include "nrg/mesh/procedural_shapes.h"

#include <nlohmann/json.hpp>

#include <iostream>
#include <memory>

namespace nrg::cli {

namespace {

struct InfoSettings {
  std::string mesh;   ///< input file; empty for the built-in demo surface
  bool json = false;  ///< print one JSON object instead of text
};

int runInfo(const InfoSettings& s, const GlobalOptions& g) {
  const Console console(g);
  MeshSummary summary;
  if (s.mesh.empty()) {
    const BumpyTorusOptions demo;
    console.note("nrg info: no MESH given, so this reports on the built-in demo surface (a torus with " +
                 std::to_string(demo.bumpsAround) + " x " + std::to_string(demo.bumpsAcross) + " bumps)");
    const LatticeSurface surface = makeBumpyTorus(demo);
    ValidationReport report;
    report.source = "built-in demo: bumpy torus";
    summary = summarizeMesh(surface.mesh, report);
  } else {
    summary = inspectMeshFile(s.mesh);
  }
  if (s.json) {
    std::cout << toJson(summary).dump(2) << '\n';
  } else {
    std::cout << formatSummary(summary);
  }
  if (!summary.valid) {
    for (const auto& f : summary.findings) {
      if (f.severity == Severity::Error) std::cerr << "error: " << summary.source << ": " << f.message << '\n';
    }
    return kBadInput;
  }
  return kOk;
}

}  // namespace

void registerInfo(CLI::App& app, const GlobalOptions& global, Command* selected) {
  auto settings = std::make_shared<InfoSettings>();
  CLI::App* sub = app.add_subcommand("info", "Report counts, topology, size and validation findings of a mesh");
  sub->add_option("MESH", settings->mesh, "Mesh file (.obj, .ply, .off, .stl); omit for the built-in demo surface");
  sub->add_flag("--json", settings->json,
                "Print one JSON object (keys: vertices, edges, faces, components, boundary_loops, genus, "
                "mean_edge_length, bbox, findings, ...)");
  sub->callback(
      [settings, &global, selected] { *selected = [settings, &global] { return runInfo(*settings, global); }; });
}

}  // namespace nrg::cli
