// `nrg eval synthetic`: the robustness study of Sec. 5 (Fig. 14) on synthetic patterns.
// `nrg eval correspondence`: the correspondence benchmark of Sec. 5 (Table I).
#include "commands.h"

#include "nrg/core/atomic_file.h"
#include "nrg/core/errors.h"
#include "nrg/eval/correspondence_benchmark.h"
#include "nrg/eval/synthetic_study.h"
#include "nrg/structure/structure_output.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <tuple>
#include <type_traits>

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
  double dmaxFactor = 0;  // 0: not given, the study's default
  int smoothing = -1;     // DetectOptions::smoothing: -1 auto, the study's default
  bool patternGiven = false;
  int maxPerCurveSide = -1;  // -1: not given, the study's default
  double lambdaV = -1;       // -1: not given
  double lambdaC = -1;       // -1: not given
  std::string manifest;      // write the study as a batch manifest instead of running it
  std::string merge;         // a batch folder of the study's jobs: merge their runs instead of running
  bool json = false;
};

/// The settings that a job's summary.json records and its runs.csv does not.
struct JobSettings {
  double dmaxFactor = 0;
  int smoothing = -1;  // DetectOptions::smoothing: -1 auto
  bool patternGiven = false;
  // Jobs of an nrg that did not record these ran with the study's defaults.
  int maxPerCurveSide = syntheticStudyDetectOptions().patch.maxPerCurveSide;
  double lambdaV = syntheticStudyDetectOptions().program.lambdaV;
  double lambdaC = syntheticStudyDetectOptions().program.lambdaC;
  bool operator==(const JobSettings&) const = default;
  [[nodiscard]] std::string describe() const {
    return "d_max factor " + nlohmann::json(dmaxFactor).dump() + ", smoothing " +
           (smoothing < 0 ? std::string("auto") : std::to_string(smoothing)) + (patternGiven ? ", pattern given" : "") +
           ", max per curve side " + std::to_string(maxPerCurveSide) + ", lambda_v " + nlohmann::json(lambdaV).dump() +
           ", lambda_c " + nlohmann::json(lambdaC).dump();
  }
};

