// `nrg correspond`: a markerless correspondence between two shapes (Sec. 4.2), with its files.
#include "commands.h"

#include "nrg/core/atomic_file.h"
#include "nrg/correspond/correspondence_output.h"
#include "nrg/mesh/mesh_io.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdio>
#include <iostream>
#include <map>
#include <memory>

namespace nrg::cli {

namespace {

struct CorrespondSettings {
  std::string source, target, out;
  bool partial = false, complete = false, sameScale = false, splitNonManifold = false, json = false;
  CorrespondenceOptions options;
};

int runCorrespond(CorrespondSettings s, const GlobalOptions& g) {
  const Console console(g);
  const MeshBuildOptions mo = meshOptions(s.splitNonManifold);
  const LoadedMesh a = loadMesh(s.source, mo);
  const LoadedMesh b = loadMesh(s.target, mo);
  if (!s.out.empty()) createOutputFolder(s.out);  // before the work: a bad folder should not cost it
  s.options.mode = s.complete ? SelectionMode::Complete : SelectionMode::Partial;
  if (s.sameScale) s.options.scale = CorrespondenceScale::Same;
  console.progress("correspondence ...");
  const CorrespondenceResult r = computeShapeCorrespondence(a.mesh, b.mesh, s.options);
  console.endProgress();
  const nlohmann::json parameters = correspondenceParameters(s.options, s.source, s.target);
  if (!s.out.empty()) {
    writeCorrespondenceFiles(s.out, r, a, b, parameters);
    console.note("wrote correspondence.json, map.txt, map_extended.txt, source.ply and target.ply to " + s.out);
  }
  if (s.json) {
    nlohmann::json j = correspondenceToJson(r, a, b, parameters);
    j.erase("hyper_vertices");  // the summary (the full lists are in correspondence.json)
    j.erase("hyper_patches");
    j["counts"] = {{"hyper_vertices", r.matches.size()}, {"hyper_patches", r.triangles.size()}};
    std::cout << j.dump(2) << '\n';
    return kOk;
  }
  int mapped = 0, extended = 0;
  for (const MappedPoint& p : r.map) {
    mapped += p.covered ? 1 : 0;
    extended += p.extended ? 1 : 0;
  }
  char buf[768];
  if (r.triangles.empty()) {
    const bool anySelected = std::any_of(r.rounds.begin(), r.rounds.end(),
                                         [](const CorrespondenceRound& round) { return round.selected > 0; });
    std::snprintf(buf, sizeof buf, "no correspondence found: %s (%zu rounds)\n",
                  anySelected ? "no selected hyper-patch passed the consistency test (--no-prune keeps them)"
                              : "no hyper-patch was selected",
                  r.rounds.size());
    std::cout << buf;
  } else {
    const CorrespondenceRound& last = r.rounds.back();
    std::snprintf(buf, sizeof buf,
                  "correspondence: %zu hyper-patches, %zu hyper-vertices; %d of %d source vertices mapped\n"
                  "extension:      %d more mapped outside the structure (%d unreached, %d rejected); %d inside "
                  "placed by multilateration\n"
                  "coverage:       source %.1f %%, target %.1f %% of the area\n"
                  "samples:        %zu source, %zu target; d_s = %.6g\n"
                  "rounds:         %zu; last LP %d variables, %d constraints, %s, %s (%d fractional), %.2f s\n",
                  r.triangles.size(), r.matches.size(), mapped, a.mesh.numVertices(), extended, r.extension.unreached,
                  r.extension.rejected, r.extension.replaced, 100 * r.sourceCoverage, 100 * r.targetCoverage,
                  r.sourceSamples.size(), r.targetSamples.size(), r.spacing, r.rounds.size(), last.lpVariables,
                  last.lpConstraints, last.lpStatus.c_str(), last.lpIntegral ? "integral" : "rounded",
                  last.lpFractional, last.lpSeconds);
    std::cout << buf;
  }
  printTimings("timings:       ", r.timings);
  return kOk;
}

}  // namespace

void registerCorrespond(CLI::App& app, const GlobalOptions& global, Command* selected) {
  auto s = std::make_shared<CorrespondSettings>();
  CLI::App* sub = app.add_subcommand(
      "correspond", "Markerless correspondence from SOURCE to TARGET by hyper-patch extraction (Sec. 4.2)");
  sub->add_option("SOURCE", s->source, "Source mesh file (.obj, .ply, .off, .stl)")->required();
  sub->add_option("TARGET", s->target, "Target mesh file")->required();
  sub->add_option("--out", s->out,
                  "Write correspondence.json, map.txt, map_extended.txt, source.ply and target.ply into this folder");
  auto* partial = sub->add_flag("--partial", s->partial,
                                "Partial program (eq. 14): match what the shapes have in common (the default)");
  sub->add_flag("--complete", s->complete, "Complete program (eq. 11): the structure must cover both closed shapes")
      ->excludes(partial);
  sub->add_option("--samples", s->options.samples, "Farthest-point samples on the source (default 200)")
      ->check(CLI::Range(4, 1 << 20));
  sub->add_option("--iterations", s->options.iterations,
                  "Rounds of extraction, geometric optimization and re-sampling, at most (default 4)")
      ->check(positiveNumber());
  sub->add_option("--resample", s->options.resample,
                  "Each later round has this fraction more samples (default 0.05, the paper's 5 %)")
      ->check(numberIn(0.0, 10.0));
  sub->add_option("--target-density", s->options.targetDensity, "Target samples per source sample (default 2)")
      ->check(numberIn(1.0, 16.0));
  sub->add_option("--neighbours", s->options.hyper.neighbours,
                  "Hyper-vertices per source sample: its nearest target samples by HKS (default 20)")
      ->check(positiveNumber());
  sub->add_option("--max-per-triangle", s->options.hyper.maxPerTriangle,
                  "Keep a hyper-patch only among the K best of its source and of its target triangle; 0 keeps "
                  "all (default 6)")
      ->check(nonNegativeNumber());
  sub->add_option("--uniqueness-fraction", s->options.uniquenessFraction,
                  "Partial mode: fraction of the covered cells (see --cell-spacing) with a uniqueness row (default 1)")
      ->check(numberIn(1e-6, 1.0));
  sub->add_option("--uniqueness", s->options.uniqueness,
                  "Partial mode: uniqueness rows on the sampled faces only, or also on one face of every "
                  "overlapping pair (default sample)")
      ->transform(CLI::CheckedTransformer(
          std::map<std::string, UniquenessCells>{{"sample", UniquenessCells::Sample},
                                                 {"overlaps", UniquenessCells::SampleAndOverlaps}},
          CLI::ignore_case))
      ->option_text("sample|overlaps");
  sub->add_option("--cell-spacing", s->options.hyper.cellSpacing,
                  "Uniqueness cells: the faces of a Poisson-disk sample of this radius (x d_s) on each shape; 0 "
                  "makes every face a cell (default 0.25)")
      ->check(numberIn(0.0, 10.0));
  sub->add_option("--rounding-batch", s->options.solve.roundingBatch,
                  "Fractional hyper-patches fixed per rounding re-solve of the whole program: the best one and "
                  "others sharing no cell with it (default 64)")
      ->check(CLI::Range(1, 1 << 20));
  sub->add_option("--consensus", s->options.consensusRadius,
                  "Between rounds, free a landmark unless its geodesic distances to at least half of the "
                  "landmarks within this radius (x d_s) agree on both shapes; 0 keeps every landmark (default 4)")
      ->check(numberIn(0.0, 1000.0));
  sub->add_flag("--prune,!--no-prune", s->options.pruneInconsistent,
                "Take out of each round's structure the triangles with a corner that fails the consensus test "
                "(its distances to the structure's other corners within --consensus disagree on the shapes), so "
                "a region matched to the wrong part is left unmatched; --consensus 0 turns it off (default on)");
  sub->add_flag("--component-consensus,!--no-component-consensus", s->options.componentConsensus,
                "With --prune, also test the structure's connected pieces against the largest and those that "
                "agree with it: a piece fewer than a third of whose distances to them (within --consensus) agree "
                "on the shapes, and with at most 2/3 of their corners, is left unmatched, so a part matched to "
                "its mirror twin (a left leg to the right) goes too (default on)");
  sub->add_option("--consensus-loosen", s->options.consensusLoosenFactor,
                  "When a round's pruning keeps under 40 % of the selection and would end the rounds with less "
                  "than half of the source covered, prune it again with the relative tolerance times this, and go "
                  "on so if that covers more (shapes that stretch; default 2, 1 turns it off)")
      ->check(numberIn(1.0, 100.0));
  sub->add_flag("--extend,!--no-extend", s->options.extendMap,
                "Map the source vertices outside the final structure too, into map_extended.txt, each to the "
                "target point whose geodesic distances to the structure's matched samples best agree with its "
                "own (default on; map.txt keeps -1 for them)");
  sub->add_flag("--multilaterate-structure,!--no-multilaterate-structure", s->options.extension.placeCovered,
                "Place the source vertices inside the structure the same way, from their image through the "
                "matched triangles, which pin each corner to a sample (default on; off: that image)");
  sub->add_flag("--sub-vertex,!--no-sub-vertex", s->options.extension.subVertex,
                "A placement continues into the faces around the best target vertex, to a surface point "
                "(default on; off: a target vertex)");
  sub->add_option("--extension-radius", s->options.extension.radius,
                  "The matched samples within this geodesic radius (x d_s) place a vertex outside the structure "
                  "(default 4; a second pass reaches 8 for the vertices left out)")
      ->check(numberIn(0.1, 1000.0));
  sub->add_flag("--same-scale", s->sameScale,
                "The shapes are in the same units (a part against the whole); default: compare relative to "
                "sqrt(area)");
  addSplitNonManifoldOption(sub, s->splitNonManifold);
  sub->add_flag("--json", s->json, "Print the summary as JSON instead of text");
  sub->callback([s, &global, selected] { *selected = [s, &global] { return runCorrespond(*s, global); }; });
}

}  // namespace nrg::cli
