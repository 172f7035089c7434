// numpy ↔ nrg conversions of the Python module (see arrays.h).
#include "arrays.h"

#include "nrg/core/errors.h"
#include "nrg/mesh/validation.h"

#include <cmath>
#include <limits>
#include <numeric>

namespace nrg::python {

namespace {

py::array asArray(const py::handle& obj, const char* name) {
  if (obj.is_none()) throw py::type_error(std::string(name) + " is None; expected a numpy array");
  py::array a = py::array::ensure(obj);  // null (error cleared) when numpy cannot convert it
  if (!a) throw py::type_error(std::string(name) + " cannot be read as a numpy array (a ragged list?)");
  return a;
}

// The array's values as int64. Unsigned values beyond int64 are refused, not wrapped.
py::array_t<std::int64_t, py::array::c_style> asInt64(const py::array& a, const char* name) {
  if (a.dtype().kind() == 'u' && a.size() > 0) {
    const py::object max = a.attr("max")();
    if (max.cast<std::uint64_t>() > static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max())) {
      throw InvalidInputError(std::string(name) + ": id " + py::str(max).cast<std::string>() + " is out of range");
    }
  }
  return py::array_t<std::int64_t, py::array::c_style | py::array::forcecast>::ensure(a);
}

std::string shapeText(const py::array& a) {
  std::string s = "(";
  for (py::ssize_t i = 0; i < a.ndim(); ++i) s += (i ? ", " : "") + std::to_string(a.shape(i));
  return s + (a.ndim() == 1 ? ",)" : ")");
}

void requireRowsBy3(const py::array& a, const char* name, const char* what) {
  if (a.ndim() != 2 || a.shape(1) != 3) {
    throw InvalidInputError(std::string(name) + " must have shape (n, 3), one row per " + what + "; got shape " +
                            shapeText(a));
  }
}

}  // namespace

Positions toPositions(const py::handle& obj, const char* name) {
  const py::array a = asArray(obj, name);
  const char kind = a.dtype().kind();
  if (kind != 'f' && kind != 'i' && kind != 'u') {
    throw py::type_error(std::string(name) + " must be a real array (float64 preferred); got dtype " +
                         py::str(a.dtype()).cast<std::string>());
  }
  requireRowsBy3(a, name, "vertex");
  const auto d = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(a);
  Positions V(d.shape(0), 3);
  std::copy_n(d.data(), d.size(), V.data());
  return V;
}

Faces toFaces(const py::handle& obj, const char* name) {
  const py::array a = asArray(obj, name);
  const char kind = a.dtype().kind();
  if (kind != 'i' && kind != 'u') {
    throw py::type_error(std::string(name) + " must be an integer array of vertex ids (int32 or int64); got dtype " +
                         py::str(a.dtype()).cast<std::string>());
  }
  requireRowsBy3(a, name, "triangle");
  const auto d = asInt64(a, name);
  Faces F(d.shape(0), 3);
  const std::int64_t* p = d.data();
  for (py::ssize_t i = 0; i < d.size(); ++i) {
    if (p[i] < std::numeric_limits<int>::min() || p[i] > std::numeric_limits<int>::max()) {
      throw InvalidInputError(std::string(name) + ": vertex id " + std::to_string(p[i]) + " of triangle " +
                              std::to_string(i / 3) + " is out of range");
    }
    F.data()[i] = static_cast<int>(p[i]);
  }
  return F;
}

std::vector<std::int64_t> toIds(const py::handle& obj, const char* name) {
  if (py::isinstance<py::bool_>(obj)) throw py::type_error(std::string(name) + " must be vertex ids, not a bool");
  if (py::isinstance<py::int_>(obj)) return {toId(obj, name)};
  const py::array a = asArray(obj, name);
  if (a.size() > 0 && a.dtype().kind() != 'i' && a.dtype().kind() != 'u') {
    throw py::type_error(std::string(name) + " must be integer vertex ids; got dtype " +
                         py::str(a.dtype()).cast<std::string>());
  }
  if (a.ndim() > 1) throw InvalidInputError(std::string(name) + " must be one-dimensional; got shape " + shapeText(a));
  const auto d = asInt64(a, name);
  return {d.data(), d.data() + d.size()};
}

