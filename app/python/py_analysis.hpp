// trayseg.analyze (py_analysis.cpp).
#pragma once

#include <pybind11/pybind11.h>

namespace trayseg::python {

void bind_analysis(pybind11::module_& m);

}  // namespace trayseg::python
