// The nrg binary end to end: exit codes, JSON keys, messages on bad input.
#include "nrg/core/atomic_file.h"
#include "nrg/mesh/mesh_io.h"
#include "nrg/mesh/procedural_shapes.h"
#include "nrg/view/structure_view.h"
#include "test_support.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <vector>

namespace nrg {
namespace {

struct CliRun {
  int code = -1;
  std::string out, err;
};

CliRun run(const std::string& args) {
  test::TempDir dir;
  const std::string outFile = dir.file("out"), errFile = dir.file("err");
  const std::string cmd = std::string(NRG_CLI) + " " + args + " >" + outFile + " 2>" + errFile;
  const int status = std::system(cmd.c_str());
  CliRun r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = readFileBytes(outFile);
  r.err = readFileBytes(errFile);
  return r;
}

TEST(Cli, VersionAndHelp) {
  const CliRun v = run("--version");
  EXPECT_EQ(v.code, 0);
  EXPECT_NE(v.out.find("nrg "), std::string::npos);
  const CliRun h = run("--help");
  EXPECT_EQ(h.code, 0);
  EXPECT_NE(h.out.find("info"), std::string::npos);
  EXPECT_EQ(run("info --help").code, 0);
}

TEST(Cli, BadCommandLinesExitWithTwo) {
  EXPECT_EQ(run("").code, 2);
  EXPECT_EQ(run("frobnicate").code, 2);
  EXPECT_EQ(run("info --no-such-flag").code, 2);
}

TEST(Cli, InfoOnTheDemoSurface) {
  const CliRun r = run("info --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  for (const char* key : {"vertices", "edges", "faces", "components", "boundary_loops", "genus", "mean_edge_length",
                          "bbox", "findings"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_EQ(j["genus"], 1);
  EXPECT_EQ(j["components"], 1);
  EXPECT_NE(r.err.find("built-in demo"), std::string::npos);
  EXPECT_EQ(run("--quiet info").err, "");
}

TEST(Cli, InfoJsonOnAFile) {
  test::TempDir dir;
  test::writeBytes(dir.file("sq.off"), "OFF\n5 2 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 4 4\n3 0 1 2\n3 0 2 3\n");
  const CliRun r = run("info " + dir.file("sq.off") + " --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["vertices"], 4);
  EXPECT_EQ(j["edges"], 5);
  EXPECT_EQ(j["faces"], 2);
  EXPECT_EQ(j["boundary_loops"], 1);
  EXPECT_EQ(j["genus"], 0);
  EXPECT_DOUBLE_EQ(j["bbox"]["max"][0].get<double>(), 1.0);
  ASSERT_EQ(j["findings"].size(), 1u);
  EXPECT_EQ(j["findings"][0]["code"], "isolated_vertices");
}

TEST(Cli, EveryBadInputClassExitsWithTwoAndAClearMessage) {
  test::TempDir dir;
  struct Case {
    const char* name;
    std::string content;
    const char* expected;
  };
  const Case cases[] = {
      {"empty.off", "", "empty file"},
      {"trunc.off", "OFF\n4 2 0\n0 0 0\n1 0 0\n", "truncated file"},
      {"garbage.obj", "hello there\n", "not a valid mesh file"},
      {"nan.off", "OFF\n3 1 0\n0 0 0\nnan 0 0\n0 1 0\n3 0 1 2\n", "non-finite"},
      {"range.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 5\n", "refers to vertex 5"},
      {"degenerate.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n2 0 0\n3 0 1 2\n", "degenerate"},
      {"duplicate.off", "OFF\n3 2 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n3 1 2 0\n", "duplicate"},
      {"nmedge.off", "OFF\n5 3 0\n0 0 0\n1 0 0\n0 1 0\n0 -1 0\n0 0 1\n3 0 1 2\n3 1 0 3\n3 0 1 4\n",
       "non-manifold edge"},
      {"nmvertex.off", "OFF\n5 2 0\n0 0 0\n1 0 0\n1 1 0\n-1 0 0\n-1 -1 0\n3 0 1 2\n3 0 3 4\n", "non-manifold vert"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    test::writeBytes(dir.file(c.name), c.content);
    const CliRun r = run("info " + dir.file(c.name));
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.err.find(c.expected), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(c.name), std::string::npos) << "the message should name the file: " << r.err;
  }
  const CliRun missing = run("info " + dir.file("missing.obj"));
  EXPECT_EQ(missing.code, 2);
  EXPECT_NE(missing.err.find("cannot open"), std::string::npos);
  const CliRun invalidJson = run("info " + dir.file("duplicate.off") + " --json");
  EXPECT_EQ(invalidJson.code, 2);
  EXPECT_EQ(nlohmann::json::parse(invalidJson.out)["valid"], false);
}

// --split-non-manifold: the commands that read a mesh accept a non-manifold vertex by giving each
// extra fan its own copy; outputs name the file's vertices, and paths do not pass the pinch.
TEST(Cli, MeshReadingCommandsSplitNonManifoldVertices) {
  test::TempDir dir;
  // Two triangles that touch at vertex 0 only.
  const std::string bowtie = dir.file("bowtie.off");
  test::writeBytes(bowtie, "OFF\n5 2 0\n0 0 0\n1 0 0\n1 1 0\n-1 0 0\n-1 -1 0\n3 0 1 2\n3 0 3 4\n");
  const CliRun refused = run("geodesic " + bowtie + " --source 1");
  EXPECT_EQ(refused.code, 2);
  EXPECT_NE(refused.err.find("non-manifold vert"), std::string::npos) << refused.err;
  const CliRun r = run("geodesic " + bowtie + " --source 1 --split-non-manifold");
  ASSERT_EQ(r.code, 0) << r.err;
  std::istringstream in(r.out);
  std::vector<std::string> d;
  for (std::string line; std::getline(in, line);)
    if (!line.empty() && line[0] != '#') d.push_back(line);
  ASSERT_EQ(d.size(), 5u) << "one line per vertex of the file, not per copy";
  EXPECT_EQ(std::stod(d[0]), 1.0);  // the split vertex: its copy in this fan
  EXPECT_EQ(std::stod(d[1]), 0.0);
  EXPECT_NEAR(std::stod(d[2]), 1.0, 1e-12);
  EXPECT_EQ(d[3], "inf");  // the other fan, past the pinch
  EXPECT_EQ(d[4], "inf");
  for (const char* command : {"samples", "candidates", "detect", "texels"}) {
    const CliRun help = run(std::string(command) + " --help");
    EXPECT_NE(help.out.find("--split-non-manifold"), std::string::npos) << command;
  }
}

TEST(Cli, SamplesFileAndJson) {
  test::TempDir dir;
  // A bumpy torus written to disk, then sampled.
  const std::string mesh = dir.file("bumpy.ply");
  {
    const LatticeSurface s = makeBumpyTorus();
    writeMesh(mesh, s.mesh);
  }
  const CliRun r = run("samples " + mesh + " --out " + dir.file("s.txt") + " --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["samples"].size(), 72u);
  EXPECT_GT(j["spacing"].get<double>(), 0);
  std::istringstream in(readFileBytes(dir.file("s.txt")));
  int ids = 0;
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    const int v = std::stoi(line);
    EXPECT_GE(v, 0);
    EXPECT_LT(v, 4608);
    ++ids;
  }
  EXPECT_EQ(ids, 72);
  EXPECT_EQ(run("samples " + mesh + " --hks-length -1").code, 2);
  EXPECT_EQ(run("samples " + dir.file("missing.off")).code, 2);
  // The HKS without truncation finds the same 72 bumps and reports no tail; an unknown method is
  // refused.
  const CliRun lanczos = run("samples " + mesh + " --hks lanczos --json");
  ASSERT_EQ(lanczos.code, 0) << lanczos.err;
  const auto jl = nlohmann::json::parse(lanczos.out);
  EXPECT_EQ(jl["samples"].size(), 72u);
  EXPECT_EQ(jl["hks_tail_weight"].get<double>(), 0);
  EXPECT_EQ(run("samples " + mesh + " --hks lanczoz").code, 2);
}

TEST(Cli, CandidatesOnTheBumpLattice) {
  test::TempDir dir;
  const std::string mesh = dir.file("bumpy.ply"), samples = dir.file("bumps.txt"), out = dir.file("c.json");
  const LatticeSurface s = makeBumpyTorus();
  writeMesh(mesh, s.mesh);
  std::string text = "# the bump centres\n";
  for (const int v : s.bumpVertices) text += std::to_string(v) + "  # a bump\n";
  writeTextFileAtomically(samples, text);
  const CliRun r = run("candidates " + mesh + " --samples " + samples + " --pattern quad --out " + out);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(readFileBytes(out));
  for (const char* key : {"patches", "curves", "stats", "parameters", "samples", "mesh"})
    EXPECT_TRUE(j.contains(key)) << key;
  ASSERT_GT(j["patches"].size(), 72u);  // the 72 lattice cells and their competitors
  EXPECT_EQ(j["stats"]["candidates"].get<std::size_t>(), j["patches"].size());
  // Every cycle is accounted for, and the curves met in the middle (one run per sample).
  const auto& st = j["stats"];
  std::int64_t accounted = 0;
  for (const char* key :
       {"pruned_by_angle", "crossing", "not_separating", "degenerate", "empty_side", "dominated", "candidates"})
    accounted += st[key].get<std::int64_t>();
  EXPECT_EQ(accounted, st["cycles"].get<std::int64_t>());
  EXPECT_EQ(st["propagations"].get<int>(), 72);
  EXPECT_GT(st["geodesic_windows"].get<std::int64_t>(), 0);
  EXPECT_GT(st["peak_run_bytes"].get<std::int64_t>(), 0);
  EXPECT_FALSE(st["full_runs"].get<bool>());
  EXPECT_EQ(j["samples"].size(), 72u);
  for (const auto& p : j["patches"]) {
    EXPECT_EQ(p["corners"].size(), 4u);
    EXPECT_FALSE(p["faces"].empty());
    EXPECT_GE(p["score"].get<double>(), 0.0);
    EXPECT_LE(p["score"].get<double>(), 1.0);
  }
  for (const auto& c : j["curves"]) EXPECT_GE(c["points"].size(), 2u);
  // Bad samples files: exit 2, the line named, no output written.
  const std::string bad = dir.file("bad.txt"), out2 = dir.file("c2.json");
  writeTextFileAtomically(bad, "0\n1\nseven\n");
  CliRun e = run("candidates " + mesh + " --samples " + bad + " --out " + out2);
  EXPECT_EQ(e.code, 2);
  EXPECT_NE(e.err.find("line 3"), std::string::npos) << e.err;
  writeTextFileAtomically(bad, "0\n99999\n");
  e = run("candidates " + mesh + " --samples " + bad + " --out " + out2);
  EXPECT_EQ(e.code, 2);
  EXPECT_NE(e.err.find("not in the mesh"), std::string::npos) << e.err;
  EXPECT_EQ(run("candidates " + mesh + " --out " + out2).code, 2);  // --samples is required
  EXPECT_FALSE(std::ifstream(out2).good());
}

TEST(Cli, DetectOnTheDemoWritesEveryOutput) {
  test::TempDir dir;
  const std::string out = dir.file("demo");
  const CliRun r = run("detect --out " + out + " --json --export-lp " + dir.file("last.mps"));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("built-in demo"), std::string::npos);
  const auto summary = nlohmann::json::parse(r.out);
  EXPECT_EQ(summary["pattern"], "quad");
  EXPECT_EQ(summary["counts"]["patches"].get<int>(), 72);
  const auto j = nlohmann::json::parse(readFileBytes(out + "/structure.json"));
  for (const char* key : {"mesh", "pattern", "location_points", "curves", "patches", "samples", "lp", "iterations",
                          "timings", "parameters"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  for (const char* key : {"variables", "constraints", "objective", "status", "integral", "fractional", "seconds"}) {
    EXPECT_TRUE(j["lp"].contains(key)) << key;
  }
  // One record per program solved; each pattern is refined on its own, and the quad pattern's
  // last program holds the 72 patches. The quad structure is the whole sample set after round 1,
  // so its refinement stops there; the triangles run every round.
  const auto& programs = j["lp"]["programs"];
  ASSERT_EQ(programs.size(), j["lp"]["solves"].get<std::size_t>());
  std::map<std::string, int> lastRound;
  for (const auto& q : programs) {
    for (const char* key : {"round", "pattern", "candidates", "variables", "constraints", "objective", "integral",
                            "fractional", "rounding_steps", "selected", "kept", "seconds"}) {
      EXPECT_TRUE(q.contains(key)) << key;
    }
    EXPECT_LE(q["kept"].get<int>(), q["selected"].get<int>());
    lastRound[q["pattern"].get<std::string>()] = q["round"].get<int>();
  }
  EXPECT_EQ(lastRound["quad"], 1);
  EXPECT_EQ(lastRound["tri"], j["iterations"].get<int>());
  // --export-lp writes each pattern's last program (of different rounds here), tagged by pattern.
  for (const auto& q : programs) {
    const std::string pattern = q["pattern"].get<std::string>();
    if (q["round"].get<int>() != lastRound[pattern]) continue;
    std::istringstream mps(readFileBytes(dir.file("last." + pattern + ".mps")));
    std::set<std::string> columns;
    bool inColumns = false;
    for (std::string line; std::getline(mps, line);) {
      if (line == "COLUMNS" || line == "RHS") {
        inColumns = line == "COLUMNS";
        continue;
      }
      std::istringstream fields(line);
      std::string name;
      if (inColumns && fields >> name && line.find("MARKER") == std::string::npos) columns.insert(name);
    }
    EXPECT_EQ(columns.size(), q["variables"].get<std::size_t>()) << pattern;
  }
  for (const auto& q : programs) {
    const bool last = q["round"].get<int>() == lastRound[q["pattern"].get<std::string>()];
    EXPECT_EQ(q["kept"].get<int>(), last && q["pattern"] == "quad" ? 72 : 0) << q["pattern"] << " " << q["round"];
  }
  EXPECT_EQ(j["patches"].size(), 72u);
  EXPECT_EQ(j["location_points"].size(), 72u);
  for (const auto& p : j["patches"]) {
    EXPECT_EQ(p["corners"].size(), 4u);
    EXPECT_EQ(p["curves"].size(), 4u);
    EXPECT_FALSE(p["faces"].empty());
  }
  for (const char* f : {"structure.ply", "curves.ply", "samples.ply"}) {
    EXPECT_TRUE(std::ifstream(out + "/" + f).good()) << f;
  }
  // The coloured mesh reads back with the input's size.
  EXPECT_EQ(loadMesh(out + "/structure.ply").mesh.numFaces(), j["mesh"]["faces"].get<int>());
  EXPECT_NE(readFileBytes(out + "/structure.ply").find("property int input_face"), std::string::npos);

  // Bad samples: exit 2.
  const std::string mesh = dir.file("t.off"), bad = dir.file("bad.txt");
  writeMesh(mesh, makeTorus(24, 12));
  writeTextFileAtomically(bad, "1\n2\n100000\n");
  EXPECT_EQ(run("detect " + mesh + " --samples " + bad).code, 2);
  // An --export-lp folder that does not exist is refused before the work: no output folder.
  const CliRun noLpFolder = run("detect --out " + dir.file("never") + " --export-lp " + dir.file("missing/x.mps"));
  EXPECT_EQ(noLpFolder.code, 2);
  EXPECT_NE(noLpFolder.err.find("does not exist"), std::string::npos) << noLpFolder.err;
  EXPECT_FALSE(std::filesystem::exists(dir.file("never")));
  EXPECT_EQ(run("detect --dmax-factor 0").code, 2);
  EXPECT_EQ(run("detect --dmax-factor -1").code, 2);
  EXPECT_EQ(run("detect --corner-scale 1.5").code, 2);
  for (const char* value : {"-1", "1.5", "x", "nan", "0x3", "100001", "5abc"}) {
    const CliRun sm = run(std::string("detect --smooth ") + value);
    EXPECT_EQ(sm.code, 2) << value;
    EXPECT_NE(sm.err.find("--smooth"), std::string::npos) << sm.err;
  }
  // The demo is clean (roughness 0.014), so auto smoothing leaves it alone.
  EXPECT_EQ(j["parameters"]["smoothing"].get<std::string>(), "auto");
  EXPECT_EQ(j["smoothing"]["iterations"].get<int>(), 0);
  EXPECT_LT(j["smoothing"]["roughness"].get<double>(), 0.25);
  for (const char* value : {"0", "1.5", "nan", "x"}) {
    const CliRun fr = run(std::string("detect --initial-fraction ") + value);
    EXPECT_EQ(fr.code, 2) << value;
    EXPECT_NE(fr.err.find("must be a number in (0, 1]"), std::string::npos) << fr.err;
  }
  const CliRun nanFactor = run("detect --dmax-factor nan");
  EXPECT_EQ(nanFactor.code, 2);
  EXPECT_NE(nanFactor.err.find("must be a positive number, not nan"), std::string::npos) << nanFactor.err;
  EXPECT_EQ(j["parameters"]["initial_fraction"].get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(j["parameters"]["max_distance"].get<double>(), 3 * j["parameters"]["spacing"].get<double>());
  const std::string wider = dir.file("wider");
  ASSERT_EQ(run("detect --dmax-factor 3.5 --max-per-curve-side 2 --whole-rounding --charge-forced-defects --smooth 2 "
                "--lambda-v 2 --lambda-c 0.75 --out " +
                wider)
                .code,
            0);
  const auto w = nlohmann::json::parse(readFileBytes(wider + "/structure.json"));
  EXPECT_DOUBLE_EQ(w["parameters"]["max_distance"].get<double>(), 3.5 * w["parameters"]["spacing"].get<double>());
  EXPECT_EQ(w["parameters"]["max_distance_factor"].get<double>(), 3.5);
  EXPECT_EQ(w["parameters"]["corner_scale"].get<double>(), 0.0);
  EXPECT_EQ(w["parameters"]["max_per_curve_side"].get<int>(), 2);
  EXPECT_EQ(w["parameters"]["smoothing"].get<int>(), 2);
  EXPECT_EQ(w["smoothing"]["iterations"].get<int>(), 2);
  EXPECT_EQ(j["parameters"]["max_per_curve_side"].get<int>(), 4);
  EXPECT_EQ(run("detect --max-per-curve-side -1").code, 2);
  EXPECT_EQ(j["parameters"]["lp_blocks_above"].get<int>(), 5000);
  EXPECT_EQ(j["parameters"]["max_block_overlap"].get<double>(), 2.5);
  EXPECT_TRUE(j["parameters"]["local_rounding"].get<bool>());
  EXPECT_FALSE(w["parameters"]["local_rounding"].get<bool>());
  EXPECT_TRUE(j["parameters"]["forced_defects_free"].get<bool>());
  EXPECT_FALSE(w["parameters"]["forced_defects_free"].get<bool>());
  EXPECT_EQ(j["parameters"]["lambda_v"].get<double>(), 1.0);  // the paper's
  EXPECT_EQ(j["parameters"]["lambda_c"].get<double>(), 0.5);
  EXPECT_EQ(w["parameters"]["lambda_v"].get<double>(), 2.0);
  EXPECT_EQ(w["parameters"]["lambda_c"].get<double>(), 0.75);
  for (const char* option : {"--lambda-v", "--lambda-c"}) {
    for (const char* value : {"-1", "nan", "inf", "x"}) {
      const CliRun refused = run(std::string("detect ") + option + " " + value);
      EXPECT_EQ(refused.code, 2) << option << " " << value;
      EXPECT_NE(refused.err.find(option), std::string::npos) << refused.err;
    }
  }
  EXPECT_EQ(j["lp"]["blocks"].get<int>(), 0);
  EXPECT_TRUE(j["lp"]["block_splits"].empty());  // no program above 5,000 candidates
  // The demo's programs above 1,000 candidates (its first round's): with no overlap limit they are
  // relaxed in blocks and give the same lattice.
  const std::string blocks = dir.file("blocks");
  const CliRun withBlocks = run("detect --lp-blocks-above 1000 --lp-block-overlap 0 --out " + blocks);
  ASSERT_EQ(withBlocks.code, 0);
  EXPECT_NE(withBlocks.out.find("relaxed in"), std::string::npos) << withBlocks.out;
  const auto b = nlohmann::json::parse(readFileBytes(blocks + "/structure.json"));
  EXPECT_EQ(b["parameters"]["lp_blocks_above"].get<int>(), 1000);
  EXPECT_EQ(b["parameters"]["max_block_overlap"].get<double>(), 0.0);
  EXPECT_GT(b["lp"]["blocks"].get<int>(), 0);
  ASSERT_FALSE(b["lp"]["block_splits"].empty());
  double leastOverlap = std::numeric_limits<double>::infinity();
  for (const auto& s : b["lp"]["block_splits"]) {
    EXPECT_GT(s["blocks"].get<int>(), 0);
    EXPECT_GT(s["candidates"].get<int>(), 1000);
    leastOverlap = std::min(leastOverlap, s["overlap"].get<double>());
  }
  EXPECT_GT(leastOverlap, 2.0);  // dense lattices (the scanned meshes measure 1.9–2.2, see the README)
  EXPECT_EQ(b["pattern"], "quad");
  EXPECT_EQ(b["patches"].size(), 72u);
  // With a limit under their overlap, the same programs are measured and solved whole.
  const std::string coupled = dir.file("coupled");
  char limit[64];
  std::snprintf(limit, sizeof limit, "%.6f", 0.99 * leastOverlap);
  const CliRun coupledRun =
      run("detect --lp-blocks-above 1000 --lp-block-overlap " + std::string(limit) + " --out " + coupled);
  ASSERT_EQ(coupledRun.code, 0);
  EXPECT_EQ(coupledRun.out.find("blocks:"), std::string::npos) << coupledRun.out;
  const auto c = nlohmann::json::parse(readFileBytes(coupled + "/structure.json"));
  EXPECT_EQ(c["lp"]["blocks"].get<int>(), 0);
  ASSERT_EQ(c["lp"]["block_splits"].size(), b["lp"]["block_splits"].size());
  for (const auto& s : c["lp"]["block_splits"]) {
    EXPECT_GE(s["overlap"].get<double>(), leastOverlap);
    EXPECT_EQ(s["blocks"].get<int>(), 0);
  }
  EXPECT_EQ(c["patches"].size(), 72u);
  EXPECT_EQ(run("detect --lp-blocks-above -1").code, 2);
  EXPECT_EQ(run("detect --lp-block-overlap -1").code, 2);
  EXPECT_EQ(run("detect --lp-block-overlap nan").code, 2);

  // view.html: written by detect --out, self-contained, with the structure embedded.
  if (!structureViewAvailable()) GTEST_SKIP() << "this build has no viewer (NRG_BUILD_VIEWER=OFF)";
  const std::string page = readFileBytes(out + "/view.html");
  EXPECT_GT(page.size(), 100000u);  // three.js is inlined
  for (const char* id : {"id=\"nrg-structure\"", "id=\"nrg-structure-ply\"", "id=\"nrg-samples-ply\""}) {
    EXPECT_NE(page.find(id), std::string::npos) << id;
  }
  for (const char* remote : {"src=\"http", "href=\"http", "import(\"http"}) {
    EXPECT_EQ(page.find(remote), std::string::npos) << remote;
  }
  const auto start = page.find('>', page.find("id=\"nrg-structure\"")) + 1;
  EXPECT_EQ(nlohmann::json::parse(page.substr(start, page.find("</script>", start) - start)), j);
}

// Writes a lattice surface to DIR/NAME.obj, detects its quad lattice from its true samples and
// extracts its texels into DIR/NAME.
LatticeSurface withTexels(const test::TempDir& dir, const std::string& name, const LatticeSurface& s) {
  const std::string mesh = dir.file(name + ".obj"), samples = dir.file(name + ".txt"), out = dir.file(name);
  writeMesh(mesh, s.mesh);
  std::string ids;
  for (const int v : s.bumpVertices) ids += std::to_string(v) + "\n";
  writeTextFileAtomically(samples, ids);
  EXPECT_EQ(run("detect " + mesh + " --samples " + samples + " --pattern quad --out " + out).code, 0);
  EXPECT_EQ(run("texels " + mesh + " --structure " + out + "/structure.json --out " + out).code, 0);
  return s;
}

TEST(Cli, EditReplaceAndSwap) {
  test::TempDir dir;
  BumpyPlaneOptions pa, pb;
  pa.rows = 3, pa.columns = 4, pa.samplesPerBump = 10;
  pb.rows = 3, pb.columns = 4, pb.samplesPerBump = 10, pb.spacing = 1.2, pb.bumpHeight = 0.144, pb.bumpWidth = 0.2;
  const LatticeSurface a = withTexels(dir, "a", makeBumpyPlane(pa)), b = withTexels(dir, "b", makeBumpyPlane(pb));
  const std::string meshA = dir.file("a.obj"), texA = dir.file("a");
  // An edit of base_texel.ply: the part above its boundary's height twice as tall.
  const LoadedMesh base = loadMesh(texA + "/base_texel.ply");
  double z0 = 0;
  for (int v = 0; v < base.mesh.numVertices(); ++v) {
    if (base.mesh.isBoundaryVertex(v)) z0 = std::max(z0, base.mesh.V()(v, 2));
  }
  Positions taller = base.mesh.V();
  for (Eigen::Index v = 0; v < taller.rows(); ++v) taller(v, 2) += std::max(0.0, taller(v, 2) - z0);
  writeMesh(dir.file("taller.obj"), taller, base.mesh.F());
  const CliRun r = run("edit replace " + meshA + " --texels " + texA + " --with " + dir.file("taller.obj") + " --out " +
                       dir.file("ea.ply") + " --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["edited_texels"].get<int>(), 12);
  EXPECT_FALSE(j["resampled"].get<bool>());
  EXPECT_EQ(j["self_intersections"]["output"].get<int>(), 0);
  const LoadedMesh edited = loadMesh(dir.file("ea.ply"));
  ASSERT_EQ(edited.mesh.numVertices(), a.mesh.numVertices());
  EXPECT_EQ(edited.mesh.F(), a.mesh.F());
  for (const int top : a.bumpVertices) EXPECT_NEAR(edited.mesh.V()(top, 2), 0.5 - z0, 0.01) << top;
  // The plane's margin, outside every texel's interior, does not move.
  for (int v = 0; v < a.mesh.numVertices(); ++v) {
    if (a.mesh.isBoundaryVertex(v)) {
      EXPECT_EQ(edited.mesh.V().row(v), a.mesh.V().row(v)) << v;
    }
  }
  // Text summary; the identity edit moves nothing.
  const CliRun same = run("edit replace " + meshA + " --texels " + texA + " --with " + texA + "/base_texel.ply --out " +
                          dir.file("same.obj"));
  ASSERT_EQ(same.code, 0) << same.err;
  EXPECT_NE(same.out.find("12 of 12 texels"), std::string::npos) << same.out;
  EXPECT_LT((loadMesh(dir.file("same.obj")).mesh.V() - a.mesh.V()).cwiseAbs().maxCoeff(), 1e-9);
  // An element whose cap spreads over its neighbours' makes the surface intersect itself: refused,
  // and nothing is written.
  Positions folded = base.mesh.V();
  const double zt = folded.col(2).maxCoeff();
  Eigen::Index topV = 0;
  folded.col(2).maxCoeff(&topV);
  const Eigen::RowVector3d c = folded.row(topV);
  for (Eigen::Index v = 0; v < folded.rows(); ++v) {
    if (folded(v, 2) > 0.5 * zt) {
      folded.row(v).head<2>() = c.head<2>() + 8 * (folded.row(v).head<2>() - c.head<2>());
      folded(v, 2) += 0.3;
    }
  }
  writeMesh(dir.file("folded.obj"), folded, base.mesh.F());
  const CliRun fold = run("edit replace " + meshA + " --texels " + texA + " --with " + dir.file("folded.obj") +
                          " --out " + dir.file("fold.ply"));
  EXPECT_EQ(fold.code, 2) << fold.out;
  EXPECT_NE(fold.err.find("intersect itself"), std::string::npos) << fold.err;
  EXPECT_FALSE(std::filesystem::exists(dir.file("fold.ply")));
  // Texels of another mesh are refused.
  writeMesh(dir.file("other.obj"), makeBumpyPlane().mesh);
  const CliRun wrong = run("edit replace " + dir.file("other.obj") + " --texels " + texA + " --with " +
                           dir.file("taller.obj") + " --out " + dir.file("x.ply"));
  EXPECT_EQ(wrong.code, 2);
  EXPECT_NE(wrong.err.find("was made on a mesh of"), std::string::npos) << wrong.err;
  // Swap: A gets B's wide low bump (0.12 of B's spacing, less B's border height, ~0.005), B gets
  // A's at 1.2 times the size, on its border.
  const CliRun sw =
      run("edit swap " + meshA + " " + dir.file("b.obj") + " --texels-a " + texA + " --texels-b " + dir.file("b") +
          " --out-a " + dir.file("sa.ply") + " --out-b " + dir.file("sb.ply") + " --json");
  ASSERT_EQ(sw.code, 0) << sw.err;
  const LoadedMesh sa = loadMesh(dir.file("sa.ply")), sb = loadMesh(dir.file("sb.ply"));
  for (const int top : a.bumpVertices) EXPECT_NEAR(sa.mesh.V()(top, 2), 0.116, 0.005) << top;
  for (const int top : b.bumpVertices) EXPECT_NEAR(sb.mesh.V()(top, 2), 0.303, 0.006) << top;
  const auto js = nlohmann::json::parse(sw.out);
  EXPECT_EQ(js["a"]["edited_texels"].get<int>(), 12);
  EXPECT_EQ(js["b"]["self_intersections"]["output"].get<int>(), 0);
}

TEST(Cli, EditRemoveRow) {
  test::TempDir dir;
  const LatticeSurface s = withTexels(dir, "torus", makeBumpyTorus());
  const std::string mesh = dir.file("torus.obj"), out = dir.file("torus");
  const auto t = nlohmann::json::parse(readFileBytes(out + "/texels.json"));
  // Of location point 0's four neighbours, two lie on its ring around the tube (removable) and
  // two on its ring around the axis (refused: the rings beside it differ in radius).
  int removed = 0, refused = 0;
  for (const auto& p : t["neighbours"]) {
    const int a = p[0].get<int>(), b = p[1].get<int>();
    if (a != 0 && b != 0) continue;
    const int q = a == 0 ? b : a;
    const std::string result = dir.file("cut" + std::to_string(q) + ".ply");
    const CliRun r = run("edit remove-row " + mesh + " --texels " + out + " --through 0 --towards " +
                         std::to_string(q) + " --out " + result + " --json");
    if (r.code == 0) {
      ++removed;
      const auto j = nlohmann::json::parse(r.out);
      EXPECT_EQ(j["row"].size(), 6u);
      EXPECT_EQ(j["closure"].get<std::string>(), "bent");
      EXPECT_EQ(j["self_intersections"]["output"].get<int>(), 0);
      const LoadedMesh cut = loadMesh(result);
      EXPECT_LT(cut.mesh.numVertices(), s.mesh.numVertices());
      EXPECT_EQ(cut.mesh.numVertices() - cut.mesh.numEdges() + cut.mesh.numFaces(), 0);  // a torus
    } else {
      ++refused;
      EXPECT_EQ(r.code, 2);
      EXPECT_NE(r.err.find("does not repeat"), std::string::npos) << r.err;
      EXPECT_FALSE(std::filesystem::exists(result));
    }
  }
  EXPECT_EQ(removed, 2);
  EXPECT_EQ(refused, 2);
}

TEST(Cli, TexelsOfADetectedLattice) {
  test::TempDir dir;
  BumpyPlaneOptions po;
  po.rows = 3, po.columns = 4, po.samplesPerBump = 10;
  const LatticeSurface s = makeBumpyPlane(po);
  const std::string mesh = dir.file("plane.obj"), samples = dir.file("s.txt"), out = dir.file("d");
  writeMesh(mesh, s.mesh);
  std::string ids;
  for (const int v : s.bumpVertices) ids += std::to_string(v) + "\n";
  writeTextFileAtomically(samples, ids);
  ASSERT_EQ(run("detect " + mesh + " --samples " + samples + " --pattern quad --out " + out).code, 0);
  const CliRun r = run("texels " + mesh + " --structure " + out + "/structure.json --out " + out + " --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto summary = nlohmann::json::parse(r.out);
  EXPECT_EQ(summary["counts"]["texels"].get<int>(), 12);
  EXPECT_TRUE(summary["consistent"].get<bool>());
  EXPECT_EQ(summary["fitted_texels"].get<int>(), 12);
  const auto j = nlohmann::json::parse(readFileBytes(out + "/texels.json"));
  ASSERT_EQ(j["texels"].size(), 12u);
  for (const auto& t : j["texels"]) {
    EXPECT_FALSE(t["faces"].empty());
    EXPECT_EQ(t["transform"].size(), 4u);
    EXPECT_NEAR(t["scale"].get<double>(), 1.0, 0.01);
    EXPECT_LT(t["icp_residual"].get<double>(), 0.01 * j["spacing"].get<double>());
  }
  for (const char* f : {"texels.ply", "base_texel.ply"}) EXPECT_TRUE(std::ifstream(out + "/" + f).good()) << f;
  EXPECT_NE(readFileBytes(out + "/texels.ply").find("property int texel"), std::string::npos);
  // The mesh is optional when structure.json names it; a different mesh is refused. Similar
  // copies draw no warning.
  const CliRun text = run("texels --structure " + out + "/structure.json");
  EXPECT_EQ(text.code, 0);
  EXPECT_NE(text.out.find("12 of 12 texels fit the base"), std::string::npos) << text.out;
  EXPECT_EQ(text.err.find("warning"), std::string::npos) << text.err;
  const std::string other = dir.file("other.obj");
  writeMesh(other, makeBumpyPlane().mesh);
  const CliRun bad = run("texels " + other + " --structure " + out + "/structure.json");
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("was detected on a mesh of"), std::string::npos) << bad.err;
  EXPECT_EQ(run("texels " + mesh + " --structure " + dir.file("missing.json")).code, 2);
  // A structure.json with a field of the wrong type is bad input, not an internal failure.
  auto broken = nlohmann::json::parse(readFileBytes(out + "/structure.json"));
  broken["location_points"][0]["vertex"] = "x";
  writeTextFileAtomically(dir.file("broken.json"), broken.dump());
  const CliRun malformed = run("texels " + mesh + " --structure " + dir.file("broken.json"));
  EXPECT_EQ(malformed.code, 2) << malformed.err;
  EXPECT_NE(malformed.err.find("not a structure.json"), std::string::npos) << malformed.err;
}

TEST(Cli, ViewWritesThePageAndRejectsFoldersWithoutAStructure) {
  if (!structureViewAvailable()) GTEST_SKIP() << "this build has no viewer (NRG_BUILD_VIEWER=OFF)";
  // A small folder by hand (the demo's page is checked in DetectOnTheDemoWritesEveryOutput).
  test::TempDir dir;
  const std::string out = dir.file("demo");
  std::filesystem::create_directories(out);
  writeMesh(out + "/structure.ply", makeTorus(12, 6));
  // A mesh path with markup in it must not end or confuse the page's script blocks.
  const nlohmann::json structure = {{"location_points", nlohmann::json::array()},
                                    {"curves", nlohmann::json::array()},
                                    {"patches", nlohmann::json::array()},
                                    {"parameters", {{"mesh", "x</script><!--<script>&y.off"}}}};
  writeTextFileAtomically(out + "/structure.json", structure.dump());
  const CliRun r = run("view " + out + " --title 'a <demo>'");
  ASSERT_EQ(r.code, 0) << r.err;
  {
    const std::string page = readFileBytes(out + "/view.html");
    EXPECT_EQ(page.find("x</script>"), std::string::npos);
    EXPECT_EQ(page.find("<!--<script>"), std::string::npos);
    const auto start = page.find('>', page.find("id=\"nrg-structure\"")) + 1;
    EXPECT_EQ(nlohmann::json::parse(page.substr(start, page.find("</script>", start) - start)), structure);
  }
  EXPECT_NE(r.out.find("view.html"), std::string::npos);
  EXPECT_NE(r.err.find("no samples.ply"), std::string::npos);
  const std::string page = readFileBytes(out + "/view.html");
  EXPECT_NE(page.find("<title>nrg structure: a &lt;demo&gt;</title>"), std::string::npos);
  EXPECT_EQ(page.find("id=\"nrg-samples-ply\""), std::string::npos);

  // Texels, when present, are embedded; a malformed texels.json is bad input.
  writeTextFileAtomically(out + "/texels.json", R"({"texels": [{"id": 0, "faces": [0, 1, 2]}]})");
  ASSERT_EQ(run("view " + out).code, 0);
  EXPECT_NE(readFileBytes(out + "/view.html").find("id=\"nrg-texels\""), std::string::npos);
  writeTextFileAtomically(out + "/texels.json", R"({"texel": []})");
  const CliRun badTexels = run("view " + out);
  EXPECT_EQ(badTexels.code, 2);
  EXPECT_NE(badTexels.err.find("'texels'"), std::string::npos) << badTexels.err;

  const CliRun missing = run("view " + dir.file("nowhere"));
  EXPECT_EQ(missing.code, 2);
  EXPECT_NE(missing.err.find("no such folder"), std::string::npos) << missing.err;
  const std::string empty = dir.file("empty");
  std::filesystem::create_directories(empty);
  const CliRun noStructure = run("view " + empty);
  EXPECT_EQ(noStructure.code, 2);
  EXPECT_NE(noStructure.err.find("nrg detect"), std::string::npos) << noStructure.err;
  writeTextFileAtomically(empty + "/structure.json", "{not json");
  writeTextFileAtomically(empty + "/structure.ply", "ply\n");
  const CliRun badJson = run("view " + empty);
  EXPECT_EQ(badJson.code, 2);
  EXPECT_NE(badJson.err.find("not valid JSON"), std::string::npos) << badJson.err;
  EXPECT_FALSE(std::filesystem::exists(empty + "/view.html"));
}

TEST(Cli, GeodesicDistancesAndPaths) {
  test::TempDir dir;
  // A 3 × 3 vertex grid in the plane, plus one isolated vertex (id 9).
  std::string off = "OFF\n10 8 0\n";
  for (int j = 0; j < 3; ++j) {
    for (int i = 0; i < 3; ++i) off += std::to_string(i) + " " + std::to_string(j) + " 0\n";
  }
  off += "5 5 5\n";
  for (int j = 0; j < 2; ++j) {
    for (int i = 0; i < 2; ++i) {
      const int a = 3 * j + i, b = a + 1, c = a + 4, d = a + 3;
      off += "3 " + std::to_string(a) + " " + std::to_string(b) + " " + std::to_string(c) + "\n";
      off += "3 " + std::to_string(a) + " " + std::to_string(c) + " " + std::to_string(d) + "\n";
    }
  }
  test::writeBytes(dir.file("g.off"), off);
  const CliRun r = run("geodesic " + dir.file("g.off") + " --source 0");
  ASSERT_EQ(r.code, 0) << r.err;
  std::istringstream lines(r.out);
  std::vector<std::string> d;
  for (std::string l; std::getline(lines, l);) d.push_back(l);
  ASSERT_EQ(d.size(), 10u);  // one line per vertex of the file, the isolated one included
  EXPECT_EQ(d[0], "0");
  EXPECT_NEAR(std::stod(d[2]), 2.0, 1e-14);
  EXPECT_NEAR(std::stod(d[8]), 2 * std::sqrt(2.0), 1e-15);
  EXPECT_EQ(d[9], "inf");
  const CliRun bounded =
      run("geodesic " + dir.file("g.off") + " --source 0 --max-distance 1.5 --out " + dir.file("d.txt"));
  ASSERT_EQ(bounded.code, 0) << bounded.err;
  const std::string text = readFileBytes(dir.file("d.txt"));
  EXPECT_NE(text.find("inf"), std::string::npos);
  const CliRun path = run("geodesic " + dir.file("g.off") + " --source 0 --path-to 8");
  ASSERT_EQ(path.code, 0) << path.err;
  EXPECT_NE(path.out.find("\nv 0 "), std::string::npos);
  EXPECT_NE(path.out.find("\nv 8 "), std::string::npos);
  EXPECT_EQ(run("geodesic " + dir.file("g.off") + " --source 9").code, 2);
  EXPECT_EQ(run("geodesic " + dir.file("g.off") + " --source 50").code, 2);
  EXPECT_EQ(run("geodesic " + dir.file("g.off") + " --source 0 --max-distance -1").code, 2);
  EXPECT_EQ(run("geodesic " + dir.file("g.off")).code, 2);
}

TEST(Cli, SynthWritesASurfaceWithItsTruth) {
  test::TempDir dir;
  const std::string out = dir.file("s");
  const CliRun r = run("synth --genus 2 --pattern tri --extra 1 --delta 0.1 --refinement 6 --out " + out);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("genus 2"), std::string::npos) << r.out;
  const auto truth = nlohmann::json::parse(readFileBytes(out + "/truth.json"));
  for (const char* key : {"location_points", "patches", "spacing", "pattern"}) EXPECT_TRUE(truth.contains(key)) << key;
  EXPECT_EQ(truth["pattern"], "tri");
  // The samples file is what detect reads.
  const CliRun info = run("info " + out + "/mesh.obj --json");
  ASSERT_EQ(info.code, 0) << info.err;
  EXPECT_EQ(nlohmann::json::parse(info.out)["genus"].get<int>(), 2);
  EXPECT_EQ(run("synth --genus 5 --out " + dir.file("bad")).code, 2);
  EXPECT_EQ(run("synth --genus 1 --smin 0 --out " + dir.file("bad")).code, 2);
  EXPECT_EQ(run("synth --genus 1").code, 2);  // --out is required
}

TEST(Cli, EvalSyntheticWritesTheTableAndThePlots) {
  test::TempDir dir;
  const std::string out = dir.file("e");
  const CliRun r = run("eval synthetic --genus 1 --pattern quad --tests a --deltas 0 --patterns 1 --out " + out);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("quad  (a)"), std::string::npos) << r.out;
  const std::string csv = readFileBytes(out + "/runs.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 2);
  const auto summary = nlohmann::json::parse(readFileBytes(out + "/summary.json"));
  EXPECT_EQ(summary["runs"].get<int>(), 1);
  EXPECT_TRUE(summary["mean_ratio"]["quad"]["a"][0].is_number());
  EXPECT_EQ(summary["dmax_factor"].get<double>(), 4.0);  // the study's default
  EXPECT_FALSE(summary["pattern_given"].get<bool>());
  EXPECT_EQ(readFileBytes(out + "/fig14.png").substr(1, 3), "PNG");
  EXPECT_EQ(readFileBytes(out + "/fig14.svg").rfind("<svg", 0), 0U);
  EXPECT_EQ(run("eval synthetic --tests z --deltas 0 --genus 1").code, 2);
  EXPECT_EQ(run("eval synthetic --patterns 0 --deltas 0 --genus 1").code, 2);
  EXPECT_EQ(run("eval synthetic --jobs -1 --deltas 0 --genus 1").code, 2);
  EXPECT_EQ(run("eval synthetic --dmax-factor 0 --deltas 0 --genus 1").code, 2);
  EXPECT_EQ(run("eval synthetic --smooth -3 --deltas 0 --genus 1").code, 2);
  EXPECT_EQ(summary["smoothing"].get<std::string>(), "auto");
  EXPECT_EQ(summary["max_per_curve_side"].get<int>(), 4);  // nrg detect's defaults
  EXPECT_EQ(summary["lambda_v"].get<double>(), 1.0);
  EXPECT_EQ(summary["lambda_c"].get<double>(), 0.5);
  for (const char* bad : {"--max-per-curve-side -1", "--lambda-v -1", "--lambda-c nan", "--lambda-v x"})
    EXPECT_EQ(run(std::string("eval synthetic --deltas 0 --genus 1 ") + bad).code, 2) << bad;
  // A manifest carries the settings other than the study's defaults to its jobs.
  const CliRun m =
      run("eval synthetic --genus 1 --tests a --deltas 0 --pattern quad --dmax-factor 3 --smooth 5 --pattern-given "
          "--max-per-curve-side 8 --lambda-v 2 --lambda-c 0.25 --manifest " +
          dir.file("m.jsonl"));
  ASSERT_EQ(m.code, 0) << m.err;
  EXPECT_NE(readFileBytes(dir.file("m.jsonl")).find(R"("max-per-curve-side":8)"), std::string::npos);
  EXPECT_NE(readFileBytes(dir.file("m.jsonl")).find(R"("lambda-v":2.0)"), std::string::npos);
  EXPECT_NE(readFileBytes(dir.file("m.jsonl")).find(R"("lambda-c":0.25)"), std::string::npos);
  // 0 is a value (keep every candidate, drop the vertex term), and counts are read in base 10.
  ASSERT_EQ(run("eval synthetic --genus 1 --tests a --deltas 0 --max-per-curve-side 0 --lambda-v 0 --manifest " +
                dir.file("zero.jsonl"))
                .code,
            0);
  EXPECT_NE(readFileBytes(dir.file("zero.jsonl")).find(R"("max-per-curve-side":0,)"), std::string::npos);
  EXPECT_NE(readFileBytes(dir.file("zero.jsonl")).find(R"("lambda-v":0.0)"), std::string::npos);
  ASSERT_EQ(
      run("eval synthetic --genus 1 --tests a --deltas 0 --max-per-curve-side 010 --manifest " + dir.file("ten.jsonl"))
          .code,
      0);
  EXPECT_NE(readFileBytes(dir.file("ten.jsonl")).find(R"("max-per-curve-side":10,)"), std::string::npos);
  EXPECT_EQ(run("eval synthetic --genus 1 --tests a --deltas 0 --max-per-curve-side 0x10").code, 2);
  EXPECT_NE(readFileBytes(dir.file("m.jsonl")).find(R"("dmax-factor":3.0)"), std::string::npos);
  EXPECT_NE(readFileBytes(dir.file("m.jsonl")).find(R"("pattern-given":true)"), std::string::npos);
  EXPECT_NE(readFileBytes(dir.file("m.jsonl")).find(R"("smooth":"5")"), std::string::npos);
  // A folder that cannot be made is refused before any run (this would take minutes otherwise).
  const CliRun file = run("eval synthetic --genus 0 1 2 3 --out " + out + "/runs.csv");
  EXPECT_EQ(file.code, 2);
  EXPECT_NE(file.err.find("cannot create the folder"), std::string::npos) << file.err;
  EXPECT_EQ(run("eval").code, 2);
}

}  // namespace
}  // namespace nrg

namespace nrg {
namespace {

/// An ellipsoid with two bumps of different sizes (no symmetry), and a rotated, scaled copy of it
/// on the same vertex ids.
std::pair<Mesh, Mesh> blobPair() {
  const Mesh sphere = makeIcosphere(3);
  Positions V = sphere.V(), W = sphere.V();
  const Eigen::Vector3d c1(1, 0, 0), c2 = Eigen::Vector3d(-0.3, 1, 0.4).normalized();
  for (int v = 0; v < V.rows(); ++v) {
    const Eigen::Vector3d p = V.row(v).transpose().normalized();
    const double r = 1 + 0.8 * std::exp(-(p - c1).squaredNorm() / 0.15) + 0.4 * std::exp(-(p - c2).squaredNorm() / 0.1);
    const Eigen::Vector3d q = r * Eigen::Vector3d(p.x(), 1.3 * p.y(), 0.8 * p.z());
    V.row(v) = q.transpose();
    W.row(v) = Eigen::RowVector3d(-2 * q.y(), 2 * q.x(), 2 * q.z() + 5);  // a quarter turn, twice the size
  }
  return {Mesh(V, sphere.F()), Mesh(W, sphere.F())};
}

TEST(Cli, CorrespondWritesTheMapAndItsFiles) {
  test::TempDir dir;
  const auto [a, b] = blobPair();
  writeMesh(dir.file("a.off"), a);
  writeMesh(dir.file("b.obj"), b);
  const std::string out = dir.file("corr");
  const CliRun r = run("correspond " + dir.file("a.off") + " " + dir.file("b.obj") + " --samples 40 --out " + out);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("hyper-patches"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("extension:      "), std::string::npos) << r.out;
  for (const char* f : {"correspondence.json", "map.txt", "map_extended.txt", "source.ply", "target.ply"}) {
    EXPECT_TRUE(std::filesystem::exists(out + "/" + f)) << f;
  }
  // map.txt: one line per source vertex; the copy has the same ids, so mapped lines name their
  // own vertex or a neighbour of it.
  std::ifstream in(out + "/map.txt");
  std::vector<int> map;
  for (int v; in >> v;) map.push_back(v);
  ASSERT_EQ(map.size(), static_cast<std::size_t>(a.numVertices()));
  int mapped = 0, near = 0;
  const double edge = (a.V().row(a.F()(0, 0)) - a.V().row(a.F()(0, 1))).norm();
  for (std::size_t v = 0; v < map.size(); ++v) {
    if (map[v] < 0) continue;
    ASSERT_LT(map[v], a.numVertices());
    ++mapped;
    near += (a.V().row(map[v]) - a.V().row(static_cast<int>(v))).norm() < 2.5 * edge ? 1 : 0;
  }
  EXPECT_GT(mapped, a.numVertices() / 2);
  EXPECT_GT(near, 9 * mapped / 10);
  // map_extended.txt: the same lines where map.txt maps, and the extension's images elsewhere.
  std::ifstream inExtended(out + "/map_extended.txt");
  std::vector<int> extendedMap;
  for (int v; inExtended >> v;) extendedMap.push_back(v);
  ASSERT_EQ(extendedMap.size(), map.size());
  int extended = 0, extendedNear = 0;
  for (std::size_t v = 0; v < map.size(); ++v) {
    if (map[v] >= 0) {
      EXPECT_EQ(extendedMap[v], map[v]) << v;
    } else if (extendedMap[v] >= 0) {
      ++extended;
      extendedNear += (a.V().row(extendedMap[v]) - a.V().row(static_cast<int>(v))).norm() < 2.5 * edge ? 1 : 0;
    }
  }
  const nlohmann::json j = nlohmann::json::parse(readFileBytes(out + "/correspondence.json"));
  EXPECT_EQ(j["mapped"].get<int>(), mapped);
  EXPECT_EQ(j["mapped_extended"].get<int>(), mapped + extended);
  EXPECT_EQ(j["extension"]["extended"].get<int>(), extended);
  // The vertices inside the structure are placed by multilateration too, at surface points.
  EXPECT_TRUE(j["parameters"]["multilaterate_structure"].get<bool>());
  EXPECT_TRUE(j["parameters"]["sub_vertex"].get<bool>());
  EXPECT_GT(j["extension"]["replaced"].get<int>(), 0);
  EXPECT_LE(j["extension"]["replaced"].get<int>(), mapped);
  EXPECT_GE(extendedNear, 9 * extended / 10);  // this blob's structure covers most or all of it
  EXPECT_TRUE(j["parameters"]["extend_map"].get<bool>());
  EXPECT_EQ(j["parameters"]["extension_radius"].get<double>(), 4.0);
  for (const char* k : {"hyper_vertices", "hyper_patches", "coverage", "rounds", "timings", "parameters"}) {
    EXPECT_TRUE(j.contains(k)) << k;
  }
  EXPECT_EQ(j["source"]["vertices"].get<int>(), a.numVertices());
  EXPECT_FALSE(j["rounds"].empty());
  EXPECT_TRUE(j["rounds"][0]["lp"].contains("integral"));
  EXPECT_TRUE(j["rounds"][0]["landmarks"].contains("freed"));
  EXPECT_GT(j["rounds"][0]["landmarks"]["made"].get<int>(), 0);
  EXPECT_EQ(j["parameters"]["consensus_radius"].get<double>(), 4.0);
  // The consensus test's distances: the first query of each shape is met in the middle.
  for (const char* side : {"source", "target"}) {
    const nlohmann::json& c = j["consensus_distances"][side];
    EXPECT_GE(c["queries"].get<int>(), 1) << side;
    EXPECT_GE(c["met"].get<int>(), 1) << side;
    EXPECT_LE(c["met"].get<int>(), c["queries"].get<int>()) << side;
    EXPECT_GE(c["single_runs"].get<int>(), 0) << side;
  }
  EXPECT_EQ(loadMesh(out + "/target.ply").mesh.numFaces(), b.numFaces());
  // The consensus radius: 0 turns the test off; a negative or non-numeric one is bad input.
  const CliRun off = run("correspond " + dir.file("a.off") + " " + dir.file("b.obj") +
                         " --samples 40 --consensus 0 --out " + dir.file("off"));
  ASSERT_EQ(off.code, 0) << off.err;
  const nlohmann::json jo = nlohmann::json::parse(readFileBytes(dir.file("off") + "/correspondence.json"));
  EXPECT_EQ(jo["parameters"]["consensus_radius"].get<double>(), 0.0);
  for (const auto& round : jo["rounds"]) EXPECT_EQ(round["landmarks"]["freed"].get<int>(), 0);
  EXPECT_GT(jo["rounds"][0]["landmarks"]["made"].get<int>(), 0);
  // Uniqueness cells: the default Poisson-disk sample (0.25 d_s) gives the first round fewer rows
  // than every face (--cell-spacing 0) does; the first round is `off`'s, as the consensus test
  // only acts after it.
  EXPECT_EQ(jo["parameters"]["cell_spacing"].get<double>(), 0.25);
  const CliRun cells =
      run("correspond " + dir.file("a.off") + " " + dir.file("b.obj") +
          " --samples 40 --iterations 1 --cell-spacing 0 --no-component-consensus --consensus-loosen 1 --out " +
          dir.file("cells"));
  ASSERT_EQ(cells.code, 0) << cells.err;
  const nlohmann::json jc = nlohmann::json::parse(readFileBytes(dir.file("cells") + "/correspondence.json"));
  EXPECT_EQ(jc["parameters"]["cell_spacing"].get<double>(), 0.0);
  // The component test: on by default, off by its flag, and off with the pruning.
  EXPECT_TRUE(j["parameters"]["component_consensus"].get<bool>());
  EXPECT_EQ(j["parameters"]["consensus_loosen_factor"].get<double>(), 2.0);
  EXPECT_TRUE(j["rounds"][0].contains("consensus_loosened"));
  EXPECT_EQ(jc["parameters"]["consensus_loosen_factor"].get<double>(), 1.0);
  EXPECT_FALSE(jc["parameters"]["component_consensus"].get<bool>());
  EXPECT_FALSE(jo["parameters"]["component_consensus"].get<bool>());
  EXPECT_EQ(jc["rounds"][0]["hyper_patches"].get<int>(), jo["rounds"][0]["hyper_patches"].get<int>());
  EXPECT_GT(jc["rounds"][0]["lp"]["constraints"].get<int>(), jo["rounds"][0]["lp"]["constraints"].get<int>());
  const CliRun badCells = run("correspond " + dir.file("a.off") + " " + dir.file("b.obj") + " --cell-spacing -1");
  EXPECT_EQ(badCells.code, 2) << badCells.err;
  EXPECT_NE(badCells.err.find("--cell-spacing"), std::string::npos) << badCells.err;
  // The rounding batch is recorded; one patch per re-solve takes at least as many steps as the
  // default 64; 0 is bad input.
  EXPECT_EQ(jo["parameters"]["rounding_batch"].get<int>(), 64);
  EXPECT_EQ(jo["parameters"]["lp_method"].get<std::string>(), "idiot");
  EXPECT_TRUE(jo["parameters"]["grow_batch"].get<bool>());
  EXPECT_TRUE(jo["parameters"]["presolve_resolves"].get<bool>());
  // The pruning: on by default, and the structure written is one round's selection less its pruned
  // hyper-patches; with --consensus 0 it is off, and recorded so.
  EXPECT_TRUE(j["parameters"]["prune_inconsistent"].get<bool>());
  bool oneRound = false;
  for (const auto& round : j["rounds"]) {
    EXPECT_LE(round["pruned"].get<int>(), round["selected"].get<int>());
    oneRound = oneRound ||
               round["selected"].get<int>() - round["pruned"].get<int>() == static_cast<int>(j["hyper_patches"].size());
  }
  EXPECT_TRUE(oneRound);
  EXPECT_FALSE(jo["parameters"]["prune_inconsistent"].get<bool>());
  for (const auto& round : jo["rounds"]) EXPECT_EQ(round["pruned"].get<int>(), 0);
  const CliRun single = run("correspond " + dir.file("a.off") + " " + dir.file("b.obj") +
                            " --samples 40 --iterations 1 --rounding-batch 1 --no-prune --out " + dir.file("single"));
  ASSERT_EQ(single.code, 0) << single.err;
  const nlohmann::json js = nlohmann::json::parse(readFileBytes(dir.file("single") + "/correspondence.json"));
  EXPECT_EQ(js["parameters"]["rounding_batch"].get<int>(), 1);
  EXPECT_FALSE(js["parameters"]["prune_inconsistent"].get<bool>());
  EXPECT_EQ(js["rounds"][0]["pruned"].get<int>(), 0);
  EXPECT_GE(js["rounds"][0]["lp"]["rounding_steps"].get<int>(), jo["rounds"][0]["lp"]["rounding_steps"].get<int>());
  const CliRun badBatch = run("correspond " + dir.file("a.off") + " " + dir.file("b.obj") + " --rounding-batch 0");
  EXPECT_EQ(badBatch.code, 2) << badBatch.err;
  EXPECT_NE(badBatch.err.find("--rounding-batch"), std::string::npos) << badBatch.err;
  for (const char* bad : {"-1", "nan", "x"}) {
    const CliRun b2 = run("correspond " + dir.file("a.off") + " " + dir.file("b.obj") + " --consensus " + bad);
    EXPECT_EQ(b2.code, 2) << bad << ": " << b2.err;
    EXPECT_NE(b2.err.find("--consensus"), std::string::npos) << b2.err;
  }

  // --no-extend: map_extended.txt is map.txt; a radius out of range is bad input. The vertices
  // inside are placed by multilateration unless --no-multilaterate-structure.
  EXPECT_GT(js["extension"]["replaced"].get<int>(), 0);
  const CliRun noExtend = run("correspond " + dir.file("a.off") + " " + dir.file("b.obj") +
                              " --samples 40 --iterations 1 --no-extend --no-multilaterate-structure --no-sub-vertex "
                              "--out " +
                              dir.file("plain"));
  ASSERT_EQ(noExtend.code, 0) << noExtend.err;
  EXPECT_EQ(readFileBytes(dir.file("plain") + "/map_extended.txt"), readFileBytes(dir.file("plain") + "/map.txt"));
  const nlohmann::json jn = nlohmann::json::parse(readFileBytes(dir.file("plain") + "/correspondence.json"));
  EXPECT_FALSE(jn["parameters"]["extend_map"].get<bool>());
  EXPECT_EQ(jn["extension"]["extended"].get<int>(), 0);
  EXPECT_FALSE(jn["parameters"]["multilaterate_structure"].get<bool>());
  EXPECT_FALSE(jn["parameters"]["sub_vertex"].get<bool>());
  EXPECT_EQ(jn["extension"]["replaced"].get<int>(), 0);
  for (const char* flag :
       {"--multilaterate-structure=maybe", "--sub-vertex=maybe", "--consensus-loosen 0.5", "--consensus-loosen nan"}) {
    const CliRun b4 = run("correspond " + dir.file("a.off") + " " + dir.file("b.obj") + " " + flag);
    EXPECT_EQ(b4.code, 2) << flag << ": " << b4.err;
  }
  for (const char* bad : {"0", "-2", "nan"}) {
    const CliRun b3 = run("correspond " + dir.file("a.off") + " " + dir.file("b.obj") + " --extension-radius " + bad);
    EXPECT_EQ(b3.code, 2) << bad << ": " << b3.err;
    EXPECT_NE(b3.err.find("--extension-radius"), std::string::npos) << b3.err;
  }

  const CliRun json =
      run("correspond " + dir.file("a.off") + " " + dir.file("b.obj") + " --samples 40 --iterations 1 --json");
  ASSERT_EQ(json.code, 0) << json.err;
  EXPECT_TRUE(nlohmann::json::parse(json.out).contains("counts"));
}

TEST(Cli, EvalCorrespondenceScoresEveryPairBesideThePeers) {
  test::TempDir dir;
  const std::string data = dir.file("blobs");
  std::filesystem::create_directories(data);
  const auto [a, b] = blobPair();
  writeMesh(data + "/a.off", a);
  writeMesh(data + "/b.off", b);
  writeTextFileAtomically(data + "/pairs.txt", "a b\n\nb a\n");
  writeTextFileAtomically(dir.file("peer_results.csv"),
                          "dataset,source,target,method,mean_error,frac_under_0.25,samples\n"
                          "blobs,a,b,some_peer,0.05000,0.9000,1024\nblobs,b,a,some_peer,0.07000,0.8000,1024\n");
  const std::string out = dir.file("eval");
  const CliRun r = run("eval correspondence " + data + " --samples 40 --eval-samples 200 --out " + out + " --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["dataset"], "blobs");
  ASSERT_EQ(j["pairs"].size(), 2U);
  for (const auto& p : j["pairs"]) {
    EXPECT_EQ(p["error"], "");
    EXPECT_EQ(p["samples"].get<int>(), 200);
    EXPECT_GT(p["mapped"].get<int>(), 100);
    EXPECT_LT(p["mean_error"].get<double>(), 0.03);  // geodesic, relative to sqrt(area)
    EXPECT_GT(p["frac_under_0.25"].get<double>(), 0.5);
    // The extended map keeps the structure's samples and adds its own.
    EXPECT_GE(p["extended_frac_under_0.25"].get<double>(), p["frac_under_0.25"].get<double>());
    EXPECT_LE(p["mapped"].get<int>() + p["extended"].get<int>(), 200);
    EXPECT_LT(p["extended_mean_error"].get<double>(), 0.05);
  }
  const std::string md = readFileBytes(out + "/summary.md");
  EXPECT_NE(md.find("nrg (hyper-patches) |"), std::string::npos) << md;
  EXPECT_NE(md.find("nrg (hyper-patches, extended map) |"), std::string::npos) << md;
  EXPECT_NE(md.find("some_peer (2 pairs) | 0.0600 | 0.850"), std::string::npos) << md;
  const std::string csv = readFileBytes(out + "/summary.csv");
  EXPECT_NE(csv.find("blobs,a,b,nrg,"), std::string::npos) << csv;
  EXPECT_NE(csv.find("blobs,a,b,nrg_extended,"), std::string::npos) << csv;
  EXPECT_NE(csv.find("blobs,b,a,some_peer,0.07000"), std::string::npos) << csv;
  std::ifstream pair(out + "/pairs/a-b.csv");
  int lines = 0;
  for (std::string line; std::getline(pair, line);) {
    if (lines++ == 0) {
      EXPECT_EQ(line, "sample,source_vertex,mapped_vertex,error,in_structure");
    }
  }
  EXPECT_EQ(lines, 201);
  // A manifest passes the correspondence options to its jobs; a bad consensus radius exits 2.
  const std::string manifest = dir.file("corr.jsonl");
  const CliRun m =
      run("eval correspondence " + data +
          " --samples 40 --consensus 2.5 --cell-spacing 0.3 --rounding-batch 8 --no-prune --no-component-consensus "
          "--no-sub-vertex --consensus-loosen 1.5 --extension-radius 3 --manifest " +
          manifest);
  ASSERT_EQ(m.code, 0) << m.err;
  std::istringstream jobs(readFileBytes(manifest));
  int jobCount = 0;
  for (std::string line; std::getline(jobs, line);) {
    const nlohmann::json job = nlohmann::json::parse(line);
    EXPECT_EQ(job["options"]["samples"].get<int>(), 40);
    EXPECT_EQ(job["options"]["consensus"].get<double>(), 2.5);
    EXPECT_EQ(job["options"]["cell-spacing"].get<double>(), 0.3);
    EXPECT_EQ(job["options"]["rounding-batch"].get<int>(), 8);
    EXPECT_FALSE(job["options"]["prune"].get<bool>());  // one key, run as --prune=false
    EXPECT_FALSE(job["options"].contains("no-prune"));
    EXPECT_FALSE(job["options"]["component-consensus"].get<bool>());
    EXPECT_TRUE(job["options"]["multilaterate-structure"].get<bool>());
    EXPECT_FALSE(job["options"]["sub-vertex"].get<bool>());
    EXPECT_EQ(job["options"]["consensus-loosen"].get<double>(), 1.5);
    EXPECT_EQ(job["options"]["extension-radius"].get<double>(), 3.0);
    ++jobCount;
  }
  EXPECT_EQ(jobCount, 2);
  const CliRun badConsensus = run("eval correspondence " + data + " --consensus -1");
  EXPECT_EQ(badConsensus.code, 2);
  EXPECT_NE(badConsensus.err.find("--consensus"), std::string::npos) << badConsensus.err;
  // A mesh that pairs.txt names but the folder lacks is found before any pair runs.
  writeTextFileAtomically(data + "/pairs.txt", "a b\na missing\n");
  const CliRun missing = run("eval correspondence " + data);
  EXPECT_EQ(missing.code, 2);
  EXPECT_NE(missing.err.find("missing.off: no such mesh"), std::string::npos) << missing.err;
  // A pairs.txt line that is not "source target", and a missing folder.
  writeTextFileAtomically(data + "/pairs.txt", "a b c\n");
  EXPECT_EQ(run("eval correspondence " + data).code, 2);
  EXPECT_EQ(run("eval correspondence " + dir.file("none")).code, 2);
}

TEST(Cli, CorrespondRejectsBadInput) {
  test::TempDir dir;
  writeMesh(dir.file("a.off"), makeIcosphere(1));
  EXPECT_EQ(run("correspond " + dir.file("a.off") + " " + dir.file("missing.off")).code, 2);
  EXPECT_EQ(run("correspond " + dir.file("a.off")).code, 2);
  EXPECT_EQ(run("correspond " + dir.file("a.off") + " " + dir.file("a.off") + " --partial --complete").code, 2);
  // An output folder that cannot be made is refused before the work.
  writeTextFileAtomically(dir.file("taken"), "a file\n");
  const CliRun taken = run("correspond " + dir.file("a.off") + " " + dir.file("a.off") + " --out " + dir.file("taken"));
  EXPECT_EQ(taken.code, 2);
  EXPECT_NE(taken.err.find("cannot create the folder"), std::string::npos) << taken.err;
  const CliRun many = run("correspond " + dir.file("a.off") + " " + dir.file("a.off") + " --samples 500");
  EXPECT_EQ(many.code, 2);
  EXPECT_NE(many.err.find("samples"), std::string::npos) << many.err;
}

}  // namespace
}  // namespace nrg
