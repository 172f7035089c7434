// Running a batch manifest: every job as a child `nrg` process writing into OUT/ID, N at a time on
// this machine or spread over MPI ranks, resumable from per-job stamps, with a summary.
#pragma once

#include "nrg/batch/batch_manifest.h"

#include <nlohmann/json.hpp>

#include <atomic>
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

namespace nrg {

/// Progress of a batch, as rank 0 sees it.
struct BatchProgress {
  int total = 0;    ///< jobs in the manifest
  int done = 0;     ///< finished, failed or resumed
  int failed = 0;   ///< of those, failed
  int resumed = 0;  ///< of those, taken from an earlier run
  int running = 0;  ///< running on this process (local runs) or anywhere (MPI)
};

/// Options of runBatch().
struct BatchOptions {
  std::string outDir;      ///< OUT: job ID writes into OUT/ID; the batch keeps OUT/_batch and OUT/summary.json
  std::string executable;  ///< the nrg binary the jobs run (default: this process's own executable)
  int jobs = 1;            ///< jobs at a time per process (under MPI: per rank)
  /// Threads of each job's TBB pool; 0 divides this machine's cores by the jobs running on it.
  int threadsPerJob = 0;
  bool retryFailed = false;  ///< rerun jobs whose earlier failure is recorded (default: keep it)
  /// Set (e.g. by a signal handler) to stop: running jobs are killed and recorded as interrupted.
  const std::atomic<bool>* stop = nullptr;
  /// Called by rank 0 whenever a job starts or ends.
  std::function<void(const BatchProgress&)> progress;
};

/// What happened to one job.
struct BatchJobRecord {
  std::string id, command;
  /// "ok"; "failed" (nonzero exit or a signal; see exitCode, signal, error); "interrupted" (the
  /// batch was stopped while it ran); "not run" (the batch stopped before it).
  std::string status = "not run";
  bool resumed = false;  ///< taken from an earlier run's stamp (same inputs and options)
  int exitCode = -1;     ///< of the nrg process; -1 when it did not exit normally
  int signal = 0;        ///< the signal that ended it, or 0
  std::string error;     ///< the job's error message (its last line on stderr), when failed
  double seconds = 0;    ///< wall time of the job's process
  int rank = 0;          ///< MPI rank that ran it (0 in local runs)
  std::string host;      ///< machine that ran it
  std::string key;       ///< the resume key (batchJobKey)
  nlohmann::json headline = nlohmann::json::object();  ///< the scalar results the command printed with --json
  nlohmann::json timings = nlohmann::json::object();   ///< the command's "timings" object
};

/// The result of a batch, in manifest order.
struct BatchSummary {
  std::vector<BatchJobRecord> jobs;
  int processes = 1;   ///< MPI ranks (1 for a local run)
  int slots = 1;       ///< jobs at a time per process
  double seconds = 0;  ///< wall time
  bool interrupted = false;
  /// Jobs with each status.
  [[nodiscard]] int count(const std::string& status) const;
};

/// Runs the manifest on this machine, `options.jobs` at a time, and writes OUT/summary.json
/// (atomically). A job whose stamp in OUT/_batch/done matches its key (same nrg version, command,
/// options and input contents) and whose output folder exists is not run again; a recorded
/// failure is kept unless retryFailed. Each job runs as `nrg <command> ... --out OUT/ID --json`
/// into a scratch folder, renamed to OUT/ID when it succeeds; its stdout and stderr stay in
/// OUT/_batch/logs/ID.out and ID.err. A failing job does not stop the others. Throws IoError
/// when OUT cannot be created.
[[nodiscard]] BatchSummary runBatch(const BatchManifest& manifest, const BatchOptions& options);

/// True when this binary was built with MPI (the NRG_WITH_MPI CMake option).
[[nodiscard]] bool batchHasMpi();

/// True when this process is one of several started by mpirun (or srun): its environment gives
/// a world size above 1.
[[nodiscard]] bool batchLaunchedByMpi();

/// runBatch() over the ranks of MPI_COMM_WORLD: rank 0 keeps the queue and hands out jobs as
/// ranks ask (every rank, rank 0 included, runs `options.jobs` at a time), so a slow job stalls
/// no one. OUT must be on a file system every rank sees. Returns the summary on rank 0 (which
/// writes OUT/summary.json as a local run does) and an empty one, with processes = 0, on the
/// others. Throws SolverError when built without MPI.
[[nodiscard]] BatchSummary runBatchMpi(const BatchManifest& manifest, const BatchOptions& options);

/// The summary as written to OUT/summary.json.
[[nodiscard]] nlohmann::json batchSummaryToJson(const BatchSummary& summary, const BatchManifest& manifest,
                                                const BatchOptions& options);

}  // namespace nrg
