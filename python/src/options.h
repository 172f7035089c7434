// Python classes for nrg's Options structs. Each field is registered once, with its Python name,
// its C++ default (read off a default-constructed struct, so the two cannot drift) and its doc;
// from that come the attribute, the keyword arguments of the constructor and of the functions
// that take the options, and the option list in their docstrings.
#pragma once

#include "nrg/core/errors.h"

#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace nrg::python {

namespace py = pybind11;

/// The Python class of the Options struct T.
template <class T>
class OptionsClass {
 public:
  /// Registers class `name` in module m.
  OptionsClass(py::module_& m, const char* name, const char* doc)
      : cls_(m, name, doc), fields_(std::make_shared<std::vector<Field>>()), name_(name) {}

  /// A plain field (number, bool, list of numbers).
  template <class V>
  OptionsClass& field(const char* name, V T::*member, const char* doc) {
    cls_.def_readwrite(name, member, doc);
    add(name, doc, py::repr(py::cast(T{}.*member)).template cast<std::string>());
    return *this;
  }

  /// An enum field, given and shown as one of the strings of `names`.
  template <class E>
  OptionsClass& choice(const char* name, E T::*member, std::vector<std::pair<std::string, E>> names, const char* doc) {
    std::string list;
    for (const auto& [text, value] : names) list += (list.empty() ? "" : ", ") + ("'" + text + "'");
    const std::string attr = name;
    auto get = [member, names](const T& self) -> std::string {
      for (const auto& [text, value] : names) {
        if (value == self.*member) return text;
      }
      return "?";
    };
    auto set = [member, names, attr, list](T& self, const std::string& text) {
      for (const auto& [t, value] : names) {
        if (t == text) {
          self.*member = value;
          return;
        }
      }
      throw InvalidInputError(attr + " must be one of " + list + "; got '" + text + "'");
    };
    cls_.def_property(name, get, set, (std::string(doc) + " One of " + list + ".").c_str());
    add(name, std::string(doc) + " One of " + list + ".", "'" + get(T{}) + "'");
    return *this;
  }

  /// A field reached through accessors (e.g. one member of a nested struct).
  template <class V>
  OptionsClass& property(const char* name, V (*get)(const T&), void (*set)(T&, V), const char* doc) {
    cls_.def_property(name, get, set, doc);
    add(name, doc, py::repr(py::cast(get(T{}))).template cast<std::string>());
    return *this;
  }

  /// A nested Options struct: set from an instance of its class or from a dict of its fields.
  template <class U>
  OptionsClass& nested(const char* name, U T::*member, const OptionsClass<U>& inner, const char* doc) {
    auto get = [member](T& self) -> U& { return self.*member; };
    const std::string attr = name;
    auto set = [member, inner, attr](T& self, const py::object& value) {
      if (py::isinstance<py::dict>(value)) {
        U copy = self.*member;
        inner.apply(copy, value.cast<py::dict>());
        self.*member = std::move(copy);
      } else if (py::isinstance(value, py::type::of<U>())) {
        self.*member = value.cast<U>();
      } else {
        throw py::type_error(attr + " must be a " + inner.name() + " or a dict of its fields; got " +
                             py::str(py::type::of(value)).template cast<std::string>());
      }
    };
    cls_.def_property(name, py::cpp_function(get, py::return_value_policy::reference_internal), set, doc);
    add(name, std::string(doc) + " A " + inner.name() + " or a dict of its fields.", inner.name() + "()");
    return *this;
  }

