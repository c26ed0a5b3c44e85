// bspline_vk.SplineBatch and make_interp_splines' core.
#pragma once

#include <pybind11/pybind11.h>

namespace bspline::python {

void bind_batch(pybind11::module_& module);

}  // namespace bspline::python
