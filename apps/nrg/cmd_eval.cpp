// `nrg eval synthetic`: the robustness study of Sec. 5 (Fig. 14) on synthetic patterns.
#include "commands.h"

#include "nrg/core/atomic_file.h"
#include "nrg/core/errors.h"
#include "nrg/eval/synthetic_study.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>

namespace nrg::cli {

namespace {

struct EvalSyntheticSettings {
  bool quick = false;
  std::string out;
  int jobs = 0;
  int patterns = 0;  // 0: not given, the study's default
  std::vector<int> genera;
  std::string tests;
  std::vector<double> deltas;
  std::string pattern;
  bool json = false;
};

int runEvalSynthetic(const EvalSyntheticSettings& s, const GlobalOptions& global) {
  const Console console(global);
  SyntheticStudyOptions o = s.quick ? quickSyntheticStudy() : SyntheticStudyOptions{};
  if (s.patterns > 0) o.patterns = s.patterns;
  if (!s.genera.empty()) o.genera = s.genera;
  if (!s.tests.empty()) o.tests = s.tests;
  if (!s.deltas.empty()) o.deltas = s.deltas;
  if (s.pattern == "tri") o.lattices = {SyntheticLattice::Tri};
  if (s.pattern == "quad") o.lattices = {SyntheticLattice::Quad};
  o.jobs = s.jobs;
  o.progress = [&console](int done, int total) {
    console.progress("run " + std::to_string(done) + " of " + std::to_string(total));
  };
  if (!s.out.empty()) {  // before the study: a bad folder should not cost its runs
    std::error_code ec;
    std::filesystem::create_directories(s.out, ec);
    if (ec || !std::filesystem::is_directory(s.out)) throw IoError("cannot create the folder " + s.out);
  }
  const SyntheticStudy study = runSyntheticStudy(o);
  console.endProgress();
  int failed = 0;
  for (const SyntheticRunRecord& r : study.runs) failed += r.error.empty() ? 0 : 1;
  nlohmann::json summary = {{"runs", study.runs.size()}, {"failed", failed}, {"seconds", study.seconds},
                            {"genera", o.genera},        {"tests", o.tests}, {"deltas", o.deltas},
                            {"patterns", o.patterns}};
  for (const SyntheticLattice l : o.lattices) {
    for (const char t : o.tests) {
      nlohmann::json curve = nlohmann::json::array();
      for (const double m : meanRatios(study, l, t, o.deltas))
        curve.push_back(std::isfinite(m) ? nlohmann::json(m) : nlohmann::json(nullptr));
      summary["mean_ratio"][latticeName(l)][std::string(1, t)] = curve;
    }
  }
  if (!s.out.empty()) {
    writeTextFileAtomically(s.out + "/runs.csv", syntheticStudyCsv(study));
    writeTextFileAtomically(s.out + "/summary.json", summary.dump(1) + '\n');
    writeTextFileAtomically(s.out + "/fig14.svg", syntheticStudySvg(study, o.deltas));
    writeTextFileAtomically(s.out + "/fig14.png", syntheticStudyPng(study, o.deltas));
    console.note("wrote runs.csv, summary.json, fig14.svg and fig14.png to " + s.out);
  }
  if (s.json) {
    std::cout << summary.dump(2) << '\n';
    return kOk;
  }
  std::printf("mean detection ratio ((correct - incorrect) / truth) over %zu runs, %d failed, %.0f s\n",
              study.runs.size(), failed, study.seconds);
  std::printf("%-5s %-4s", "", "test");
  for (const double d : o.deltas) std::printf(" %6.3g", d);
  std::printf("   (delta / s)\n");
  for (const SyntheticLattice l : o.lattices) {
    for (const char t : o.tests) {
      std::printf("%-5s (%c) ", latticeName(l).c_str(), t);
      for (const double m : meanRatios(study, l, t, o.deltas)) std::printf(" %6.3f", m);
      std::printf("\n");
    }
  }
  return failed == 0 ? kOk : kInternal;
}

}  // namespace

void registerEval(CLI::App& app, const GlobalOptions& global, Command* selected) {
  CLI::App* eval = app.add_subcommand("eval", "Evaluation studies");
  eval->require_subcommand(1);
  auto s = std::make_shared<EvalSyntheticSettings>();
  CLI::App* sub =
      eval->add_subcommand("synthetic",
                           "The robustness study of Fig. 14: synthetic tri and quad patterns of genus 0-3, modified "
                           "(tests a-e), detected and scored");
  sub->add_flag("--quick", s->quick, "The torus only, delta in {0, 0.1, 0.2, 0.3}, one pattern per setting");
  sub->add_option("--out", s->out, "Write runs.csv, summary.json, fig14.svg and fig14.png into this folder");
  sub->add_option("--jobs", s->jobs, "Runs in parallel (default: every core)")->check(CLI::NonNegativeNumber);
  sub->add_option("--patterns", s->patterns, "Random patterns per setting (default 20; 1 with --quick)")
      ->check(CLI::PositiveNumber);
  sub->add_option("--genus", s->genera, "Genera to run (default 0 1 2 3; 1 with --quick)")->check(CLI::Range(0, 3));
  sub->add_option("--tests", s->tests, "Tests to run, as letters (default abcde)");
  sub->add_option("--deltas", s->deltas,
                  "Displacement bounds to run, relative to the spacing (default 0 to 0.5 in 20 steps)")
      ->check(CLI::Range(0.0, 1.0));
  sub->add_option("--pattern", s->pattern, "Lattices to run: tri, quad or both (default both)")
      ->check(CLI::IsMember({"tri", "quad", "both"}));
  sub->add_flag("--json", s->json, "Print the summary as JSON instead of a table");
  sub->callback([s, &global, selected] { *selected = [s, &global] { return runEvalSynthetic(*s, global); }; });
}

}  // namespace nrg::cli
