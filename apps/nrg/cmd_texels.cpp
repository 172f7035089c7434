// `nrg texels`: the texels of a detected structure (Sec. 4.1), with their transforms and the base texel.
#include "commands.h"

#include "nrg/core/atomic_file.h"
#include "nrg/core/errors.h"
#include "nrg/mesh/mesh_io.h"
#include "nrg/mesh/procedural_shapes.h"
#include "nrg/texel/texel_output.h"

#include <nlohmann/json.hpp>

#include <cstdio>
#include <iostream>
#include <map>
#include <memory>

namespace nrg::cli {

namespace {

struct TexelSettings {
  std::string mesh, structure, out;
  bool json = false;
  TexelOptions options;
};

int runTexels(TexelSettings s, const GlobalOptions& g) {
  const Console console(g);
  nlohmann::json st;
  try {
    st = nlohmann::json::parse(readFileBytes(s.structure));
  } catch (const nlohmann::json::exception& e) {
    throw InvalidInputError(s.structure + ": not a structure.json (" + e.what() + ")");
  }
  if (!st.contains("location_points") || !st.contains("curves") || !st.contains("mesh")) {
    throw InvalidInputError(s.structure + ": not a structure.json of nrg detect (no location_points, curves or mesh)");
  }
  // Every field of the wrong type or shape is bad input (exit 2), not an internal failure.
  std::string meshName = s.mesh;
  LoadedMesh m;
  std::vector<int> centres;
  std::map<int, int> pointOf;  // mesh vertex → location point index
  std::vector<std::pair<int, int>> neighbours;
  try {
    // The mesh: as given, else the one the structure names (the built-in demo, or its path).
    if (meshName.empty()) meshName = st.value("/parameters/mesh"_json_pointer, std::string());
    if (meshName.empty()) throw InvalidInputError("give the MESH that " + s.structure + " was detected on");
    m = meshName == "built-in demo" ? loadedFromMesh(makeBumpyTorus().mesh, "built-in demo") : loadMesh(meshName);
    const nlohmann::json& size = st.at("mesh");
    if (size.value("vertices", -1) != m.inputVertexCount || size.value("faces", -1) != m.mesh.numFaces()) {
      throw InvalidInputError(s.structure + " was detected on a mesh of " + size.dump() + ", not on " + meshName +
                              " (" + std::to_string(m.inputVertexCount) + " vertices, " +
                              std::to_string(m.mesh.numFaces()) + " faces)");
    }
    for (const auto& p : st.at("location_points")) {
      const int v = meshVertexOf(m, p.at("vertex").get<std::int64_t>(), "location point vertex");
      pointOf[v] = static_cast<int>(centres.size());
      centres.push_back(v);
    }
    for (const auto& c : st.at("curves")) {
      const int a = meshVertexOf(m, c.at("ends").at(0).get<std::int64_t>(), "curve end");
      const int b = meshVertexOf(m, c.at("ends").at(1).get<std::int64_t>(), "curve end");
      if (!pointOf.count(a) || !pointOf.count(b)) {
        throw InvalidInputError(s.structure + ": a curve ends off the location points");
      }
      neighbours.emplace_back(pointOf[a], pointOf[b]);
    }
  } catch (const nlohmann::json::exception& e) {
    throw InvalidInputError(s.structure + ": not a structure.json of nrg detect (" + e.what() + ")");
  }
  if (centres.size() < 2 || neighbours.empty()) {
    throw InvalidInputError(s.structure + " has " + std::to_string(centres.size()) + " location points and " +
                            std::to_string(neighbours.size()) +
                            " curves: texels need a structure (at least two location points joined by a curve)");
  }
  console.progress("extracting " + std::to_string(centres.size()) + " texels ...");
  const TexelResult r = extractTexels(m.mesh, centres, neighbours, s.options);
  console.endProgress();
  const nlohmann::json parameters = {{"mesh", meshName},
                                     {"structure", s.structure},
                                     {"region_radius", s.options.regionRadius},
                                     {"max_iterations", s.options.maxIterations},
                                     {"tolerance", s.options.tolerance},
                                     {"planar_tolerance", s.options.planarTolerance},
                                     {"trim_fraction", s.options.icp.trimFraction}};
  if (!s.out.empty()) {
    writeTexelFiles(s.out, r, m, parameters);
    console.note("wrote texels.json, texels.ply and base_texel.ply to " + s.out);
  }
  if (s.json) {
    nlohmann::json j = texelsToJson(r, m, parameters);
    j.erase("texels");
    j["counts"] = {{"texels", r.texels.size()}, {"neighbours", r.neighbours.size()}};
    std::cout << j.dump(2) << '\n';
    return kOk;
  }
  double worst = 0, smin = 1e300, smax = 0;
  for (const Texel& x : r.texels) {
    worst = std::max(worst, x.icpResidual);
    smin = std::min(smin, x.transform.s);
    smax = std::max(smax, x.transform.s);
  }
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "texels:    %zu (reference %d), %zu neighbour pairs, spacing %.6g\n"
                "base:      %lld vertices, %lld faces\n"
                "fit:       ICP residual at most %.3g (%.2f%% of the spacing); scales %.3g to %.3g\n"
                "sync:      residual %.3g; %d rounds%s\n",
                r.texels.size(), r.reference, r.neighbours.size(), r.spacing, static_cast<long long>(r.baseV.rows()),
                static_cast<long long>(r.baseF.rows()), worst, 100 * worst / r.spacing, smin, smax, r.syncResidual,
                r.iterations, r.converged ? " (converged)" : " (not converged)");
  std::cout << buf;
  return kOk;
}

}  // namespace

void registerTexels(CLI::App& app, const GlobalOptions& global, Command* selected) {
  auto s = std::make_shared<TexelSettings>();
  CLI::App* sub = app.add_subcommand("texels", "Extract the texels of a structure: regions, transforms, base texel");
  sub->add_option("MESH", s->mesh, "The mesh the structure was detected on (default: the one structure.json names)");
  sub->add_option("--structure", s->structure, "structure.json of nrg detect")->required();
  sub->add_option("--out", s->out, "Write texels.json, texels.ply and base_texel.ply into this folder");
  sub->add_flag("--json", s->json, "Print the summary as JSON instead of text");
  sub->add_option("--max-iterations", s->options.maxIterations, "Refinement rounds (default 5)")
      ->check(CLI::PositiveNumber);
  sub->add_option(
         "--region-radius", s->options.regionRadius,
         "Texel regions end at this geodesic distance from their centre, relative to the spacing (default 0.75)")
      ->check(CLI::PositiveNumber);
  sub->callback([s, &global, selected] { *selected = [s, &global] { return runTexels(*s, global); }; });
}

}  // namespace nrg::cli
