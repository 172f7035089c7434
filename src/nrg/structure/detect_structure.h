// Near-regular structure detection (Sec. 3 and 4.1): samples, candidate patches of both patterns,
// the LP of eq. 14 (or eq. 11) and progressive refinement of the samples, run separately per
// pattern, then the per-component choice between triangles and quads (Fig. 9).
#pragma once

#include "nrg/geodesic/surface_point.h"
#include "nrg/lp/patch_selection_program.h"
#include "nrg/lp/patch_selection_solver.h"
#include "nrg/mesh/mesh.h"
#include "nrg/patch/candidate_patches.h"
#include "nrg/spectral/hks_samples.h"

#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace nrg {

/// Which patch patterns to detect.
enum class PatternChoice {
  /// both, each refined on its own, keeping per connected component of the final structures the
  /// one with the higher regularity Σ w_P · area_P less λ_v × its mean patch area per unit of
  /// valence defect (eq. 8) at its inner points; near ties go to the pattern whose patches use
  /// more location points (see the README)
  Auto,
  Triangle,  ///< 3-cycles only
  Quad,      ///< 4-cycles only
};

/// Options of detectStructure(). Lengths are absolute (mesh units) unless stated.
struct DetectOptions {
  std::vector<int> samples;     ///< sample vertices; empty takes the HKS extrema (hksSamples)
  HksSampleOptions hksSamples;  ///< how the HKS extrema are found when `samples` is empty
  PatternChoice pattern = PatternChoice::Auto;
  SelectionMode mode = SelectionMode::Partial;  ///< eq. 14 (partial) or eq. 11 (complete)
  double spacing = 0;                           ///< d_s; 0 estimates it from all samples
  double maxDistanceFactor = 3;                 ///< d_max = this × d_s (the paper's 3)
  double maxDistance = 0;                       ///< d_max; overrides the factor when > 0
  int maxIterations = 3;                        ///< progressive refinement rounds per pattern (Sec. 4.1), at least 1
  /// Taubin λ|μ pairs (computeTaubinSmoothing) applied to a copy of the geometry before any
  /// stage, for noisy scans: per-vertex noise bends the exact geodesics and their corner angles,
  /// and makes the HKS noisy. 0 measures the input as it is; -1 (auto) smooths by
  /// `autoSmoothingIterations` pairs when meshRoughness() of the input exceeds
  /// `autoSmoothingRoughness`. The result keeps the input's vertex and face ids, but its
  /// lengths, areas and angles are those of the smoothed surface, and its curves are the smoothed
  /// surface's geodesics, drawn on the input through their surface points.
  int smoothing = -1;
  /// The meshRoughness() above which auto smoothing applies. Measured: at most 0.075 on the
  /// shared meshes and 0.056 on the clean synthetic patterns (0.18 on a coarse creased surface),
  /// 0.46–0.65 with the synthetic study's 1% noise.
  double autoSmoothingRoughness = 0.25;
  /// The pairs auto smoothing runs (about √N mean edge lengths of reach). Each pair averages
  /// white noise over more vertices whatever the resolution; 10 to 30 detect the synthetic
  /// study's noisy lattices, 30 starts to bend coarse ones.
  int autoSmoothingIterations = 16;
  /// After those pairs, when meshRoughness() of the smoothed copy is still above this, auto
  /// smoothing runs more: N = autoSmoothingIterations × (roughness left / this)³ pairs in all, at
  /// most autoSmoothingMaxIterations (0 turns it off). Stronger noise leaves more of itself at the
  /// pattern's scale, where each pair averages less of it. Set on the synthetic study's 1% noise
  /// (the noise grows with the bounding box, the spacing does not): 16 pairs left 0.021–0.022 on
  /// the torus, 0.033 on the genus-2 chain of tori and 0.044 on genus 3; genus 2's quads (test
  /// (d), δ = 0) scored 0.11 after 16 pairs, 0.92 after 32–36 and 1.00 after 48–64, genus 3's
  /// 0.20, 0.91 after 64–96 and 0.96 after 128, and the torus 1.00 after 16, 32 or 64.
  double autoSmoothingResidual = 0.022;
  int autoSmoothingMaxIterations = 128;  ///< the most pairs auto smoothing runs
  /// Fraction of the samples, most salient first, that the first round uses (1 = all). With HKS
  /// samples the order is by saliency; given samples keep the file's order.
  double initialFraction = 1.0;
  /// Refinement adds the samples whose geodesic distance to the structure's vertices is below
  /// this × the mean curve length of the structure (the paper's 2).
  double neighbourFactor = 2.0;
  HksMethod hksMethod = HksMethod::Contour;          ///< how the HKS descriptors of the edge score are computed
  int eigenpairs = 50;                               ///< their eigenpairs (HksMethod::Eigen)
  std::vector<double> hksLengths = {0.5, 1.0, 2.0};  ///< their diffusion lengths, relative to d_s
  CandidatePatchOptions patch;                       ///< corner pruning and score (pattern and descriptors set per run)
  SelectionProgramOptions program;                   ///< λ_v, λ_c, uniqueness (mode and η are set per pattern)
  SelectionSolveOptions solve;                       ///< rounding, the exact Cbc run
  bool keepPrograms = false;  ///< keep each pattern's last program in the result (for MPS export)
  int threads = 0;            ///< worker threads; 0 uses every core
  /// Called at the start of each stage with a short description (the CLI shows it on a TTY).
  std::function<void(const std::string&)> progress;
};

