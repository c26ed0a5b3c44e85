// sample(): uniform grids on a Vulkan device (or on the CPU), into new arrays or the caller's.
// Shared by BSpline.sample and SplineBatch.sample: where a job runs and in which precision, and
// the CPU path.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <cstddef>
#include <memory>
#include <optional>
#include <string>

#include "bspline/spline.hpp"
#include "bspline/vulkan/evaluator.hpp"
#include "devices.hpp"

namespace bspline::python {

class PySpline;

// Where a sample job runs: a device (null: the CPU) and the precision of the result.
struct Placement {
  std::shared_ptr<Device> device;
  vulkan::Precision precision = vulkan::Precision::f64;
  bool single() const noexcept { return precision == vulkan::Precision::f32; }
};

// Opens `device` (see DeviceCache::open). The precision: `requested`, else f64 where the
// device has shaderFloat64 (and on the CPU), else f32. On the CPU, f32 results are the float64
// values rounded.
Placement place(const std::string& device, std::optional<vulkan::Precision> requested);

// The sample count of a request: an integer >= 0, else ValueError naming `name`.
std::size_t count_of(py::handle count, const std::string& name);
// A derivative order nu: an integer >= 0 (orders above the degree are the zero spline's, as
// SciPy's), else ValueError naming `name`.
int order_of(py::handle nu, const std::string& name);
// A grid end: None (`fallback`) or a finite number, else ValueError naming `name`.
double end_of(py::handle value, double fallback, const std::string& name);

// `count` samples of d^nu f / dt^nu over [a, b] on the CPU, written (as doubles, or rounded to
// floats with `single`) at `data`: count x dimension values, on up to `threads` threads (0: all).
void sample_on_cpu(const Spline& spline, std::size_t count, double a, double b, int nu, Extrapolation mode,
                   void* data, bool single, unsigned threads = 0);

// BSpline.sample (see py_spline.cpp's docstring).
py::array sample_spline(PySpline& self, py::handle count, py::handle a, py::handle b, py::handle nu, const std::string& device,
                        py::handle precision, py::handle out, py::handle extrapolate);

}  // namespace bspline::python
