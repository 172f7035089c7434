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

/// V as #V×3 float64 (any real or integer dtype converts; others raise TypeError). Lists and
/// other sequences convert as numpy.asarray() would.
[[nodiscard]] Positions toPositions(const py::handle& V, const char* name = "V");

/// F as #F×3 int (any integer dtype; others raise TypeError; ids must fit in int).
[[nodiscard]] Faces toFaces(const py::handle& F, const char* name = "F");

/// Integer ids from an int, a sequence or a 1-D integer array (bools are not ids: TypeError).
[[nodiscard]] std::vector<std::int64_t> toIds(const py::handle& ids, const char* name);

/// One integer id (TypeError for a bool, a float or anything else).
[[nodiscard]] std::int64_t toId(const py::handle& id, const char* name);

/// A positive length or None (for no bound: +inf). TypeError for a non-number.
[[nodiscard]] double toBound(const py::handle& value, const char* name);

/// (V, F) copied out of Python objects (GIL held); build the mesh from it with the GIL released.
struct ArrayMesh {
  Positions V;
  Faces F;
};

/// Reads V and F (see toPositions, toFaces). Call with the GIL held.
[[nodiscard]] ArrayMesh readArrays(const py::handle& V, const py::handle& F);

/// The arrays as a polygon soup (validation still to do).
[[nodiscard]] PolygonSoup toSoup(const ArrayMesh& a);

/// Validates the arrays as `nrg info` validates a file (buildMesh with the default options: faces
/// re-oriented, isolated vertices dropped) and throws the error findings as
/// InvalidInputError/TopologyError. Touches no Python object: call it with the GIL released.
[[nodiscard]] LoadedMesh buildArrayMesh(const ArrayMesh& a);

/// A float64 numpy array of the given shape that owns a copy of `data` (row-major).
[[nodiscard]] py::array_t<double> toNumpy(const double* data, std::vector<py::ssize_t> shape);

/// A per-vertex array of the mesh (#mesh vertices) spread to the input's vertex ids
/// (#input vertices, `fill` at isolated vertices).
[[nodiscard]] py::array_t<double> perInputVertex(const LoadedMesh& m, const Eigen::VectorXd& values, double fill);

/// A JSON value as Python objects (dict, list, int, float, str, bool, None).
[[nodiscard]] py::object toPython(const nlohmann::json& j);

}  // namespace nrg::python
