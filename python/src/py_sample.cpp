#include "py_sample.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <span>
#include <vector>

#include "arrays.hpp"
#include "bspline/error.hpp"
#include "py_spline.hpp"

namespace bspline::python {

Placement place(const std::string& device, std::optional<vulkan::Precision> requested) {
  Placement placement{device_cache().open(device), vulkan::Precision::f64};
  if (placement.device && device == "auto" &&
      vulkan::auto_prefers_cpu(placement.device->context.info(), requested == vulkan::Precision::f32)) {
    placement.device = nullptr;  // lavapipe alone: the CPU path is the faster
  }
  const bool float64 = !placement.device || placement.device->context.info().float64;
  placement.precision = requested.value_or(float64 ? vulkan::Precision::f64 : vulkan::Precision::f32);
  return placement;
}

std::size_t count_of(py::handle count, const std::string& name) {
  PyObject* index = py::isinstance<py::bool_>(count) ? nullptr : PyNumber_Index(count.ptr());
  if (!index) {
    PyErr_Clear();
    value_error(name + ": expected an integer, got " + std::string(py::repr(count)));
  }
  int overflow = 0;
  const long long value = PyLong_AsLongLongAndOverflow(index, &overflow);
  Py_DECREF(index);
  if (overflow < 0 || (overflow == 0 && value < 0)) value_error(name + ": must be >= 0, got " + std::string(py::repr(count)));
  if (overflow > 0) value_error(name + ": " + std::string(py::repr(count)) + " is too large");
  return static_cast<std::size_t>(value);
}

int order_of(py::handle nu, const std::string& name) {
  const std::size_t order = count_of(nu, name);
  if (order > 1000) value_error(name + ": " + std::to_string(order) + " is not a derivative order of a spline");
  return static_cast<int>(order);
}

double end_of(py::handle value, double fallback, const std::string& name) {
  if (value.is_none()) return fallback;
  double end = 0;
  try {
    end = value.cast<double>();
  } catch (const py::cast_error&) {
    value_error(name + ": expected a number, got " + std::string(py::repr(value)));
  }
  if (!std::isfinite(end)) value_error(name + ": must be finite, got " + format_number(end));
  return end;
}

void sample_on_cpu(const Spline& spline, std::size_t count, double a, double b, int nu, Extrapolation mode,
                   void* data, bool single, unsigned threads) {
  const std::size_t d = spline.dimension();
  if (!single) {
    spline.evaluate_grid(count, a, b, 0, {static_cast<double*>(data), count * d}, nu, mode, threads);
    return;
  }
  constexpr std::size_t block = 1 << 18;  // samples evaluated in double, then rounded
  std::vector<double> values(std::min(block, count) * d);
  for (std::size_t first = 0; first < count; first += block) {
    const std::span<double> chunk(values.data(), std::min(block, count - first) * d);
    spline.evaluate_grid(count, a, b, first, chunk, nu, mode, threads);
    std::copy(chunk.begin(), chunk.end(), static_cast<float*>(data) + first * d);
  }
}

namespace {

// The samples on the device, streamed chunk by chunk into `data`.
void sample_on_device(PySpline& self, const Placement& where, std::size_t count, double a, double b, int nu,
                      Extrapolation mode, void* data) {
  const std::size_t d = self.spline().dimension();
  const std::scoped_lock lock(where.device->queue);
  vulkan::Evaluator& evaluator = self.evaluator(where.device, where.precision);
  evaluator.check_uniform(count, a, b, nu, mode);
  if (where.single()) {
    evaluator.evaluate_uniform(count, a, b, nu, mode,
                               vulkan::FloatSampleSink([&](std::size_t first, std::span<const float> values) {
                                 std::memcpy(static_cast<float*>(data) + first * d, values.data(), values.size_bytes());
                               }));
  } else {
    evaluator.evaluate_uniform(count, a, b, nu, mode,
                               vulkan::SampleSink([&](std::size_t first, std::span<const double> values) {
                                 std::memcpy(static_cast<double*>(data) + first * d, values.data(), values.size_bytes());
                               }));
  }
}

}  // namespace

py::array sample_spline(PySpline& self, py::handle count_value, py::handle a_value, py::handle b_value,
                        py::handle order, const std::string& device, py::handle precision_value, py::handle out_value,
                        py::handle extrapolate) {
  const Spline& spline = self.spline();
  const std::size_t count = count_of(count_value, "count");
  const int nu = order_of(order, "nu");
  const double a = end_of(a_value, spline.domain_begin(), "a");
  const double b = end_of(b_value, spline.domain_end(), "b");
  std::optional<vulkan::Precision> precision = parse_precision(precision_value);
  const std::vector<py::ssize_t> leading{static_cast<py::ssize_t>(count)};
  const bool given = !out_value.is_none();
  py::array out = py::array_t<double>(0);
  if (given) {
    if (!py::isinstance<py::array>(out_value)) value_error("out: expected a numpy.ndarray");
    out = py::reinterpret_borrow<py::array>(out_value);
    if (!precision) {
      const char size = static_cast<char>(out.dtype().itemsize() / (self.shape().complex ? 2 : 1));
      precision = size == 4 ? vulkan::Precision::f32 : vulkan::Precision::f64;
    }
  }
  const Extrapolation mode = self.mode(extrapolate);
  const double ends[2] = {a, b};
  check_sampling(spline.sampling_domain(), nu, mode, ends);  // before anything is written
  const Placement where = place(device, precision);
  if (given) {
    check_out(out, leading, self.shape(), where.single());
  } else {
    out = new_values(leading, self.shape(), where.single());
  }
  if (count == 0) return out;
  void* data = out.mutable_data();
  const py::gil_scoped_release unlocked;
  if (where.device) {
    sample_on_device(self, where, count, a, b, nu, mode, data);
  } else {
    sample_on_cpu(spline, count, a, b, nu, mode, data, where.single());
  }
  return out;
}

}  // namespace bspline::python
