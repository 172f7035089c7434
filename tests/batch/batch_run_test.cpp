// nrg batch end to end: a dozen small jobs (two of which must fail) run locally and under
// mpirun; the summaries agree, every job's outputs equal what the single command writes (byte for
// byte, wall-clock times aside), and a killed batch, run again, finishes only what was missing.
#include "nrg/batch/batch_run.h"

#include "nrg/core/atomic_file.h"
#include "nrg/mesh/mesh_io.h"
#include "nrg/mesh/procedural_shapes.h"
#include "nrg/synth/synthetic_output.h"
#include "nrg/view/structure_view.h"
#include "test_support.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <regex>
#include <set>
#include <thread>
#include <tuple>

namespace nrg {
namespace {

namespace fs = std::filesystem;

int shell(const std::string& cmd) {
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string nrgCommand(const std::string& args, const std::string& log) {
  return std::string(NRG_CLI) + " " + args + " >" + log + ".out 2>" + log + ".err";
}

/// A file's bytes with wall-clock times zeroed: values of "seconds" and "*_seconds" keys and the
/// entries of "timings" objects, the only parts of an output that differ between two runs.
std::string withoutTimes(const std::string& text) {
  static const std::regex seconds(R"re(("[a-z_]*seconds"\s*:\s*)-?[0-9][0-9.eE+-]*)re");
  static const std::regex timings(R"re(("timings"\s*:\s*)\{[^{}]*\})re");
  return std::regex_replace(std::regex_replace(text, seconds, "$1 0"), timings, "$1{}");
}

/// Every file under a and b is the same, times aside; returns the differing relative paths.
std::vector<std::string> differingFiles(const fs::path& a, const fs::path& b) {
  std::vector<std::string> diff;
  std::set<std::string> names;
  for (const fs::path& root : {a, b})
    for (const auto& e : fs::recursive_directory_iterator(root))
      if (e.is_regular_file()) names.insert(fs::relative(e.path(), root).string());
  for (const auto& n : names) {
    if (!fs::exists(a / n) || !fs::exists(b / n) ||
        withoutTimes(readFileBytes((a / n).string())) != withoutTimes(readFileBytes((b / n).string())))
      diff.push_back(n);
  }
  return diff;
}

/// The inputs and manifest of the dozen-job batch.
struct Dozen {
  test::TempDir dir;
  std::string manifest = dir.file("jobs.jsonl");
  Dozen() {
    for (const auto& [name, genus, lattice] :
         {std::tuple{"syn0", 0, SyntheticLattice::Tri}, std::tuple{"syn1", 1, SyntheticLattice::Quad}}) {
      SyntheticPatternOptions o;
      o.genus = genus;
      o.lattice = lattice;
      o.refinement = 6;
      writeSyntheticPattern(dir.file(name), makeSyntheticPattern(o), o);
    }
    writeMesh(dir.file("torus.off"), makeTorus(48, 16));
    writeMesh(dir.file("sphere.obj"), makeIcosphere(3));
    Positions W = makeIcosphere(3).V();
    for (int v = 0; v < W.rows(); ++v) W.row(v) = Eigen::RowVector3d(-2 * W(v, 1), 2 * W(v, 0), 2 * W(v, 2) + 5);
    Positions V = makeIcosphere(3).V();
    for (int v = 0; v < V.rows(); ++v) {
      const double r = 1 + 0.8 * std::exp(-(V.row(v) - Eigen::RowVector3d(1, 0, 0)).squaredNorm() / 0.15);
      V.row(v) *= r;
      W.row(v) = Eigen::RowVector3d(-2 * V(v, 1), 2 * V(v, 0), 2 * V(v, 2) + 5);
    }
    writeMesh(dir.file("blob_a.off"), Mesh(V, makeIcosphere(3).F()));
    writeMesh(dir.file("blob_b.off"), Mesh(W, makeIcosphere(3).F()));
    test::writeBytes(dir.file("garbage.obj"), "this is not a mesh\n");
    test::writeBytes(dir.file("torus_samples.txt"), "0\n3\n100\n");  // one small patch: no cover
    test::writeBytes(manifest, R"(# a dozen small jobs; the last two must fail
{"id": "synth-g0", "command": "synth", "options": {"genus": 0, "pattern": "tri", "refinement": 6}}
{"id": "synth-g1", "command": "synth", "options": {"genus": 1, "pattern": "quad", "refinement": 6, "extra": 1.0}}
{"id": "synth-g2", "command": "synth", "options": {"genus": 2, "pattern": "quad", "refinement": 6, "seed": 4}}
{"id": "synth-g3", "command": "synth", "options": {"genus": 3, "pattern": "tri", "refinement": 6, "delta": 0.2}}
{"id": "samples-blob", "command": "samples", "mesh": "blob_a.off"}
{"id": "samples-sphere", "command": "samples", "mesh": "sphere.obj", "options": {"hks": "probing"}}
{"id": "detect-quad", "command": "detect", "mesh": "syn1/mesh.obj", "options": {"samples": "syn1/samples.txt", "max-iterations": 1}}
{"id": "detect-tri", "command": "detect", "mesh": "syn0/mesh.obj", "options": {"samples": "syn0/samples.txt", "pattern": "tri"}}
{"id": "candidates", "command": "candidates", "mesh": "syn0/mesh.obj", "options": {"samples": "syn0/samples.txt", "pattern": "tri"}}
{"id": "correspond", "command": "correspond", "source": "blob_a.off", "target": "blob_b.off", "options": {"samples": 40, "iterations": 1}}
{"id": "garbage", "command": "detect", "mesh": "garbage.obj"}
{"id": "complete-plain", "command": "detect", "mesh": "torus.off", "options": {"mode": "complete", "samples": "torus_samples.txt"}}
)");
  }
};

nlohmann::json summaryOf(const std::string& out) {
  return nlohmann::json::parse(readFileBytes(out + "/summary.json"));
}

void expectTheDozen(const nlohmann::json& s) {
  ASSERT_EQ(s["jobs"].size(), 12U);
  EXPECT_EQ(s["counts"]["ok"], 10);
  EXPECT_EQ(s["counts"]["failed"], 2);
  for (const auto& j : s["jobs"]) {
    const std::string id = j["id"];
    if (id == "garbage") {
      EXPECT_EQ(j["status"], "failed");
      EXPECT_EQ(j["exit_code"], 2);  // bad input
      EXPECT_NE(j["error"].get<std::string>().find("not a valid mesh"), std::string::npos) << j["error"];
    } else if (id == "complete-plain") {
      EXPECT_EQ(j["status"], "failed");
      EXPECT_EQ(j["exit_code"], 1);
      EXPECT_NE(j["error"].get<std::string>().find("partial"), std::string::npos) << j["error"];
    } else {
      EXPECT_EQ(j["status"], "ok") << id << ": " << j["error"];
    }
  }
}

/// The summary's job entries without what differs between runs (times, rank, host).
nlohmann::json comparable(nlohmann::json s) {
  nlohmann::json jobs = s["jobs"];
  for (auto& j : jobs) {
    for (const char* k : {"seconds", "rank", "host", "timings", "resumed"}) j.erase(k);
  }
  return jobs;
}

/// `mpirun -np P nrg ARGS` as a shell command, its output into LOG.out and LOG.err.
std::string mpirun(int processes, const std::string& args, const std::string& log) {
  return std::string("OMPI_MCA_btl_vader_single_copy_mechanism=none ") + NRG_MPIRUN + " -np " +
         std::to_string(processes) + " --oversubscribe --bind-to none --allow-run-as-root " + NRG_CLI + " " + args +
         " >" + log + ".out 2>" + log + ".err";
}

bool haveMpi() {
  return !std::string(NRG_MPIRUN).empty() && batchHasMpi();
}

/// The dozen under `mpirun -np 2`: the same summary as the local run and the same files.
void runUnderMpi(const Dozen& d, const std::string& local, const nlohmann::json& s1) {
  const std::string mpi = d.dir.file("mpi");
  EXPECT_EQ(shell(mpirun(2, "batch " + d.manifest + " --out " + mpi, d.dir.file("m"))), 1);  // two jobs fail
  const nlohmann::json sm = summaryOf(mpi);
  EXPECT_EQ(sm["processes"], 2) << readFileBytes(d.dir.file("m.err"));
  expectTheDozen(sm);
  EXPECT_EQ(comparable(sm), comparable(s1));
  std::set<int> ranks;
  for (const auto& j : sm["jobs"]) ranks.insert(j["rank"].get<int>());
  EXPECT_EQ(ranks, (std::set<int>{0, 1}));  // both ranks ran jobs
  for (const auto& j : s1["jobs"]) {
    const std::string id = j["id"];
    if (j["status"] == "ok") {
      EXPECT_EQ(differingFiles(local + "/" + id, mpi + "/" + id), std::vector<std::string>{}) << id;
    }
  }
}

TEST(Batch, ADozenJobsLocallyAndUnderMpiAgree) {
  const Dozen d;
  const std::string local = d.dir.file("local");
  // Two jobs fail, so the batch exits 1; the others are unaffected.
  EXPECT_EQ(shell(nrgCommand("batch " + d.manifest + " --out " + local + " --jobs 2", d.dir.file("b1"))), 1)
      << readFileBytes(d.dir.file("b1.err"));
  const nlohmann::json s1 = summaryOf(local);
  expectTheDozen(s1);
  EXPECT_EQ(s1["processes"], 1);
  EXPECT_NE(readFileBytes(d.dir.file("b1.out")).find("failed:    garbage"), std::string::npos);
  for (const char* f : {"structure.json", "structure.ply", "curves.ply"})
    EXPECT_TRUE(fs::exists(local + "/detect-quad/" + f)) << f;
  EXPECT_EQ(fs::exists(local + "/detect-quad/view.html"), structureViewAvailable());  // NRG_BUILD_VIEWER
  EXPECT_TRUE(fs::exists(local + "/samples-blob/samples.txt"));
  EXPECT_TRUE(fs::exists(local + "/candidates/candidates.json"));
  EXPECT_TRUE(fs::exists(local + "/correspond/map.txt"));
  EXPECT_FALSE(fs::exists(local + "/garbage"));  // a failed job leaves no output folder
  EXPECT_TRUE(fs::exists(local + "/_batch/logs/garbage.err"));
  // Headline numbers come from the command's --json output.
  for (const auto& j : s1["jobs"])
    if (j["id"] == "detect-quad") {
      EXPECT_GT(j["headline"]["counts"]["patches"].get<int>(), 10);
      EXPECT_EQ(j["headline"]["pattern"], "quad");
      EXPECT_TRUE(j["timings"].contains("lp"));
    }

  // The single commands write the same files.
  const std::string single = d.dir.file("single");
  ASSERT_EQ(shell(nrgCommand("detect " + d.dir.file("syn0/mesh.obj") + " --samples " + d.dir.file("syn0/samples.txt") +
                                 " --pattern tri --out " + single + "/detect-tri",
                             d.dir.file("s1"))),
            0);
  ASSERT_EQ(shell(nrgCommand("synth --genus 3 --pattern tri --refinement 6 --delta 0.2 --out " + single + "/synth-g3",
                             d.dir.file("s2"))),
            0);
  for (const char* id : {"detect-tri", "synth-g3"})
    EXPECT_EQ(differingFiles(local + "/" + id, single + "/" + id), std::vector<std::string>{}) << id;

  // Run again: every job is resumed from its stamp (recorded failures included), none runs.
  EXPECT_EQ(shell(nrgCommand("batch " + d.manifest + " --out " + local + " --json", d.dir.file("b2"))), 1);
  const nlohmann::json s2 = summaryOf(local);
  EXPECT_EQ(s2["counts"]["resumed"], 12);
  EXPECT_EQ(comparable(s2), comparable(s1));
  if (haveMpi()) runUnderMpi(d, local, s1);
  // --retry-failed reruns only the two failures.
  EXPECT_EQ(shell(nrgCommand("batch " + d.manifest + " --out " + local + " --retry-failed", d.dir.file("b3"))), 1);
  EXPECT_EQ(summaryOf(local)["counts"]["resumed"], 10);
  // A changed input reruns the jobs that read it.
  writeMesh(d.dir.file("torus.off"), makeTorus(40, 16));
  writeMesh(d.dir.file("sphere.obj"), makeIcosphere(2));
  EXPECT_EQ(shell(nrgCommand("batch " + d.manifest + " --out " + local, d.dir.file("b4"))), 1);
  const nlohmann::json s4 = summaryOf(local);
  EXPECT_EQ(s4["counts"]["resumed"], 10);
  for (const auto& j : s4["jobs"])
    EXPECT_EQ(j["resumed"].get<bool>(), j["id"] != "samples-sphere" && j["id"] != "complete-plain") << j["id"];
  if (!haveMpi()) GTEST_SKIP() << "built without MPI: everything but the mpirun half ran";
}

TEST(Batch, UnderMpiEveryRankRunsSeveralJobsAtATime) {
  if (!haveMpi()) GTEST_SKIP() << "built without MPI";
  test::TempDir dir;
  std::string text;
  for (int k = 0; k < 7; ++k)
    text += R"({"id": "s)" + std::to_string(k) + R"(", "command": "synth", "options": {"genus": )" +
            std::to_string(k % 4) + R"(, "refinement": 4, "seed": )" + std::to_string(k + 1) + "}}\n";
  test::writeBytes(dir.file("m.jsonl"), text);
  // Two ranks with two slots each, and more ranks than jobs.
  ASSERT_EQ(shell(mpirun(2, "batch " + dir.file("m.jsonl") + " --out " + dir.file("a") + " --jobs 2", dir.file("a"))),
            0)
      << readFileBytes(dir.file("a.err"));
  ASSERT_EQ(shell(mpirun(3, "batch " + dir.file("m.jsonl") + " --out " + dir.file("b"), dir.file("b"))), 0)
      << readFileBytes(dir.file("b.err"));
  ASSERT_EQ(shell(nrgCommand("batch " + dir.file("m.jsonl") + " --out " + dir.file("c"), dir.file("c"))), 0);
  const nlohmann::json a = summaryOf(dir.file("a")), b = summaryOf(dir.file("b")), c = summaryOf(dir.file("c"));
  EXPECT_EQ(a["processes"], 2);
  EXPECT_EQ(a["jobs_per_process"], 2);
  EXPECT_EQ(b["processes"], 3);
  EXPECT_EQ(a["counts"]["ok"], 7);
  EXPECT_EQ(comparable(a), comparable(c));
  EXPECT_EQ(comparable(b), comparable(c));
  for (int k = 0; k < 7; ++k) {
    const std::string id = "s" + std::to_string(k);
    EXPECT_EQ(differingFiles(dir.file("a") + "/" + id, dir.file("c") + "/" + id), std::vector<std::string>{}) << id;
  }
}

/// Eight detect jobs of about half a second each on one small synthetic surface, for the tests
/// that stop a batch midway.
struct EightDetects {
  test::TempDir dir;
  std::string manifest = dir.file("m.jsonl");
  std::string out = dir.file("out");
  EightDetects() {
    SyntheticPatternOptions o;
    o.genus = 0;
    o.lattice = SyntheticLattice::Tri;
    o.refinement = 6;
    writeSyntheticPattern(dir.file("syn"), makeSyntheticPattern(o), o);
    std::string text;
    for (int k = 0; k < 8; ++k)
      text +=
          R"({"id": "d)" + std::to_string(k) +
          R"(", "command": "detect", "mesh": "syn/mesh.obj", "options": {"samples": "syn/samples.txt", "pattern": "tri", "dmax": )" +
          std::to_string(1.2 + 0.05 * k) + "}}\n";
    test::writeBytes(manifest, text);
  }
  /// Starts `nrg batch` on them, one job at a time, in the background.
  [[nodiscard]] pid_t start() const {
    const pid_t pid = ::fork();
    if (pid == 0) {
      ::freopen("/dev/null", "w", stdout);
      ::execl(NRG_CLI, NRG_CLI, "batch", manifest.c_str(), "--out", out.c_str(), "--jobs", "1",
              static_cast<char*>(nullptr));
      ::_exit(127);
    }
    return pid;
  }
};

TEST(Batch, AKilledBatchRunAgainFinishesOnlyWhatIsMissing) {
  const EightDetects batch;
  const test::TempDir& dir = batch.dir;
  const std::string& manifest = batch.manifest;
  const std::string& out = batch.out;
  const pid_t pid = batch.start();
  ASSERT_GE(pid, 0);
  auto stamps = [&] {
    std::error_code ec;
    int n = 0;
    for (const auto& e : fs::directory_iterator(out + "/_batch/done", ec))
      n += e.is_regular_file() && e.path().extension() == ".json" ? 1 : 0;  // not the temporary files
    return n;
  };
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::minutes(5);
  while (stamps() < 2 && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  ::kill(pid, SIGKILL);
  int status = 0;
  ::waitpid(pid, &status, 0);
  const int doneBefore = stamps();
  std::this_thread::sleep_for(std::chrono::milliseconds(500));  // the orphaned job gets SIGTERM and ends
  ASSERT_GE(doneBefore, 2);
  ASSERT_LT(doneBefore, 8) << "the batch finished before it could be killed";
  EXPECT_FALSE(fs::exists(out + "/summary.json"));

  EXPECT_EQ(shell(nrgCommand("batch " + manifest + " --out " + out, dir.file("again"))), 0)
      << readFileBytes(dir.file("again.err"));
  const nlohmann::json s = summaryOf(out);
  EXPECT_EQ(s["counts"]["ok"], 8);
  EXPECT_EQ(s["counts"]["resumed"], doneBefore);  // only the missing jobs ran
  for (int k = 0; k < 8; ++k) EXPECT_TRUE(fs::exists(out + "/d" + std::to_string(k) + "/structure.json")) << k;
}

TEST(Batch, AnInterruptedBatchStopsItsJobsAndSaysSo) {
  const EightDetects batch;
  const test::TempDir& dir = batch.dir;
  const std::string& manifest = batch.manifest;
  const std::string& out = batch.out;
  const pid_t pid = batch.start();
  ASSERT_GE(pid, 0);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::minutes(5);
  while (!fs::exists(out + "/_batch/done/d0.json") && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  ::kill(pid, SIGINT);
  int status = 0;
  ::waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 1);
  const nlohmann::json s = summaryOf(out);
  EXPECT_TRUE(s["interrupted"].get<bool>());
  const int ok = s["counts"]["ok"];
  EXPECT_GE(ok, 1);
  EXPECT_LT(ok, 8);
  EXPECT_EQ(s["counts"]["failed"], 0);  // the job it stopped is interrupted, not failed
  EXPECT_LE(s["counts"]["interrupted"].get<int>(), 1);
  EXPECT_EQ(ok + s["counts"]["interrupted"].get<int>() + s["counts"]["not run"].get<int>(), 8);
  // Nothing interrupted left a stamp: the next run does exactly the rest.
  EXPECT_EQ(shell(nrgCommand("batch " + manifest + " --out " + out, dir.file("again"))), 0);
  EXPECT_EQ(summaryOf(out)["counts"]["resumed"], ok);
}

TEST(Batch, TheSyntheticStudyAsABatchMergesIntoTheSameRuns) {
  test::TempDir dir;
  const std::string study = "eval synthetic --genus 0 --tests a --deltas 0.1 --patterns 1";
  ASSERT_EQ(shell(nrgCommand(study + " --manifest " + dir.file("m.jsonl"), dir.file("w"))), 0);
  const std::string m = readFileBytes(dir.file("m.jsonl"));
  EXPECT_EQ(std::count(m.begin(), m.end(), '\n'), 2);  // tri and quad
  EXPECT_EQ(shell(nrgCommand("batch " + dir.file("m.jsonl") + " --out " + dir.file("b") + " --jobs 2", dir.file("r"))),
            0)
      << readFileBytes(dir.file("r.err"));
  ASSERT_EQ(shell(nrgCommand("eval synthetic --merge " + dir.file("b") + " --out " + dir.file("merged") + " --json",
                             dir.file("mg"))),
            0)
      << readFileBytes(dir.file("mg.err"));
  ASSERT_EQ(shell(nrgCommand(study + " --out " + dir.file("direct"), dir.file("d"))), 0);
  // The same runs (the seconds column aside) and the same mean ratios.
  auto withoutSeconds = [](const std::string& csv) {
    return std::regex_replace(csv, std::regex(R"re(,[0-9.]+,("[^"]*")\n)re"), ",$1\n");
  };
  EXPECT_EQ(withoutSeconds(readFileBytes(dir.file("merged/runs.csv"))),
            withoutSeconds(readFileBytes(dir.file("direct/runs.csv"))));
  const auto merged = nlohmann::json::parse(readFileBytes(dir.file("merged/summary.json")));
  const auto direct = nlohmann::json::parse(readFileBytes(dir.file("direct/summary.json")));
  EXPECT_EQ(merged["mean_ratio"], direct["mean_ratio"]);
  EXPECT_EQ(merged["runs"], 2);
  EXPECT_TRUE(merged["missing_jobs"].empty());
  EXPECT_EQ(merged["dmax_factor"], direct["dmax_factor"]);
  EXPECT_EQ(merged["smoothing"], "auto");
  EXPECT_EQ(direct["smoothing"], "auto");
  EXPECT_NE(shell(nrgCommand("eval synthetic --merge " + dir.file("nowhere"), dir.file("x"))), 0);

  // The settings that runs.csv does not hold come from the jobs' own summaries: all of them, or
  // none when they disagree.
  std::vector<std::string> jobSummaries;
  for (const auto& e : std::filesystem::directory_iterator(dir.file("b")))
    if (std::filesystem::exists(e.path() / "runs.csv")) jobSummaries.push_back((e.path() / "summary.json").string());
  ASSERT_EQ(jobSummaries.size(), 2u);
  auto setJob = [](const std::string& path, double factor, bool given, const nlohmann::json& smoothing) {
    auto j = nlohmann::json::parse(readFileBytes(path));
    j["dmax_factor"] = factor;
    j["pattern_given"] = given;
    j["smoothing"] = smoothing;
    writeTextFileAtomically(path, j.dump());
  };
  setJob(jobSummaries[0], 3.0, true, 5);
  EXPECT_EQ(
      shell(nrgCommand("eval synthetic --merge " + dir.file("b") + " --out " + dir.file("mixed"), dir.file("mx"))), 2);
  EXPECT_NE(readFileBytes(dir.file("mx.err")).find("different settings"), std::string::npos)
      << readFileBytes(dir.file("mx.err"));
  EXPECT_FALSE(std::filesystem::exists(dir.file("mixed")));
  setJob(jobSummaries[1], 3.0, true, 4);
  EXPECT_EQ(
      shell(nrgCommand("eval synthetic --merge " + dir.file("b") + " --out " + dir.file("mixed"), dir.file("mx"))), 2);
  setJob(jobSummaries[1], 3.0, true, "16");  // neither "auto" nor a number: refused
  EXPECT_EQ(
      shell(nrgCommand("eval synthetic --merge " + dir.file("b") + " --out " + dir.file("mixed"), dir.file("mx"))), 2);
  EXPECT_NE(readFileBytes(dir.file("mx.err")).find("smoothing must be"), std::string::npos)
      << readFileBytes(dir.file("mx.err"));
  // So do the candidate limit and the LP weights; a summary without them ran with the defaults.
  auto setKey = [](const std::string& path, const char* key, const nlohmann::json& value) {
    auto j = nlohmann::json::parse(readFileBytes(path));
    if (value.is_null()) {
      j.erase(key);
    } else {
      j[key] = value;
    }
    writeTextFileAtomically(path, j.dump());
  };
  setJob(jobSummaries[1], 3.0, true, 5);
  setKey(jobSummaries[1], "lambda_v", 2.0);
  EXPECT_EQ(
      shell(nrgCommand("eval synthetic --merge " + dir.file("b") + " --out " + dir.file("mixed"), dir.file("mx"))), 2);
  EXPECT_NE(readFileBytes(dir.file("mx.err")).find("lambda_v 2"), std::string::npos)
      << readFileBytes(dir.file("mx.err"));
  setKey(jobSummaries[1], "lambda_v", nullptr);
  setKey(jobSummaries[1], "max_per_curve_side", "x");
  EXPECT_EQ(
      shell(nrgCommand("eval synthetic --merge " + dir.file("b") + " --out " + dir.file("mixed"), dir.file("mx"))), 2);
  EXPECT_NE(readFileBytes(dir.file("mx.err")).find("max_per_curve_side must be a whole number"), std::string::npos)
      << readFileBytes(dir.file("mx.err"));
  setKey(jobSummaries[1], "max_per_curve_side", nullptr);
  ASSERT_EQ(shell(nrgCommand("eval synthetic --merge " + dir.file("b") + " --out " + dir.file("m3"), dir.file("m3"))),
            0);
  const auto m3 = nlohmann::json::parse(readFileBytes(dir.file("m3/summary.json")));
  EXPECT_EQ(m3["dmax_factor"], 3.0);
  EXPECT_EQ(m3["pattern_given"], true);
  EXPECT_EQ(m3["smoothing"], 5);
  EXPECT_EQ(m3["max_per_curve_side"], 4);
  EXPECT_EQ(m3["lambda_v"], 1.0);
  EXPECT_EQ(m3["lambda_c"], 0.5);
}

TEST(Batch, TheCorrespondenceBenchmarkAsABatchMergesIntoTheSameScores) {
  test::TempDir dir;
  fs::create_directories(dir.file("blobs"));
  Positions V = makeIcosphere(3).V(), W = V;
  for (int v = 0; v < V.rows(); ++v) {
    V.row(v) *= 1 + 0.8 * std::exp(-(V.row(v) - Eigen::RowVector3d(1, 0, 0)).squaredNorm() / 0.15);
    W.row(v) = Eigen::RowVector3d(-2 * V(v, 1), 2 * V(v, 0), 2 * V(v, 2) + 5);
  }
  writeMesh(dir.file("blobs/a.off"), Mesh(V, makeIcosphere(3).F()));
  writeMesh(dir.file("blobs/b.off"), Mesh(W, makeIcosphere(3).F()));
  test::writeBytes(dir.file("blobs/pairs.txt"), "a b\nb a\n");
  const std::string bench = "eval correspondence " + dir.file("blobs") + " --samples 40 --eval-samples 100";
  ASSERT_EQ(shell(nrgCommand(bench + " --manifest " + dir.file("m.jsonl"), dir.file("w"))), 0);
  EXPECT_EQ(shell(nrgCommand("batch " + dir.file("m.jsonl") + " --out " + dir.file("b") + " --jobs 2", dir.file("r"))),
            0)
      << readFileBytes(dir.file("r.err"));
  ASSERT_EQ(shell(nrgCommand("eval correspondence " + dir.file("blobs") + " --merge " + dir.file("b") + " --out " +
                                 dir.file("merged"),
                             dir.file("mg"))),
            0)
      << readFileBytes(dir.file("mg.err"));
  ASSERT_EQ(shell(nrgCommand(bench + " --out " + dir.file("direct"), dir.file("d"))), 0);
  EXPECT_EQ(differingFiles(dir.file("merged/pairs"), dir.file("direct/pairs")), std::vector<std::string>{});
  // summary.csv: the same scores; only the seconds column (the pair's wall time) differs.
  auto withoutSeconds = [](const std::string& csv) {
    return std::regex_replace(csv, std::regex(R"re(,[0-9.]+,([^,\n]*)\n)re"), ",$1\n");
  };
  EXPECT_EQ(withoutSeconds(readFileBytes(dir.file("merged/summary.csv"))),
            withoutSeconds(readFileBytes(dir.file("direct/summary.csv"))));
  // scores.json records the settings, the merged one those of its jobs; a job run with other
  // settings stops the merge (exit 2, naming the setting).
  const auto merged = nlohmann::json::parse(readFileBytes(dir.file("merged/scores.json")));
  EXPECT_EQ(merged["settings"]["eval_samples"], 100);
  EXPECT_EQ(merged["settings"]["correspondence"]["samples"], 40);
  EXPECT_EQ(merged["settings"], nlohmann::json::parse(readFileBytes(dir.file("direct/scores.json")))["settings"]);
  const std::string job = dir.file("b/b-a/scores.json");
  auto scores = nlohmann::json::parse(readFileBytes(job));
  scores["settings"]["correspondence"]["samples"] = 41;
  test::writeBytes(job, scores.dump());
  const std::string merge = "eval correspondence " + dir.file("blobs") + " --merge " + dir.file("b") + " --out ";
  EXPECT_EQ(shell(nrgCommand(merge + dir.file("m2"), dir.file("m2"))), 2);
  EXPECT_NE(readFileBytes(dir.file("m2.err")).find("correspondence/samples (40 against 41)"), std::string::npos)
      << readFileBytes(dir.file("m2.err"));
  // A job without settings among jobs with them cannot be checked: exit 2. With none recorded
  // (every job of an older nrg) the merge goes on, unchecked, and says so.
  scores.erase("settings");
  test::writeBytes(job, scores.dump());
  EXPECT_EQ(shell(nrgCommand(merge + dir.file("m3"), dir.file("m3"))), 2);
  EXPECT_NE(readFileBytes(dir.file("m3.err")).find("the pair b a recorded no settings"), std::string::npos)
      << readFileBytes(dir.file("m3.err"));
  const std::string first = dir.file("b/a-b/scores.json");
  auto firstScores = nlohmann::json::parse(readFileBytes(first));
  firstScores["settings"] = nullptr;
  test::writeBytes(first, firstScores.dump());
  EXPECT_EQ(shell(nrgCommand(merge + dir.file("m4"), dir.file("m4"))), 0) << readFileBytes(dir.file("m4.err"));
  EXPECT_NE(readFileBytes(dir.file("m4.err")).find("no job recorded its settings"), std::string::npos)
      << readFileBytes(dir.file("m4.err"));
  EXPECT_TRUE(nlohmann::json::parse(readFileBytes(dir.file("m4/scores.json")))["settings"].is_null());
  // A job's scores.json that is not JSON, or has no pairs, is bad input (exit 2), and no merged
  // files are written.
  for (const char* bad : {"{not json", "{\"settings\": null}"}) {
    test::writeBytes(job, bad);
    EXPECT_EQ(shell(nrgCommand(merge + dir.file("m5"), dir.file("m5"))), 2) << bad;
    EXPECT_NE(readFileBytes(dir.file("m5.err")).find("b-a/scores.json: not the scores.json"), std::string::npos)
        << readFileBytes(dir.file("m5.err"));
    EXPECT_FALSE(fs::exists(dir.file("m5/scores.json")));
  }
}

TEST(Batch, BadManifestsAndOptionsExitWithTwo) {
  test::TempDir dir;
  test::writeBytes(dir.file("bad.jsonl"), "{\"id\": \"a\", \"command\": \"nope\"}\n");
  EXPECT_EQ(shell(nrgCommand("batch " + dir.file("bad.jsonl") + " --out " + dir.file("o"), dir.file("r1"))), 2);
  EXPECT_NE(readFileBytes(dir.file("r1.err")).find("bad.jsonl:1: unknown command"), std::string::npos);
  EXPECT_EQ(shell(nrgCommand("batch " + dir.file("missing.jsonl") + " --out " + dir.file("o"), dir.file("r2"))), 2);
  test::writeBytes(dir.file("empty.jsonl"), "# nothing\n");
  EXPECT_EQ(shell(nrgCommand("batch " + dir.file("empty.jsonl") + " --out " + dir.file("o"), dir.file("r3"))), 2);
  test::writeBytes(dir.file("ok.jsonl"), "{\"id\": \"a\", \"command\": \"synth\"}\n");
  EXPECT_EQ(
      shell(nrgCommand("batch " + dir.file("ok.jsonl") + " --out " + dir.file("o") + " --jobs 0", dir.file("r4"))), 2);
  test::writeBytes(dir.file("file"), "x");
  EXPECT_EQ(shell(nrgCommand("batch " + dir.file("ok.jsonl") + " --out " + dir.file("file"), dir.file("r5"))), 2);
}

}  // namespace
}  // namespace nrg
