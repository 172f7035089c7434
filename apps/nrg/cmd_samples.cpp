// `nrg samples`: HKS extrema as sample points, with the spacing estimate d_s.
#include "commands.h"

#include "nrg/core/atomic_file.h"
#include "nrg/core/errors.h"
#include "nrg/mesh/mesh_io.h"
#include "nrg/spectral/hks_samples.h"

#include <nlohmann/json.hpp>

#include <cstdio>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>

namespace nrg::cli {

namespace {

struct SamplesSettings {
  std::string mesh;
  bool splitNonManifold = false;  ///< --split-non-manifold
  std::string out;
  bool json = false;
  HksSampleOptions options;
};

int runSamples(const SamplesSettings& s, const GlobalOptions& g) {
  const Console console(g);
  const LoadedMesh m = loadMesh(s.mesh, meshOptions(s.splitNonManifold));
  console.progress("computing the HKS and its extrema ...");
  const HksSampleResult r = computeHksSamples(m.mesh, s.options);
  console.endProgress();
  if (r.samples.empty()) throw InvalidInputError(s.mesh + ": no HKS extrema found; try a smaller --spacing");
  // The samples file: one 0-based vertex id of the file as read per line, '#' comments allowed.
  std::ostringstream text;
  char buf[160];
  std::snprintf(buf, sizeof buf, "# %zu HKS samples of %s, d_s = %.9g, t = %.9g\n", r.samples.size(), s.mesh.c_str(),
                r.spacing, r.hksTime);
  text << buf;
  for (const int v : r.samples) text << m.inputVertex[static_cast<std::size_t>(v)] << '\n';
  if (!s.out.empty()) {
    writeTextFileAtomically(s.out, text.str());
    console.note("wrote " + s.out);
  }
  if (s.json) {
    nlohmann::json j = {{"samples", nlohmann::json::array()},
                        {"spacing", r.spacing},
                        {"hks_time", r.hksTime},
                        {"hks_tail_weight", r.tailWeight},
                        {"eigen_converged", r.eigenConverged},
                        {"seconds", r.seconds}};
    for (std::size_t i = 0; i < r.samples.size(); ++i) {
      j["samples"].push_back({{"vertex", m.inputVertex[static_cast<std::size_t>(r.samples[i])]},
                              {"saliency", r.saliency[i]},
                              {"minimum", r.isMinimum[i] != 0}});
    }
    std::cout << j.dump(2) << '\n';
  } else {
    if (s.out.empty()) std::cout << text.str();
    std::snprintf(buf, sizeof buf, "%zu samples, d_s = %.9g\n", r.samples.size(), r.spacing);
    (s.out.empty() ? std::cerr : std::cout) << buf;
  }
  return kOk;
}

}  // namespace

void registerSamples(CLI::App& app, const GlobalOptions& global, Command* selected) {
  auto s = std::make_shared<SamplesSettings>();
  CLI::App* sub =
      app.add_subcommand("samples", "Sample points: HKS extrema by geodesic non-maximum suppression, and d_s");
  sub->add_option("MESH", s->mesh, "Mesh file (.obj, .ply, .off, .stl)")->required();
  addSplitNonManifoldOption(sub, s->splitNonManifold);
  sub->add_option("--out", s->out, "Write the samples file (one vertex id per line) here, atomically");
  sub->add_flag("--json", s->json, "Print the samples, saliencies and d_s as JSON");
  sub->add_option("--spacing", s->options.spacing, "Expected spacing d_s (mesh units); 0 estimates it")
      ->check(nonNegativeNumber());
  sub->add_option("--hks-length", s->options.hksLength, "HKS diffusion length sqrt(4t), relative to d_s")
      ->check(positiveNumber());
  sub->add_option("--radius", s->options.suppressionRadius, "Non-maximum suppression radius, relative to d_s")
      ->check(positiveNumber());
  sub->add_flag("--minima", s->options.minima, "Also take local minima of the HKS");
  sub->add_option("--eigenpairs", s->options.eigenpairs, "Eigenpairs of the HKS expansion (--hks eigen only)")
      ->check(positiveNumber());
  sub->add_option("--hks", s->options.method,
                  "HKS method: contour (default: resolvents by selected inversion, the full expansion to ~3e-4), "
                  "eigen (truncated expansion; wrong at small t), lanczos (Gauss rule per vertex, to ~1e-4; slow on "
                  "large meshes) or probing (Chebyshev, to 1%; slower)")
      ->transform(CLI::CheckedTransformer(std::map<std::string, HksMethod>{{"contour", HksMethod::Contour},
                                                                           {"eigen", HksMethod::Eigen},
                                                                           {"lanczos", HksMethod::Lanczos},
                                                                           {"probing", HksMethod::Probing}},
                                          CLI::ignore_case))
      ->option_text("contour|eigen|lanczos|probing");
  sub->callback([s, &global, selected] { *selected = [s, &global] { return runSamples(*s, global); }; });
}

}  // namespace nrg::cli
