// numpy arrays in and out of the core: input read in place where it is already C-contiguous
// float64 (converted once otherwise), results as new arrays or the caller's `out`, and the
// shapes SciPy gives them.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <cstddef>
#include <span>
#include <string>
#include <vector>

namespace bspline::python {

namespace py = pybind11;
using Doubles = py::array_t<double, py::array::c_style>;

// Throws py::value_error with the message (the one way this layer reports bad input).
[[noreturn]] void value_error(const std::string& message);

// `value` as C-contiguous doubles, without a copy where it already is one. Accepts whatever
// numpy reads as real numbers (floats, integers); throws ValueError naming `name` for complex,
// non-numeric (strings, objects, bool) or unreadable input.
Doubles as_doubles(py::handle value, const std::string& name);

// The values of every sample: `dimension` doubles a sample, the layout of the core. A curve's
// values have `shape` (y's shape without the interpolation axis); complex ones are stored as
// (re, im) pairs, so dimension = 2 * prod(shape).
struct ValueShape {
  std::vector<py::ssize_t> shape;
  bool complex = false;
  std::size_t dimension() const;
};

// A new array of `shape` (float64, or complex128 read from (re, im) pairs) holding a copy of
// the values at `data`: writeable, as SciPy's evaluation needs, and never the spline's own.
py::array copy_of(const double* data, const std::vector<py::ssize_t>& shape, bool complex);

// The dtype of values: float64 / complex128, or float32 / complex64 with `single`.
py::dtype value_dtype(const ValueShape& shape, bool single);

// A new, uninitialized array of shape `leading` + the value shape; its buffer holds the core's
// layout (complex: re, im pairs), so results are written into it directly.
py::array new_values(std::vector<py::ssize_t> leading, const ValueShape& shape, bool single = false);

// Checks that `out` can take the samples: an ndarray, C-contiguous, writeable, of the value
// dtype and of shape `leading` + the value shape. Throws ValueError saying what differs.
void check_out(const py::array& out, const std::vector<py::ssize_t>& leading, const ValueShape& shape, bool single);

}  // namespace bspline::python
