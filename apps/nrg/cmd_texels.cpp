// `nrg texels`: the texels of a detected structure (Sec. 4.1), with their transforms and the base texel.
#include "commands.h"

#include "nrg/core/atomic_file.h"
#include "nrg/core/errors.h"
#include "nrg/mesh/mesh_io.h"
#include "nrg/mesh/procedural_shapes.h"
#include "nrg/texel/texel_output.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <map>
#include <memory>
#include <vector>

namespace nrg::cli {

namespace {

struct TexelSettings {
  std::string mesh, structure, out;
  bool json = false;
  bool splitNonManifold = false;  ///< --split-non-manifold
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
    m = meshName == "built-in demo" ? loadedFromMesh(makeBumpyTorus().mesh, "built-in demo")
                                    : loadMesh(meshName, meshOptions(s.splitNonManifold));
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
  std::vector<double> fits;
  double smin = 1e300, smax = 0;
  int scaled = 0;
  for (const Texel& x : r.texels) {
    if (x.aligned) fits.push_back(x.icpResidual);
    smin = std::min(smin, x.transform.s);
    smax = std::max(smax, x.transform.s);
    scaled += x.scaleEstimated ? 1 : 0;
  }
  std::sort(fits.begin(), fits.end());
  const double median = fits.empty() ? 0.0 : fits[fits.size() / 2], worst = fits.empty() ? 0.0 : fits.back();
  const int aligned = static_cast<int>(r.neighbours.size()) - r.failedPairs;
  char change[64] = "";
  if (std::isfinite(r.change))
    std::snprintf(change, sizeof change, ", last change %.2g%% of the spacing", 100 * r.change);
  char buf[1024];
  std::snprintf(buf, sizeof buf,
                "texels:    %zu (reference %d; %d location points skipped), spacing %.6g\n"
                "base:      %lld vertices, %lld faces, relief %.3g (%.2f%% of the spacing)\n"
                "fit:       ICP residual median %.2f%%, max %.2f%% of the spacing; %d of %zu texels fit the base\n"
                "scales:    %.3g to %.3g (%d texels scaled, the rest rigid)\n"
                "pairs:     %d of %zu aligned (%d rigid); synchronization residual %.3g, %d outlier pairs\n"
                "rounds:    %d%s (%s)\n",
                r.texels.size(), r.reference, r.skippedLocationPoints, r.spacing,
                static_cast<long long>(r.baseV.rows()), static_cast<long long>(r.baseF.rows()), r.relief,
                100 * r.relief / r.spacing, 100 * median / r.spacing, 100 * worst / r.spacing, r.fittedTexels,
                r.texels.size(), smin, smax, scaled, aligned, r.neighbours.size(), r.rigidPairs, r.syncResidual,
                r.outlierPairs, r.iterations, change, r.converged ? "converged" : "not converged");
  std::cout << buf;
  if (!r.consistent) {
    console.note(
        "warning: the texels are not similar copies of one base texel: " + std::to_string(r.outlierPairs) + " of " +
        std::to_string(aligned) + " aligned pairs disagree with the cycles they lie on, and " +
        std::to_string(r.texels.size() - static_cast<std::size_t>(r.fittedTexels)) + " of " +
        std::to_string(r.texels.size()) + " texels do not fit the base texel (ICP residual above " +
        std::to_string(100 * s.options.fitTolerance).substr(0, 4) +
        "% of its relief, or no alignment); their transforms are unreliable (see texels.json: aligned, icp_residual)");
  }
  return kOk;
}

}  // namespace

void registerTexels(CLI::App& app, const GlobalOptions& global, Command* selected) {
  auto s = std::make_shared<TexelSettings>();
  CLI::App* sub = app.add_subcommand("texels", "Extract the texels of a structure: regions, transforms, base texel");
  sub->add_option("MESH", s->mesh, "The mesh the structure was detected on (default: the one structure.json names)");
  addSplitNonManifoldOption(sub, s->splitNonManifold);
  sub->add_option("--structure", s->structure, "structure.json of nrg detect")->required();
  sub->add_option("--out", s->out, "Write texels.json, texels.ply and base_texel.ply into this folder");
  sub->add_flag("--json", s->json, "Print the summary as JSON instead of text");
  sub->add_option("--max-iterations", s->options.maxIterations, "Refinement rounds (default 5)")
      ->check(positiveNumber());
  sub->add_option(
         "--region-radius", s->options.regionRadius,
         "Texel regions end at this geodesic distance from their centre, relative to the spacing (default 0.75)")
      ->check(positiveNumber());
  sub->callback([s, &global, selected] { *selected = [s, &global] { return runTexels(*s, global); }; });
}

}  // namespace nrg::cli
