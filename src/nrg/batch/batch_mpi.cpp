// `nrg batch` over MPI ranks: rank 0 keeps the queue (BatchLedger) and answers each rank's request
// for work with the next job, so ranks pull jobs as they free up. Every rank, rank 0 included,
// runs its jobs as child processes (BatchExecutor). Messages carry a job index (rank 0 → worker)
// or a finished job's record as JSON (worker → rank 0); every rank reads the same manifest.
#include "nrg/batch/batch_detail.h"
#include "nrg/batch/batch_run.h"
#include "nrg/core/atomic_file.h"
#include "nrg/core/errors.h"

#include <cstdlib>
#include <optional>
#include <thread>

#ifdef NRG_WITH_MPI
#include <mpi.h>
#endif

namespace nrg {

bool batchHasMpi() {
#ifdef NRG_WITH_MPI
  return true;
#else
  return false;
#endif
}

bool batchLaunchedByMpi() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK"})
    if (std::getenv(v) != nullptr) return true;
  return false;
}

#ifndef NRG_WITH_MPI

BatchSummary runBatchMpi(const BatchManifest&, const BatchOptions&) {
  throw SolverError("this nrg was built without MPI (configure with -DNRG_WITH_MPI=ON and libopenmpi-dev)");
}

#else

namespace {

enum Tag : int { kReady = 1, kResult = 2, kJob = 3, kStop = 4 };

void sendText(int to, int tag, const std::string& text) {
  MPI_Send(text.data(), static_cast<int>(text.size()), MPI_CHAR, to, tag, MPI_COMM_WORLD);
}

/// A waiting message, received, or nullopt when there is none.
struct Message {
  int from = 0, tag = 0;
  std::string text;
};
std::optional<Message> receiveIfAny(int from) {
  int flag = 0;
  MPI_Status st;
  MPI_Iprobe(from, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &st);
  if (flag == 0) return std::nullopt;
  int n = 0;
  MPI_Get_count(&st, MPI_CHAR, &n);
  Message m;
  m.from = st.MPI_SOURCE;
  m.tag = st.MPI_TAG;
  m.text.resize(static_cast<std::size_t>(n));
  MPI_Recv(m.text.data(), n, MPI_CHAR, st.MPI_SOURCE, st.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  return m;
}

/// Processes of this job on this machine.
int localProcesses() {
  MPI_Comm local;
  MPI_Comm_split_type(MPI_COMM_WORLD, MPI_COMM_TYPE_SHARED, 0, MPI_INFO_NULL, &local);
  int n = 1;
  MPI_Comm_size(local, &n);
  MPI_Comm_free(&local);
  return n;
}

bool stopRequested(const BatchOptions& o) {
  return o.stop != nullptr && o.stop->load();
}

void idle() {
  std::this_thread::sleep_for(std::chrono::milliseconds(2));
}

}  // namespace

BatchSummary runBatchMpi(const BatchManifest& manifest, const BatchOptions& options) {
  if (options.jobs < 1) throw InvalidInputError("--jobs must be at least 1");
  int initialized = 0;
  MPI_Initialized(&initialized);
  if (initialized == 0) MPI_Init(nullptr, nullptr);
  int rank = 0, size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  const int threads = detail::batchThreadsPerJob(options, localProcesses());
  const auto t0 = std::chrono::steady_clock::now();

  if (rank != 0) {
    // A worker: one request per free slot; each job ends with its result, which asks for the next.
    int ready = 0;  // rank 0 has created OUT and read the stamps
    MPI_Bcast(&ready, 1, MPI_INT, 0, MPI_COMM_WORLD);
    if (ready == 0) {
      MPI_Finalize();
      BatchSummary none;
      none.processes = 0;
      return none;
    }
    detail::BatchExecutor exec(manifest, options, threads, rank);
    for (int s = 0; s < options.jobs; ++s) sendText(0, kReady, "");
    int stopped = 0;
    while (stopped < options.jobs) {
      if (stopRequested(options)) {
        exec.killAll();
        MPI_Abort(MPI_COMM_WORLD, 1);
      }
      bool busy = false;
      if (auto m = receiveIfAny(0)) {
        busy = true;
        if (m->tag == kJob) exec.start(std::stoul(m->text));
        if (m->tag == kStop) ++stopped;
      }
      for (auto& [i, r] : exec.poll()) {
        busy = true;
        nlohmann::json j = detail::batchRecordToJson(r);
        j["index"] = i;
        sendText(0, kResult, j.dump());
      }
      if (!busy) idle();
    }
    MPI_Finalize();
    BatchSummary none;
    none.processes = 0;
    return none;
  }

  std::optional<detail::BatchLedger> book;
  std::optional<detail::BatchExecutor> local;
  int ready = 1;
  try {
    createOutputFolder(options.outDir);
    book.emplace(manifest, options);
    local.emplace(manifest, options, threads, 0);
  } catch (...) {
    ready = 0;
    MPI_Bcast(&ready, 1, MPI_INT, 0, MPI_COMM_WORLD);
    MPI_Finalize();
    throw;
  }
  MPI_Bcast(&ready, 1, MPI_INT, 0, MPI_COMM_WORLD);
  detail::BatchLedger& ledger = *book;
  detail::BatchExecutor& exec = *local;
  std::vector<int> stopsSent(static_cast<std::size_t>(size), 0);
  int remoteRunning = 0;
  auto workersDone = [&] {
    for (int w = 1; w < size; ++w)
      if (stopsSent[static_cast<std::size_t>(w)] < options.jobs) return false;
    return true;
  };
  ledger.report(0);
  while (true) {
    if (stopRequested(options)) {
      for (auto& [i, r] : exec.killAll()) ledger.record(i, std::move(r));
      ledger.finish(size, true, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
      MPI_Abort(MPI_COMM_WORLD, 1);
    }
    bool busy = false;
    while (auto m = receiveIfAny(MPI_ANY_SOURCE)) {
      busy = true;
      if (m->tag == kResult) {
        const nlohmann::json j = nlohmann::json::parse(m->text);
        ledger.record(j.at("index").get<std::size_t>(), detail::batchRecordFromJson(j));
        --remoteRunning;
      }
      if (const auto i = ledger.next()) {
        sendText(m->from, kJob, std::to_string(*i));
        ++remoteRunning;
      } else {
        sendText(m->from, kStop, "");
        ++stopsSent[static_cast<std::size_t>(m->from)];
      }
    }
    while (exec.running() < options.jobs) {
      const auto i = ledger.next();
      if (!i) break;
      exec.start(*i);
      busy = true;
    }
    for (auto& [i, r] : exec.poll()) {
      ledger.record(i, std::move(r));
      busy = true;
    }
    if (busy) ledger.report(exec.running() + remoteRunning);
    if (exec.running() == 0 && ledger.queueEmpty() && ledger.outstanding() == 0 && workersDone()) break;
    if (!busy) idle();
  }
  BatchSummary s =
      ledger.finish(size, false, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  MPI_Finalize();
  return s;
}

#endif

}  // namespace nrg
