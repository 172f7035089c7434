// The `nrg` Python module: meshes, spectral analysis, exact geodesics and structure detection
// (Huang, Guibas & Mitra 2014) on numpy arrays. This file holds the module, its exceptions, and
// the mesh, HKS and geodesic functions; bindings.h lists the other parts.
#include "arrays.h"
#include "bindings.h"
#include "options.h"

#include "nrg/core/errors.h"
#include "nrg/geodesic/exact_geodesic.h"
#include "nrg/mesh/geometry.h"
#include "nrg/mesh/mesh_summary.h"
#include "nrg/mesh/procedural_shapes.h"
#include "nrg/spectral/heat_kernel_diagonal.h"
#include "nrg/spectral/heat_kernel_signature.h"
#include "nrg/synth/synthetic_output.h"

#include <cmath>
#include <limits>

namespace nrg::python {

namespace {

// The exception classes, created once and kept for the life of the process (the interpreter
// may call the translator until it shuts down, so they are never released).
PyObject* gError = nullptr;
PyObject* gInvalidInput = nullptr;
PyObject* gTopology = nullptr;
PyObject* gIo = nullptr;
PyObject* gSolver = nullptr;

PyObject* newException(py::module_& m, const char* name, const char* doc, py::object bases) {
  const std::string full = std::string("nrg.") + name;
  PyObject* e = PyErr_NewExceptionWithDoc(full.c_str(), doc, bases.ptr(), nullptr);
  if (e == nullptr) throw py::error_already_set();
  m.attr(name) = py::handle(e);  // the attribute takes a reference; `e` keeps ours
  return e;
}

void bindErrors(py::module_& m) {
  gError = newException(m, "Error", "Base class of every error nrg raises on purpose.",
                        py::reinterpret_borrow<py::object>(PyExc_Exception));
  gInvalidInput = newException(m, "InvalidInputError",
                               "The input violates a precondition: bad arrays, NaN coordinates, bad ids, bad options.",
                               py::make_tuple(py::handle(gError), py::handle(PyExc_ValueError)));
  gTopology = newException(m, "TopologyError", "The mesh is non-manifold or non-orientable.",
                           py::make_tuple(py::handle(gInvalidInput)));
  gIo = newException(m, "IoError", "A file cannot be opened, read or written.",
                     py::make_tuple(py::handle(gError), py::handle(PyExc_OSError)));
  gSolver = newException(m, "SolverError", "A numerical solver (eigensolver, LP) failed.",
                         py::make_tuple(py::handle(gError), py::handle(PyExc_RuntimeError)));
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const TopologyError& e) {
      PyErr_SetString(gTopology, e.what());
    } catch (const InvalidInputError& e) {
      PyErr_SetString(gInvalidInput, e.what());
    } catch (const IoError& e) {
      PyErr_SetString(gIo, e.what());
    } catch (const SolverError& e) {
      PyErr_SetString(gSolver, e.what());
    } catch (const Error& e) {
      PyErr_SetString(gError, e.what());
    }
  });
}

py::tuple meshArrays(const Mesh& mesh) {
  py::array_t<double> V = toNumpy(mesh.V().data(), {mesh.numVertices(), 3});
  py::array_t<std::int32_t> F({mesh.numFaces(), 3});
  std::copy_n(mesh.F().data(), F.size(), F.mutable_data());
  return py::make_tuple(V, F);
}

// (V, F, bumps) of a procedural lattice surface.
py::tuple latticeArrays(const LatticeSurface& s) {
  py::tuple vf = meshArrays(s.mesh);
  py::array_t<std::int32_t> bumps(static_cast<py::ssize_t>(s.bumpVertices.size()));
  std::copy(s.bumpVertices.begin(), s.bumpVertices.end(), bumps.mutable_data());
  return py::make_tuple(vf[0], vf[1], bumps);
}

