// `nrg synth`: a synthetic surface with a near-regular pattern and its ground truth (Sec. 5).
#include "commands.h"

#include "nrg/synth/synthetic_output.h"

#include <cstdio>
#include <iostream>
#include <map>
#include <memory>

namespace nrg::cli {

namespace {

struct SynthSettings {
  SyntheticPatternOptions options;
  std::string out;
  bool json = false;
};

int runSynth(const SynthSettings& s, const GlobalOptions& global) {
  const Console console(global);
  const SyntheticPattern p = makeSyntheticPattern(s.options);
  writeSyntheticPattern(s.out, p, s.options);
  console.note("wrote mesh.obj, samples.txt and truth.json to " + s.out);
  if (s.json) {
    nlohmann::json j = syntheticTruthJson(p, s.options);
    j.erase("location_points");
    j.erase("patches");
    j.erase("extra_points");
    j["counts"] = {{"location_points", p.locationPoints.size()},
                   {"patches", p.patches.size()},
                   {"extra_points", p.extraPoints.size()},
                   {"samples", p.samples.size()}};
    std::cout << j.dump(2) << '\n';
    return kOk;
  }
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "surface:   genus %d, %d vertices, %d faces\n"
                "pattern:   %s, %zu location points, %zu patches, spacing %.6g\n"
                "samples:   %zu (%zu extra)\n",
                p.genus, p.mesh.numVertices(), p.mesh.numFaces(), latticeName(p.lattice).c_str(),
                p.locationPoints.size(), p.patches.size(), p.spacing, p.samples.size(), p.extraPoints.size());
  std::cout << buf;
  return kOk;
}

}  // namespace

void registerSynth(CLI::App& app, const GlobalOptions& global, Command* selected) {
  auto s = std::make_shared<SynthSettings>();
  CLI::App* sub = app.add_subcommand(
      "synth", "Make a surface of genus 0-3 with a tri or quad pattern of bumps, modified, with its ground truth");
  sub->add_option("--genus", s->options.genus,
                  "Genus of the surface: 0 (sphere), 1 (torus), 2 or 3 (tori in a row, joined by tubes)")
      ->check(CLI::Range(0, 3));
  sub->add_option("--pattern", s->options.lattice, "Lattice: tri or quad (default quad)")
      ->transform(CLI::CheckedTransformer(
          std::map<std::string, SyntheticLattice>{{"tri", SyntheticLattice::Tri}, {"quad", SyntheticLattice::Quad}}));
  sub->add_option("--extra", s->options.extra, "(i) Extra elements, a fraction of the true ones (1.0 = 100%)");
  sub->add_option("--delta", s->options.delta,
                  "(ii) Move each element by a random distance in [0, D] spacings, in a random direction");
  sub->add_option("--smin", s->options.minScale, "(iii) Scale each element by a random factor in [S, 1]");
  sub->add_option("--noise", s->options.noise, "(iv) Normal noise, a fraction of the bounding-box diagonal");
  sub->add_option("--crop", s->options.crop, "(v) Remove a contiguous fraction C of the elements");
  sub->add_option("--seed", s->options.seed, "Random seed (default 1)");
  sub->add_option("--refinement", s->options.refinement, "Mesh cells per lattice edge (default 12)");
  sub->add_option("--out", s->out, "Write mesh.obj, samples.txt and truth.json into this folder")->required();
  sub->add_flag("--json", s->json, "Print the summary as JSON instead of text");
  sub->callback([s, &global, selected] { *selected = [s, &global] { return runSynth(*s, global); }; });
}

}  // namespace nrg::cli
