#include "py_spline.hpp"

#include <pybind11/stl.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <tuple>
#include <vector>

#include "bspline/error.hpp"
#include "bspline/interpolate.hpp"
#include "py_sample.hpp"

namespace bspline::python {

using namespace pybind11::literals;

Extrapolation extrapolation_of(py::handle extrapolate) {
  if (py::isinstance<py::bool_>(extrapolate)) {
    return extrapolate.cast<bool>() ? Extrapolation::extend : Extrapolation::nan;
  }
  if (py::isinstance<py::str>(extrapolate)) {
    const auto name = extrapolate.cast<std::string>();
    if (name == "extend" || name == "periodic" || name == "clamp" || name == "nan" || name == "error") {
      return parse_extrapolation(name);
    }
  }
  value_error("extrapolate " + std::string(py::repr(extrapolate)) +
              ": expected True, False, 'periodic', 'clamp', 'nan', 'error' or 'extend'");
}

PySpline::PySpline(Spline spline, ValueShape shape, int axis, py::object extrapolate)
    : spline_(std::move(spline)), shape_(std::move(shape)), axis_(axis) {
  set_extrapolate(std::move(extrapolate));
}

void PySpline::set_extrapolate(py::object extrapolate) {
  if (spline_.periodic() || extrapolation_of(extrapolate) != Extrapolation::periodic) {
    extrapolate_ = std::move(extrapolate);
    return;
  }
  value_error("extrapolate 'periodic' needs a periodic spline (bc_type='periodic')");
}

Extrapolation PySpline::mode(py::handle extrapolate) const {
  return extrapolation_of(extrapolate.is_none() ? py::handle(extrapolate_) : extrapolate);
}

vulkan::Evaluator& PySpline::evaluator(const std::shared_ptr<Device>& device, vulkan::Precision precision) {
  const std::scoped_lock lock(mutex_);
  Uploaded& uploaded = uploaded_[{device.get(), precision}];
  if (!uploaded.evaluator) {
    try {
      uploaded.evaluator = std::make_unique<vulkan::Evaluator>(device->context, spline_, precision);
    } catch (const vulkan::VulkanError& e) {
      uploaded_.erase({device.get(), precision});
      if (e.failure() != vulkan::Failure::unsupported) throw;
      throw vulkan::VulkanError(e.failure(), std::string(e.what()) + " (use precision='f32')", e.result());
    }
    uploaded.device = device;
  }
  return *uploaded.evaluator;
}

namespace {

// SciPy's result layout for a spline with `axis`: the sample dimensions go where the
// interpolation axis was.
py::array move_sample_axes(py::array values, py::ssize_t sample_dims, int axis) {
  if (axis == 0) return values;
  std::vector<py::ssize_t> order;
  const py::ssize_t dims = values.ndim();
  for (py::ssize_t i = sample_dims; i < sample_dims + axis; ++i) order.push_back(i);
  for (py::ssize_t i = 0; i < sample_dims; ++i) order.push_back(i);
  for (py::ssize_t i = sample_dims + axis; i < dims; ++i) order.push_back(i);
  return values.attr("transpose")(py::tuple(py::cast(order)));
}

constexpr std::size_t release_gil_above = 1024;  // values: below, releasing costs more than it frees

py::array call(const PySpline& self, py::handle x, py::handle order, py::handle extrapolate) {
  const int nu = order_of(order, "nu");
  const Doubles t = as_doubles(x, "x");
  const std::vector<py::ssize_t> leading(t.shape(), t.shape() + t.ndim());
  py::array values = new_values(leading, self.shape());
  const auto count = static_cast<std::size_t>(t.size());
  const std::span<const double> at(t.data(), count);
  const std::span<double> out(static_cast<double*>(values.mutable_data()), count * self.spline().dimension());
  const Extrapolation mode = self.mode(extrapolate);
  if (out.size() > release_gil_above) {
    const py::gil_scoped_release unlocked;
    self.spline().evaluate(at, out, nu, mode);
  } else {
    self.spline().evaluate(at, out, nu, mode);
  }
  return move_sample_axes(std::move(values), t.ndim(), self.axis());
}

std::vector<py::ssize_t> coefficient_shape(const PySpline& self) {
  std::vector<py::ssize_t> shape{static_cast<py::ssize_t>(self.spline().coefficient_count())};
  shape.insert(shape.end(), self.shape().shape.begin(), self.shape().shape.end());
  return shape;
}

// A derived spline keeps the value shape and axis; its extrapolation is SciPy's.
std::unique_ptr<PySpline> derived(const PySpline& self, Spline spline, py::object extrapolate) {
  return std::make_unique<PySpline>(std::move(spline), self.shape(), self.axis(), std::move(extrapolate));
}

std::unique_ptr<PySpline> derivative(const PySpline& self, py::handle order) {
  const int nu = order_of(order, "nu");
  Spline d = [&] {
    const py::gil_scoped_release unlocked;
    return self.spline().derivative(nu);
  }();
  return derived(self, std::move(d), self.extrapolate());
}

// SciPy's integrate: extrapolate=False integrates over the part of [a, b] inside the domain.
py::array integrate(const PySpline& self, double a, double b, py::handle extrapolate) {
  const py::handle how = extrapolate.is_none() ? py::handle(self.extrapolate()) : extrapolate;
  const bool inside_only = py::isinstance<py::bool_>(how) && !how.cast<bool>();
  std::vector<double> integral(self.spline().dimension(), 0.0);
  if (inside_only) {
    const double sign = b < a ? -1.0 : 1.0;
    const double lo = std::max(std::min(a, b), self.spline().domain_begin());
    const double hi = std::min(std::max(a, b), self.spline().domain_end());
    if (lo < hi) integral = self.spline().integral(lo, hi, Extrapolation::extend);
    for (double& v : integral) v *= sign;
  } else {
    const Extrapolation mode = extrapolation_of(how);
    const py::gil_scoped_release unlocked;
    integral = self.spline().integral(a, b, mode);
  }
  py::array values = new_values({}, self.shape());
  std::copy(integral.begin(), integral.end(), static_cast<double*>(values.mutable_data()));
  return values;
}

// PPoly.roots' convention: each root once; an interval where the spline equals the value
// gives its start followed by NaN. One array per component (an object array of the value shape
// where y had more than one component).
py::object roots(const PySpline& self, double value) {
  if (self.shape().complex) value_error("roots: the spline is complex; take the roots of its real or imaginary part");
  const std::size_t dimension = self.spline().dimension();
  std::vector<std::vector<Spline::Root>> found(dimension);
  {
    const py::gil_scoped_release unlocked;
    for (std::size_t k = 0; k < dimension; ++k) found[k] = self.spline().roots(value, k);
  }
  auto to_array = [](const std::vector<Spline::Root>& roots) {
    std::vector<double> flat;
    for (const Spline::Root& r : roots) {
      flat.push_back(r.begin);
      if (r.end > r.begin) flat.push_back(std::numeric_limits<double>::quiet_NaN());
    }
    py::array_t<double> array(static_cast<py::ssize_t>(flat.size()));
    std::copy(flat.begin(), flat.end(), array.mutable_data());
    return array;
  };
  if (self.shape().shape.empty()) return to_array(found[0]);
  py::object result = py::module_::import("numpy").attr("empty")(py::tuple(py::cast(self.shape().shape)),
                                                                   "dtype"_a = "object");
  py::object flat = result.attr("reshape")(-1);
  for (std::size_t k = 0; k < dimension; ++k) flat[py::int_(k)] = to_array(found[k]);
  return result;
}

std::unique_ptr<PySpline> antiderivative(const PySpline& self, py::handle order) {
  const int nu = order_of(order, "nu");
  Spline integral = [&] {
    const py::gil_scoped_release unlocked;
    return self.spline().antiderivative(nu);
  }();
  // As SciPy: the antiderivative of a periodic spline is not periodic; NaN outside.
  const bool periodic = py::isinstance<py::str>(self.extrapolate()) &&
                        self.extrapolate().cast<std::string>() == "periodic";
  return derived(self, std::move(integral), periodic ? py::object(py::bool_(false)) : self.extrapolate());
}

}  // namespace

std::string in_scipy_names(std::string message) {
  // The core names the points (t_i, p_i), the seed's names; here they are x[i] and y[i].
  for (std::size_t at = 1; (at = message.find('[', at)) != std::string::npos; ++at) {
    char& name = message[at - 1];
    const bool word = at == 1 || message[at - 2] == ' ';  // "t[3]", not "knots[3]"
    if (word && (name == 't' || name == 'p')) name = name == 't' ? 'x' : 'y';
  }
  return message;
}

Boundary boundary_of(py::handle spec) {
  if (py::isinstance<py::str>(spec)) return parse_boundary(spec.cast<std::string>());
  std::vector<EndCondition> conditions;
  for (py::handle item : spec) {
    const auto [end, order, values] = item.cast<std::tuple<std::string, int, std::vector<double>>>();
    conditions.push_back({end == "left" ? End::left : End::right, order, values});
  }
  return Boundary::explicit_conditions(std::move(conditions));
}

namespace {

// make_interp_spline's core: x (m + 1), y (m + 1, d) doubles, a settled boundary.
std::unique_ptr<PySpline> fit(py::handle x, py::handle y, int k, py::handle boundary, ValueShape shape, int axis) {
  const Doubles t = as_doubles(x, "x");
  const Doubles values = as_doubles(y, "y");
  const Boundary ends = boundary_of(boundary);
  const Points points{{t.data(), static_cast<std::size_t>(t.size())},
                      {values.data(), static_cast<std::size_t>(values.size())},
                      shape.dimension()};
  Spline spline = [&] {
    const py::gil_scoped_release unlocked;
    try {
      return interpolate(points, k, ends);
    } catch (const Error& e) {
      throw Error(e.kind(), in_scipy_names(e.what()), e.index());
    }
  }();
  py::object extrapolate = spline.periodic() ? py::object(py::str("periodic")) : py::object(py::bool_(true));
  return std::make_unique<PySpline>(std::move(spline), std::move(shape), axis, std::move(extrapolate));
}

}  // namespace

void bind_spline(py::module_& module) {
  module.def(
      "_fit",
      [](py::handle x, py::handle y, int k, py::handle boundary, std::vector<py::ssize_t> shape, bool complex,
         int axis) { return fit(x, y, k, boundary, ValueShape{std::move(shape), complex}, axis); },
      "x"_a, "y"_a, "k"_a, "boundary"_a, "shape"_a, "complex"_a, "axis"_a,
      "make_interp_spline's core (see bspline_vk/__init__.py): y of shape (len(x), d).");
  py::class_<PySpline>(module, "BSpline", R"(An interpolating B-spline, made by make_interp_spline.

t, c, k are SciPy's: scipy.interpolate.BSpline(s.t, s.c, s.k) is the same function. Calls
evaluate on the CPU in float64; sample() evaluates a uniform grid on a Vulkan device.)")
      .def("__call__", &call, "x"_a, "nu"_a = 0, "extrapolate"_a = py::none(),
           "Values (or the nu-th derivative) at x: shape x.shape + y's value shape, placed at axis as SciPy does.")
      .def_property_readonly(
          "t", [](const PySpline& s) {
            const auto knots = s.spline().knots();
            return copy_of(knots.data(), {static_cast<py::ssize_t>(knots.size())}, false);
          }, "The knots (a copy).")
      .def_property_readonly(
          "c", [](const PySpline& s) {
            return copy_of(s.spline().coefficients().data(), coefficient_shape(s), s.shape().complex);
          }, "The coefficients, shape (len(t) - k - 1,) + y's value shape (a copy).")
      .def_property_readonly("k", [](const PySpline& s) { return s.spline().degree(); }, "The degree.")
      .def_property_readonly("axis", &PySpline::axis, "The interpolation axis of y.")
      .def_property("extrapolate", &PySpline::extrapolate, &PySpline::set_extrapolate,
                    "True, False (NaN outside), 'periodic', 'clamp' or 'error'.")
      .def_property_readonly("domain", [](const PySpline& s) {
            return py::make_tuple(s.spline().domain_begin(), s.spline().domain_end());
          }, "(t[k], t[len(t) - k - 1]): the interval the points span.")
      .def("derivative", &derivative, "nu"_a = 1, "The nu-th derivative as a spline of degree k - nu.")
      .def("antiderivative", &antiderivative, "nu"_a = 1,
           "The nu-th antiderivative (degree k + nu), zero at the domain's start.")
      .def("integrate", &integrate, "a"_a, "b"_a, "extrapolate"_a = py::none(),
           "The integral over [a, b], of y's value shape. extrapolate=False: over the part inside the domain.")
      .def("roots", &roots, "value"_a = 0.0,
           "Where the spline equals value inside the domain, sorted (PPoly.roots' convention).")
      .def("sample", &sample_spline, "count"_a, "a"_a = py::none(), "b"_a = py::none(), "nu"_a = 0,
           "device"_a = "auto", "precision"_a = py::none(), "out"_a = py::none(), "extrapolate"_a = py::none(),
           R"(count samples over [a, b] (default: the domain), numpy.linspace's grid, on a Vulkan device.

device: 'auto' (a Vulkan device if there is one, else the CPU), 'cpu', 'gpu' or 'gpu:N'.
precision: 'f32' or 'f64' (None: f64 where the device has it). Returns a new array of shape
(count,) + y's value shape, or fills out (C-contiguous, that dtype and shape).)")
      .def("__repr__", [](const PySpline& s) {
        return "<bspline_vk.BSpline k=" + std::to_string(s.spline().degree()) + " on [" +
               format_number(s.spline().domain_begin()) + ", " + format_number(s.spline().domain_end()) + "], " +
               std::to_string(s.spline().intervals()) + " intervals, " + to_string(s.spline().boundary()) + ">";
      });
}

}  // namespace bspline::python
