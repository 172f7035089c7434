#include "cli_common.h"

#include "nrg/core/errors.h"

#include <unistd.h>

#include <iostream>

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

void addCornerScaleOption(CLI::App* sub, double& cornerScale) {
  sub->add_option("--corner-scale", cornerScale,
                  "Measure corner angles along chords to each curve's point at this fraction of its length "
                  "(0, the default: the geodesics' tangents; e.g. 0.5 on rough or noisy surfaces)")
      ->check(CLI::Range(0.0, 1.0));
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
