// bspline_vk.SplineBatch: many splines fitted together (on all cores) and sampled in one
// dispatch of bspline::vulkan::Batch.
#include "py_batch.hpp"

#include <pybind11/stl.h>

#include <cstring>
#include <map>
#include <memory>
#include <mutex>
#include <vector>

#include "arrays.hpp"
#include "bspline/batch.hpp"
#include "bspline/parallel.hpp"
#include "bspline/vulkan/batch.hpp"
#include "py_sample.hpp"
#include "py_spline.hpp"

namespace bspline::python {

using namespace pybind11::literals;

namespace {

class PyBatch {
 public:
  PyBatch(std::vector<Spline> splines, std::vector<ValueShape> shapes)
      : splines_(std::move(splines)), shapes_(std::move(shapes)) {}

  std::size_t size() const noexcept { return splines_.size(); }

  std::unique_ptr<PySpline> at(py::ssize_t index) const {
    const auto n = static_cast<py::ssize_t>(size());
    if (index < -n || index >= n) throw py::index_error("curve " + std::to_string(index) + " of " + std::to_string(n));
    const auto i = static_cast<std::size_t>(index < 0 ? index + n : index);
    const Spline& s = splines_[i];
    py::object extrapolate = s.periodic() ? py::object(py::str("periodic")) : py::object(py::bool_(true));
    return std::make_unique<PySpline>(s, shapes_[i], 0, std::move(extrapolate));
  }

  py::list sample(py::handle counts, py::handle a, py::handle b, py::handle order, const std::string& device,
                  py::handle precision, py::handle extrapolate) {
    const int nu = order_of(order, "nu");
    const std::vector<vulkan::CurveRequest> requests = requests_of(counts, a, b);
    const std::optional<Extrapolation> mode =
        extrapolate.is_none() ? std::nullopt : std::optional(extrapolation_of(extrapolate));
    for (std::size_t i = 0; i < size(); ++i) {  // every curve's refusals before any work
      const double ends[2] = {*requests[i].a, *requests[i].b};
      try {
        check_sampling(splines_[i].sampling_domain(), nu, mode, ends);
      } catch (const Error& e) {
        throw Error(e.kind(), "curve " + std::to_string(i) + ": " + e.what(), e.index());
      }
    }
    const Placement where = place(device, parse_precision(precision));
    std::vector<py::array> results;
    for (std::size_t i = 0; i < size(); ++i) {
      results.push_back(new_values({static_cast<py::ssize_t>(requests[i].count)}, shapes_[i], where.single()));
    }
    std::vector<void*> data;
    for (py::array& r : results) data.push_back(r.mutable_data());
    {
      const py::gil_scoped_release unlocked;
      if (where.device) {
        sample_on_device(where, requests, nu, mode, data);
      } else {
        parallel_for(size(), 1, 0, [&](std::size_t begin, std::size_t end) {  // curves on every thread
          for (std::size_t i = begin; i < end; ++i) {
            const Spline& s = splines_[i];
            sample_on_cpu(s, requests[i].count, *requests[i].a, *requests[i].b, nu,
                          mode.value_or(s.default_extrapolation()), data[i], where.single(), 1);
          }
        });
      }
    }
    py::list list;
    for (py::array& r : results) list.append(std::move(r));
    return list;
  }

 private:
  // counts: one integer for every curve or one per curve; a, b: None (each curve's domain), one
  // number, or one per curve.
  std::vector<vulkan::CurveRequest> requests_of(py::handle counts, py::handle a, py::handle b) const {
    auto item = [&](py::handle value, std::size_t i, const char* name) -> py::object {
      if (value.is_none() || !py::isinstance<py::sequence>(value) || py::isinstance<py::str>(value)) {
        return py::reinterpret_borrow<py::object>(value);
      }
      const auto list = py::reinterpret_borrow<py::sequence>(value);
      if (list.size() != size()) {
        value_error(std::string(name) + ": " + std::to_string(list.size()) + " values for " + std::to_string(size()) +
                    " curves");
      }
      return list[i];
    };
    std::vector<vulkan::CurveRequest> requests(size());
    for (std::size_t i = 0; i < size(); ++i) {
      const std::string curve = "curve " + std::to_string(i) + ": ";
      requests[i].count = count_of(item(counts, i, "count"), curve + "count");
      requests[i].a = end_of(item(a, i, "a"), splines_[i].domain_begin(), curve + "a");
      requests[i].b = end_of(item(b, i, "b"), splines_[i].domain_end(), curve + "b");
    }
    return requests;
  }