std::vector<Rgb> toColors(const py::object& colors, const char* name) {
  std::vector<Rgb> out;
  if (colors.is_none()) return out;
  const py::array a = py::array::ensure(colors);
  if (!a || (a.dtype().kind() != 'u' && a.dtype().kind() != 'i')) {
    throw py::type_error(std::string(name) + " must be an integer array of RGB values 0-255 (uint8)");
  }
  if (a.ndim() != 2 || a.shape(1) != 3) throw InvalidInputError(std::string(name) + " must have shape (n, 3)");
  const auto d = py::array_t<std::int64_t, py::array::c_style | py::array::forcecast>::ensure(a);
  out.resize(static_cast<std::size_t>(d.shape(0)));
  for (py::ssize_t i = 0; i < d.size(); ++i) {
    const std::int64_t c = d.data()[i];
    if (c < 0 || c > 255)
      throw InvalidInputError(std::string(name) + ": colour value " + std::to_string(c) + " is not in 0-255");
    out[static_cast<std::size_t>(i / 3)][static_cast<std::size_t>(i % 3)] = static_cast<std::uint8_t>(c);
  }
  return out;
}

/// The Options classes of hks().
struct HksClasses {
  OptionsClass<EigenpairOptions> eigen;
  OptionsClass<HeatKernelDiagonalOptions> probing;
};

std::vector<double> toTimes(const py::object& t) {
  try {
    const py::array a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(t);
    if (!a || py::isinstance<py::str>(t) || py::isinstance<py::bool_>(t)) throw py::cast_error();
    if (a.ndim() > 1) throw InvalidInputError("t must be one time or a 1-D list of times");
    const auto d = py::array_t<double, py::array::c_style>::ensure(a);
    return {d.data(), d.data() + d.size()};
  } catch (const py::cast_error&) {
    throw py::type_error("t must be a number or a list of numbers (diffusion times, mesh units^2)");
  }
}

py::object hks(const HksClasses& classes, const py::object& V, const py::object& F, const py::object& t,
               const std::string& method, const std::string& normalization, int eigenpairs, const py::object& eigen,
               const py::object& probing) {
  const ArrayMesh arrays = readArrays(V, F);
  const bool scalar = py::array::ensure(t) && py::array::ensure(t).ndim() == 0;
  const std::vector<double> times = toTimes(t);
  if (times.empty()) throw InvalidInputError("t is empty: give one diffusion time or a list of them");
  if (method != "contour" && method != "eigen" && method != "lanczos" && method != "probing") {
    throw InvalidInputError("method must be 'contour', 'eigen', 'lanczos' or 'probing'; got '" + method + "'");
  }
  if (normalization != "none" && normalization != "area") {
    throw InvalidInputError("normalization must be 'none' or 'area'; got '" + normalization + "'");
  }
  if (eigenpairs < 1) throw InvalidInputError("eigenpairs must be at least 1");
  EigenpairOptions eo = optionsFrom(classes.eigen, eigen, "eigen");
  HeatKernelDiagonalOptions po = optionsFrom(classes.probing, probing, "probing");
  po.method = method == "contour"   ? HeatKernelDiagonalMethod::Contour
              : method == "lanczos" ? HeatKernelDiagonalMethod::Lanczos
                                    : HeatKernelDiagonalMethod::ChebyshevProbing;
  Eigen::MatrixXd values;
  double tail = 0;
  LoadedMesh m;
  {
    py::gil_scoped_release release;
    m = buildArrayMesh(arrays);
    if (method == "eigen") {
      eo.count = std::min(eigenpairs, m.mesh.numVertices() - 1);
      const LaplaceEigensolver solver(m.mesh, po.laplacian);
      const Eigenbasis basis = solver.compute(eo);
      if (!basis.converged) throw SolverError("the Laplace-Beltrami eigensolver did not converge");
      values = computeHks(basis, times, normalization == "area" ? HksNormalization::Area : HksNormalization::None);
      for (const double time : times) tail = std::max(tail, hksTailWeight(basis, time));
    } else {
      values = computeHeatKernelDiagonal(m.mesh, times, po).values;
      if (normalization == "area") values *= totalArea(m.mesh);
    }
  }
  if (tail > 1e-2) {
    const std::string msg =
        "the HKS from " + std::to_string(eo.count) +
        " eigenpairs is truncated at this t (tail weight exp(-lambda_k t) = " + std::to_string(tail) +
        "); use method='contour' or more eigenpairs";
    if (PyErr_WarnEx(PyExc_RuntimeWarning, msg.c_str(), 1) != 0) throw py::error_already_set();
  }
  // Rows of the mesh's vertices, spread to the input's ids (NaN at isolated vertices).
  const auto cols = static_cast<py::ssize_t>(times.size());
  py::array_t<double> out({static_cast<py::ssize_t>(m.inputVertexCount), cols});
  double* p = out.mutable_data();
  std::fill_n(p, out.size(), std::numeric_limits<double>::quiet_NaN());
  for (std::size_t v = 0; v < m.inputVertex.size(); ++v) {
    for (py::ssize_t c = 0; c < cols; ++c) p[m.inputVertex[v] * cols + c] = values(static_cast<Eigen::Index>(v), c);
  }
  if (scalar) return out.attr("reshape")(m.inputVertexCount);
  return out;
}

