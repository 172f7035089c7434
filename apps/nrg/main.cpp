// nrg: near-regular structure discovery on triangle meshes (Huang, Guibas & Mitra, TOG 2014).
#include "cli_common.h"
#include "commands.h"

#include "nrg/core/thread_limit.h"

#include <iostream>

int main(int argc, char** argv) {
  using namespace nrg::cli;
  CLI::App app{"nrg: near-regular structure discovery on triangle meshes", "nrg"};
  app.set_version_flag("--version", std::string("nrg ") + NRG_VERSION);
  app.require_subcommand(1);
  app.fallthrough();
  GlobalOptions global;
  app.add_flag("-q,--quiet", global.quiet, "Print only results and errors");
  app.add_flag("-v,--verbose", global.verbose, "Print extra diagnostics on stderr");
  int threads = 0;
  app.add_option("--threads", threads, "Threads of the parallel stages (default: every core)")
      ->check(nonNegativeNumber());

  Command selected;
  registerInfo(app, global, &selected);
  registerGeodesic(app, global, &selected);
  registerSamples(app, global, &selected);
  registerCandidates(app, global, &selected);
  registerDetect(app, global, &selected);
  registerTexels(app, global, &selected);
  registerCorrespond(app, global, &selected);
  registerEdit(app, global, &selected);
  registerSynth(app, global, &selected);
  registerEval(app, global, &selected);
  registerView(app, global, &selected);
  registerBatch(app, global, &selected);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? kOk : kBadInput;
  }
  if (threads > 0) nrg::limitThreads(threads);
  return runCommand(selected);
}
