// `nrg batch` on one machine: jobs as child processes, N at a time, resumable from stamps.
// The MPI runner (batch_mpi.cpp) shares the executor and the ledger.
#include "nrg/batch/batch_run.h"

#include "nrg/batch/batch_detail.h"
#include "nrg/core/atomic_file.h"
#include "nrg/core/errors.h"
#include "nrg/core/thread_limit.h"

#include <fcntl.h>
#include <sched.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>
#include <unordered_map>

namespace nrg {

namespace fs = std::filesystem;

int BatchSummary::count(const std::string& status) const {
  return static_cast<int>(std::count_if(jobs.begin(), jobs.end(), [&](const auto& r) { return r.status == status; }));
}

namespace detail {

namespace {

fs::path batchDir(const BatchOptions& o) {
  return fs::path(o.outDir) / "_batch";
}
fs::path stampPath(const BatchOptions& o, const std::string& id) {
  return batchDir(o) / "done" / (id + ".json");
}
fs::path logPath(const BatchOptions& o, const std::string& id, const char* ext) {
  return batchDir(o) / "logs" / (id + ext);
}
fs::path workPath(const BatchOptions& o, const std::string& id) {
  return batchDir(o) / "work" / id;
}

/// The scalar results of a command's --json output: top-level scalars and objects of scalars,
/// without parameters, timings and times ("seconds" keys), which differ between runs.
nlohmann::json headlineOf(const nlohmann::json& out) {
  nlohmann::json h = nlohmann::json::object();
  if (!out.is_object()) return h;
  auto isTime = [](const std::string& k) { return k == "seconds" || k.ends_with("_seconds"); };
  for (const auto& [k, v] : out.items()) {
    if (k == "parameters" || k == "timings" || isTime(k)) continue;
    if (v.is_primitive()) {
      h[k] = v;
    } else if (v.is_object()) {
      nlohmann::json sub = nlohmann::json::object();
      for (const auto& [k2, v2] : v.items())
        if (v2.is_primitive() && !isTime(k2)) sub[k2] = v2;
      if (!sub.empty()) h[k] = std::move(sub);
    }
  }
  return h;
}

std::string lastLine(const std::string& text) {
  std::istringstream in(text);
  std::string line, last;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const auto cr = line.rfind('\r');  // progress lines overwrite themselves
    if (cr != std::string::npos) line = line.substr(cr + 1);
    if (line.find_first_not_of(" \t") != std::string::npos && line.find("\033[K") == std::string::npos) last = line;
  }
  if (last.starts_with("error: ")) last.erase(0, 7);
  return last;
}

std::string readIfExists(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string selfExecutable() {
  std::error_code ec;
  const fs::path p = fs::read_symlink("/proc/self/exe", ec);
  if (ec) throw IoError("cannot find the nrg executable (/proc/self/exe): " + ec.message());
  return p.string();
}

}  // namespace

nlohmann::json batchRecordToJson(const BatchJobRecord& r) {
  return {{"id", r.id},
          {"command", r.command},
          {"status", r.status},
          {"resumed", r.resumed},
          {"exit_code", r.exitCode},
          {"signal", r.signal},
          {"error", r.error},
          {"seconds", r.seconds},
          {"rank", r.rank},
          {"host", r.host},
          {"key", r.key},
          {"headline", r.headline},
          {"timings", r.timings}};
}

BatchJobRecord batchRecordFromJson(const nlohmann::json& j) {
  try {
    BatchJobRecord r;
    r.id = j.at("id").get<std::string>();
    r.command = j.at("command").get<std::string>();
    r.status = j.at("status").get<std::string>();
    r.resumed = j.at("resumed").get<bool>();
    r.exitCode = j.at("exit_code").get<int>();
    r.signal = j.at("signal").get<int>();
    r.error = j.at("error").get<std::string>();
    r.seconds = j.at("seconds").get<double>();
    r.rank = j.at("rank").get<int>();
    r.host = j.at("host").get<std::string>();
    r.key = j.at("key").get<std::string>();
    r.headline = j.at("headline");
    r.timings = j.at("timings");
    return r;
  } catch (const nlohmann::json::exception& e) {
    throw InvalidInputError(std::string("malformed batch record: ") + e.what());
  }
}

std::string hostName() {
  char buf[256] = {};
  if (::gethostname(buf, sizeof buf - 1) != 0) return "unknown";
  return buf;
}

int batchThreadsPerJob(const BatchOptions& o, int processesOnThisMachine) {
  if (o.threadsPerJob > 0) return o.threadsPerJob;
  int cores = static_cast<int>(std::max(1U, std::thread::hardware_concurrency()));
  cpu_set_t set;
  if (::sched_getaffinity(0, sizeof set, &set) == 0) cores = std::max(1, CPU_COUNT(&set));  // cgroups, cpusets
  if (threadLimit() > 0) cores = std::min(cores, threadLimit());                            // the global --threads
  return std::max(1, cores / std::max(1, o.jobs * std::max(1, processesOnThisMachine)));
}

// ---------------------------------------------------------------------------------------------
// BatchExecutor

BatchExecutor::BatchExecutor(const BatchManifest& manifest, const BatchOptions& options, int threads, int rank)
    : manifest_(manifest),
      options_(options),
      threads_(threads),
      rank_(rank),
      host_(hostName()),
      executable_(options.executable.empty() ? selfExecutable() : options.executable) {
  if (::access(executable_.c_str(), X_OK) != 0) throw IoError("cannot run '" + executable_ + "'");
  ::signal(SIGCHLD, SIG_DFL);  // jobs must stay waitable, whatever this process inherited
  std::error_code ec;
  for (const char* sub : {"logs", "work", "done"}) fs::create_directories(batchDir(options_) / sub, ec);
  if (ec) throw IoError("cannot create '" + batchDir(options_).string() + "': " + ec.message());
}

BatchExecutor::~BatchExecutor() {
  killAll();
}

void BatchExecutor::start(std::size_t index) {
  const BatchJob& job = manifest_.jobs.at(index);
  const fs::path work = workPath(options_, job.id);
  std::error_code ec;
  fs::remove_all(fs::path(options_.outDir) / job.id, ec);
  fs::remove_all(work, ec);
  fs::create_directories(work, ec);
  const std::vector<std::string> args = batchJobArguments(job, work.string(), threads_);
  std::vector<std::string> all;
  all.push_back(executable_);
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  const std::string out = logPath(options_, job.id, ".out").string();
  const std::string err = logPath(options_, job.id, ".err").string();
  const pid_t parent = ::getpid();

  const pid_t pid = ::fork();
  if (pid < 0) throw IoError(std::string("cannot start a job process: ") + std::strerror(errno));
  if (pid == 0) {
    // The child: only async-signal-safe calls until execv.
    ::prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (::getppid() != parent) ::_exit(127);
    ::setpgid(0, 0);  // a terminal's Ctrl-C goes to the batch, which stops its jobs itself
    const int in = ::open("/dev/null", O_RDONLY);
    const int o = ::open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int e = ::open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (in < 0 || o < 0 || e < 0) ::_exit(126);
    ::dup2(in, STDIN_FILENO);
    ::dup2(o, STDOUT_FILENO);
    ::dup2(e, STDERR_FILENO);
    ::close_range(3, ~0U, 0);  // no MPI sockets or other descriptors in the job
    ::execv(argv[0], argv.data());
    static const char msg[] = "error: cannot execute nrg\n";
    [[maybe_unused]] const auto n = ::write(STDERR_FILENO, msg, sizeof msg - 1);
    ::_exit(127);
  }
  children_[pid] = {index, std::chrono::steady_clock::now()};
}

BatchJobRecord BatchExecutor::finish(std::size_t index, int status, double seconds) {
  const BatchJob& job = manifest_.jobs[index];
  BatchJobRecord r;
  r.id = job.id;
  r.command = job.command;
  r.seconds = seconds;
  r.rank = rank_;
  r.host = host_;
  if (WIFEXITED(status)) r.exitCode = WEXITSTATUS(status);
  if (WIFSIGNALED(status)) r.signal = WTERMSIG(status);
  const std::string out = readIfExists(logPath(options_, job.id, ".out"));
  const fs::path work = workPath(options_, job.id);
  const fs::path dest = fs::path(options_.outDir) / job.id;
  std::error_code ec;
  if (r.exitCode == 0) {
    try {
      const nlohmann::json j = nlohmann::json::parse(out);
      r.headline = headlineOf(j);
      if (j.is_object() && j.contains("timings") && j["timings"].is_object()) r.timings = j["timings"];
    } catch (const nlohmann::json::parse_error&) {
      // Commands without --json print text; the logs keep it.
    }
    fs::remove_all(dest, ec);
    fs::rename(work, dest, ec);
    if (ec) {
      r.status = "failed";
      r.error = "cannot move the output into '" + dest.string() + "': " + ec.message();
    } else {
      r.status = "ok";
    }
  } else {
    r.status = "failed";
    r.error = lastLine(readIfExists(logPath(options_, job.id, ".err")));
    // Messages quote paths, which need not be UTF-8: replace what JSON cannot hold.
    r.error =
        nlohmann::json::parse(nlohmann::json(r.error).dump(-1, ' ', false, nlohmann::json::error_handler_t::replace))
            .get<std::string>();
    if (r.exitCode == 126 || r.exitCode == 127)
      r.error =
          "the job could not start (exit " + std::to_string(r.exitCode) + ")" + (r.error.empty() ? "" : ": " + r.error);
    if (r.signal != 0)
      r.error = "killed by signal " + std::to_string(r.signal) + (r.error.empty() ? "" : ": " + r.error);
    if (r.error.empty()) r.error = "exit code " + std::to_string(r.exitCode);
    fs::remove_all(work, ec);
  }
  return r;
}

std::vector<std::pair<std::size_t, BatchJobRecord>> BatchExecutor::poll() {
  std::vector<std::pair<std::size_t, BatchJobRecord>> ended;
  for (auto it = children_.begin(); it != children_.end();) {
    int status = 0;
    const pid_t got = ::waitpid(it->first, &status, WNOHANG);
    if (got == it->first || (got < 0 && errno == ECHILD)) {
      const double sec = std::chrono::duration<double>(std::chrono::steady_clock::now() - it->second.started).count();
      if (got < 0) status = SIGKILL;  // lost (reaped elsewhere): report it as killed, never stamped
      ended.emplace_back(it->second.index, finish(it->second.index, status, sec));
      it = children_.erase(it);
    } else {
      ++it;
    }
  }
  return ended;
}

std::vector<std::pair<std::size_t, BatchJobRecord>> BatchExecutor::killAll() {
  std::vector<std::pair<std::size_t, BatchJobRecord>> ended = poll();  // those done already stay done
  for (const auto& [pid, child] : children_) ::kill(pid, SIGTERM);
  const auto grace = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  while (!children_.empty()) {
    for (auto& e : poll()) {
      if (e.second.status != "ok") e.second.status = "interrupted";
      ended.push_back(std::move(e));
    }
    if (children_.empty()) break;
    if (std::chrono::steady_clock::now() > grace) {
      for (const auto& [pid, child] : children_) ::kill(pid, SIGKILL);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return ended;
}

// ---------------------------------------------------------------------------------------------
// BatchLedger

BatchLedger::BatchLedger(const BatchManifest& manifest, const BatchOptions& options)
    : manifest_(manifest), options_(options), records_(manifest.jobs.size()), done_(manifest.jobs.size(), false) {
  std::unordered_map<std::string, std::uint64_t> hashes;
  auto fileHash = [&](const std::string& f) {
    auto it = hashes.find(f);
    if (it == hashes.end()) it = hashes.emplace(f, hashInputPath(f)).first;
    return it->second;
  };
  for (std::size_t i = 0; i < manifest.jobs.size(); ++i) {
    const BatchJob& job = manifest.jobs[i];
    BatchJobRecord& r = records_[i];
    r.id = job.id;
    r.command = job.command;
    try {
      r.key = batchJobKey(job, fileHash);
    } catch (const std::exception& e) {
      r.status = "failed";
      r.error = e.what();
      done_[i] = true;
      continue;
    }
    std::error_code ec;
    const fs::path stamp = stampPath(options, job.id);
    if (fs::exists(stamp, ec)) {
      try {
        BatchJobRecord old = batchRecordFromJson(nlohmann::json::parse(readFileBytes(stamp.string())));
        const bool outputs = fs::is_directory(fs::path(options.outDir) / job.id, ec);
        if (old.key == r.key && ((old.status == "ok" && outputs) || (old.status == "failed" && !options.retryFailed))) {
          old.resumed = true;
          r = std::move(old);
          done_[i] = true;
          continue;
        }
      } catch (const std::exception&) {
        // An unreadable stamp: run the job again.
      }
      fs::remove(stamp, ec);
    }
    queue_.push_back(i);
  }
}

std::optional<std::size_t> BatchLedger::next() {
  if (queue_.empty()) return std::nullopt;
  const std::size_t i = queue_.front();
  queue_.pop_front();
  ++outstanding_;
  return i;
}

void BatchLedger::record(std::size_t index, BatchJobRecord r) {
  r.key = records_[index].key;
  if (!done_[index]) --outstanding_;
  done_[index] = true;
  // A failure is final only when nrg itself reported it (exit 1 or 2); deaths by a signal and
  // jobs that could not start run again next time.
  if (r.status == "ok" || (r.status == "failed" && r.signal == 0 && (r.exitCode == 1 || r.exitCode == 2))) {
    try {
      writeTextFileAtomically(
          stampPath(options_, r.id).string(),
          batchRecordToJson(r).dump(1, ' ', false, nlohmann::json::error_handler_t::replace) + "\n");
    } catch (const std::exception&) {
      // Without a stamp the job runs again next time; the summary still has it.
    }
  }
  records_[index] = std::move(r);
}

void BatchLedger::report(int running) const {
  if (!options_.progress) return;
  BatchProgress p;
  p.total = static_cast<int>(records_.size());
  for (std::size_t i = 0; i < records_.size(); ++i) {
    if (!done_[i]) continue;
    ++p.done;
    if (records_[i].status == "failed") ++p.failed;
    if (records_[i].resumed) ++p.resumed;
  }
  p.running = running;
  options_.progress(p);
}

BatchSummary BatchLedger::finish(int processes, bool interrupted, double seconds) {
  BatchSummary s;
  s.jobs = records_;
  s.processes = processes;
  s.slots = options_.jobs;
  s.seconds = seconds;
  s.interrupted = interrupted;
  writeTextFileAtomically(
      (fs::path(options_.outDir) / "summary.json").string(),
      batchSummaryToJson(s, manifest_, options_).dump(1, ' ', false, nlohmann::json::error_handler_t::replace) + "\n");
  return s;
}

}  // namespace detail

nlohmann::json batchSummaryToJson(const BatchSummary& s, const BatchManifest& manifest, const BatchOptions& o) {
  nlohmann::json jobs = nlohmann::json::array();
  for (const auto& r : s.jobs) {
    nlohmann::json j = detail::batchRecordToJson(r);
    j.erase("key");
    jobs.push_back(std::move(j));
  }
  nlohmann::json counts = nlohmann::json::object();
  for (const char* st : {"ok", "failed", "interrupted", "not run"}) counts[st] = s.count(st);
  counts["resumed"] =
      static_cast<int>(std::count_if(s.jobs.begin(), s.jobs.end(), [](const auto& r) { return r.resumed; }));
  return {{"manifest", manifest.path},
          {"out", o.outDir},
          {"nrg_version", NRG_VERSION},
          {"processes", s.processes},
          {"jobs_per_process", s.slots},
          {"interrupted", s.interrupted},
          {"seconds", s.seconds},
          {"counts", counts},
          {"jobs", jobs}};
}

BatchSummary runBatch(const BatchManifest& manifest, const BatchOptions& options) {
  if (options.jobs < 1) throw InvalidInputError("--jobs must be at least 1");
  createOutputFolder(options.outDir);
  const auto t0 = std::chrono::steady_clock::now();
  detail::BatchLedger ledger(manifest, options);
  detail::BatchExecutor exec(manifest, options, detail::batchThreadsPerJob(options, 1), 0);
  bool interrupted = false;
  auto stopping = [&] { return options.stop != nullptr && options.stop->load(); };
  ledger.report(0);
  while (true) {
    if (stopping()) {
      for (auto& [i, r] : exec.killAll()) ledger.record(i, std::move(r));
      interrupted = true;
      break;
    }
    bool changed = false;
    while (exec.running() < options.jobs && !stopping()) {
      const auto i = ledger.next();
      if (!i) break;
      changed = true;
      try {
        exec.start(*i);
      } catch (const std::exception& e) {  // e.g. fork failing: this job fails, the others go on
        BatchJobRecord r;
        r.id = manifest.jobs[*i].id;
        r.command = manifest.jobs[*i].command;
        r.status = "failed";
        r.error = std::string("could not start the job: ") + e.what();
        ledger.record(*i, std::move(r));
      }
    }
    for (auto& [i, r] : exec.poll()) {
      if (stopping() && r.signal != 0) r.status = "interrupted";  // the signal reached the job too
      ledger.record(i, std::move(r));
      changed = true;
    }
    if (changed) ledger.report(exec.running());
    if (exec.running() == 0 && ledger.queueEmpty()) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return ledger.finish(1, interrupted, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
}

}  // namespace nrg
