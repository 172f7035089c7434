// The robustness study of Huang, Guibas & Mitra 2014, Sec. 5 (Fig. 14): synthetic patterns,
// modified, detected and scored.
#pragma once

#include "nrg/eval/detection_score.h"
#include "nrg/structure/detect_structure.h"
#include "nrg/synth/synthetic_pattern.h"

#include <functional>
#include <string>
#include <vector>

namespace nrg {

/// The modifications of one of the paper's tests (a)–(e) (Fig. 14): (a) 100% extra elements;
/// (b) 200%; (c) = (b) with scales in [0.5, 1]; (d) = (c) with 1% normal noise; (e) = (d) with
/// 50% of the elements cropped. Throws InvalidInputError for another letter.
[[nodiscard]] SyntheticPatternOptions syntheticTest(char test);

/// The study's default detection: DetectOptions with maxDistanceFactor = 4.
[[nodiscard]] DetectOptions syntheticStudyDetectOptions();

/// Options of runSyntheticStudy().
struct SyntheticStudyOptions {
  std::vector<int> genera = {0, 1, 2, 3};
  std::vector<SyntheticLattice> lattices = {SyntheticLattice::Tri, SyntheticLattice::Quad};
  std::string tests = "abcde";  ///< the paper's tests to run, by letter
  /// The displacement bounds δ (relative to the spacing s): 0 to 0.5 in 20 steps.
  std::vector<double> deltas = {0,     0.025, 0.05,  0.075, 0.1,   0.125, 0.15,  0.175, 0.2,   0.225, 0.25,
                                0.275, 0.3,   0.325, 0.35,  0.375, 0.4,   0.425, 0.45,  0.475, 0.5};
  int patterns = 20;    ///< random patterns per setting (the paper: 20)
  int refinement = 12;  ///< mesh cells per lattice edge of the surfaces
  unsigned seed = 1;    ///< the study's seed; each run's pattern seed derives from it
  /// The detection (its samples are set per run). Its d_max is 4 d_s, not the paper's 3: with
  /// 100–200% random extra elements, d_s (the mean distance to the nearest sample) falls to
  /// 0.42–0.5 s, and 3 d_s (1.26–1.5 s) misses the longest true curves, which run to 1.55 s over
  /// the elements' bumps. See syntheticStudyDetectOptions().
  DetectOptions detect = syntheticStudyDetectOptions();
  /// Detect each lattice with its own pattern (tri or quad) instead of `detect.pattern`: this
  /// measures the extraction apart from the choice between the patterns (Fig. 9).
  bool patternGiven = false;
  DetectionScoreOptions score;
  int jobs = 0;  ///< runs in parallel; 0 uses every core (each run then detects on one thread)
  /// Called after each run with the runs done and the total (from worker threads, serialized).
  std::function<void(int, int)> progress;
};

/// The smaller study of `nrg eval synthetic --quick`: the torus only, δ ∈ {0, 0.1, 0.2, 0.3}, one
/// pattern per setting.
[[nodiscard]] SyntheticStudyOptions quickSyntheticStudy();

/// One detection of the study.
struct SyntheticRunRecord {
  int genus = 0;
  SyntheticLattice lattice = SyntheticLattice::Quad;
  char test = 'a';
  double delta = 0;
  int pattern = 0;    ///< index among the setting's patterns
  unsigned seed = 0;  ///< of the synthetic pattern
  int vertices = 0, samples = 0;
  DetectionScore score;
  std::string detectedPattern;  ///< "tri", "quad", "mixed" or "none"
  double seconds = 0;           ///< synthesis and detection
  std::string error;            ///< non-empty when the run failed (its score is then all zero)
};

/// Every run of the study, in a fixed order (genus, lattice, test, δ, pattern).
struct SyntheticStudy {
  std::vector<SyntheticRunRecord> runs;
  double seconds = 0;  ///< wall time
};

/// Runs the study: for every genus, lattice, test, δ and pattern, makes the surface
/// (makeSyntheticPattern), detects with its samples (detectStructure) and scores it
/// (scoreDetection). Runs are independent and run in parallel; a failed run is recorded, not
/// thrown.
[[nodiscard]] SyntheticStudy runSyntheticStudy(const SyntheticStudyOptions& options);

/// The mean detection ratio of the runs of one lattice and test at each δ (over genera and
/// patterns; NaN where there are none), in the order of `deltas`.
[[nodiscard]] std::vector<double> meanRatios(const SyntheticStudy& study, SyntheticLattice lattice, char test,
                                             const std::vector<double>& deltas);

/// Every run as a CSV line, with a header.
[[nodiscard]] std::string syntheticStudyCsv(const SyntheticStudy& study);

/// The runs of a runs.csv written by syntheticStudyCsv(), in file order (pattern indices count
/// the runs of each setting). Throws InvalidInputError on a malformed line.
[[nodiscard]] std::vector<SyntheticRunRecord> parseSyntheticStudyCsv(const std::string& csv);

/// The study as an `nrg batch` manifest (JSON Lines): one `eval synthetic` job per genus,
/// lattice, test and δ, each running that setting's patterns with the seeds the whole study uses,
/// so that merging the jobs' runs.csv gives the study's runs. A job carries the d_max factor,
/// smoothing, pattern-given, the candidate limit and λ_v, λ_c when they differ from the
/// defaults, and no other detection option. Throws InvalidInputError for a seed or refinement
/// other than the defaults.
[[nodiscard]] std::string syntheticStudyManifest(const SyntheticStudyOptions& options);

/// Puts runs into the study's order (genus, tri before quad, test, δ, pattern), as
/// runSyntheticStudy() makes them with the default lattices.
void sortSyntheticRuns(std::vector<SyntheticRunRecord>& runs);

/// A plot in the style of Fig. 14: the mean ratio against δ, one curve per test, a tri and a quad
/// panel. As SVG text, and as PNG bytes (RGB, drawn by the same code).
[[nodiscard]] std::string syntheticStudySvg(const SyntheticStudy& study, const std::vector<double>& deltas);
[[nodiscard]] std::string syntheticStudyPng(const SyntheticStudy& study, const std::vector<double>& deltas);

}  // namespace nrg