/// The runs of a batch of `eval synthetic` jobs (BATCH/ID/runs.csv), the ids of the jobs the
/// batch's summary lists as not ok, and the settings the jobs' own summaries give (d_max factor,
/// smoothing, pattern given, candidate limit, λ_v and λ_c), which must agree.
SyntheticStudy mergeSyntheticBatch(const std::string& dir, std::vector<std::string>& missing,
                                   std::optional<JobSettings>& settings) {
  namespace fs = std::filesystem;
  if (!fs::is_directory(dir)) throw IoError(dir + ": not a folder");
  SyntheticStudy study;
  std::vector<fs::path> folders;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.is_directory() && fs::exists(e.path() / "runs.csv")) folders.push_back(e.path());
  std::sort(folders.begin(), folders.end());
  for (const auto& f : folders) {
    std::vector<SyntheticRunRecord> runs;
    try {
      runs = parseSyntheticStudyCsv(readFileBytes((f / "runs.csv").string()));
    } catch (const InvalidInputError& e) {
      throw InvalidInputError(f.string() + "/" + e.what());  // which job's runs.csv
    }
    study.runs.insert(study.runs.end(), runs.begin(), runs.end());
    const fs::path jobSummary = f / "summary.json";
    if (!fs::exists(jobSummary)) continue;
    const nlohmann::json j = nlohmann::json::parse(readFileBytes(jobSummary.string()), nullptr, false);
    if (!j.is_object() || !j.contains("dmax_factor") || !j["dmax_factor"].is_number()) continue;
    const auto given = j.find("pattern_given");
    // Jobs of an nrg without smoothing record none, and ran without it.
    const auto smooth = j.find("smoothing");
    int smoothing = 0;
    if (smooth != j.end()) {
      if (smooth->is_number_unsigned()) {
        smoothing = smooth->get<int>();
      } else if (smooth->is_string() && smooth->get<std::string>() == "auto") {
        smoothing = -1;
      } else {
        throw InvalidInputError(jobSummary.string() + ": smoothing must be \"auto\" or a whole number, not " +
                                smooth->dump());
      }
    }
    JobSettings js{j["dmax_factor"].get<double>(), smoothing,
                   given != j.end() && given->is_boolean() && given->get<bool>()};
    auto number = [&](const char* key, auto& value, bool whole) {
      const auto it = j.find(key);
      if (it == j.end()) return;
      if (!(whole ? it->is_number_unsigned() && it->get<std::uint64_t>() <= 100000
                  : (it->is_number() && std::isfinite(it->get<double>()) && it->get<double>() >= 0))) {
        throw InvalidInputError(jobSummary.string() + ": " + key + " must be a " +
                                (whole ? "whole number from 0 to 100000" : "finite number >= 0") + ", not " +
                                it->dump());
      }
      value = it->get<std::remove_reference_t<decltype(value)>>();
    };
    number("max_per_curve_side", js.maxPerCurveSide, true);
    number("lambda_v", js.lambdaV, false);
    number("lambda_c", js.lambdaC, false);
    if (settings && *settings != js) {
      throw InvalidInputError(dir + ": its jobs ran with different settings (" + f.filename().string() + " with " +
                              js.describe() + ", others with " + settings->describe() +
                              "); merge one setting at a time");
    }
    settings = js;
  }
  if (study.runs.empty()) throw InvalidInputError(dir + ": no job folder with a runs.csv of nrg eval synthetic");
  sortSyntheticRuns(study.runs);
  for (const auto& r : study.runs) study.seconds += r.seconds;
  const fs::path summary = fs::path(dir) / "summary.json";
  if (fs::exists(summary)) {
    const nlohmann::json j = nlohmann::json::parse(readFileBytes(summary.string()), nullptr, false);
    if (j.is_object() && j.contains("jobs"))
      for (const auto& job : j["jobs"])
        if (job.value("command", "") == "eval synthetic" && job.value("status", "") != "ok")
          missing.push_back(job.value("id", "?"));
  }
  return study;
}

