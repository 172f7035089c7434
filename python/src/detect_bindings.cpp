// The Python bindings of sample points (HKS extrema, Sec. 4.1) and structure detection (Sec. 3
// and 4.1 of Huang, Guibas & Mitra 2014): samples(), detect(), Structure and their Options classes.
#include "arrays.h"
#include "bindings.h"
#include "options.h"

#include "nrg/edit/edit_check.h"
#include "nrg/edit/row_removal.h"
#include "nrg/edit/texel_swap.h"
#include "nrg/structure/detect_structure.h"
#include "nrg/structure/structure_output.h"
#include "nrg/texel/texel_output.h"
#include "nrg/view/structure_view.h"

#include <algorithm>
#include <memory>
#include <set>

namespace nrg::python {

namespace {

/// A detected structure: the result, the mesh it refers to, and its structure.json.
struct Structure {
  std::shared_ptr<const LoadedMesh> mesh;
  StructureResult result;
  nlohmann::json parameters;
  nlohmann::json json;
};

/// The keys of structure.json, each an attribute of Structure.
const char* const kStructureKeys[] = {"mesh",      "pattern",    "location_points", "curves",    "patches",
                                      "samples",   "lp",         "iterations",      "converged", "regularity",
                                      "smoothing", "candidates", "timings",         "parameters"};

std::vector<int> toMeshSamples(const LoadedMesh& m, const std::vector<std::int64_t>& ids) {
  std::vector<int> out;
  std::set<int> seen;
  for (const std::int64_t id : ids) {
    const int v = meshVertexOf(m, id, "sample");
    if (!seen.insert(v).second) throw InvalidInputError("sample " + std::to_string(id) + " is listed twice");
    out.push_back(v);
  }
  return out;
}

template <class T>
T withOptions(const OptionsClass<T>& cls, const py::object& options, const py::kwargs& kwargs) {
  T o = optionsFrom(cls, options, "options");
  cls.apply(o, kwargs);
  return o;
}

// A texels() dict back as the TexelResult it came from, for `structure`'s mesh.
TexelResult texelsFromDict(const Structure& s, const py::dict& d) {
  py::dict plain;
  for (const auto& [key, value] : d) {
    const std::string k = py::str(key);
    if (k != "base_V" && k != "base_F") plain[key] = value;
  }
  if (!d.contains("base_V") || !d.contains("base_F"))
    throw InvalidInputError("texels: not a dict of nrg.texels() (no base_V, base_F)");
  const std::string text = py::str(py::module_::import("json").attr("dumps")(plain));
  TexelResult r = texelsFromJson(nlohmann::json::parse(text), *s.mesh, "texels");
  r.baseV = toPositions(d["base_V"], "base_V");
  r.baseF = toFaces(d["base_F"], "base_F");
  return r;
}

// An edited surface as a dict: V, F (the structure's mesh ids) and the check's numbers; raises
// InvalidInputError, as nrg edit refuses, when the check fails.
py::dict editedSurface(const LoadedMesh& m, const Positions& V, const Faces& F) {
  const EditCheck c = checkEditedSurface(m.mesh, V, F, "the edited surface");
  if (!c.ok) throw InvalidInputError(c.message);
  py::dict d;
  d["V"] = toNumpy(V.data(), {V.rows(), 3});
  py::array_t<std::int32_t> f({F.rows(), static_cast<Eigen::Index>(3)});
  std::copy_n(F.data(), f.size(), f.mutable_data());
  d["F"] = f;
  d["self_intersections"] = c.outputIntersections;
  return d;
}

py::dict replaceSummary(const LoadedMesh& m, const TexelReplaceResult& r) {
  py::dict d = editedSurface(m, r.V, m.mesh.F());
  d["edited_texels"] = r.editedTexels;
  d["free_vertices"] = r.freeVertices;
  d["matched_vertices"] = r.matchedVertices;
  d["max_displacement"] = r.maxDisplacement;
  return d;
}

}  // namespace

void bindDetection(py::module_& m) {
  OptionsClass<HksSampleOptions> hksSamples(m, "HksSampleOptions",
                                            "Options of samples(): HKS extrema as sample points.");
  hksSamples
      .choice("method", &HksSampleOptions::method,
              {{"contour", HksMethod::Contour},
               {"eigen", HksMethod::Eigen},
               {"lanczos", HksMethod::Lanczos},
               {"probing", HksMethod::Probing}},
              "How the HKS is computed: a contour integral of resolvents by selected inversion (the full expansion "
              "to about 3e-4 at any t; 0.3 s on 10k vertices, 1.6 s on 50k), the truncated eigen-expansion "
              "(inaccurate at small t when tail_weight is not small), the Lanczos Gauss rule per vertex (to about "
              "1e-4; seconds on 10k vertices, minutes on 50k) or Chebyshev probing (within 1%, slower).")
      .field("spacing", &HksSampleOptions::spacing,
             "Expected sample spacing d_s (absolute, mesh units). 0 starts from 10 x the mean edge length and "
             "re-estimates d_s from the samples `refinements` times.")
      .field("refinements", &HksSampleOptions::refinements,
             "Re-estimations of d_s (and the HKS time) when spacing = 0.")
      .field("hks_length", &HksSampleOptions::hksLength,
             "HKS time scale as a diffusion length sqrt(4t), relative to d_s: t = (hks_length * d_s)^2 / 4.")
      .field("suppression_radius", &HksSampleOptions::suppressionRadius,
             "Geodesic non-maximum suppression radius, relative to d_s.")
      .field("minima", &HksSampleOptions::minima, "Also take local minima of the HKS.")
      .field("eigenpairs", &HksSampleOptions::eigenpairs, "Eigenpairs of the HKS expansion (method 'eigen').")
      .field("threads", &HksSampleOptions::threads,
             "Worker threads for the geodesic neighbourhoods; 0 = all cores (within detect(): detect's threads).")
      .finish();

  OptionsClass<CandidatePatchOptions> patch(m, "CandidatePatchOptions",
                                            "Options of the candidate patches (Sec. 3.1) that detect() builds.");
  patch
      .field("max_corner_deviation", &CandidatePatchOptions::maxCornerDeviation,
             "Cycles with a corner angle farther than this from the regular angle (pi/3 or pi/2) are not "
             "candidates (radians; pi or more keeps every cycle).")
      .field("corner_scale", &CandidatePatchOptions::cornerScale,
             "Where corner angles look along each curve, as a fraction of its length in [0, 1]: 0 takes the "
             "geodesics' tangents (the paper's), f > 0 the chords to the curves' points at f x their length "
             "(robust to roughness at the corners).")
      .field("max_per_curve_side", &CandidatePatchOptions::maxPerCurveSide,
             "Keep a candidate only when, on each of its curves, it is among this many best-scored candidates on "
             "its side of the curve (ties kept); 0 keeps every candidate.")
      .field("singular_corners", &CandidatePatchOptions::singularCorners,
             "On a closed surface of nonzero Euler characteristic, rank a patch that scores better with one corner "
             "at the singular points' angle (a cube's 120 degrees among quads) among those at that corner instead "
             "of on its curve sides; its score stays the regular one.")
      .field("singular_min_deviation", &CandidatePatchOptions::singularMinDeviation,
             "Singular corners apply only where the singular angle is farther than this from the regular one "
             "(radians; the default pi/12 takes quads, not triangles).")
      .field("max_per_singular_corner", &CandidatePatchOptions::maxPerSingularCorner,
             "Keep a singular candidate only when it is among this many best at its singular corner (ties kept).")
      .property<double>(
          "score_sigma", [](const CandidatePatchOptions& o) { return o.scoreOptions.sigma; },
          [](CandidatePatchOptions& o, double v) { o.scoreOptions.sigma = v; },
          "Sigma of the shape score s_shape = exp(-a^2 / 2 sigma^2), a the largest corner deviation (radians).")
      .field("threads", &CandidatePatchOptions::threads, "Worker threads; 0 uses detect's `threads`.")
      .finish();

  OptionsClass<SelectionProgramOptions> program(
      m, "SelectionProgramOptions",
      "Options of the patch-selection programs (eq. 11 and 14). detect() sets the mode and the canonical valence "
      "(6 for triangles, 4 for quads) per run.");
  program
      .field("lambda_v", &SelectionProgramOptions::lambdaV,
             "lambda_v, weight of the vertex regularity term (0 turns the term and the x_v variables off).")
      .field("lambda_c", &SelectionProgramOptions::lambdaC, "lambda_c, weight of the curve term (partial mode).")
      .field("forced_defects_free", &SelectionProgramOptions::forcedDefectsFree,
             "The vertex term pays nothing for the eta chi units of valence deficit that Euler's formula forces on "
             "a lattice covering a closed surface of Euler characteristic chi > 0 (a sphere's 12 five-valent "
             "vertices; at most one per vertex; on a structure that covers only part of the surface they go to its "
             "border vertices); False charges them, as the paper's eq. 8 does.")
      .field("uniqueness_fraction", &SelectionProgramOptions::uniquenessFraction,
             "Fraction of the covered cells in the uniform sample F* of eq. 13 (partial mode).")
      .field("sample_offset", &SelectionProgramOptions::sampleOffset,
             "Offset of the stride sample F* (a seed, for reproducible variation).")
      .choice(
          "uniqueness", &SelectionProgramOptions::uniqueness,
          {{"sample", UniquenessCells::Sample}, {"sample_and_overlaps", UniquenessCells::SampleAndOverlaps}},
          "Cells with uniqueness rows in partial mode: the paper's sample F* only, or F* plus the first shared "
          "cell of every overlapping pair (then no two overlapping patches are both selected). Complete mode always "
          "uses the first covered cell of each cell group.")
      .finish();

  OptionsClass<SelectionSolveOptions> solve(m, "SelectionSolveOptions",
                                            "Options of the LP solves: Clp, rounding (Sec. 3.4), an exact Cbc run.");
  solve
      .choice(
          "method", &SelectionSolveOptions::method,
          {{"dual_simplex", LpMethod::DualSimplex}, {"barrier", LpMethod::Barrier}, {"automatic", LpMethod::Automatic}},
          "Clp's LP algorithm: the dual simplex, the barrier, or Clp's own choice from the program's shape.")
      .field("integrality_tolerance", &SelectionSolveOptions::integralityTolerance,
             "A value within this of 0 or 1 counts as integral.")
      .field("round", &SelectionSolveOptions::round, "Round a fractional solution (Sec. 3.4).")
      .field("max_rounding_steps", &SelectionSolveOptions::maxRoundingSteps, "A safety bound on rounding steps.")
      .field("rounding_batch", &SelectionSolveOptions::roundingBatch,
             "Fractional patches fixed per rounding re-solve (0: 1 with local re-solves, the paper's step; 32 "
             "with whole ones).")
      .field("grow_batch", &SelectionSolveOptions::growBatch,
             "Whole re-solves: grow each rounding batch as the paper's single steps would on the current values "
             "(from next to the selection or to the batch so far) instead of drawing it from next to the selection.")
      .field("local_rounding", &SelectionSolveOptions::localRounding,
             "Partial mode: re-solve only the fixed patches' neighbourhood after each rounding step.")
      .field("rounding_hops", &SelectionSolveOptions::roundingHops,
             "Depth of a local re-solve, in rows crossed from the fixed patches.")
      .field("decompose_above", &SelectionSolveOptions::decomposeAbove,
             "Relax a partial program with more candidates than this (default 5000) by overlapping blocks, when "
             "their overlap is at most max_block_overlap (0: never).")
      .field("max_block_overlap", &SelectionSolveOptions::maxBlockOverlap,
             "Use blocks only when their programs together hold at most this many times the columns (default 2.5; "
             "0: no limit; below 1: never).")
      .field("block_patches", &SelectionSolveOptions::blockPatches, "Candidate patches of a block's own.")
      .field("block_sweeps", &SelectionSolveOptions::blockSweeps, "Relaxation sweeps over the blocks, at most.")
      .field("exact", &SelectionSolveOptions::exact,
             "Also solve the integer program with Cbc, and use its selection when it finds one (else the rounded "
             "LP's); lp['exact'] and lp['integrality_gap'] report it.")
      .field("exact_time_limit", &SelectionSolveOptions::exactTimeLimit, "Seconds for Cbc.")
      .finish();

  OptionsClass<DetectOptions> detect(m, "DetectOptions",
                                     "Options of detect(). Lengths are absolute (mesh units) unless stated.");
  detect
      .choice("pattern", &DetectOptions::pattern,
              {{"auto", PatternChoice::Auto}, {"tri", PatternChoice::Triangle}, {"quad", PatternChoice::Quad}},
              "Patch pattern: both, each refined on its own, keeping per connected component of the final "
              "structures the one with the higher regularity; or triangles only; or quads only.")
      .choice("mode", &DetectOptions::mode,
              {{"partial", SelectionMode::Partial}, {"complete", SelectionMode::Complete}},
              "The program: partial (eq. 14) or complete (eq. 11: the structure must cover the surface).")
      .field("spacing", &DetectOptions::spacing, "d_s; 0 estimates it from all samples.")
      .field("max_distance_factor", &DetectOptions::maxDistanceFactor, "d_max = this x d_s (the paper's 3).")
      .field("max_distance", &DetectOptions::maxDistance, "d_max; overrides the factor when > 0.")
      .field("max_iterations", &DetectOptions::maxIterations,
             "Progressive refinement rounds per pattern (Sec. 4.1), at least 1.")
      .field("smoothing", &DetectOptions::smoothing,
             "Taubin smoothing pairs applied to a copy of the geometry first, for noisy scans: -1 (auto) smooths "
             "auto_smoothing_iterations pairs when the input's roughness exceeds auto_smoothing_roughness, 0 never, "
             "N always N. Ids are kept; lengths, areas and angles are the smoothed surface's.")
      .field("auto_smoothing_roughness", &DetectOptions::autoSmoothingRoughness,
             "The roughness above which auto smoothing applies (clean meshes measure 0.05-0.14).")
      .field("auto_smoothing_iterations", &DetectOptions::autoSmoothingIterations,
             "The Taubin pairs auto smoothing runs first.")
      .field("auto_smoothing_residual", &DetectOptions::autoSmoothingResidual,
             "When the roughness left after those pairs exceeds this, auto smoothing runs "
             "auto_smoothing_iterations x (left / this)^3 pairs in all (0: never more).")
      .field("auto_smoothing_max_iterations", &DetectOptions::autoSmoothingMaxIterations,
             "The most pairs auto smoothing runs.")
      .field("initial_fraction", &DetectOptions::initialFraction,
             "Fraction of the samples that the first round uses (1 = all): the most salient HKS samples, or the "
             "first of the given samples in their order.")
      .field("neighbour_factor", &DetectOptions::neighbourFactor,
             "Refinement adds the samples closer to the structure than this x its mean curve length (the paper's 2).")
      .choice("hks_method", &DetectOptions::hksMethod,
              {{"contour", HksMethod::Contour},
               {"eigen", HksMethod::Eigen},
               {"lanczos", HksMethod::Lanczos},
               {"probing", HksMethod::Probing}},
              "How the HKS descriptors of the edge score are computed (see HksSampleOptions.method).")
      .field("eigenpairs", &DetectOptions::eigenpairs,
             "Eigenpairs of the HKS descriptors of the edge score (hks_method 'eigen').")
      .field("hks_lengths", &DetectOptions::hksLengths,
             "Diffusion lengths sqrt(4t) of the HKS descriptors, relative to d_s.")
      .field("threads", &DetectOptions::threads, "Worker threads; 0 uses every core.")
      .nested("hks_samples", &DetectOptions::hksSamples, hksSamples,
              "How the HKS samples are found when none are given.")
      .nested("patch", &DetectOptions::patch, patch, "Candidate patches: corner pruning and score.")
      .nested("program", &DetectOptions::program, program, "The selection programs' weights and uniqueness cells.")
      .nested("solve", &DetectOptions::solve, solve, "Rounding and the exact Cbc run.")
      .finish();

  m.def(
      "samples",
      [hksSamples](const py::object& V, const py::object& F, const py::object& options, const py::kwargs& kwargs) {
        const HksSampleOptions o = withOptions(hksSamples, options, kwargs);
        const ArrayMesh arrays = readArrays(V, F);
        LoadedMesh mesh;
        HksSampleResult r;
        {
          py::gil_scoped_release release;
          mesh = buildArrayMesh(arrays);
          r = computeHksSamples(mesh.mesh, o);
        }
        const auto n = static_cast<py::ssize_t>(r.samples.size());
        py::array_t<std::int64_t> ids(n);
        py::array_t<bool> isMinimum(n);
        for (py::ssize_t i = 0; i < n; ++i) {
          ids.mutable_at(i) = mesh.inputVertex[static_cast<std::size_t>(r.samples[static_cast<std::size_t>(i)])];
          isMinimum.mutable_at(i) = r.isMinimum[static_cast<std::size_t>(i)] != 0;
        }
        py::dict d;
        d["samples"] = ids;
        d["saliency"] = toNumpy(r.saliency.data(), {n});
        d["is_minimum"] = isMinimum;
        d["spacing"] = r.spacing;
        d["hks_time"] = r.hksTime;
        d["tail_weight"] = r.tailWeight;
        d["hks"] = perInputVertex(mesh, r.hks, std::numeric_limits<double>::quiet_NaN());
        d["eigen_converged"] = r.eigenConverged;
        d["seconds"] = r.seconds;
        return d;
      },
      py::arg("V"), py::arg("F"), py::kw_only(), py::arg("options") = py::none(),
      ("Sample points: local maxima of the heat kernel signature by geodesic non-maximum suppression\n"
       "(Sec. 4.1), the samples `nrg samples` writes. Returns a dict: samples (vertex ids by decreasing\n"
       "saliency), saliency, is_minimum, spacing (d_s), hks_time, tail_weight (method 'eigen':\n"
       "exp(-lambda_k t), near 0 when the eigenpairs resolve t; 0 for the other methods), hks (#V,),\n"
       "eigen_converged (the HKS solver met its tolerance), seconds.\n\n"
       "options: a HksSampleOptions; any of its fields can also be given as a keyword argument:\n\n" +
       hksSamples.doc())
          .c_str());

  py::class_<Structure, std::shared_ptr<Structure>> structure(
      m, "Structure",
      "A detected near-regular structure. Its attributes are the keys of structure.json (see the\n"
      "README); each returns a fresh copy as Python lists and dicts. Vertex and face ids are those of\n"
      "the (V, F) arrays given to detect().");
  for (const char* key : kStructureKeys) {
    const std::string k = key;
    structure.def_property_readonly(
        key, [k](const Structure& s) { return toPython(s.json.at(k)); }, ("structure.json's `" + k + "`").c_str());
  }
  structure
      .def(
          "to_json",
          [](const Structure& s, const py::object& indent) {
            return s.json.dump(indent.is_none() ? -1 : indent.cast<int>());
          },
          py::arg("indent") = 1,
          "structure.json as a string; with the default indent, the text `nrg detect --out` writes (less its "
          "final newline); indent=None gives it on one line.")
      .def(
          "write",
          [](const Structure& s, const std::string& dir) {
            py::gil_scoped_release release;
            writeStructureFiles(dir, s.result, *s.mesh, s.parameters);
            if (structureViewAvailable()) (void)writeStructureView(dir);
          },
          py::arg("dir"),
          "Writes the files `nrg detect --out DIR` writes: structure.json, structure.ply (faces coloured by "
          "patch), curves.ply, samples.ply and, when built with the viewer, view.html.")
      .def("__repr__", [](const Structure& s) {
        return "<nrg.Structure " + s.result.pattern + ": " + std::to_string(s.result.patches.size()) + " patches, " +
               std::to_string(s.result.locationPoints.size()) + " location points, " +
               std::to_string(s.result.curves.size()) + " curves>";
      });

  m.def(
      "detect",
      [detect](const py::object& V, const py::object& F, const py::object& samples, const py::object& options,
               const py::kwargs& kwargs) {
        DetectOptions o = withOptions(detect, options, kwargs);
        const ArrayMesh arrays = readArrays(V, F);
        std::vector<std::int64_t> ids;
        if (!samples.is_none()) {
          ids = toIds(samples, "samples");
          if (ids.empty()) throw InvalidInputError("samples is empty: give sample vertex ids, or None for HKS samples");
        }
        auto s = std::make_shared<Structure>();
        s->parameters = detectParameters(o, "(V, F) arrays", "");
        {
          py::gil_scoped_release release;
          auto mesh = std::make_shared<LoadedMesh>(buildArrayMesh(arrays));
          s->mesh = mesh;
          o.samples = toMeshSamples(*mesh, ids);
          s->result = detectStructure(mesh->mesh, o);
          s->json = structureToJson(s->result, *mesh, s->parameters);
        }
        return s;
      },
      py::arg("V"), py::arg("F"), py::arg("samples") = py::none(), py::kw_only(), py::arg("options") = py::none(),
      ("Detects the near-regular structure (Sec. 3 and 4.1), as `nrg detect` does.\n\n"
       "samples: vertex ids of the sample points, or None for the HKS extrema (see samples()).\n"
       "Returns a Structure. An empty structure (pattern 'none') is a result, not an error. Raises\n"
       "InvalidInputError for bad arrays, samples or options, SolverError when an LP fails.\n\n"
       "options: a DetectOptions; any of its fields can also be given as a keyword argument\n"
       "(nested ones as an options object or a dict; assign lists such as hks_lengths whole, since\n"
       "the attribute returns a copy). Not exposed: the progress callback and the kept LP programs\n"
       "(`nrg detect --export-lp` writes those).\n\n" +
       detect.doc())
          .c_str());

  OptionsClass<SimilarityIcpOptions> icp(m, "SimilarityIcpOptions",
                                         "Options of the trimmed point-to-plane similarity ICP of texels().");
  icp.field("max_iterations", &SimilarityIcpOptions::maxIterations, "ICP iterations at most.")
      .field("trim_fraction", &SimilarityIcpOptions::trimFraction,
             "Each iteration keeps this fraction of the correspondences, the closest: the overlap assumed (0, 1].")
      .field("max_normal_angle", &SimilarityIcpOptions::maxNormalAngle,
             "Pairs whose normals differ by more than this are not correspondences (radians).")
      .field("tolerance", &SimilarityIcpOptions::tolerance,
             "Stop when an update moves the source by less than this, relative to its RMS radius.")
      .field("scale", &SimilarityIcpOptions::scale, "Estimate the uniform scale (else rigid motions only).")
      .field("max_step_rotation", &SimilarityIcpOptions::maxStepRotation,
             "Trust region of one step: rotation (radians).")
      .field("max_step_log_scale", &SimilarityIcpOptions::maxStepLogScale,
             "Trust region of one step: |log scale change|.")
      .field("max_scale_change", &SimilarityIcpOptions::maxScaleChange,
             "A run whose scale changes by more than this factor from its start fails (a collapsing source).")
      .field("stall_iterations", &SimilarityIcpOptions::stallIterations,
             "Stop when the residual has not improved for this many iterations; the best iterate is the answer.")
      .finish();
  OptionsClass<TexelOptions> texel(m, "TexelOptions",
                                   "Options of texels(). Lengths are relative to the spacing (the mean distance "
                                   "between neighbouring texel centres).");
  texel
      .field("region_radius", &TexelOptions::regionRadius,
             "Texel regions end at this geodesic distance from their centre (relative to the spacing).")
      .field("max_iterations", &TexelOptions::maxIterations, "Refinement rounds (the paper: steady after 3-5).")
      .field("tolerance", &TexelOptions::tolerance,
             "Rounds stop when no point of the placed base texel moves off its previous placement by more than "
             "this along the normal (relative to the spacing).")
      .field("planar_tolerance", &TexelOptions::planarTolerance,
             "Base-texel trimming: planar within this of the boundary's plane (relative to the spacing).")
      .field("scale_gain", &TexelOptions::scaleGain,
             "A texel's scale is kept only when the similarity fit's residual is below this fraction of the "
             "rigid fit's; else it is aligned rigidly.")
      .field("max_scale_refinement", &TexelOptions::maxScaleRefinement,
             "Refinement keeps each scale within this factor of the synchronized one (>= 1).")
      .field("target_radius", &TexelOptions::targetRadius,
             "Alignments target the surface within this distance of the texel centre (relative to the spacing).")
      .field("max_centre_shift", &TexelOptions::maxCentreShift,
             "A texel centre stays within this of its location point (relative to the spacing).")
      .field("fit_tolerance", &TexelOptions::fitTolerance,
             "A texel fits the base when its ICP residual is at most this fraction of the base's relief.")
      .field("threads", &TexelOptions::threads, "Worker threads; 0 uses every core.")
      .nested("icp", &TexelOptions::icp, icp, "The pairwise and base-to-surface alignments.")
      .finish();
  m.def(
      "texels",
      [texel](const Structure& s, const py::object& options, const py::kwargs& kwargs) {
        const TexelOptions o = withOptions(texel, options, kwargs);
        TexelResult r;
        nlohmann::json j;
        {
          py::gil_scoped_release release;
          std::vector<int> centres = s.result.locationPoints;
          std::vector<std::pair<int, int>> neighbours;
          for (const StructureCurve& c : s.result.curves) {
            const auto a = std::lower_bound(centres.begin(), centres.end(), c.a) - centres.begin();
            const auto b = std::lower_bound(centres.begin(), centres.end(), c.b) - centres.begin();
            neighbours.emplace_back(static_cast<int>(a), static_cast<int>(b));
          }
          if (centres.size() < 2 || neighbours.empty()) {
            throw InvalidInputError("texels need a structure: at least two location points joined by a curve");
          }
          r = extractTexels(s.mesh->mesh, centres, neighbours, o);
          j = texelsToJson(r, *s.mesh, nlohmann::json::object());
        }
        py::dict d = toPython(j);
        d["base_V"] = toNumpy(r.baseV.data(), {r.baseV.rows(), 3});
        py::array_t<std::int32_t> F({r.baseF.rows(), static_cast<Eigen::Index>(3)});
        std::copy_n(r.baseF.data(), F.size(), F.mutable_data());
        d["base_F"] = F;
        return d;
      },
      py::arg("structure"), py::kw_only(), py::arg("options") = py::none(),
      ("The texels of a detected structure (Sec. 4.1), as `nrg texels` finds them: a dict with the keys\n"
       "of texels.json (texels with faces, 4x4 transform, scale, scale_estimated, icp_residual;\n"
       "reference, neighbours, spacing, sync_residual, iterations, converged, ...) plus base_V, base_F\n"
       "(the trimmed base texel in the reference texel's frame).\n\n"
       "options: a TexelOptions; any of its fields can also be given as a keyword argument:\n\n" +
       texel.doc())
          .c_str());
  m.def(
      "edit_replace",
      [](const Structure& s, const py::dict& texels, const py::handle& newV, const py::object& newF) {
        const TexelResult t = texelsFromDict(s, texels);
        const Positions V = toPositions(newV, "new_V");
        const Faces F = newF.is_none() ? Faces() : toFaces(newF, "new_F");
        TexelReplaceResult r;
        {
          py::gil_scoped_release release;
          const Positions newBase = newF.is_none() ? V : resampleBaseTexel(t.baseV, t.baseF, V, F);
          r = replaceBaseTexel(s.mesh->mesh, t, t.baseV, t.baseF, newBase);
        }
        return replaceSummary(*s.mesh, r);
      },
      py::arg("structure"), py::arg("texels"), py::arg("new_V"), py::arg("new_F") = py::none(),
      "Gives every texel a new base texel, as `nrg edit replace` does: new_V alone moves base_V's\n"
      "vertices (the same connectivity); with new_F it is any mesh, resampled along the base\n"
      "texel's normal. Returns a dict: V, F (the edited surface), edited_texels, free_vertices,\n"
      "matched_vertices, max_displacement, self_intersections. Raises InvalidInputError when the\n"
      "result fails the checks (validation, no new self-intersections).");
  m.def(
      "edit_swap",
      [](const Structure& a, const py::dict& ta, const Structure& b, const py::dict& tb) {
        const TexelResult x = texelsFromDict(a, ta), y = texelsFromDict(b, tb);
        TexelSwapResult r;
        {
          py::gil_scoped_release release;
          r = swapBaseTexels(a.mesh->mesh, x, b.mesh->mesh, y);
        }
        return py::make_tuple(replaceSummary(*a.mesh, r.a), replaceSummary(*b.mesh, r.b));
      },
      py::arg("structure_a"), py::arg("texels_a"), py::arg("structure_b"), py::arg("texels_b"),
      "Swaps the elements of two structures, as `nrg edit swap` does: returns (A with B's element,\n"
      "B with A's), dicts as edit_replace() returns.");
  m.def(
      "edit_remove_row",
      [](const Structure& s, const py::dict& texels, int through, int towards) {
        const TexelResult t = texelsFromDict(s, texels);
        RowRemovalOptions o;
        o.throughPoint = through;
        o.towardsPoint = towards;
        RowRemovalResult r;
        {
          py::gil_scoped_release release;
          r = removeTexelRow(s.mesh->mesh, t, o);
        }
        py::dict d = editedSurface(*s.mesh, r.V, r.F);
        d["row"] = r.row;
        d["closure"] = r.closure;
        d["step_angle"] = r.stepAngle;
        d["step_length"] = r.stepLength;
        return d;
      },
      py::arg("structure"), py::arg("texels"), py::arg("through"), py::arg("towards"),
      "Removes the closed row of texels through location point `through` towards its neighbour\n"
      "`towards` and closes the gap, as `nrg edit remove-row` does. Returns a dict: V, F, row,\n"
      "closure ('moved' or 'bent'), step_angle, step_length, self_intersections.");
}

}  // namespace nrg::python
