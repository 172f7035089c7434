#include "cli_common.h"

#include "nrg/core/errors.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <iostream>
#include <optional>
#include <sstream>

namespace nrg::cli {

namespace {
bool stderrIsTty() {
  return ::isatty(STDERR_FILENO) == 1;
}
}  // namespace

void Console::note(const std::string& message) const {
  if (!g_.quiet) std::cerr << message << '\n';
}

void Console::detail(const std::string& message) const {
  if (g_.verbose && !g_.quiet) std::cerr << message << '\n';
}

void Console::progress(const std::string& message) const {
  if (!g_.quiet && stderrIsTty()) std::cerr << "\r\033[K" << message << std::flush;
}

void Console::endProgress() const {
  if (!g_.quiet && stderrIsTty()) std::cerr << "\r\033[K" << std::flush;
}

namespace {

// The number in `text`, or nullopt unless all of it is one finite number.
std::optional<double> finiteNumber(const std::string& text) {
  char* end = nullptr;
  const double x = std::strtod(text.c_str(), &end);
  if (text.empty() || end != text.c_str() + text.size() || !std::isfinite(x)) return std::nullopt;
  return x;
}

// A check that `text` is one finite number x with ok(x); its message says the number must be `want`.
CLI::Validator finiteNumberCheck(std::function<bool(double)> ok, const std::string& want, const std::string& name) {
  return {[ok = std::move(ok), want](const std::string& text) {
            const auto x = finiteNumber(text);
            return x && ok(*x) ? std::string() : "must be " + want + ", not " + text;
          },
          name};
}

// Whether `text` is a whole number from 0 to 100000 in base 10: digits only (CLI11's own integer
// reading would take 010 as 8 and 0x10 as 16).
bool isCount(const std::string& text) {
  return !text.empty() && text.size() <= 6 &&
         std::all_of(text.begin(), text.end(), [](char c) { return c >= '0' && c <= '9'; }) &&
         std::stoi(text) <= 100000;
}

}  // namespace

const CLI::Validator& positiveNumber() {
  static const CLI::Validator v = finiteNumberCheck([](double x) { return x > 0; }, "a positive number", "POSITIVE");
  return v;
}

const CLI::Validator& nonNegativeNumber() {
  static const CLI::Validator v = finiteNumberCheck([](double x) { return x >= 0; }, "a number >= 0", "NONNEGATIVE");
  return v;
}

CLI::Validator numberIn(double lo, double hi, bool openLow) {
  std::ostringstream range;
  range << (openLow ? "(" : "[") << lo << ", " << hi << "]";
  return finiteNumberCheck([=](double x) { return (openLow ? x > lo : x >= lo) && x <= hi; },
                           "a number in " + range.str(), "in " + range.str());
}

void addCornerScaleOption(CLI::App* sub, double& cornerScale) {
  sub->add_option("--corner-scale", cornerScale,
                  "Measure corner angles along chords to each curve's point at this fraction of its length "
                  "(0, the default: the geodesics' tangents; e.g. 0.5 on rough or noisy surfaces)")
      ->check(numberIn(0, 1));
}

void addSmoothOption(CLI::App* sub, int& smoothing) {
  const CLI::Validator autoOrCount(
      [](std::string& v) -> std::string {
        if (v == "auto" || isCount(v)) return {};
        return "must be auto or a whole number of pairs from 0 to 100000, not " + v;
      },
      "");
  sub->add_option_function<std::string>(
         "--smooth", [&smoothing](const std::string& v) { smoothing = v == "auto" ? -1 : std::stoi(v); },
         "Taubin smoothing pairs applied to a copy of the geometry first, for noisy scans: auto (the default) "
         "smooths 16 pairs when the input's roughness exceeds 0.25 (clean meshes measure below 0.1, 1% noise "
         "0.5), and up to 128 when those leave more than 0.022; 0 never, N always N. Ids are kept; lengths and "
         "angles are the smoothed surface's")
      ->check(autoOrCount)
      ->type_name("auto|N");
}

void addSplitNonManifoldOption(CLI::App* sub, bool& split) {
  sub->add_flag("--split-non-manifold", split,
                "Give each extra fan at a non-manifold vertex its own copy instead of rejecting the mesh (paths "
                "then do not pass through the pinch; outputs name the file's vertex)");
}

MeshBuildOptions meshOptions(bool splitNonManifold) {
  MeshBuildOptions o;
  o.splitNonManifoldVertices = splitNonManifold;
  return o;
}

void addMaxPerCurveSideOption(CLI::App* sub, int& maxPerCurveSide) {
  const CLI::Validator count(
      [](std::string& v) -> std::string {
        return isCount(v) ? std::string() : "must be a whole number from 0 to 100000, not " + v;
      },
      "");
  sub->add_option_function<std::string>(
         "--max-per-curve-side", [&maxPerCurveSide](const std::string& v) { maxPerCurveSide = std::stoi(v); },
         "Keep a candidate only if it is among the K best on each side of each of its curves (default 4; "
         "0 keeps all; 2 is several times faster on dense samples at a small loss)")
      ->check(count)
      ->type_name("INT:NONNEGATIVE");
}

void addSingularCornerOptions(CLI::App* sub, bool& singularCorners, int& maxPerSingularCorner) {
  sub->add_flag_callback(
      "--no-singular-corners", [&singularCorners] { singularCorners = false; },
      "Rank every quad on its curve sides with all corners against 90 degrees, as the paper does. By default, on a "
      "closed surface that is not a torus, a quad that scores better with one corner at the angle of the singular "
      "points its lattice needs (120 degrees on a sphere, 72 at genus 2 or more) is ranked among those at the same "
      "corner instead, so that a cube's corners are not pruned away");
  const CLI::Validator positive(
      [](std::string& v) -> std::string {
        return isCount(v) && std::stoi(v) > 0 ? std::string() : "must be a whole number from 1 to 100000, not " + v;
      },
      "");
  sub->add_option_function<std::string>(
         "--max-per-singular-corner",
         [&maxPerSingularCorner](const std::string& v) { maxPerSingularCorner = std::stoi(v); },
         "Keep a singular candidate only if it is among the K best at its singular corner (default 8)")
      ->check(positive)
      ->type_name("INT:POSITIVE");
}

void addLambdaOptions(CLI::App* sub, double& lambdaV, double& lambdaC) {
  sub->add_option(
         "--lambda-v", lambdaV,
         "Weight lambda_v of the vertex regularity term (eq. 11, 14; default 1, the paper's): higher "
         "prefers a smaller but more regular partial structure, lower a larger, more approximate one, "
         "0 drops the term; where both patterns are detected it also prices each one's valence defects in the choice "
         "between them")
      ->check(nonNegativeNumber());
  sub->add_option("--lambda-c", lambdaC,
                  "Weight lambda_c of partial mode's curve term (eq. 13, 14; default 0.5, the paper's): how much "
                  "a curve with patches on one side only costs")
      ->check(nonNegativeNumber());
}

int runCommand(const Command& body) {
  try {
    return body();
  } catch (const InvalidInputError& e) {
    std::cerr << "error: " << e.what() << '\n';
    return kBadInput;
  } catch (const IoError& e) {
    std::cerr << "error: " << e.what() << '\n';
    return kBadInput;
  } catch (const Error& e) {
    std::cerr << "internal error: " << e.what() << '\n';
    return kInternal;
  } catch (const std::bad_alloc&) {
    std::cerr << "internal error: out of memory\n";
    return kInternal;
  } catch (const std::exception& e) {
    std::cerr << "internal error: " << e.what() << '\n';
    return kInternal;
  }
}

}  // namespace nrg::cli