  /// Adds the keyword constructor, __repr__, ==, copy support and the `fields` tuple; call after
  /// the fields.
  OptionsClass& finish() {
    auto fields = fields_;
    const OptionsClass self = *this;
    cls_.def(py::init([self](const py::kwargs& kwargs) {
               T t;
               self.apply(t, kwargs);
               return t;
             }),
             ("Every field is a keyword argument:\n\n" + doc()).c_str());
    cls_.def("__repr__", [self](const py::object& o) {
      std::string s = self.name() + "(";
      bool first = true;
      for (const Field& f : *self.fields_) {
        s += (first ? "" : ", ") + f.name + "=" + py::repr(o.attr(f.name.c_str())).template cast<std::string>();
        first = false;
      }
      return s + ")";
    });
    cls_.def("__eq__", [self](const py::object& a, const py::object& b) {
      if (!py::isinstance(b, py::type::of<T>())) return false;
      for (const Field& f : *self.fields_) {
        if (!a.attr(f.name.c_str()).equal(b.attr(f.name.c_str()))) return false;
      }
      return true;
    });
    cls_.def("__copy__", [](const T& t) { return T(t); });
    cls_.def(
        "__deepcopy__", [](const T& t, const py::object&) { return T(t); }, py::arg("memo"));
    py::list names;
    for (const Field& f : *fields) names.append(f.name);
    cls_.attr("fields") = py::tuple(names);
    return *this;
  }

  /// Sets the fields named by `kwargs` on t. Raises TypeError for a name that is not a field.
  void apply(T& t, const py::dict& kwargs) const {
    py::object obj = py::cast(&t, py::return_value_policy::reference);
    for (const auto& [key, value] : kwargs) {
      const auto k = py::str(key).cast<std::string>();
      if (!has(k)) {
        std::string valid;
        for (const Field& f : *fields_) valid += (valid.empty() ? "" : ", ") + f.name;
        throw py::type_error("unknown option '" + k + "' of " + name_ + "; the options are: " + valid);
      }
      try {
        py::setattr(obj, key, value);
      } catch (py::error_already_set& e) {
        if (!e.matches(PyExc_TypeError)) throw;
        // Messages of nested options already name the option; pybind11's own do not.
        const auto msg = py::str(e.value()).template cast<std::string>();
        if (msg.find("option '") != std::string::npos || msg.find(" must be a ") != std::string::npos) throw;
        throw py::type_error("option '" + k + "' of " + name_ + ": " + py::repr(value).template cast<std::string>() +
                             " has the wrong type (the default is " + defaultOf(k) + ")");
      }
    }
  }

  /// The option list for docstrings: "name = default" and its meaning, one entry per field.
  [[nodiscard]] std::string doc() const {
    std::string s;
    for (const Field& f : *fields_) s += "    " + f.name + " = " + f.defaultRepr + "\n        " + f.doc + "\n";
    return s;
  }

  [[nodiscard]] const std::string& name() const { return name_; }
  [[nodiscard]] std::string defaultOf(const std::string& field) const {
    for (const Field& f : *fields_) {
      if (f.name == field) return f.defaultRepr;
    }
    return "?";
  }
  [[nodiscard]] bool has(const std::string& field) const {
    for (const Field& f : *fields_) {
      if (f.name == field) return true;
    }
    return false;
  }

 private:
  struct Field {
    std::string name, doc, defaultRepr;
  };
  void add(const char* name, std::string doc, std::string defaultRepr) {
    fields_->push_back({name, std::move(doc), std::move(defaultRepr)});
  }

  py::class_<T> cls_;
  std::shared_ptr<std::vector<Field>> fields_;
  std::string name_;
};

/// Options from the function argument `argument`: None gives the defaults, a dict sets the fields
/// it names on them, an instance of the class is copied; anything else is a TypeError.
template <class T>
[[nodiscard]] T optionsFrom(const OptionsClass<T>& cls, const py::object& value, const char* argument) {
  T o;
  if (value.is_none()) return o;
  if (py::isinstance<py::dict>(value)) {
    cls.apply(o, value.cast<py::dict>());
    return o;
  }
  if (!py::isinstance(value, py::type::of<T>())) {
    throw py::type_error(std::string(argument) + " must be a " + cls.name() + " or a dict of its fields; got " +
                         py::str(py::type::of(value)).template cast<std::string>());
  }
  return value.cast<T>();
}

}  // namespace nrg::python
