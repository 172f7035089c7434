// The robustness study of Huang, Guibas & Mitra 2014, Sec. 5, Fig. 14: tests (a)–(e) over the
// displacement bound δ on tri and quad patterns of genus 0–3.
#include "nrg/eval/synthetic_study.h"

#include "nrg/core/errors.h"
#include "nrg/core/thread_limit.h"
#include "nrg/eval/plot_canvas.h"

#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <mutex>
#include <sstream>
#include <thread>
#include <tuple>

namespace nrg {

SyntheticPatternOptions syntheticTest(char test) {
  SyntheticPatternOptions o;
  switch (test) {
    case 'e': o.crop = 0.5; [[fallthrough]];
    case 'd': o.noise = 0.01; [[fallthrough]];
    case 'c': o.minScale = 0.5; [[fallthrough]];
    case 'b': o.extra = 2.0; break;
    case 'a': o.extra = 1.0; break;
    default: throw InvalidInputError(std::string("synthetic study: no test '") + test + "' (the tests are a to e)");
  }
  return o;
}

DetectOptions syntheticStudyDetectOptions() {
  DetectOptions d;
  d.maxDistanceFactor = 4;
  return d;
}

SyntheticStudyOptions quickSyntheticStudy() {
  SyntheticStudyOptions o;
  o.genera = {1};
  o.deltas = {0, 0.1, 0.2, 0.3};
  o.patterns = 1;
  return o;
}

SyntheticStudy runSyntheticStudy(const SyntheticStudyOptions& o) {
  if (o.patterns < 1) throw InvalidInputError("synthetic study: needs at least one pattern per setting");
  if (o.genera.empty() || o.lattices.empty() || o.tests.empty() || o.deltas.empty())
    throw InvalidInputError("synthetic study: needs a genus, a lattice, a test and a delta");
  for (const char t : o.tests) (void)syntheticTest(t);
  for (const int g : o.genera) {
    if (g < 0 || g > 3) throw InvalidInputError("synthetic study: genera are 0 to 3");
  }
  const auto start = std::chrono::steady_clock::now();
  SyntheticStudy study;
  for (const int g : o.genera) {
    for (const SyntheticLattice l : o.lattices) {
      for (const char t : o.tests) {
        for (std::size_t d = 0; d < o.deltas.size(); ++d) {
          for (int p = 0; p < o.patterns; ++p) {
            SyntheticRunRecord r;
            r.genus = g, r.lattice = l, r.test = t, r.delta = o.deltas[d], r.pattern = p;
            // One seed per (genus, lattice, pattern): the settings of a pattern differ only in
            // their modifications.
            r.seed =
                o.seed * 1000003U + static_cast<unsigned>(((g * 2 + (l == SyntheticLattice::Tri ? 0 : 1)) * 1000 + p));
            study.runs.push_back(r);
          }
        }
      }
    }
  }
  const int cap = threadLimit();  // the global --threads flag
  const int jobs =
      o.jobs > 0 ? o.jobs : (cap > 0 ? cap : static_cast<int>(std::max(1U, std::thread::hardware_concurrency())));
  std::mutex progressMutex;
  int done = 0;
  auto runOne = [&](std::size_t k) {
    SyntheticRunRecord& r = study.runs[k];
    const auto t0 = std::chrono::steady_clock::now();
    try {
      SyntheticPatternOptions so = syntheticTest(r.test);
      so.genus = r.genus, so.lattice = r.lattice, so.delta = r.delta, so.seed = r.seed;
      so.refinement = o.refinement;
      const SyntheticPattern s = makeSyntheticPattern(so);
      DetectOptions dopt = o.detect;
      dopt.samples = s.samples;
      if (o.patternGiven)
        dopt.pattern = r.lattice == SyntheticLattice::Tri ? PatternChoice::Triangle : PatternChoice::Quad;
      if (jobs > 1) dopt.threads = 1;
      dopt.progress = nullptr;
      const StructureResult det = detectStructure(s.mesh, dopt);
      std::vector<std::vector<int>> patches;
      for (const StructurePatch& p : det.patches) patches.push_back(p.corners);
      r.vertices = s.mesh.numVertices();
      r.samples = static_cast<int>(s.samples.size());
      r.score = scoreDetection(s.mesh, {s.locationPoints, s.patches, s.spacing}, det.locationPoints, patches, o.score);
      r.detectedPattern = det.pattern;
    } catch (const std::exception& e) {
      r.error = e.what();
      r.score = DetectionScore{};
    }
    r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (o.progress) {
      const std::lock_guard<std::mutex> lock(progressMutex);
      o.progress(++done, static_cast<int>(study.runs.size()));
    }
  };
  tbb::task_arena arena(jobs);
  arena.execute([&] {
    tbb::parallel_for(
        std::size_t{0}, study.runs.size(), [&](std::size_t k) { runOne(k); }, tbb::simple_partitioner());
  });
  study.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return study;
}

std::vector<double> meanRatios(const SyntheticStudy& study, SyntheticLattice lattice, char test,
                               const std::vector<double>& deltas) {
  std::vector<double> sum(deltas.size(), 0.0), count(deltas.size(), 0.0);
  for (const SyntheticRunRecord& r : study.runs) {
    if (r.lattice != lattice || r.test != test) continue;
    for (std::size_t d = 0; d < deltas.size(); ++d) {
      if (std::abs(r.delta - deltas[d]) < 1e-12) sum[d] += r.score.ratio, count[d] += 1;
    }
  }
  std::vector<double> out(deltas.size());
  for (std::size_t d = 0; d < deltas.size(); ++d)
    out[d] = count[d] > 0 ? sum[d] / count[d] : std::numeric_limits<double>::quiet_NaN();
  return out;
}

std::string syntheticStudyCsv(const SyntheticStudy& study) {
  std::string out =
      "genus,pattern,test,delta,seed,vertices,samples,truth,detected,correct,incorrect,ratio,true_patches,"
      "detected_patches,matched_patches,patch_precision,patch_recall,detected_pattern,seconds,error\n";
  for (const SyntheticRunRecord& r : study.runs) {
    std::string error = r.error;
    std::replace(error.begin(), error.end(), '"', '\'');
    char buf[512];
    std::snprintf(buf, sizeof buf, "%d,%s,%c,%.4g,%u,%d,%d,%d,%d,%d,%d,%.17g,%d,%d,%d,%.17g,%.17g,%s,%.3f,\"%s\"\n",
                  r.genus, latticeName(r.lattice).c_str(), r.test, r.delta, r.seed, r.vertices, r.samples,
                  r.score.truth, r.score.detected, r.score.correct, r.score.incorrect, r.score.ratio,
                  r.score.truePatches, r.score.detectedPatches, r.score.matchedPatches, r.score.patchPrecision,
                  r.score.patchRecall, r.detectedPattern.c_str(), r.seconds, error.substr(0, 300).c_str());
    out += buf;
  }
  return out;
}

std::vector<SyntheticRunRecord> parseSyntheticStudyCsv(const std::string& csv) {
  std::vector<SyntheticRunRecord> runs;
  std::istringstream in(csv);
  std::string line;
  int lineNo = 0;
  std::map<std::tuple<int, int, char, double>, int> patternIndex;
  while (std::getline(in, line)) {
    ++lineNo;
    if (lineNo == 1) {
      if (!line.starts_with("genus,pattern,test,delta,seed,"))
        throw InvalidInputError("runs.csv: the header is not that of nrg eval synthetic");
      continue;
    }
    if (line.empty()) continue;
    std::vector<std::string> f;
    std::size_t pos = 0;
    for (int k = 0; k < 19; ++k) {
      const std::size_t comma = line.find(',', pos);
      if (comma == std::string::npos)
        throw InvalidInputError("runs.csv:" + std::to_string(lineNo) + ": too few fields");
      f.push_back(line.substr(pos, comma - pos));
      pos = comma + 1;
    }
    std::string error = line.substr(pos);
    if (error.size() >= 2 && error.front() == '"' && error.back() == '"') error = error.substr(1, error.size() - 2);
    try {
      SyntheticRunRecord r;
      r.genus = std::stoi(f[0]);
      if (f[1] != "tri" && f[1] != "quad") throw std::invalid_argument("lattice");
      r.lattice = f[1] == "tri" ? SyntheticLattice::Tri : SyntheticLattice::Quad;
      if (f[2].size() != 1) throw std::invalid_argument("test");
      r.test = f[2][0];
      r.delta = std::stod(f[3]);
      r.seed = static_cast<unsigned>(std::stoul(f[4]));
      r.vertices = std::stoi(f[5]);
      r.samples = std::stoi(f[6]);
      r.score.truth = std::stoi(f[7]);
      r.score.detected = std::stoi(f[8]);
      r.score.correct = std::stoi(f[9]);
      r.score.incorrect = std::stoi(f[10]);
      r.score.ratio = std::stod(f[11]);
      r.score.truePatches = std::stoi(f[12]);
      r.score.detectedPatches = std::stoi(f[13]);
      r.score.matchedPatches = std::stoi(f[14]);
      r.score.patchPrecision = std::stod(f[15]);
      r.score.patchRecall = std::stod(f[16]);
      r.detectedPattern = f[17];
      r.seconds = std::stod(f[18]);
      r.error = error;
      r.pattern = patternIndex[{r.genus, static_cast<int>(r.lattice), r.test, r.delta}]++;
      runs.push_back(std::move(r));
    } catch (const std::logic_error&) {
      throw InvalidInputError("runs.csv:" + std::to_string(lineNo) + ": malformed run");
    }
  }
  return runs;
}

std::string syntheticStudyManifest(const SyntheticStudyOptions& o) {
  const SyntheticStudyOptions defaults;
  if (o.seed != defaults.seed || o.refinement != defaults.refinement)
    throw InvalidInputError("synthetic study manifest: a job carries the default seed and refinement only");
  for (const char t : o.tests) (void)syntheticTest(t);
  std::string out;
  for (const int g : o.genera) {
    for (const SyntheticLattice l : o.lattices) {
      for (const char t : o.tests) {
        for (const double d : o.deltas) {
          char id[96];
          std::snprintf(id, sizeof id, "g%d-%s-%c-d%.4g", g, latticeName(l).c_str(), t, d);
          nlohmann::json job = {{"id", id},
                                {"command", "eval synthetic"},
                                {"options",
                                 {{"genus", {g}},
                                  {"pattern", latticeName(l)},
                                  {"tests", std::string(1, t)},
                                  {"deltas", {d}},
                                  {"patterns", o.patterns}}}};
          if (o.detect.maxDistanceFactor != defaults.detect.maxDistanceFactor)
            job["options"]["dmax-factor"] = o.detect.maxDistanceFactor;
          if (o.detect.smoothing != defaults.detect.smoothing)
            job["options"]["smooth"] =
                o.detect.smoothing < 0 ? std::string("auto") : std::to_string(o.detect.smoothing);
          if (o.patternGiven) job["options"]["pattern-given"] = true;
          if (o.detect.patch.maxPerCurveSide != defaults.detect.patch.maxPerCurveSide)
            job["options"]["max-per-curve-side"] = o.detect.patch.maxPerCurveSide;
          if (o.detect.program.lambdaV != defaults.detect.program.lambdaV)
            job["options"]["lambda-v"] = o.detect.program.lambdaV;
          if (o.detect.program.lambdaC != defaults.detect.program.lambdaC)
            job["options"]["lambda-c"] = o.detect.program.lambdaC;
          out += job.dump() + "\n";
        }
      }
    }
  }
  return out;
}

void sortSyntheticRuns(std::vector<SyntheticRunRecord>& runs) {
  std::stable_sort(runs.begin(), runs.end(), [](const SyntheticRunRecord& a, const SyntheticRunRecord& b) {
    return std::tuple(a.genus, static_cast<int>(a.lattice), a.test, a.delta, a.pattern) <
           std::tuple(b.genus, static_cast<int>(b.lattice), b.test, b.delta, b.pattern);
  });
}

namespace {

// Draws the two panels of Fig. 14 (tri, quad): ratio against δ, one curve per test.
void drawStudy(detail::Canvas& c, const SyntheticStudy& study, const std::vector<double>& deltas, int width,
               int height) {
  const std::array<detail::Rgb, 5> colours = {detail::Rgb{31, 119, 180}, detail::Rgb{255, 127, 14},
                                              detail::Rgb{44, 160, 44}, detail::Rgb{214, 39, 40},
                                              detail::Rgb{148, 103, 189}};
  const detail::Rgb black{0, 0, 0}, grey{200, 200, 200};
  const double dmax = std::max(0.05, *std::max_element(deltas.begin(), deltas.end()));
  double ymin = 0;
  for (const SyntheticRunRecord& r : study.runs) ymin = std::min(ymin, r.score.ratio);
  ymin = std::max(-1.0, std::floor(ymin * 2) / 2);
  const double ymax = 1.0;
  const int panels = 2;
  const double margin = 60, panelW = (width - margin * 1.5) / panels, top = 40, bottom = height - 50.0;
  const std::array<SyntheticLattice, 2> lattices = {SyntheticLattice::Tri, SyntheticLattice::Quad};
  for (int p = 0; p < panels; ++p) {
    const double left = margin + p * panelW, right = left + panelW - 30;
    auto X = [&](double d) { return left + (right - left) * d / dmax; };
    auto Y = [&](double v) { return bottom - (bottom - top) * (v - ymin) / (ymax - ymin); };
    for (double v = ymin; v <= ymax + 1e-9; v += 0.5) {
      c.line(left, Y(v), right, Y(v), grey, 1);
      char label[16];
      std::snprintf(label, sizeof label, "%.1f", v);
      c.text(left - 6, Y(v) + 4, label, black, 11, 1);
    }
    for (double d = 0; d <= dmax + 1e-9; d += 0.1) {
      c.line(X(d), bottom, X(d), bottom + 4, black, 1);
      char label[16];
      std::snprintf(label, sizeof label, "%.1f", d);
      c.text(X(d), bottom + 18, label, black, 11, 0);
    }
    c.line(left, bottom, right, bottom, black, 1.5);
    c.line(left, top, left, bottom, black, 1.5);
    c.text((left + right) / 2, top - 14, latticeName(lattices[static_cast<std::size_t>(p)]), black, 14, 0);
    c.text((left + right) / 2, bottom + 38, "delta / s", black, 12, 0);
    c.text(left - 40, top - 14, "ratio", black, 12, -1);
    std::string tests;
    for (const SyntheticRunRecord& r : study.runs) {
      if (tests.find(r.test) == std::string::npos) tests += r.test;
    }
    std::sort(tests.begin(), tests.end());
    for (std::size_t k = 0; k < tests.size(); ++k) {
      const detail::Rgb colour = colours[static_cast<std::size_t>(tests[k] - 'a') % colours.size()];
      const std::vector<double> m = meanRatios(study, lattices[static_cast<std::size_t>(p)], tests[k], deltas);
      for (std::size_t d = 0; d + 1 < deltas.size(); ++d) {
        if (std::isfinite(m[d]) && std::isfinite(m[d + 1]))
          c.line(X(deltas[d]), Y(m[d]), X(deltas[d + 1]), Y(m[d + 1]), colour, 2);
      }
      for (std::size_t d = 0; d < deltas.size(); ++d) {
        if (std::isfinite(m[d])) c.line(X(deltas[d]), Y(m[d]), X(deltas[d]), Y(m[d]), colour, 5);
      }
      const double ly = bottom - 14 - 16.0 * static_cast<double>(tests.size() - 1 - k);
      c.line(right - 70, ly - 4, right - 50, ly - 4, colour, 2);
      c.text(right - 44, ly, std::string("(") + tests[k] + ")", black, 11, -1);
    }
  }
}

constexpr int kPlotWidth = 900, kPlotHeight = 420;

}  // namespace

std::string syntheticStudySvg(const SyntheticStudy& study, const std::vector<double>& deltas) {
  detail::SvgCanvas c(kPlotWidth, kPlotHeight);
  drawStudy(c, study, deltas, kPlotWidth, kPlotHeight);
  return c.str();
}

std::string syntheticStudyPng(const SyntheticStudy& study, const std::vector<double>& deltas) {
  detail::RasterCanvas c(kPlotWidth, kPlotHeight);
  drawStudy(c, study, deltas, kPlotWidth, kPlotHeight);
  return c.png();
}

}  // namespace nrg