std::int64_t toId(const py::handle& obj, const char* name) {
  const bool integer = py::isinstance<py::int_>(obj) ||
                       (py::isinstance<py::array>(obj) && py::array::ensure(obj).ndim() == 0 &&
                        std::string("iu").find(py::array::ensure(obj).dtype().kind()) != std::string::npos);
  if (py::isinstance<py::bool_>(obj) || !integer) {
    throw py::type_error(std::string(name) + " must be an integer vertex id; got " +
                         py::str(py::type::of(obj)).cast<std::string>());
  }
  try {
    return py::int_(py::reinterpret_borrow<py::object>(obj)).cast<std::int64_t>();
  } catch (const py::cast_error&) {
    throw InvalidInputError(std::string(name) + " " + py::str(obj).cast<std::string>() + " is out of range");
  }
}

double toBound(const py::handle& value, const char* name) {
  if (value.is_none()) return std::numeric_limits<double>::infinity();
  if (py::isinstance<py::bool_>(value) || !PyNumber_Check(value.ptr())) {
    throw py::type_error(std::string(name) + " must be a number or None; got " +
                         py::str(py::type::of(value)).cast<std::string>());
  }
  const double d = py::float_(py::reinterpret_borrow<py::object>(value)).cast<double>();
  if (!(d > 0)) throw InvalidInputError(std::string(name) + " must be positive (or None for no bound)");
  return d;
}

ArrayMesh readArrays(const py::handle& V, const py::handle& F) {
  return {toPositions(V, "V"), toFaces(F, "F")};
}

PolygonSoup toSoup(const ArrayMesh& a) {
  PolygonSoup soup;
  soup.points.resize(static_cast<std::size_t>(a.V.rows()));
  for (Eigen::Index i = 0; i < a.V.rows(); ++i) {
    soup.points[static_cast<std::size_t>(i)] = {a.V(i, 0), a.V(i, 1), a.V(i, 2)};
  }
  soup.polygons.resize(static_cast<std::size_t>(a.F.rows()));
  for (Eigen::Index i = 0; i < a.F.rows(); ++i) {
    soup.polygons[static_cast<std::size_t>(i)] = {a.F(i, 0), a.F(i, 1), a.F(i, 2)};
  }
  return soup;
}

LoadedMesh buildArrayMesh(const ArrayMesh& a) {
  MeshBuildResult built = buildMesh(toSoup(a), "the (V, F) arrays");
  built.report.throwIfError();
  return {std::move(*built.mesh), std::move(built.report), std::move(built.inputVertex), std::move(built.inputFace),
          built.inputVertexCount};
}

py::array_t<double> toNumpy(const double* data, std::vector<py::ssize_t> shape) {
  py::array_t<double> out(shape);
  std::copy_n(data, out.size(), out.mutable_data());
  return out;
}

py::array_t<double> perInputVertex(const LoadedMesh& m, const Eigen::VectorXd& values, double fill) {
  py::array_t<double> out(m.inputVertexCount);
  double* p = out.mutable_data();
  std::fill_n(p, m.inputVertexCount, fill);
  for (std::size_t v = 0; v < m.inputVertex.size(); ++v) {
    p[m.inputVertex[v]] = values[static_cast<Eigen::Index>(v)];
  }
  return out;
}

py::object toPython(const nlohmann::json& j) {
  switch (j.type()) {
    case nlohmann::json::value_t::null: return py::none();
    case nlohmann::json::value_t::boolean: return py::bool_(j.get<bool>());
    case nlohmann::json::value_t::number_integer: return py::int_(j.get<std::int64_t>());
    case nlohmann::json::value_t::number_unsigned: return py::int_(j.get<std::uint64_t>());
    case nlohmann::json::value_t::number_float: return py::float_(j.get<double>());
    case nlohmann::json::value_t::string: return py::str(j.get_ref<const std::string&>());
    case nlohmann::json::value_t::array: {
      py::list l(j.size());
      for (std::size_t i = 0; i < j.size(); ++i) l[i] = toPython(j[i]);
      return l;
    }
    case nlohmann::json::value_t::object: {
      py::dict d;
      for (const auto& [key, value] : j.items()) d[py::str(key)] = toPython(value);
      return d;
    }
    default: return py::none();
  }
}

}  // namespace nrg::python
