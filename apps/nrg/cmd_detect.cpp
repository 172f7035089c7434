// `nrg detect`: the near-regular structure of a mesh (Sec. 3 and 4.1), with its output files.
#include "commands.h"

#include "nrg/core/atomic_file.h"
#include "nrg/core/errors.h"
#include "nrg/lp/integer_program.h"
#include "nrg/mesh/mesh_io.h"
#include "nrg/mesh/procedural_shapes.h"
#include "nrg/mesh/vertex_list_file.h"
#include "nrg/structure/structure_output.h"
#include "nrg/view/structure_view.h"

#include <nlohmann/json.hpp>

#include <cstdio>
#include <iostream>
#include <limits>
#include <map>
#include <memory>

namespace nrg::cli {

namespace {

struct DetectSettings {
  std::string mesh, samples, out, exportLp;
  bool splitNonManifold = false;  ///< --split-non-manifold
  bool json = false;
  DetectOptions options;
};

int runDetect(DetectSettings s, const GlobalOptions& g) {
  const Console console(g);
  LoadedMesh m;
  if (s.mesh.empty()) {
    const BumpyTorusOptions demo;
    console.note("nrg detect: no MESH given, so this runs on the built-in demo surface (a torus with a " +
                 std::to_string(demo.bumpsAround) + " x " + std::to_string(demo.bumpsAcross) + " lattice of bumps)");
    m = loadedFromMesh(makeBumpyTorus().mesh, "built-in demo");
  } else {
    m = loadMesh(s.mesh, meshOptions(s.splitNonManifold));
  }
  if (!s.samples.empty()) s.options.samples = readVertexList(s.samples, m);
  if (!s.exportLp.empty()) requireOutputFolderOf(s.exportLp);  // before the work, not after the outputs
  s.options.keepPrograms = !s.exportLp.empty();
  s.options.progress = [&console](const std::string& stage) { console.progress(stage + " ..."); };
  const StructureResult r = detectStructure(m.mesh, s.options);
  console.endProgress();

  const nlohmann::json parameters = detectParameters(s.options, s.mesh.empty() ? "built-in demo" : s.mesh, s.samples);
  if (!s.out.empty()) {
    writeStructureFiles(s.out, r, m, parameters);
    if (structureViewAvailable()) {
      (void)writeStructureView(s.out);
      console.note("wrote structure.json, structure.ply, curves.ply, samples.ply and view.html to " + s.out);
    } else {
      console.note("wrote structure.json, structure.ply, curves.ply and samples.ply to " + s.out +
                   " (no view.html: this nrg was built without the viewer)");
    }
  }
  if (!s.exportLp.empty()) {
    for (const auto& [pattern, program] : r.programs) {
      std::string path = s.exportLp;
      if (s.options.pattern == PatternChoice::Auto) {  // both patterns: name.mps → name.tri.mps and name.quad.mps
        const std::string tag = pattern == PatchPattern::Triangle ? ".tri" : ".quad";
        const auto dot = path.rfind('.');
        path = dot == std::string::npos || dot < path.find_last_of('/') + 1 ? path + tag : path.insert(dot, tag);
      }
      writeMps(program, path);
      console.note("wrote the last " + std::string(pattern == PatchPattern::Triangle ? "tri" : "quad") + " LP to " +
                   path);
    }
  }
  if (s.json) {
    nlohmann::json j = structureToJson(r, m, parameters);
    j.erase("curves");  // the summary: counts, LP and timings (the full structure is in structure.json)
    j.erase("patches");
    j.erase("location_points");
    j.erase("samples");
    j["counts"] = {{"location_points", r.locationPoints.size()},
                   {"curves", r.curves.size()},
                   {"patches", r.patches.size()},
                   {"samples", r.inputSamples.size()},
                   {"active_samples", r.activeSamples.size()}};
    std::cout << j.dump(2) << '\n';
    return kOk;
  }
  char buf[512];
  if (r.patches.empty()) {
    std::snprintf(buf, sizeof buf,
                  "no near-regular structure found: %zu samples, d_s = %.6g, %zu candidate patches, none selected\n",
                  r.inputSamples.size(), r.spacing, r.candidates);
    std::cout << buf;
  } else {
    std::snprintf(buf, sizeof buf,
                  "structure: %s, %zu patches, %zu location points, %zu curves (regularity %.4g)\n"
                  "samples:   %zu input, %zu active; d_s = %.6g, d_max = %.6g\n"
                  "LP:        %d variables, %d constraints, %s, %s (%d fractional), %.2f s over %d solves\n"
                  "rounds:    %d%s\n",
                  r.pattern.c_str(), r.patches.size(), r.locationPoints.size(), r.curves.size(), r.regularity,
                  r.inputSamples.size(), r.activeSamples.size(), r.spacing, r.maxDistance, r.lp.variables,
                  r.lp.constraints, r.lp.status.c_str(), r.lp.integral ? "integral" : "rounded", r.lp.fractional,
                  r.lp.seconds, r.lp.solves, r.iterations, r.converged ? " (converged)" : "");
    std::cout << buf;
    if (r.smoothingIterations > 0) {
      std::snprintf(buf, sizeof buf, "smoothed:  %d Taubin pairs (input roughness %.3g%s, %.3g left)\n",
                    r.smoothingIterations, r.roughness, s.options.smoothing < 0 ? ", over the auto threshold" : "",
                    r.smoothedRoughness);
      std::cout << buf;
    }
    if (r.lp.blocks > 0) {
      int programs = 0;
      for (const auto& b : r.lp.blockSplits) programs += b.blocks > 0 ? 1 : 0;
      std::snprintf(buf, sizeof buf,
                    "blocks:    %d program%s relaxed in %d blocks (a feasible point of the LP, not its optimum; "
                    "--lp-blocks-above 0 solves whole)\n",
                    programs, programs == 1 ? "" : "s", r.lp.blocks);
      std::cout << buf;
    }
  }
  printTimings("timings:  ", r.timings);
  return kOk;
}

}  // namespace

void registerDetect(CLI::App& app, const GlobalOptions& global, Command* selected) {
  auto s = std::make_shared<DetectSettings>();
  CLI::App* sub = app.add_subcommand("detect", "Detect the near-regular structure: location points, curves, patches");
  sub->add_option("MESH", s->mesh, "Mesh file (.obj, .ply, .off, .stl); omit for the built-in demo surface");
  addSplitNonManifoldOption(sub, s->splitNonManifold);
  sub->add_option("--samples", s->samples, "Samples file (one 0-based vertex id per line); default: HKS extrema");
  sub->add_option("--pattern", s->options.pattern,
                  "Patch pattern: auto (both, each refined on its own, then chosen per component), tri or quad")
      ->transform(CLI::CheckedTransformer(
          std::map<std::string, PatternChoice>{
              {"auto", PatternChoice::Auto}, {"tri", PatternChoice::Triangle}, {"quad", PatternChoice::Quad}},
          CLI::ignore_case))
      ->option_text("auto|tri|quad");
  sub->add_option("--mode", s->options.mode, "partial (eq. 14, default) or complete (eq. 11: must cover the surface)")
      ->transform(CLI::CheckedTransformer(std::map<std::string, SelectionMode>{{"partial", SelectionMode::Partial},
                                                                               {"complete", SelectionMode::Complete}},
                                          CLI::ignore_case))
      ->option_text("partial|complete");
  sub->add_option("--out", s->out,
                  "Write structure.json, structure.ply, curves.ply, samples.ply and view.html into this folder");
  sub->add_flag("--json", s->json, "Print the summary as JSON instead of text");
  sub->add_flag("--exact", s->options.solve.exact,
                "Also solve the integer program exactly with Cbc and use its answer");
  sub->add_option("--lp-blocks-above", s->options.solve.decomposeAbove,
                  "Relax a program with more candidate patches than this by overlapping blocks instead of whole, "
                  "when the blocks are loosely coupled (see --lp-block-overlap; default 5000, 0: always whole)")
      ->check(CLI::Range(0, std::numeric_limits<int>::max()));
  sub->add_option("--lp-block-overlap", s->options.solve.maxBlockOverlap,
                  "Use blocks only when their programs together hold at most this many times the program's "
                  "columns (default 2.5; about 2 on scanned meshes, 2.8-5.9 on dense lattices; 0: no limit, "
                  "below 1: never)")
      ->check(nonNegativeNumber());
  sub->add_flag(
      "--whole-rounding", [s](std::int64_t) { s->options.solve.localRounding = false; },
      "Re-solve the whole program at each rounding step (the reference; slow on large programs) "
      "instead of the fixed patch's neighbourhood (a program relaxed in blocks still rounds locally)");
  addLambdaOptions(sub, s->options.program.lambdaV, s->options.program.lambdaC);
  sub->add_flag(
      "--charge-forced-defects", [s](std::int64_t) { s->options.program.forcedDefectsFree = false; },
      "Charge the vertex term (eq. 8) for every valence defect, as the paper does, including the 6 chi (tri) "
      "or 4 chi (quad) units of deficit that Euler's formula forces on a lattice covering a closed surface of "
      "Euler characteristic chi > 0 (a sphere's 12 five-valent vertices); by default up to that many, at most "
      "one per vertex, are free (on a structure that covers only part of the surface they go to its border)");
  sub->add_option("--export-lp", s->exportLp,
                  "Write each pattern's last LP as MPS (name.tri.mps / name.quad.mps for auto)");
  sub->add_option("--max-iterations", s->options.maxIterations,
                  "Progressive refinement rounds, per pattern (default 3)")
      ->check(positiveNumber());
  sub->add_option("--initial-fraction", s->options.initialFraction,
                  "Share of the samples that the first round uses, the most salient HKS samples or the first of "
                  "--samples (default 1: all)")
      ->check(numberIn(0, 1, true));
  addSmoothOption(sub, s->options.smoothing);
  sub->add_option("--spacing", s->options.spacing, "Sample spacing d_s (mesh units); default: estimated")
      ->check(positiveNumber());
  sub->add_option("--dmax", s->options.maxDistance,
                  "Longest candidate curve d_max (mesh units); default --dmax-factor x d_s")
      ->check(positiveNumber());
  addCornerScaleOption(sub, s->options.patch.cornerScale);
  addMaxPerCurveSideOption(sub, s->options.patch.maxPerCurveSide);
  addSingularCornerOptions(sub, s->options.patch.singularCorners, s->options.patch.maxPerSingularCorner);
  sub->add_option("--dmax-factor", s->options.maxDistanceFactor,
                  "d_max as a multiple of d_s when --dmax is not given (default 3, the paper's)")
      ->check(positiveNumber());
  sub->callback([s, &global, selected] { *selected = [s, &global] { return runDetect(*s, global); }; });
}

}  // namespace nrg::cli
