// bspline_vk.BSpline: a fitted spline with SciPy's BSpline face (t, c, k, axis, extrapolate,
// __call__, derivative, antiderivative, integrate) plus roots and sample on Vulkan. The core's
// Spline does the work; this layer only shapes arrays and reads SciPy's arguments.
#pragma once

#include <pybind11/pybind11.h>

#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <utility>

#include "arrays.hpp"
#include "bspline/spline.hpp"
#include "bspline/vulkan/evaluator.hpp"
#include "devices.hpp"

namespace bspline::python {

// The Extrapolation for SciPy's `extrapolate`: True extends, False gives NaN, and the names
// "extend", "periodic", "clamp", "nan", "error". Throws ValueError for anything else.
Extrapolation extrapolation_of(py::handle extrapolate);

class PySpline {
 public:
  PySpline(Spline spline, ValueShape shape, int axis, py::object extrapolate);

  const Spline& spline() const noexcept { return spline_; }
  const ValueShape& shape() const noexcept { return shape_; }
  int axis() const noexcept { return axis_; }
  // SciPy's attribute: True, False, or a mode's name.
  const py::object& extrapolate() const noexcept { return extrapolate_; }
  void set_extrapolate(py::object extrapolate);
  // The mode of a call: `extrapolate`, or this spline's when it is None.
  Extrapolation mode(py::handle extrapolate) const;

  // This spline on `device` in `precision`, uploaded on first use and kept. The caller holds
  // device.queue. Throws VulkanError (float64 on a device without it: naming precision='f32').
  vulkan::Evaluator& evaluator(const std::shared_ptr<Device>& device, vulkan::Precision precision);

 private:
  Spline spline_;
  ValueShape shape_;
  int axis_ = 0;
  py::object extrapolate_;
  struct Uploaded {
    std::shared_ptr<Device> device;  // outlives its evaluator
    std::unique_ptr<vulkan::Evaluator> evaluator;
  };
  std::mutex mutex_;
  std::map<std::pair<const Device*, vulkan::Precision>, Uploaded> uploaded_;
};

// The boundary make_interp_spline settled (bspline_vk/__init__.py): a rule's name
// ("not-a-knot", "natural", "clamped", "periodic"), or a list of (end, order, values) items with
// end "left" or "right" and values one per component.
Boundary boundary_of(py::handle spec);

// A message of the core about the points with SciPy's names for them: t[i] becomes x[i] and
// p[i] becomes y[i].
std::string in_scipy_names(std::string message);

void bind_spline(py::module_& module);

}  // namespace bspline::python