int runEvalSynthetic(const EvalSyntheticSettings& s, const GlobalOptions& global) {
  const Console console(global);
  SyntheticStudyOptions o = s.quick ? quickSyntheticStudy() : SyntheticStudyOptions{};
  if (s.patterns > 0) o.patterns = s.patterns;
  if (!s.genera.empty()) o.genera = s.genera;
  if (!s.tests.empty()) o.tests = s.tests;
  if (!s.deltas.empty()) o.deltas = s.deltas;
  if (s.pattern == "tri") o.lattices = {SyntheticLattice::Tri};
  if (s.pattern == "quad") o.lattices = {SyntheticLattice::Quad};
  if (s.dmaxFactor > 0) o.detect.maxDistanceFactor = s.dmaxFactor;
  o.detect.smoothing = s.smoothing;
  o.patternGiven = s.patternGiven;
  if (s.maxPerCurveSide >= 0) o.detect.patch.maxPerCurveSide = s.maxPerCurveSide;
  if (s.lambdaV >= 0) o.detect.program.lambdaV = s.lambdaV;
  if (s.lambdaC >= 0) o.detect.program.lambdaC = s.lambdaC;
  o.jobs = s.jobs;
  o.progress = [&console](int done, int total) {
    console.progress("run " + std::to_string(done) + " of " + std::to_string(total));
  };
  if (!s.manifest.empty()) {
    const std::string text = syntheticStudyManifest(o);
    writeTextFileAtomically(s.manifest, text);
    const auto jobs = std::count(text.begin(), text.end(), '\n');
    std::printf("manifest:  %s, %ld jobs (one per genus, lattice, test and delta; %d patterns each)\n",
                s.manifest.c_str(), static_cast<long>(jobs), o.patterns);
    std::printf("run:       nrg batch %s --out BATCH, then nrg eval synthetic --merge BATCH --out DIR\n",
                s.manifest.c_str());
    return kOk;
  }
  // The output folder is made before a study (a bad folder should not cost its runs), after a
  // merge (a batch that cannot be merged leaves none).
  if (!s.out.empty() && s.merge.empty()) createOutputFolder(s.out);
  std::vector<std::string> missing;
  SyntheticStudy study;
  if (!s.merge.empty()) {
    std::optional<JobSettings> jobs;
    study = mergeSyntheticBatch(s.merge, missing, jobs);
    // The study's settings are those of the merged runs and jobs.
    if (jobs) {
      o.detect.maxDistanceFactor = jobs->dmaxFactor;
      o.detect.smoothing = jobs->smoothing;
      o.patternGiven = jobs->patternGiven;
      o.detect.patch.maxPerCurveSide = jobs->maxPerCurveSide;
      o.detect.program.lambdaV = jobs->lambdaV;
      o.detect.program.lambdaC = jobs->lambdaC;
    } else {
      console.note("warning: no job of " + s.merge + " has a summary.json, so dmax_factor, smoothing, " +
                   "pattern_given, max_per_curve_side, lambda_v and lambda_c are this command's");
    }
    std::set<int> genera;
    std::set<double> deltas;
    std::set<char> tests;
    std::set<SyntheticLattice> lattices;
    int most = 0;
    std::map<std::tuple<int, int, char, double>, int> perSetting;
    for (const auto& r : study.runs) {
      genera.insert(r.genus), deltas.insert(r.delta), tests.insert(r.test), lattices.insert(r.lattice);
      most = std::max(most, ++perSetting[{r.genus, static_cast<int>(r.lattice), r.test, r.delta}]);
    }
    o.genera.assign(genera.begin(), genera.end());
    o.deltas.assign(deltas.begin(), deltas.end());
    o.tests.assign(tests.begin(), tests.end());
    o.lattices.assign(lattices.begin(), lattices.end());
    o.patterns = most;
    if (!s.out.empty()) createOutputFolder(s.out);
  } else {
    study = runSyntheticStudy(o);
  }
  console.endProgress();
  for (const auto& id : missing)
    console.note("warning: job " + id + " of the batch did not succeed: its runs are missing");
  int failed = 0;
  for (const SyntheticRunRecord& r : study.runs) failed += r.error.empty() ? 0 : 1;
  nlohmann::json summary = {{"runs", study.runs.size()},
                            {"failed", failed},
                            {"seconds", study.seconds},
                            {"genera", o.genera},
                            {"tests", o.tests},
                            {"deltas", o.deltas},
                            {"patterns", o.patterns},
                            {"dmax_factor", o.detect.maxDistanceFactor},
                            {"smoothing", smoothingSetting(o.detect.smoothing)},
                            {"pattern_given", o.patternGiven},
                            {"max_per_curve_side", o.detect.patch.maxPerCurveSide},
                            {"lambda_v", o.detect.program.lambdaV},
                            {"lambda_c", o.detect.program.lambdaC}};
  if (!s.merge.empty()) summary["missing_jobs"] = missing;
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
  return failed == 0 && missing.empty() ? kOk : kInternal;
}

struct EvalCorrespondenceSettings {
  std::string dataset, out, peers;
  std::string manifest;  // write the benchmark as a batch manifest instead of running it
  std::string merge;     // a batch folder of its jobs: merge their scores instead of running
  bool json = false;
  CorrespondenceBenchmarkOptions options;
};