  // One dispatch for every curve; the doubles it returns are copied (or rounded) into `data`.
  void sample_on_device(const Placement& where, const std::vector<vulkan::CurveRequest>& requests, int nu,
                        std::optional<Extrapolation> mode, const std::vector<void*>& data) {
    const std::scoped_lock lock(where.device->queue);
    vulkan::Batch& batch = uploaded(where);
    vulkan::BatchPlacement placement;
    const std::vector<double> values = batch.evaluate(requests, nu, mode, &placement);
    for (std::size_t i = 0; i < size(); ++i) {
      const double* first = values.data() + placement.positions[i];
      const std::size_t n = requests[i].count * splines_[i].dimension();
      if (where.single()) {
        std::copy_n(first, n, static_cast<float*>(data[i]));
      } else {
        std::memcpy(data[i], first, n * sizeof(double));
      }
    }
  }

  vulkan::Batch& uploaded(const Placement& where) {
    const std::scoped_lock lock(mutex_);
    Uploaded& u = uploaded_[{where.device.get(), where.precision}];
    if (!u.batch) {
      try {
        u.batch = std::make_unique<vulkan::Batch>(where.device->context, splines_, where.precision);
      } catch (...) {
        uploaded_.erase({where.device.get(), where.precision});
        throw;
      }
      u.device = where.device;
    }
    return *u.batch;
  }

  std::vector<Spline> splines_;
  std::vector<ValueShape> shapes_;
  struct Uploaded {
    std::shared_ptr<Device> device;  // outlives its batch
    std::unique_ptr<vulkan::Batch> batch;
  };
  std::mutex mutex_;
  std::map<std::pair<const Device*, vulkan::Precision>, Uploaded> uploaded_;
};

// make_interp_splines' core: each problem (x, y as (m + 1, d) doubles, settled boundary, value
// shape, complex) fitted on all cores.
std::unique_ptr<PyBatch> fit_all(const py::list& problems, int k) {
  std::vector<Doubles> arrays;  // keep the inputs alive (and in place) while the fit reads them
  std::vector<CurveProblem> curves;
  std::vector<ValueShape> shapes;
  for (py::handle problem : problems) {
    const auto item = py::reinterpret_borrow<py::tuple>(problem);
    arrays.push_back(as_doubles(item[0], "x"));
    arrays.push_back(as_doubles(item[1], "y"));
    shapes.push_back({item[3].cast<std::vector<py::ssize_t>>(), item[4].cast<bool>()});
    curves.push_back({{}, k, boundary_of(item[2])});
  }
  if (curves.empty()) value_error("make_interp_splines: no curves");
  for (std::size_t i = 0; i < curves.size(); ++i) {
    const Doubles& x = arrays[2 * i];
    const Doubles& y = arrays[2 * i + 1];
    curves[i].points = {{x.data(), static_cast<std::size_t>(x.size())},
                        {y.data(), static_cast<std::size_t>(y.size())},
                        shapes[i].dimension()};
  }
  std::vector<Spline> splines = [&] {
    const py::gil_scoped_release unlocked;
    try {
      return interpolate_all(curves);
    } catch (const Error& e) {
      throw Error(e.kind(), in_scipy_names(e.what()), e.index());
    }
  }();
  return std::make_unique<PyBatch>(std::move(splines), std::move(shapes));
}

}  // namespace

void bind_batch(py::module_& module) {
  module.def("_fit_all", &fit_all, "problems"_a, "k"_a,
             "make_interp_splines' core (see bspline_vk/__init__.py).");
  py::class_<PyBatch>(module, "SplineBatch", R"(Splines fitted together by make_interp_splines.

len(batch) curves; batch[i] is curve i as a BSpline; batch.sample(...) samples every curve in one
Vulkan dispatch.)")
      .def("__len__", &PyBatch::size)
      .def("__getitem__", &PyBatch::at, "index"_a)
      .def("sample", &PyBatch::sample, "count"_a, "a"_a = py::none(), "b"_a = py::none(), "nu"_a = 0,
           "device"_a = "auto", "precision"_a = py::none(), "extrapolate"_a = py::none(),
           R"(Samples every curve: count (one integer, or one per curve) over [a, b] (None: each
curve's domain; a number, or one per curve). Returns a list of arrays, curve i's of shape
(count_i,) + its value shape, float32 or float64 as precision says (see BSpline.sample).)");
}

}  // namespace bspline::python
