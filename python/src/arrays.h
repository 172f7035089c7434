// Conversions between numpy arrays and nrg's types for the Python module, with the checks a
// Python caller expects: TypeError for a wrong dtype, nrg.InvalidInputError for a wrong shape,
// non-finite coordinates or out-of-range ids.
#pragma once

#include "nrg/mesh/mesh_io.h"

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace nrg::python {

namespace py = pybind11;

/// V as #V×3 float64 (any real or integer dtype converts; others raise TypeError).
[[nodiscard]] Positions toPositions(const py::handle& V, const char* name = "V");

/// F as #F×3 int (any integer dtype; others raise TypeError; ids must fit in int).
[[nodiscard]] Faces toFaces(const py::handle& F, const char* name = "F");

/// A 1-D list of integer ids (an int, a sequence or an integer array).
[[nodiscard]] std::vector<std::int64_t> toIds(const py::handle& ids, const char* name);

/// Validates (V, F) as `nrg info` validates a file (buildMesh with the default options: faces
/// re-oriented, isolated vertices dropped) and throws the error findings as
/// InvalidInputError/TopologyError. Call with the GIL held: it reads the arrays.
[[nodiscard]] LoadedMesh loadArrays(const py::handle& V, const py::handle& F);

/// A float64 numpy array of the given shape that owns a copy of `data` (row-major).
[[nodiscard]] py::array_t<double> toNumpy(const double* data, std::vector<py::ssize_t> shape);

/// A per-vertex array of the mesh (#mesh vertices) spread to the input's vertex ids
/// (#input vertices, `fill` at isolated vertices).
[[nodiscard]] py::array_t<double> perInputVertex(const LoadedMesh& m, const Eigen::VectorXd& values, double fill);

/// A JSON value as Python objects (dict, list, int, float, str, bool, None).
[[nodiscard]] py::object toPython(const nlohmann::json& j);

}  // namespace nrg::python