/// A curve of the structure.
struct StructureCurve {
  int a = -1, b = -1;     ///< end mesh vertices
  bool boundary = false;  ///< along the mesh boundary
  double length = 0;
  std::vector<SurfacePoint> points;
};

/// A patch of the structure.
struct StructurePatch {
  PatchPattern pattern = PatchPattern::Triangle;
  std::vector<int> corners;  ///< mesh vertices in loop order, inside on the left
  std::vector<int> curves;   ///< ids into StructureResult::curves, curve k joins corners k, k+1
  std::vector<int> faces;    ///< mesh faces inside, sorted
  double score = 0;          ///< w_P
  double area = 0;
  std::vector<double> cornerAngles;  ///< radians
};

/// The LP runs. The sizes, value, integrality and Cbc figures are those of each pattern's last
/// program (the one whose selection the per-component choice judged), summed over the patterns.
struct LpSummary {
  int variables = 0, constraints = 0;
  double objective = 0;         ///< sum of the relaxations' values (optima, unless `blocks` > 0)
  std::string status = "none";  ///< "optimal" when every run (of any round) was
  bool integral = true;         ///< the first relaxation of every pattern's last program was integral
  int fractional = 0;           ///< fractional patch variables of those relaxations
  double seconds = 0;           ///< LP wall time over all rounds (the patterns' programs run concurrently)
  /// The first solves of the programs, each program's own time summed over the patterns and
  /// rounds; the rest of a program's time is rounding. With concurrent programs this sum can
  /// exceed `seconds`.
  double relaxationSeconds = 0;
  int roundingSteps = 0;  ///< rounding re-solves over all rounds
  /// Blocks the programs were relaxed by, over all rounds (SelectionResult::blocks summed; 0:
  /// every program was solved whole).
  int blocks = 0;
  /// A program whose block split was measured (see SelectionSolveOptions::maxBlockOverlap).
  struct BlockSplit {
    int round = 0;
    PatchPattern pattern = PatchPattern::Triangle;
    int candidates = 0;
    double overlap = 0;  ///< SelectionResult::blockOverlap
    int blocks = 0;      ///< 0 when the overlap was over the limit and the program was solved whole
  };
  std::vector<BlockSplit> blockSplits;  ///< every such program, over all rounds
  /// One solved program (one pattern of one round).
  struct Program {
    int round = 0;
    PatchPattern pattern = PatchPattern::Triangle;
    int candidates = 0;  ///< candidate patches (the program's patch columns)
    int variables = 0, constraints = 0;
    double objective = 0;   ///< its relaxation's value (SelectionResult::objective)
    bool integral = false;  ///< its first relaxation was integral (no rounding was needed)
    int fractional = 0;     ///< fractional patch variables of that relaxation
    int roundingSteps = 0;  ///< its rounding re-solves
    int selected = 0;       ///< patches its solution selects (rounded, or Cbc's when exact)
    int kept = 0;           ///< of those, the patches in the final structure (0 unless it is its pattern's last)
    double seconds = 0;     ///< its own wall time: relaxation, rounding and any Cbc run
  };
  std::vector<Program> programs;  ///< every program solved, over all rounds, in order
  int solves = 0;                 ///< programs solved over all rounds
  bool exactRun = false;          ///< Cbc ran for a pattern's last program (then the gap below is meaningful)
  double integralityGap = 0;      ///< the largest gap of those Cbc runs
};

/// The detected structure with its diagnostics.
struct StructureResult {
  std::string pattern = "none";        ///< "tri", "quad", "mixed", or "none" when empty
  std::vector<int> locationPoints;     ///< mesh vertices of the structure (patch corners), sorted
  std::vector<StructureCurve> curves;  ///< the curves of the selected patches
  std::vector<StructurePatch> patches;
  std::vector<int> inputSamples;  ///< every sample (mesh vertices)
  /// the samples of the last round of each pattern whose structure was kept (of every pattern
  /// when none was), sorted
  std::vector<int> activeSamples;
  double spacing = 0, maxDistance = 0;
  double regularity = 0;            ///< Σ w_P · area_P of the selected patches
  double roughness = 0;             ///< meshRoughness() of the input
  int smoothingIterations = 0;      ///< Taubin pairs applied to the geometry (0: none)
  double smoothedRoughness = 0;     ///< meshRoughness() of the smoothed copy (0 when none was made)
  int iterations = 0;               ///< rounds run (by the pattern that ran most)
  bool converged = false;           ///< every pattern's last round changed neither its structure nor its samples
  std::size_t candidates = 0;       ///< candidate patches of each pattern's last round, summed
  std::size_t candidateCurves = 0;  ///< distinct candidate curves of the patterns' last rounds
  LpSummary lp;
  std::vector<std::pair<std::string, double>> timings;            ///< stage → seconds, in order
  std::vector<std::pair<PatchPattern, IntegerProgram>> programs;  ///< with keepPrograms
};

/// Detects the near-regular structure. Throws InvalidInputError for bad options or samples, or
/// when no samples can be found; SolverError when an LP fails. An empty structure is a result,
/// not an error (pattern "none").
[[nodiscard]] StructureResult detectStructure(const Mesh& mesh, const DetectOptions& options = {});

}  // namespace nrg
