// The parts of the `nrg` Python module, each bound in its own .cpp (compile time on 2 cores).
#pragma once

#include <pybind11/pybind11.h>

namespace nrg::python {

/// samples(), detect(), texels(), the Structure class and the Options classes they take.
void bindDetection(pybind11::module_& m);

}  // namespace nrg::python