int runEvalCorrespondence(CorrespondenceBenchmarkOptions o, const EvalCorrespondenceSettings& s,
                          const GlobalOptions& g) {
  const Console console(g);
  const std::filesystem::path dir(s.dataset);
  std::string dataset = dir.filename().string();
  if (dataset.empty()) dataset = dir.parent_path().filename().string();
  std::vector<PeerResult> peers;
  const std::string peerFile = s.peers.empty() ? (dir / ".." / "peer_results.csv").string() : s.peers;
  if (std::filesystem::exists(peerFile)) {
    peers = readPeerResults(peerFile);
  } else if (!s.peers.empty()) {
    throw IoError(s.peers + ": no such file");
  }
  o.progress = [&console](int i, int n, const std::string& pair) {
    console.progress("pair " + std::to_string(i + 1) + " of " + std::to_string(n) + ": " + pair + " ...");
  };
  if (!s.manifest.empty()) {
    const std::string text = correspondenceBenchmarkManifest(std::filesystem::absolute(dir).string(), o);
    writeTextFileAtomically(s.manifest, text);
    std::printf("manifest:  %s, %ld jobs (one per pair)\n", s.manifest.c_str(),
                static_cast<long>(std::count(text.begin(), text.end(), '\n')));
    std::printf("run:       nrg batch %s --out BATCH, then nrg eval correspondence %s --merge BATCH --out DIR\n",
                s.manifest.c_str(), s.dataset.c_str());
    return kOk;
  }
  if (!s.out.empty()) createOutputFolder(s.out);  // before the pairs: a bad folder should not cost their runs
  std::vector<PairScore> scores;
  // The scores' settings: this run's, or (merging) those its jobs recorded.
  nlohmann::json settings = s.merge.empty() ? correspondenceBenchmarkSettings(o) : nlohmann::json();
  if (!s.merge.empty()) {
    // Every pair of pairs.txt, from its job's scores.json; a pair without one is reported missing.
    // The jobs must have run with the same settings, which become the merged scores' settings.
    // Jobs of an older nrg recorded none: all of them may be merged (unchecked), not a mix.
    std::string settingsFrom, unrecordedPair;
    int unrecorded = 0, recorded = 0;
    for (const auto& [a, b] : readBenchmarkPairs(s.dataset)) {
      const std::filesystem::path f = std::filesystem::path(s.merge) / (a + "-" + b) / "scores.json";
      if (!std::filesystem::exists(f)) {
        console.note("warning: no scores for the pair " + a + " " + b + " in " + s.merge);
        continue;
      }
      nlohmann::json job;
      try {
        job = nlohmann::json::parse(readFileBytes(f.string()));
        if (!job.at("pairs").is_array()) throw InvalidInputError("");
      } catch (const std::exception&) {
        throw InvalidInputError(f.string() + ": not the scores.json of an eval correspondence job (run its job again)");
      }
      if (!job.contains("settings") || job["settings"].is_null()) {
        if (unrecorded++ == 0) unrecordedPair = a + " " + b;
      } else if (recorded++ == 0) {
        settings = job["settings"];
        settingsFrom = a + " " + b;
      } else if (const std::string d = settingsDifference(settings, job["settings"]); !d.empty()) {
        throw InvalidInputError(f.string() + ": the pair " + a + " " + b + " ran with other settings than " +
                                settingsFrom + ": " + d + "; merge the runs of one setting at a time");
      }
      for (const auto& j : job.at("pairs")) scores.push_back(pairScoreFromJson(j));
    }
    if (scores.empty()) throw InvalidInputError(s.merge + ": no job folder with the scores of a pair");
    if (unrecorded > 0 && recorded > 0) {
      throw InvalidInputError(s.merge + ": the pair " + unrecordedPair +
                              " recorded no settings (an older nrg) while others did, so they cannot be checked " +
                              "against each other; run it again, or merge the runs of one nrg at a time");
    }
    if (unrecorded > 0) {
      console.note("warning: no job recorded its settings (an older nrg); the merged scores are unchecked");
    }
  } else {
    scores = runCorrespondenceBenchmark(s.dataset, o);
  }
  console.endProgress();
  if (!s.out.empty()) {
    writeCorrespondenceBenchmark(s.out, dataset, scores, peers);
    nlohmann::json all = nlohmann::json::array();
    for (const PairScore& p : scores) all.push_back(pairScoreToJson(p));
    writeTextFileAtomically(
        s.out + "/scores.json",
        nlohmann::json{{"dataset", dataset}, {"settings", settings}, {"pairs", all}}.dump(1) + "\n");
    console.note("wrote summary.csv, summary.md, scores.json and pairs/*.csv to " + s.out);
  }
  int failed = 0;
  for (const PairScore& p : scores) failed += p.error.empty() ? 0 : 1;
  if (s.json) {
    nlohmann::json j = nlohmann::json::array();
    for (const PairScore& p : scores) {
      j.push_back({{"source", p.source},
                   {"target", p.target},
                   {"samples", p.samples},
                   {"mapped", p.mapped},
                   {"mean_error", std::isnan(p.meanError) ? nlohmann::json() : nlohmann::json(p.meanError)},
                   {"frac_under_0.25", p.fractionUnder},
                   {"p_m", p.areaInCorrespondence},
                   {"e_geo", std::isnan(p.eGeo) ? nlohmann::json() : nlohmann::json(p.eGeo)},
                   {"extended", p.extended},
                   {"extended_mean_error",
                    std::isnan(p.extendedMeanError) ? nlohmann::json() : nlohmann::json(p.extendedMeanError)},
                   {"extended_frac_under_0.25", p.extendedFractionUnder},
                   {"seconds", p.seconds},
                   {"error", p.error}});
    }
    std::cout << nlohmann::json{{"dataset", dataset}, {"pairs", j}}.dump(2) << '\n';
  } else {
    std::cout << correspondenceSummaryTable(dataset, scores, peers);
    for (const PairScore& p : scores) {
      if (!p.error.empty()) std::cout << "failed: " << p.source << " " << p.target << ": " << p.error << '\n';
    }
  }
  return failed == static_cast<int>(scores.size()) && !scores.empty() ? kInternal : kOk;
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
  sub->add_option("--jobs", s->jobs, "Runs in parallel (default: every core)")->check(nonNegativeNumber());
  sub->add_option("--patterns", s->patterns, "Random patterns per setting (default 20; 1 with --quick)")
      ->check(positiveNumber());
  sub->add_option("--genus", s->genera, "Genera to run (default 0 1 2 3; 1 with --quick)")->check(CLI::Range(0, 3));
  sub->add_option("--tests", s->tests, "Tests to run, as letters (default abcde)");
  sub->add_option("--deltas", s->deltas,
                  "Displacement bounds to run, relative to the spacing (default 0 to 0.5 in 20 steps)")
      ->check(numberIn(0.0, 1.0));
  sub->add_option("--pattern", s->pattern, "Lattices to run: tri, quad or both (default both)")
      ->check(CLI::IsMember({"tri", "quad", "both"}));
  sub->add_option("--dmax-factor", s->dmaxFactor,
                  "Each detection's d_max as a multiple of d_s (default 4; nrg detect's default is 3)")
      ->check(positiveNumber());
  addSmoothOption(sub, s->smoothing);
  sub->add_flag("--pattern-given", s->patternGiven,
                "Detect each lattice with its own pattern (tri or quad) instead of choosing (auto)");
  addMaxPerCurveSideOption(sub, s->maxPerCurveSide);
  addLambdaOptions(sub, s->lambdaV, s->lambdaC);
  sub->add_flag("--json", s->json, "Print the summary as JSON instead of a table");
  auto* manifest = sub->add_option(
      "--manifest", s->manifest,
      "Write the study as an nrg batch manifest (one job per genus, lattice, test and delta) instead of running it");
  sub->add_option("--merge", s->merge,
                  "Merge the runs of a finished batch of that manifest (its --out folder) instead of running")
      ->excludes(manifest);
  sub->callback([s, &global, selected] { *selected = [s, &global] { return runEvalSynthetic(*s, global); }; });

  auto c = std::make_shared<EvalCorrespondenceSettings>();
  CLI::App* corr = eval->add_subcommand(
      "correspondence",
      "The correspondence benchmark (Table I): every pair of DATASET_DIR/pairs.txt, scored by the BIM protocol");
  corr->add_option("DATASET_DIR", c->dataset, "Folder with pairs.txt and NAME.off meshes (vertex i ↔ vertex i)")
      ->required();
  corr->add_option("--out", c->out,
                   "Write summary.csv, summary.md, scores.json and pairs/SOURCE-TARGET.csv into this folder");
  corr->add_option("--peers", c->peers, "Peers' results (default: DATASET_DIR/../peer_results.csv if present)");
  corr->add_option("--pairs", c->options.maxPairs, "Run the first N pairs only")->check(positiveNumber());
  corr->add_option("--eval-samples", c->options.samples, "Farthest-point samples scored per pair (default 1024)")
      ->check(positiveNumber());
  corr->add_option("--samples", c->options.correspondence.samples, "Correspondence samples on the source (default 200)")
      ->check(CLI::Range(4, 1 << 20));
  corr->add_option("--iterations", c->options.correspondence.iterations, "Correspondence rounds (default 4)")
      ->check(positiveNumber());
  corr->add_option("--cell-spacing", c->options.correspondence.hyper.cellSpacing,
                   "Correspondence uniqueness cells, x d_s (default 0.25; 0: every face; see nrg correspond)")
      ->check(numberIn(0.0, 10.0));
  corr->add_option("--rounding-batch", c->options.correspondence.solve.roundingBatch,
                   "Correspondence hyper-patches fixed per rounding re-solve (default 64; see nrg correspond)")
      ->check(CLI::Range(1, 1 << 20));
  corr->add_option("--consensus", c->options.correspondence.consensusRadius,
                   "Correspondence consensus radius between rounds, x d_s (default 4; 0 keeps every landmark; see "
                   "nrg correspond)")
      ->check(numberIn(0.0, 1000.0));
  corr->add_flag("--prune,!--no-prune", c->options.correspondence.pruneInconsistent,
                 "Correspondence: leave the structure's inconsistent triangles unmatched (default on; see nrg "
                 "correspond)");
  corr->add_flag("--component-consensus,!--no-component-consensus", c->options.correspondence.componentConsensus,
                 "Correspondence: test the structure's pieces against the largest too (default on; see nrg "
                 "correspond)");
  corr->add_option("--consensus-loosen", c->options.correspondence.consensusLoosenFactor,
                   "Correspondence: loosen the consensus by this factor for shapes that stretch (default 2; 1 "
                   "off; see nrg correspond)")
      ->check(numberIn(1.0, 100.0));
  corr->add_flag("--multilaterate-structure,!--no-multilaterate-structure",
                 c->options.correspondence.extension.placeCovered,
                 "Correspondence: place the vertices inside the structure by multilateration too (default on; see "
                 "nrg correspond)");
  corr->add_flag("--sub-vertex,!--no-sub-vertex", c->options.correspondence.extension.subVertex,
                 "Correspondence: placements are surface points, not only target vertices (default on; see nrg "
                 "correspond)");
  corr->add_option("--extension-radius", c->options.correspondence.extension.radius,
                   "Correspondence: matched samples within this radius (x d_s) place a vertex outside the "
                   "structure (default 4; see nrg correspond)")
      ->check(numberIn(0.1, 1000.0));
  corr->add_flag("--json", c->json, "Print the per-pair scores as JSON instead of the table");
  corr->add_option("--pair", c->options.onlyPair, "Run only this pair of pairs.txt (SOURCE TARGET)")->expected(2);
  auto* cm = corr->add_option("--manifest", c->manifest,
                              "Write the benchmark as an nrg batch manifest (one job per pair) instead of running it");
  corr->add_option("--merge", c->merge,
                   "Merge the scores of a finished batch of that manifest (its --out folder) instead of running")
      ->excludes(cm);
  corr->callback(
      [c, &global, selected] { *selected = [c, &global] { return runEvalCorrespondence(c->options, *c, global); }; });
}

}  // namespace nrg::cli