py::array_t<double> geodesicDistance(const py::object& V, const py::object& F, const py::object& source,
                                     const py::object& maxDistance) {
  const ArrayMesh arrays = readArrays(V, F);
  const std::vector<std::int64_t> ids = toIds(source, "source");
  if (ids.empty()) throw InvalidInputError("source is empty: give a vertex id or a list of them");
  ExactGeodesicOptions o;
  o.maxDistance = toBound(maxDistance, "max_distance");
  Eigen::VectorXd d;
  LoadedMesh m;
  {
    py::gil_scoped_release release;
    m = buildArrayMesh(arrays);
    std::vector<SurfacePoint> sources;
    for (const std::int64_t id : ids) sources.push_back(SurfacePoint::atVertex(meshVertexOf(m, id, "source vertex")));
    GeodesicPropagator prop(m.mesh);
    prop.propagate(sources, o);
    d = prop.distances();
  }
  return perInputVertex(m, d, std::numeric_limits<double>::infinity());
}

py::dict pathEnd(const PathEnd& e) {
  py::dict d;
  d["tangent"] = toNumpy(e.tangent.data(), {3});
  d["polar_angle"] = e.polarAngle < 0 ? py::object(py::none()) : py::object(py::float_(e.polarAngle));
  d["angle_sum"] = e.polarAngle < 0 ? py::object(py::none()) : py::object(py::float_(e.angleSum));
  return d;
}

py::dict geodesicPath(const py::object& V, const py::object& F, const py::object& aObj, const py::object& bObj,
                      const py::object& maxDistance, double tieTolerance, double tieSeparation) {
  const ArrayMesh arrays = readArrays(V, F);
  const std::int64_t a = toId(aObj, "a");
  const std::int64_t b = toId(bObj, "b");
  ExactGeodesicOptions o;
  o.maxDistance = toBound(maxDistance, "max_distance");
  o.tieTolerance = tieTolerance;
  o.tieSeparation = tieSeparation;
  GeodesicPath path;
  LoadedMesh m;
  {
    py::gil_scoped_release release;
    m = buildArrayMesh(arrays);
    const int source = meshVertexOf(m, a, "source vertex");
    const int target = meshVertexOf(m, b, "target vertex");
    GeodesicPropagator prop(m.mesh);
    prop.propagate(source, o);
    if (!std::isfinite(prop.distance(target))) {
      throw InvalidInputError("vertex " + std::to_string(b) + " is not reachable from vertex " + std::to_string(a) +
                              (std::isfinite(o.maxDistance) ? " within max_distance" : " (another component)"));
    }
    path = prop.pathTo(target);
  }
  const auto n = static_cast<py::ssize_t>(path.points.size());
  py::array_t<double> points({n, static_cast<py::ssize_t>(3)});
  py::array_t<double> t(n);
  py::list kinds, elements;
  for (py::ssize_t i = 0; i < n; ++i) {
    const SurfacePoint& p = path.points[static_cast<std::size_t>(i)];
    const Eigen::Vector3d x = p.position(m.mesh);
    for (int k = 0; k < 3; ++k) points.mutable_at(i, k) = x[k];
    t.mutable_at(i) = std::numeric_limits<double>::quiet_NaN();
    switch (p.kind) {
      case SurfacePoint::Kind::Vertex:
        kinds.append("vertex");
        elements.append(m.inputVertex[static_cast<std::size_t>(p.element)]);
        break;
      case SurfacePoint::Kind::Edge: {
        const auto [u, w] = m.mesh.edgeVertices(p.element);
        kinds.append("edge");
        elements.append(
            py::make_tuple(m.inputVertex[static_cast<std::size_t>(u)], m.inputVertex[static_cast<std::size_t>(w)]));
        t.mutable_at(i) = p.t;
        break;
      }
      case SurfacePoint::Kind::Face:
        kinds.append("face");
        elements.append(m.inputFace[static_cast<std::size_t>(p.element)]);
        break;
    }
  }
  py::dict d;
  d["points"] = points;
  d["kinds"] = kinds;
  d["elements"] = elements;
  d["t"] = t;
  d["length"] = path.length;
  d["tie"] = path.tie;
  d["source"] = pathEnd(path.source);
  d["target"] = pathEnd(path.target);
  return d;
}

}  // namespace

}  // namespace nrg::python

