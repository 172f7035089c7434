// Batch manifests: parsing and its errors, the command line of a job, and the resume keys.
#include "nrg/batch/batch_manifest.h"

#include "nrg/core/errors.h"
#include "test_support.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace nrg {
namespace {

std::string errorOf(const std::string& text) {
  try {
    (void)parseBatchManifest(text, "/data", "m.jsonl");
  } catch (const InvalidInputError& e) {
    return e.what();
  }
  return "";
}

TEST(BatchManifest, ParsesJobsResolvingPathsAgainstTheManifestFolder) {
  const BatchManifest m = parseBatchManifest(
      "# comment\n\n"
      R"({"id": "a", "command": "detect", "mesh": "meshes/x.obj", "options": {"samples": "s.txt", "pattern": "quad"}})"
      "\n"
      R"({"id": "b.2", "command": "correspond", "source": "/abs/s.off", "target": "t.off", "options": {"partial": true}})"
      "\n"
      R"({"id": "c", "command": "synth", "options": {"genus": 2, "delta": 0.25}})"
      "\n"
      R"({"id": "d", "command": "detect"})"
      "\n",
      "/data");
  ASSERT_EQ(m.jobs.size(), 4U);
  EXPECT_EQ(m.jobs[0].line, 3);
  EXPECT_EQ(m.jobs[0].inputs, std::vector<std::string>{"/data/meshes/x.obj"});
  EXPECT_EQ(m.jobs[0].options["samples"], "/data/s.txt");
  EXPECT_EQ(m.jobs[0].inputFiles, (std::vector<std::string>{"/data/meshes/x.obj", "/data/s.txt"}));
  EXPECT_EQ(m.jobs[1].inputs, (std::vector<std::string>{"/abs/s.off", "/data/t.off"}));
  EXPECT_TRUE(m.jobs[2].inputs.empty());
  EXPECT_TRUE(m.jobs[3].inputs.empty());  // detect without a mesh: the built-in demo
}

TEST(BatchManifest, RejectsMalformedLinesNamingTheLine) {
  EXPECT_NE(errorOf("{\"id\": \"a\", \"command\": \"synth\"}\nnot json\n").find("m.jsonl:2:"), std::string::npos);
  EXPECT_NE(errorOf("[1, 2]").find("not a JSON object"), std::string::npos);
  EXPECT_NE(errorOf(R"({"command": "synth"})").find("\"id\""), std::string::npos);
  EXPECT_NE(errorOf(R"({"id": "../x", "command": "synth"})").find("must match"), std::string::npos);
  EXPECT_NE(errorOf(R"({"id": "summary.json", "command": "synth"})").find("collide"), std::string::npos);
  EXPECT_NE(errorOf(R"({"id": "a", "command": "frobnicate"})").find("unknown command"), std::string::npos);
  EXPECT_NE(errorOf(R"({"id": "a", "command": "samples"})").find("needs \"mesh\""), std::string::npos);
  EXPECT_NE(errorOf(R"({"id": "a", "command": "synth", "mesh": "x.obj"})").find("unknown key"), std::string::npos);
  EXPECT_NE(errorOf(R"({"id": "a", "command": "synth", "options": {"out": "x"}})").find("set by the batch"),
            std::string::npos);
  EXPECT_NE(errorOf(R"({"id": "a", "command": "synth", "options": {"--genus": 1}})").find("flag name"),
            std::string::npos);
  EXPECT_NE(errorOf(R"({"id": "a", "command": "synth", "options": {"genus": {"x": 1}}})").find("must be a string"),
            std::string::npos);
  EXPECT_NE(errorOf(R"({"id": "a", "command": "detect", "options": {"samples": 3}})").find("must be a path"),
            std::string::npos);
  EXPECT_NE(errorOf("{\"id\": \"a\", \"command\": \"synth\"}\n{\"id\": \"a\", \"command\": \"synth\"}")
                .find("m.jsonl:2: duplicate id"),
            std::string::npos);
  EXPECT_NE(errorOf(R"({"id": "a", "command": "synth", "options": {"version": true}})").find("set by the batch"),
            std::string::npos);
  EXPECT_NE(errorOf(R"({"id": "a", "command": "detect", "options": {"export-lp": "x.mps"}})").find("outside"),
            std::string::npos);
  EXPECT_EQ(errorOf(R"({"id": "a", "command": "synth"})"), "");
}

TEST(BatchManifest, JobArgumentsAreTheSingleCommandLine) {
  const BatchManifest m = parseBatchManifest(
      R"({"id": "a", "command": "detect", "mesh": "x.obj", "options": {"pattern": "quad", "exact": true, "skip": false, "spacing": 0.5, "max-iterations": 2}})"
      "\n"
      R"({"id": "b", "command": "samples", "mesh": "x.obj"})"
      "\n"
      R"({"id": "c", "command": "eval synthetic", "options": {"deltas": [0, 0.1], "quick": true}})",
      "/d");
  // Options come in key order; a false flag is passed as --flag=false (CLI11 reads it as off).
  EXPECT_EQ(
      batchJobArguments(m.jobs[0], "/o/a", 1),
      (std::vector<std::string>{"--threads", "1", "detect", "/d/x.obj", "--exact", "--max-iterations", "2", "--pattern",
                                "quad", "--skip=false", "--spacing", "0.5", "--out", "/o/a", "--json"}));
  EXPECT_EQ(batchJobArguments(m.jobs[1], "/o/b"),
            (std::vector<std::string>{"samples", "/d/x.obj", "--out", "/o/b/samples.txt", "--json"}));
  EXPECT_EQ(batchJobArguments(m.jobs[2], "/o/c"), (std::vector<std::string>{"eval", "synthetic", "--deltas", "0", "0.1",
                                                                            "--quick", "--out", "/o/c", "--json"}));
}

TEST(BatchManifest, KeysChangeWithOptionsAndInputContents) {
  test::TempDir dir;
  test::writeBytes(dir.file("x.obj"), "v 0 0 0\n");
  const std::string line = R"({"id": "a", "command": "samples", "mesh": "x.obj", "options": {"spacing": 0.5}})";
  const BatchManifest m1 = parseBatchManifest(line, dir.path().string());
  const BatchManifest m2 = parseBatchManifest(
      R"({"id": "a", "command": "samples", "mesh": "x.obj", "options": {"spacing": 0.25}})", dir.path().string());
  const std::string k1 = batchJobKey(m1.jobs[0], hashInputPath);
  EXPECT_EQ(k1.size(), 16U);
  EXPECT_EQ(batchJobKey(parseBatchManifest(line, dir.path().string()).jobs[0], hashInputPath), k1);
  EXPECT_NE(batchJobKey(m2.jobs[0], hashInputPath), k1);
  test::writeBytes(dir.file("x.obj"), "v 0 0 1\n");
  EXPECT_NE(batchJobKey(m1.jobs[0], hashInputPath), k1);
  EXPECT_THROW((void)hashInputPath(dir.file("missing.obj")), IoError);
  // A folder hashes its files' names and contents.
  const std::uint64_t h = hashInputPath(dir.path().string());
  test::writeBytes(dir.file("y.off"), "OFF\n");
  EXPECT_NE(hashInputPath(dir.path().string()), h);
  EXPECT_EQ(fnv1a64(""), 14695981039346656037ULL);
  EXPECT_EQ(fnv1a64("a"), 0xaf63dc4c8601ec8cULL);  // the published FNV-1a test vector
}

}  // namespace
}  // namespace nrg
