// The detection score of Sec. 5 and the synthetic study's runner, table and plots.
#include "nrg/eval/synthetic_study.h"
#include "nrg/core/errors.h"
#include "nrg/eval/detection_score.h"
#include "nrg/mesh/procedural_shapes.h"
#include "nrg/structure/detect_structure.h"
#include "nrg/synth/synthetic_pattern.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace nrg {
namespace {

TEST(DetectionScore, CountsSnapsOneToOneAndMatchesPatchesByCorners) {
  const Mesh grid = makeGrid(10, 10, 10.0, 10.0);  // vertex (i, j) = j * 11 + i at (i, j)
  auto v = [](int i, int j) { return j * 11 + i; };
  const GroundTruth truth{{v(2, 2), v(4, 2), v(4, 4), v(2, 4)}, {{v(2, 2), v(4, 2), v(4, 4), v(2, 4)}}, 2.0};
  // Exact detection: ratio 1, the patch found.
  DetectionScore s = scoreDetection(grid, truth, truth.locationPoints, truth.patches);
  EXPECT_EQ(s.correct, 4);
  EXPECT_EQ(s.incorrect, 0);
  EXPECT_DOUBLE_EQ(s.ratio, 1.0);
  EXPECT_EQ(s.matchedPatches, 1);
  EXPECT_DOUBLE_EQ(s.patchPrecision, 1.0);
  EXPECT_DOUBLE_EQ(s.patchRecall, 1.0);
  // Points within 0.5 s snap (one per true element); farther ones and a second point near the
  // same element are incorrect: (3 − 3) / 4.
  const std::vector<int> detected = {v(3, 2) /* 1 from (2,2) and (4,2) */, v(4, 4), v(2, 5), v(2, 4), v(8, 8), v(9, 9)};
  s = scoreDetection(grid, truth, detected, {{v(3, 2), v(4, 4), v(2, 4), v(8, 8)}});
  EXPECT_EQ(s.detected, 6);
  EXPECT_EQ(s.correct, 3);  // v(3,2) → one of the two, v(4,4), v(2,4); v(2,5) loses to v(2,4)
  EXPECT_EQ(s.incorrect, 3);
  EXPECT_DOUBLE_EQ(s.ratio, 0.0);
  EXPECT_EQ(s.matchedPatches, 0);
  EXPECT_DOUBLE_EQ(s.patchRecall, 0.0);
  EXPECT_THROW((void)scoreDetection(grid, {{1000}, {}, 1.0}, {}, {}), InvalidInputError);
  EXPECT_THROW((void)scoreDetection(grid, {{1}, {}, 0.0}, {}, {}), InvalidInputError);
}

TEST(SyntheticStudy, RunsScoresAndPlots) {
  SyntheticStudyOptions o;
  o.genera = {1};
  o.lattices = {SyntheticLattice::Quad};
  o.tests = "a";
  o.deltas = {0.0, 0.2};
  o.patterns = 1;
  o.refinement = 8;
  o.patternGiven = true;  // detected as quads only
  int calls = 0;
  o.progress = [&](int done, int total) {
    ++calls;
    EXPECT_LE(done, total);
  };
  const SyntheticStudy study = runSyntheticStudy(o);
  ASSERT_EQ(study.runs.size(), 2U);
  EXPECT_EQ(calls, 2);
  for (const SyntheticRunRecord& r : study.runs) {
    EXPECT_TRUE(r.error.empty()) << r.error;
    EXPECT_EQ(r.score.truth, 64);
    EXPECT_EQ(r.samples, 128);
    EXPECT_GT(r.score.detected, 0);
    EXPECT_LE(r.score.ratio, 1.0);
    EXPECT_EQ(r.score.correct + r.score.incorrect, r.score.detected);
    EXPECT_EQ(r.detectedPattern, "quad");
  }
  const std::vector<double> m = meanRatios(study, SyntheticLattice::Quad, 'a', o.deltas);
  EXPECT_DOUBLE_EQ(m[0], study.runs[0].score.ratio);
  EXPECT_TRUE(std::isnan(meanRatios(study, SyntheticLattice::Tri, 'a', o.deltas)[0]));
  const std::string csv = syntheticStudyCsv(study);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 3);
  EXPECT_EQ(csv.rfind("genus,pattern,test,delta", 0), 0U);
  const std::string svg = syntheticStudySvg(study, o.deltas);
  EXPECT_EQ(svg.rfind("<svg", 0), 0U);
  EXPECT_NE(svg.find(">quad</text>"), std::string::npos);
  const std::string png = syntheticStudyPng(study, o.deltas);
  EXPECT_EQ(png.substr(1, 3), "PNG");
  EXPECT_NE(png.find("IEND"), std::string::npos);
  o.tests = "z";
  EXPECT_THROW((void)runSyntheticStudy(o), InvalidInputError);
  EXPECT_THROW((void)syntheticTest('f'), InvalidInputError);
  EXPECT_DOUBLE_EQ(syntheticTest('e').crop, 0.5);
  EXPECT_DOUBLE_EQ(syntheticTest('d').noise, 0.01);
  EXPECT_DOUBLE_EQ(syntheticTest('c').minScale, 0.5);
  EXPECT_DOUBLE_EQ(syntheticTest('b').extra, 2.0);
}

}  // namespace
}  // namespace nrg

