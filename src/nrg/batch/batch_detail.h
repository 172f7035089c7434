// Internal pieces shared by the local and the MPI batch runners (batch_run.cpp, batch_mpi.cpp).
#pragma once

#include "nrg/batch/batch_run.h"

#include <sys/types.h>

#include <chrono>
#include <cstddef>
#include <deque>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace nrg::detail {

/// A record as JSON (the summary's job entries, the stamps, and the MPI result messages).
[[nodiscard]] nlohmann::json batchRecordToJson(const BatchJobRecord& r);
/// The inverse of batchRecordToJson(). Throws InvalidInputError on a malformed object.
[[nodiscard]] BatchJobRecord batchRecordFromJson(const nlohmann::json& j);

/// This machine's host name.
[[nodiscard]] std::string hostName();

/// Threads per job: options.threadsPerJob, or the cores divided by the jobs this machine runs.
[[nodiscard]] int batchThreadsPerJob(const BatchOptions& options, int processesOnThisMachine);

/// Runs jobs of a manifest as child nrg processes (one per job, stdout/stderr to the job's logs).
/// Children get SIGTERM when this process dies.
class BatchExecutor {
 public:
  BatchExecutor(const BatchManifest& manifest, const BatchOptions& options, int threads, int rank);
  ~BatchExecutor();
  BatchExecutor(const BatchExecutor&) = delete;
  BatchExecutor& operator=(const BatchExecutor&) = delete;

  /// Starts job `index` (clearing its old output folder first).
  void start(std::size_t index);
  /// The jobs that have ended since the last call, as (index, record), without blocking.
  [[nodiscard]] std::vector<std::pair<std::size_t, BatchJobRecord>> poll();
  /// Jobs running now.
  [[nodiscard]] int running() const { return static_cast<int>(children_.size()); }
  /// Kills every running job and returns them, recorded as interrupted.
  std::vector<std::pair<std::size_t, BatchJobRecord>> killAll();

 private:
  struct Child {
    std::size_t index;
    std::chrono::steady_clock::time_point started;
  };
  BatchJobRecord finish(std::size_t index, int waitStatus, double seconds);

  const BatchManifest& manifest_;
  const BatchOptions& options_;
  int threads_, rank_;
  std::string host_, executable_;
  std::map<pid_t, Child> children_;
};

/// Rank 0's book of a batch: the resume check at the start, the queue, the records and stamps,
/// and the summary at the end.
class BatchLedger {
 public:
  BatchLedger(const BatchManifest& manifest, const BatchOptions& options);
  /// The next job to run, if any.
  [[nodiscard]] std::optional<std::size_t> next();
  /// Records a finished job (writes its stamp unless it was interrupted or killed by a signal).
  void record(std::size_t index, BatchJobRecord r);
  /// Counts jobs handed out by next() and not yet recorded.
  [[nodiscard]] int outstanding() const { return outstanding_; }
  [[nodiscard]] bool queueEmpty() const { return queue_.empty(); }
  /// Reports progress; `running` jobs anywhere.
  void report(int running) const;
  /// The summary; also written to OUT/summary.json.
  BatchSummary finish(int processes, bool interrupted, double seconds);

 private:
  const BatchManifest& manifest_;
  const BatchOptions& options_;
  std::vector<BatchJobRecord> records_;
  std::vector<bool> done_;
  std::deque<std::size_t> queue_;
  int outstanding_ = 0;
};

}  // namespace nrg::detail
