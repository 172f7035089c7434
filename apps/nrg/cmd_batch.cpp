// `nrg batch`: the jobs of a manifest, N at a time on this machine or over MPI ranks.
#include "commands.h"

#include "nrg/batch/batch_run.h"
#include "nrg/core/errors.h"

#include <csignal>
#include <cstdio>
#include <iostream>
#include <memory>

namespace nrg::cli {

namespace {

struct BatchSettings {
  std::string manifest;
  BatchOptions options;
  bool json = false;
};

std::atomic<bool> gStop{false};

extern "C" void onStopSignal(int /*signal*/) {
  gStop.store(true);
}

int runBatchCommand(BatchSettings& s, const GlobalOptions& global) {
  const Console console(global);
  const bool mpi = batchLaunchedByMpi();
  if (mpi && !batchHasMpi())
    throw InvalidInputError(
        "this nrg was built without MPI: run nrg batch without mpirun, or rebuild with "
        "libopenmpi-dev installed (-DNRG_WITH_MPI=ON)");
  const BatchManifest manifest = readBatchManifest(s.manifest);
  if (manifest.jobs.empty()) throw InvalidInputError(s.manifest + ": the manifest has no jobs");
  static_assert(std::atomic<bool>::is_always_lock_free);
  std::signal(SIGINT, onStopSignal);
  std::signal(SIGTERM, onStopSignal);
  s.options.stop = &gStop;
  s.options.progress = [&console](const BatchProgress& p) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "batch: %d/%d done (%d failed, %d resumed), %d running", p.done, p.total, p.failed,
                  p.resumed, p.running);
    console.progress(buf);
  };
  const BatchSummary summary = mpi ? runBatchMpi(manifest, s.options) : runBatch(manifest, s.options);
  console.endProgress();
  if (summary.processes == 0) return kOk;  // an MPI worker: rank 0 reports
  const int failed = summary.count("failed");
  int resumed = 0;
  for (const auto& r : summary.jobs) resumed += r.resumed ? 1 : 0;
  if (s.json) {
    std::cout << batchSummaryToJson(summary, manifest, s.options)
                     .dump(2, ' ', false, nlohmann::json::error_handler_t::replace)
              << '\n';
  } else {
    char buf[512];
    std::snprintf(buf, sizeof buf, "batch:     %zu jobs on %d process%s x %d: %d ok (%d resumed), %d failed%s\n",
                  summary.jobs.size(), summary.processes, summary.processes == 1 ? "" : "es", summary.slots,
                  summary.count("ok"), resumed, failed, summary.interrupted ? ", interrupted" : "");
    std::cout << buf;
    for (const auto& r : summary.jobs)
      if (r.status == "failed") std::cout << "failed:    " << r.id << " (" << r.command << "): " << r.error << '\n';
    std::snprintf(buf, sizeof buf, "time:      %.2f s\nsummary:   %s/summary.json\n", summary.seconds,
                  s.options.outDir.c_str());
    std::cout << buf;
  }
  return failed == 0 && !summary.interrupted ? kOk : kInternal;
}

}  // namespace

void registerBatch(CLI::App& app, const GlobalOptions& global, Command* selected) {
  auto s = std::make_shared<BatchSettings>();
  CLI::App* sub = app.add_subcommand(
      "batch",
      "Run the jobs of a JSON Lines manifest, N at a time here or over MPI ranks (mpirun -np P nrg batch ...)");
  sub->add_option(
         "MANIFEST", s->manifest,
         "One job per line: {\"id\", \"command\", \"mesh\"|\"source\",\"target\"|\"dataset\", \"options\": {...}}")
      ->required();
  sub->add_option("--out", s->options.outDir, "Job ID writes into DIR/ID; DIR/summary.json lists every job")
      ->required();
  sub->add_option("--jobs", s->options.jobs, "Jobs at a time (per MPI rank under mpirun; default 1)")
      ->check(positiveNumber());
  sub->add_option("--threads-per-job", s->options.threadsPerJob,
                  "Threads of each job (default: this machine's cores over the jobs running on it)")
      ->check(nonNegativeNumber());
  sub->add_flag("--retry-failed", s->options.retryFailed,
                "Rerun jobs whose failure an earlier run recorded (default: keep the record)");
  sub->add_flag("--json", s->json, "Print the summary as JSON instead of text");
  sub->callback([s, &global, selected] { *selected = [s, &global] { return runBatchCommand(*s, global); }; });
}

}  // namespace nrg::cli
