// `nrg batch` over MPI ranks: rank 0 keeps the queue (BatchLedger) and answers each rank's request
// for work with the next job, so ranks pull jobs as they free up. Every rank, rank 0 included,
// runs its jobs as child processes (BatchExecutor). Messages carry a job index (rank 0 → worker)
// or a finished job's record as JSON (worker → rank 0); every rank reads the same manifest.
#include "nrg/batch/batch_detail.h"
#include "nrg/batch/batch_run.h"
#include "nrg/core/atomic_file.h"
#include "nrg/core/errors.h"

#include <cstdio>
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
  // A world of more than one process (mpirun, or srun with PMI-2); a singleton runs locally.
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE"}) {
    const char* n = std::getenv(v);
    if (n != nullptr && std::atoi(n) > 1) return true;
  }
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

namespace {

std::string resultMessage(std::size_t index, const BatchJobRecord& r) {
  nlohmann::json j = detail::batchRecordToJson(r);
  j["index"] = index;
  return j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

/// A worker rank: one request per free slot; each job ends with its result, which asks for the
/// next. On a stop request it kills its jobs, reports them interrupted and waits for rank 0 to
/// end the run (or ends it after a grace period).
void runWorker(const BatchManifest& manifest, const BatchOptions& options, int threads, int rank) {
  detail::BatchExecutor exec(manifest, options, threads, rank);
  for (int s = 0; s < options.jobs; ++s) sendText(0, kReady, "");
  int stopped = 0;
  while (stopped < options.jobs) {
    if (stopRequested(options)) {
      for (auto& [i, r] : exec.killAll()) sendText(0, kResult, resultMessage(i, r));
      std::this_thread::sleep_for(std::chrono::seconds(5));  // rank 0 writes the summary and aborts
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
      sendText(0, kResult, resultMessage(i, r));
    }
    if (!busy) idle();
  }
}

/// Rank 0: the queue, its own jobs, and every other rank's requests, until all jobs are recorded
/// and every rank has been told to stop.
BatchSummary runRoot(detail::BatchLedger& ledger, detail::BatchExecutor& exec, const BatchOptions& options, int size,
                     std::chrono::steady_clock::time_point t0) {
  auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
  std::vector<int> stopsSent(static_cast<std::size_t>(size), 0);
  int remoteRunning = 0;
  auto workersDone = [&] {
    for (int w = 1; w < size; ++w)
      if (stopsSent[static_cast<std::size_t>(w)] < options.jobs) return false;
    return true;
  };
  auto recordResult = [&](const Message& m) {
    const nlohmann::json j = nlohmann::json::parse(m.text);
    ledger.record(j.at("index").get<std::size_t>(), detail::batchRecordFromJson(j));
    --remoteRunning;
  };
  ledger.report(0);
  while (true) {
    if (stopRequested(options)) {
      for (auto& [i, r] : exec.killAll()) ledger.record(i, std::move(r));
      // The other ranks kill their jobs too (mpirun passes the signal on) and report them.
      const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(2);
      while (std::chrono::steady_clock::now() < until && remoteRunning > 0) {
        if (auto m = receiveIfAny(MPI_ANY_SOURCE)) {
          if (m->tag == kResult) recordResult(*m);
        } else {
          idle();
        }
      }
      (void)ledger.finish(size, true, elapsed());
      MPI_Abort(MPI_COMM_WORLD, 1);
    }
    bool busy = false;
    while (auto m = receiveIfAny(MPI_ANY_SOURCE)) {
      busy = true;
      if (m->tag == kResult) recordResult(*m);
      const auto i = stopRequested(options) ? std::nullopt : ledger.next();
      if (i) {
        sendText(m->from, kJob, std::to_string(*i));
        ++remoteRunning;
      } else {
        sendText(m->from, kStop, "");
        ++stopsSent[static_cast<std::size_t>(m->from)];
      }
    }
    while (exec.running() < options.jobs && !stopRequested(options)) {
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
  return ledger.finish(size, false, elapsed());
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
    int ready = 0;  // rank 0 has created OUT and read the stamps
    MPI_Bcast(&ready, 1, MPI_INT, 0, MPI_COMM_WORLD);
    if (ready != 0) {
      try {
        runWorker(manifest, options, threads, rank);
      } catch (const std::exception& e) {
        // A worker that cannot go on ends the run: rank 0 would wait for it forever.
        std::fprintf(stderr, "nrg batch, rank %d: %s\n", rank, e.what());
        MPI_Abort(MPI_COMM_WORLD, 1);
      }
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
  BatchSummary s;
  try {
    s = runRoot(*book, *local, options, size, t0);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "nrg batch, rank 0: %s\n", e.what());
    try {
      (void)book->finish(size, true, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    } catch (const std::exception&) {
      // The stamps still hold every finished job.
    }
    MPI_Abort(MPI_COMM_WORLD, 1);
  }
  MPI_Finalize();
  return s;
}

#endif

}  // namespace nrg