namespace nrg {
namespace {

// Every run of the study succeeded with at least this detection ratio.
void expectEveryRatioAtLeast(const SyntheticStudy& study, double least) {
  for (const SyntheticRunRecord& r : study.runs) {
    EXPECT_TRUE(r.error.empty()) << r.error;
    EXPECT_GE(r.score.ratio, least) << (r.lattice == SyntheticLattice::Tri ? "tri" : "quad") << " test " << r.test
                                    << " delta " << r.delta << ": " << r.score.correct << " correct, "
                                    << r.score.incorrect << " incorrect of " << r.score.truth;
  }
}

// The regression check of Fig. 14 on the torus: at δ = 0 and 0.1 s, with 100% extra elements (a),
// 200% (b), and 200% with scales in [0.5, 1] (c), tri and quad, the detection ratio is at least
// 0.95 in every run (measured: 1 in 11 of the 12 runs, 0.97 in one). Test (d) is the next test;
// the sphere's and plates' lattices are not yet here (#8).
TEST(SyntheticStudy, TheTorusIsDetectedAmongDistractorsAtSmallDisplacements) {
  SyntheticStudyOptions o;
  o.genera = {1};
  o.tests = "abc";
  o.deltas = {0.0, 0.1};
  o.patterns = 1;
  o.refinement = 8;
  const SyntheticStudy study = runSyntheticStudy(o);
  ASSERT_EQ(study.runs.size(), 12U);
  expectEveryRatioAtLeast(study, 0.95);
}

// A quad lattice at δ = 0.2 s among 100% extra elements. Its first quad program misses a few
// cells, where displaced elements bend the quads, and triangles through distractors cover them.
// Refined on its own, the quad structure recovers them and is kept (measured: 63 of 64 correct, 1
// incorrect); when refinement followed each round's winner, the triangles kept the torus (0.52).
TEST(SyntheticStudy, EachPatternIsRefinedOnItsOwnBeforeThePatternsCompete) {
  SyntheticStudyOptions o;
  o.genera = {1};
  o.lattices = {SyntheticLattice::Quad};
  o.tests = "a";
  o.deltas = {0.2};
  o.patterns = 1;
  const SyntheticStudy study = runSyntheticStudy(o);
  ASSERT_EQ(study.runs.size(), 1U);
  EXPECT_EQ(study.runs[0].detectedPattern, "quad");
  expectEveryRatioAtLeast(study, 0.95);
}

// A quad lattice at δ = 0.2 s among 100% extra elements, where the triangles through the
// distractors (the quads split by their diagonals, extras inside) score a higher Σ w_P · area_P
// than the quads (measured: 8.62 against 8.51). Their valences are irregular (18 units of defect
// at 55 inner points, against 3 at 48), and the choice between the patterns counts them as the
// program does, so the quads are kept (measured: ratio 0.72, 50 correct and 4 incorrect; 0.61
// with the triangles, which were kept before the valences counted).
TEST(SyntheticStudy, TheChoiceBetweenPatternsCountsTheValences) {
  SyntheticPatternOptions so = syntheticTest('a');
  so.genus = 1, so.lattice = SyntheticLattice::Quad, so.delta = 0.2, so.seed = 1003004;
  const SyntheticPattern s = makeSyntheticPattern(so);
  DetectOptions o = syntheticStudyDetectOptions();
  o.samples = s.samples;
  auto run = [&](PatternChoice choice) {
    o.pattern = choice;
    return detectStructure(s.mesh, o);
  };
  const StructureResult tri = run(PatternChoice::Triangle), chosen = run(PatternChoice::Auto);
  EXPECT_EQ(chosen.pattern, "quad");
  EXPECT_GT(tri.regularity, chosen.regularity);
  std::vector<std::vector<int>> patches;
  for (const StructurePatch& p : chosen.patches) patches.push_back(p.corners);
  const DetectionScore score =
      scoreDetection(s.mesh, {s.locationPoints, s.patches, s.spacing}, chosen.locationPoints, patches);
  EXPECT_GE(score.ratio, 0.65) << score.correct << " correct, " << score.incorrect << " incorrect";
}

// Test (d) adds normal noise of 1% of the bounding-box diagonal (about 1.1 mesh edges at the
// study's refinement 12): exact geodesics zig-zag and the HKS is noisy. The input's roughness is
// about 0.65, over the auto threshold of 0.25, so the detection smooths the geometry first. This
// runs at the study's own refinement and seed; measured with other seeds, 2 of 12 such runs (both
// quad) gave 0.906, with 3 and 5 incorrect points.
TEST(SyntheticStudy, TheNoisyTorusIsDetectedAfterAutomaticSmoothing) {
  SyntheticStudyOptions o;
  o.genera = {1};
  o.tests = "d";
  o.deltas = {0.0, 0.1};
  o.patterns = 1;
  const SyntheticStudy study = runSyntheticStudy(o);
  ASSERT_EQ(study.runs.size(), 4U);
  expectEveryRatioAtLeast(study, 0.95);
  // Without the smoothing the same first run loses the lattice (measured: 0.23).
  o.detect.smoothing = 0;
  o.deltas = {0.0};
  o.lattices = {SyntheticLattice::Tri};
  const SyntheticStudy raw = runSyntheticStudy(o);
  ASSERT_EQ(raw.runs.size(), 1U);
  EXPECT_LT(raw.runs[0].score.ratio, 0.5);
}

TEST(SyntheticStudy, RunsCsvRoundTripsAndTheManifestCoversEverySetting) {
  SyntheticStudy study;
  for (const char t : {'a', 'b'}) {
    for (int p = 0; p < 2; ++p) {
      SyntheticRunRecord r;
      r.genus = 1, r.lattice = SyntheticLattice::Tri, r.test = t, r.delta = 0.125, r.pattern = p, r.seed = 7 + p;
      r.vertices = 1000, r.samples = 90;
      r.score.truth = 30, r.score.detected = 31, r.score.correct = 25, r.score.incorrect = 6;
      r.score.ratio = 19.0 / 30.0;
      r.score.truePatches = 60, r.score.detectedPatches = 50, r.score.matchedPatches = 45;
      r.score.patchPrecision = 0.9, r.score.patchRecall = 0.75;
      r.detectedPattern = "tri", r.seconds = 1.5;
      if (p == 1) r.error = "a message, with a comma";
      study.runs.push_back(r);
    }
  }
  std::vector<SyntheticRunRecord> back = parseSyntheticStudyCsv(syntheticStudyCsv(study));
  ASSERT_EQ(back.size(), 4U);
  for (std::size_t k = 0; k < back.size(); ++k) {
    EXPECT_EQ(back[k].test, study.runs[k].test);
    EXPECT_EQ(back[k].seed, study.runs[k].seed);
    EXPECT_EQ(back[k].pattern, study.runs[k].pattern);
    EXPECT_EQ(back[k].score.ratio, study.runs[k].score.ratio);  // exact: written with 17 digits
    EXPECT_EQ(back[k].score.correct, 25);
    EXPECT_EQ(back[k].error, study.runs[k].error);
  }
  std::reverse(back.begin(), back.end());
  sortSyntheticRuns(back);
  EXPECT_EQ(back[0].test, 'a');
  EXPECT_EQ(back[1].pattern, 1);
  EXPECT_THROW((void)parseSyntheticStudyCsv("not,a,header\n"), InvalidInputError);
  EXPECT_THROW((void)parseSyntheticStudyCsv(syntheticStudyCsv(study) + "1,tri,a\n"), InvalidInputError);

  SyntheticStudyOptions o;
  o.genera = {0, 1};
  o.tests = "ab";
  o.deltas = {0, 0.1, 0.2};
  o.patterns = 3;
  const std::string m = syntheticStudyManifest(o);
  EXPECT_EQ(std::count(m.begin(), m.end(), '\n'), 2 * 2 * 2 * 3);
  EXPECT_NE(m.find(R"({"command":"eval synthetic","id":"g1-quad-b-d0.2","options":{"deltas":[0.2],"genus":[1],)"
                   R"("pattern":"quad","patterns":3,"tests":"b"}})"),
            std::string::npos)
      << m;
  o.seed = 5;
  EXPECT_THROW((void)syntheticStudyManifest(o), InvalidInputError);
}

}  // namespace
}  // namespace nrg
