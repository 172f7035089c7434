// Shared pieces of the nrg command-line tool: global flags, console output, exit codes.
#pragma once

#include "nrg/mesh/validation.h"

#include <CLI/CLI.hpp>

#include <cstdio>
#include <functional>
#include <iostream>
#include <string>

namespace nrg::cli {

/// Exit codes: 0 success, 1 internal failure, 2 bad input (including bad command lines).
enum ExitCode : int { kOk = 0, kInternal = 1, kBadInput = 2 };

/// Accepts a finite number > 0, and says so when it rejects one (CLI11's PositiveNumber names
/// its range up to DBL_MAX in full, and lets "nan" through).
[[nodiscard]] const CLI::Validator& positiveNumber();

/// Accepts a finite number ≥ 0, and says so when it rejects one.
[[nodiscard]] const CLI::Validator& nonNegativeNumber();

/// Accepts a finite number in [lo, hi] (with `openLow`, in (lo, hi]), rejecting "nan".
[[nodiscard]] CLI::Validator numberIn(double lo, double hi, bool openLow = false);

/// Flags every subcommand shares.
struct GlobalOptions {
  bool quiet = false;    ///< only results and errors
  bool verbose = false;  ///< extra diagnostics on stderr
};

/// Messages to stderr, honouring --quiet and --verbose; progress only when stderr is a TTY.
class Console {
 public:
  explicit Console(const GlobalOptions& g) : g_(g) {}
  /// A note for the user (suppressed by --quiet).
  void note(const std::string& message) const;
  /// A detail shown only with --verbose.
  void detail(const std::string& message) const;
  /// A progress line, only on a TTY and not with --quiet; overwritten by the next one.
  void progress(const std::string& message) const;
  /// Clears a pending progress line.
  void endProgress() const;

 private:
  const GlobalOptions& g_;
};

/// Prints `label` and then " stage 1.23 s" per (stage, seconds) pair on one line of stdout.
template <class Timings>
void printTimings(const std::string& label, const Timings& timings) {
  std::cout << label;
  char buf[256];
  for (const auto& [stage, sec] : timings) {
    std::snprintf(buf, sizeof buf, " %s %.2f s", stage.c_str(), sec);
    std::cout << buf;
  }
  std::cout << '\n';
}

/// `--corner-scale F` of the commands that build candidate patches (CandidatePatchOptions::cornerScale).
void addCornerScaleOption(CLI::App* sub, double& cornerScale);
/// --smooth auto|N of detect and eval synthetic (DetectOptions::smoothing: -1 auto, 0 off, N pairs).
void addSmoothOption(CLI::App* sub, int& smoothing);
/// --split-non-manifold of the commands that read a mesh (MeshBuildOptions::splitNonManifoldVertices):
/// each extra fan of faces at a non-manifold vertex gets its own copy, which outputs report as the
/// file's vertex.
void addSplitNonManifoldOption(CLI::App* sub, bool& split);
/// The mesh build options of a command with --split-non-manifold.
[[nodiscard]] MeshBuildOptions meshOptions(bool splitNonManifold);

/// `--max-per-curve-side K` of the commands that build candidate patches
/// (CandidatePatchOptions::maxPerCurveSide).
void addMaxPerCurveSideOption(CLI::App* sub, int& maxPerCurveSide);
/// `--no-singular-corners` and `--max-per-singular-corner K` of the commands that build candidate
/// patches (CandidatePatchOptions::singularCorners, maxPerSingularCorner).
void addSingularCornerOptions(CLI::App* sub, bool& singularCorners, int& maxPerSingularCorner);
/// --lambda-v and --lambda-c: the weights of the vertex and curve terms (eq. 14), finite and >= 0.
void addLambdaOptions(CLI::App* sub, double& lambdaV, double& lambdaC);

/// A subcommand body: returns the exit code. It may throw nrg errors; run() maps them.
using Command = std::function<int()>;

/// Runs a subcommand body, mapping exceptions to messages on stderr and exit codes:
/// InvalidInputError / TopologyError / IoError → 2, anything else → 1.
int runCommand(const Command& body);

}  // namespace nrg::cli