PYBIND11_MODULE(nrg, m) {
  using namespace nrg;
  using namespace nrg::python;
  m.doc() =
      "nrg: near-regular structure discovery on triangle meshes (Huang, Guibas & Mitra, TOG 2014).\n\n"
      "Meshes are numpy arrays: V float64 (#V, 3), F int32 or int64 (#F, 3), 0-based. Every function\n"
      "validates (V, F) as `nrg info` does (faces re-oriented, isolated vertices dropped) and gives\n"
      "results in the ids of the arrays passed in.";
  m.attr("__version__") = NRG_VERSION;
  bindErrors(m);

  m.def(
      "read_mesh",
      [](const std::string& path) {
        LoadedMesh loaded;
        {
          py::gil_scoped_release release;
          loaded = loadMesh(path);
        }
        return meshArrays(loaded.mesh);
      },
      py::arg("path"),
      "Reads and validates a mesh file (.obj, .ply, .off, .stl) as `nrg info` does.\n\n"
      "Returns (V, F): float64 (#V, 3) and int32 (#F, 3). Isolated vertices are dropped and faces\n"
      "re-oriented consistently, so ids can differ from the file's when it had either. Raises IoError\n"
      "when the file cannot be read, InvalidInputError or TopologyError when it gives no valid mesh.");

  m.def(
      "write_mesh",
      [](const std::string& path, const py::object& V, const py::object& F, const py::object& vertexColors,
         const py::object& faceColors, bool binary) {
        MeshWriteOptions o;
        o.vertexColors = toColors(vertexColors, "vertex_colors");
        o.faceColors = toColors(faceColors, "face_colors");
        o.binary = binary;
        const ArrayMesh a = readArrays(V, F);
        py::gil_scoped_release release;
        if (!a.V.allFinite())
          throw InvalidInputError("V has NaN or infinite coordinates; the file would not read back");
        if (a.F.size() > 0 && (a.F.minCoeff() < 0 || a.F.maxCoeff() >= a.V.rows())) {
          throw InvalidInputError("F has vertex ids outside [0, " + std::to_string(a.V.rows()) +
                                  "); the file would not read back");
        }
        writeMesh(path, a.V, a.F, o);
      },
      py::arg("path"), py::arg("V"), py::arg("F"), py::arg("vertex_colors") = py::none(),
      py::arg("face_colors") = py::none(), py::arg("binary") = true,
      "Writes (V, F) as .obj, .ply or .off (by the extension), atomically, with doubles that round-trip.\n\n"
      "vertex_colors, face_colors: None or uint8 (n, 3) RGB (PLY only). binary: binary PLY (else ASCII).\n"
      "Raises InvalidInputError for non-finite coordinates or ids outside [0, #V), IoError when the file\n"
      "cannot be written.");

  m.def(
      "validate",
      [](const py::object& V, const py::object& F) {
        const ArrayMesh a = readArrays(V, F);
        nlohmann::json j;
        {
          py::gil_scoped_release release;
          const MeshBuildResult built = buildMesh(toSoup(a), "the (V, F) arrays");
          j = toJson(built.mesh ? summarizeMesh(*built.mesh, built.report) : summarizeInvalid(built.report));
        }
        return toPython(j);
      },
      py::arg("V"), py::arg("F"),
      "Validates (V, F) and summarizes it: the report `nrg info --json` gives for a file, as a dict.\n\n"
      "Keys: valid, source, vertices, edges, faces, components, boundary_loops, genus,\n"
      "euler_characteristic, mean_edge_length, area, bbox, per_component, findings (each with code,\n"
      "severity, message, count, elements). Problems of the mesh (NaN, bad ids, non-manifold parts)\n"
      "are findings, not exceptions. Raises TypeError for arrays of the wrong dtype, and\n"
      "InvalidInputError for the wrong shape or ids beyond the int32 range.");

  m.def(
      "bumpy_torus",
      [](int bumpsAround, int bumpsAcross, int samplesPerBump, double majorRadius, double minorRadius,
         double bumpHeight, double bumpWidth) {
        BumpyTorusOptions o;
        o.bumpsAround = bumpsAround;
        o.bumpsAcross = bumpsAcross;
        o.samplesPerBump = samplesPerBump;
        o.majorRadius = majorRadius;
        o.minorRadius = minorRadius;
        o.bumpHeight = bumpHeight;
        o.bumpWidth = bumpWidth;
        return latticeArrays(makeBumpyTorus(o));
      },
      py::arg("bumps_around") = BumpyTorusOptions{}.bumpsAround,
      py::arg("bumps_across") = BumpyTorusOptions{}.bumpsAcross,
      py::arg("samples_per_bump") = BumpyTorusOptions{}.samplesPerBump,
      py::arg("major_radius") = BumpyTorusOptions{}.majorRadius,
      py::arg("minor_radius") = BumpyTorusOptions{}.minorRadius,
      py::arg("bump_height") = BumpyTorusOptions{}.bumpHeight, py::arg("bump_width") = BumpyTorusOptions{}.bumpWidth,
      "A torus with a quad lattice of Gaussian bumps; with the defaults, the built-in demo surface of\n"
      "`nrg detect`. Returns (V, F, bumps): bumps holds the vertex at the top of each bump, bump (i, j)\n"
      "at index i * bumps_across + j.\n\n"
      "bumps_around: bumps around the z axis; bumps_across: bumps around the tube; samples_per_bump:\n"
      "mesh vertices between adjacent bumps in each direction; major_radius, minor_radius: R and r\n"
      "(absolute); bump_height: displacement at a bump's top along the normal (absolute); bump_width:\n"
      "Gaussian sigma of a bump, relative to the local lattice spacing.");

  m.def(
      "bumpy_plane",
      [](int rows, int columns, int samplesPerBump, double spacing, double bumpHeight, double bumpWidth,
         const std::vector<double>& scales) {
        BumpyPlaneOptions o;
        o.rows = rows;
        o.columns = columns;
        o.samplesPerBump = samplesPerBump;
        o.spacing = spacing;
        o.bumpHeight = bumpHeight;
        o.bumpWidth = bumpWidth;
        o.scales = scales;
        return latticeArrays(makeBumpyPlane(o));
      },
      py::arg("rows") = BumpyPlaneOptions{}.rows, py::arg("columns") = BumpyPlaneOptions{}.columns,
      py::arg("samples_per_bump") = BumpyPlaneOptions{}.samplesPerBump,
      py::arg("spacing") = BumpyPlaneOptions{}.spacing, py::arg("bump_height") = BumpyPlaneOptions{}.bumpHeight,
      py::arg("bump_width") = BumpyPlaneOptions{}.bumpWidth, py::arg("scales") = std::vector<double>{},
      "A flat grid with a rows x columns lattice of similar Gaussian bumps. Returns (V, F, bumps), bump\n"
      "(i, j) at index i * columns + j with its foot at ((j + 1/2) spacing, (i + 1/2) spacing).\n\n"
      "samples_per_bump: grid cells per spacing (even); spacing, bump_height: absolute; bump_width:\n"
      "Gaussian sigma relative to the spacing; scales: empty, or one factor per bump (row-major), each\n"
      "bump scaled about its foot in height and width alike.");

  m.def(
      "synthetic_pattern",
      [](int genus, const std::string& pattern, double extra, double delta, double minScale, double noise, double crop,
         unsigned seed, int refinement) {
        SyntheticPatternOptions o;
        o.genus = genus;
        if (pattern != "tri" && pattern != "quad")
          throw InvalidInputError("synthetic_pattern: pattern must be 'tri' or 'quad', not '" + pattern + "'");
        o.lattice = pattern == "tri" ? SyntheticLattice::Tri : SyntheticLattice::Quad;
        o.extra = extra, o.delta = delta, o.minScale = minScale, o.noise = noise, o.crop = crop, o.seed = seed;
        o.refinement = refinement;
        SyntheticPattern p;
        {
          py::gil_scoped_release release;
          p = makeSyntheticPattern(o);
        }
        py::dict d = toPython(syntheticTruthJson(p, o));
        py::tuple vf = meshArrays(p.mesh);
        d["V"] = vf[0];
        d["F"] = vf[1];
        d["samples"] = py::cast(p.samples);
        d["scales"] = py::cast(p.scales);
        return d;
      },
      py::arg("genus") = SyntheticPatternOptions{}.genus, py::arg("pattern") = "quad",
      py::arg("extra") = SyntheticPatternOptions{}.extra, py::arg("delta") = SyntheticPatternOptions{}.delta,
      py::arg("min_scale") = SyntheticPatternOptions{}.minScale, py::arg("noise") = SyntheticPatternOptions{}.noise,
      py::arg("crop") = SyntheticPatternOptions{}.crop, py::arg("seed") = SyntheticPatternOptions{}.seed,
      py::arg("refinement") = SyntheticPatternOptions{}.refinement,
      "A surface of genus 0-3 with a tri or quad pattern of bumps and its ground truth, as `nrg synth`\n"
      "makes it. Returns a dict with the keys of truth.json (location_points, patches, spacing,\n"
      "pattern, genus, extra_points, vertices, faces, options) plus V, F, samples (every element,\n"
      "true and extra, shuffled) and scales (one per sample).\n\n"
      "extra: (i) extra elements, a fraction of the true ones; delta: (ii) moves of up to delta\n"
      "spacings; min_scale: (iii) scales in [min_scale, 1]; noise: (iv) normal noise as a fraction of\n"
      "the bounding-box diagonal; crop: (v) a contiguous fraction removed; refinement: mesh cells per\n"
      "lattice edge.");

  OptionsClass<EigenpairOptions> eigen(
      m, "EigenpairOptions",
      "Options of the Laplace-Beltrami eigensolver (Spectra, shift-and-invert) of hks(); "
      "the number of eigenpairs is hks()'s `eigenpairs`.");
  eigen.field("tolerance", &EigenpairOptions::tolerance, "Spectra's relative convergence tolerance.")
      .field("lanczos_vectors", &EigenpairOptions::lanczosVectors,
             "Krylov subspace size; 0 chooses max(2k' + 1, k' + 20) for the k' = k + max(8, k/4) pairs computed (the "
             "extra ones guard against missing a copy of a repeated eigenvalue).")
      .field("max_iterations", &EigenpairOptions::maxIterations, "Restarts of the implicitly restarted Lanczos method.")
      .finish();
  OptionsClass<HeatKernelDiagonalOptions> probing(
      m, "HeatKernelDiagonalOptions",
      "Options of the heat kernel diagonal without truncation (hks(method='contour', 'lanczos' or 'probing')), and "
      "of the Laplacian.");
  probing
      .field(
          "contour_pairs", &HeatKernelDiagonalOptions::contourPairs,
          "contour: conjugate pairs of quadrature nodes, 3 to 12 (the rule's largest error per eigenmode: 4e-4 at 3, "
          "2.2e-6 at 5, 3.5e-7 at 6, 1.6e-12 at 12); each costs one complex sparse factorization per time.")
      .field("quadrature_tolerance", &HeatKernelDiagonalOptions::quadratureTolerance,
             "lanczos: a vertex stops when one more step changes its Gauss rule by less than this, relative (the "
             "remaining error is larger: about 1e-4 at 1e-6).")
      .field("max_lanczos_steps", &HeatKernelDiagonalOptions::maxLanczosSteps,
             "lanczos: a safety bound on the steps per vertex.")
      .field("separation", &HeatKernelDiagonalOptions::separation,
             "Vertices probed together are at least this far apart (Euclidean), relative to the diffusion length "
             "sqrt(4t) or to the mean edge length when that is longer; cross-talk is about exp(-separation^2).")
      .field("tolerance", &HeatKernelDiagonalOptions::tolerance,
             "Chebyshev coefficients are kept while they exceed this, relative to the first.")
      .field("max_degree", &HeatKernelDiagonalOptions::maxDegree, "A safety bound on the polynomial degree.")
      .field("block_columns", &HeatKernelDiagonalOptions::blockColumns,
             "Probing vectors per block (memory: #V x 3 x block_columns doubles).")
      .field("threads", &HeatKernelDiagonalOptions::threads,
             "Resolvents (contour), vertices (lanczos) or blocks (probing) run in parallel on this many threads; 0 = "
             "all cores.")
      .property<double>(
          "max_cotangent", [](const HeatKernelDiagonalOptions& o) { return o.laplacian.maxCotangent; },
          [](HeatKernelDiagonalOptions& o, double v) { o.laplacian.maxCotangent = v; },
          "Each cotangent weight of the Laplacian is clamped to [-max_cotangent, max_cotangent] (both methods).")
      .finish();
  const HksClasses hksClasses{eigen, probing};
  m.def(
      "hks",
      [hksClasses](const py::object& V, const py::object& F, const py::object& t, const std::string& method,
                   const std::string& normalization, int eigenpairs, const py::object& eigenOptions,
                   const py::object& probingOptions) {
        return hks(hksClasses, V, F, t, method, normalization, eigenpairs, eigenOptions, probingOptions);
      },
      py::arg("V"), py::arg("F"), py::arg("t"), py::kw_only(), py::arg("method") = "contour",
      py::arg("normalization") = "none", py::arg("eigenpairs") = 200, py::arg("eigen") = py::none(),
      py::arg("probing") = py::none(),
      ("The heat kernel signature k_t(x, x) = sum_i exp(-lambda_i t) phi_i(x)^2 (Sun et al. 2009).\n\n"
       "t: one diffusion time (mesh units^2; the diffusion length is sqrt(4 t)) or a list of them.\n"
       "Returns float64 (#V,) for one time, (#V, len(t)) for a list (NaN at isolated vertices).\n"
       "method: 'contour' (the heat kernel diagonal as a contour integral of resolvents, by selected\n"
       "inversion: the full expansion to about 3e-4 at any t, for 6 sparse factorizations per time),\n"
       "'eigen' (truncated expansion over `eigenpairs` Laplace-Beltrami eigenpairs; a RuntimeWarning\n"
       "says when exp(-lambda_k t) > 0.01, i.e. the truncation shows), 'lanczos' (a Lanczos Gauss\n"
       "rule per vertex: the full expansion to about 1e-4) or 'probing' (Chebyshev probing, within 1%).\n"
       "normalization: 'none' (1 / mesh units^2) or 'area' (times the surface area: scale-invariant).\n\n"
       "eigen: an EigenpairOptions or a dict of its fields:\n\n" +
       eigen.doc() +
       "\nprobing: a HeatKernelDiagonalOptions or a dict of its fields, for 'contour', 'lanczos' and 'probing' (its "
       "max_cotangent applies to every method):\n\n" +
       probing.doc())
          .c_str());

  m.def("geodesic_distance", &geodesicDistance, py::arg("V"), py::arg("F"), py::arg("source"),
        py::arg("max_distance") = py::none(),
        "Exact polyhedral geodesic distances (window propagation) from a vertex or a list of vertices.\n\n"
        "Returns float64 (#V,): the distance to the nearest source, inf beyond max_distance (mesh\n"
        "units; None propagates over the whole component), on other components and at isolated\n"
        "vertices.");

  m.def("geodesic_path", &geodesicPath, py::arg("V"), py::arg("F"), py::arg("a"), py::arg("b"),
        py::arg("max_distance") = py::none(), py::kw_only(),
        py::arg("tie_tolerance") = ExactGeodesicOptions{}.tieTolerance,
        py::arg("tie_separation") = ExactGeodesicOptions{}.tieSeparation,
        "The shortest geodesic from vertex a to vertex b, as a dict:\n\n"
        "points: float64 (n, 3) positions from a to b; kinds: 'vertex' or 'edge' per point (paths\n"
        "between vertices cross faces only on edges); elements: the vertex id, or the edge's two\n"
        "vertex ids; t: the position along the edge (0 at its first vertex, NaN for vertices);\n"
        "length: equals the geodesic distance; tie: another distinct path is nearly as short;\n"
        "source, target: dicts with the unit tangent at that end (pointing along the path), and at a\n"
        "vertex its intrinsic polar angle (radians, clockwise seen from the outward normal) and angle\n"
        "sum. Raises InvalidInputError when b is not reachable (within max_distance).\n\n"
        "tie_tolerance (relative to the mean edge length): two distinct paths whose lengths differ by\n"
        "less are a tie; tie_separation (relative to the mean edge length): only when they are\n"
        "farther apart than this somewhere (Hausdorff distance).");

  bindDetection(m);
}
