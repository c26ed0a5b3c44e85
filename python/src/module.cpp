// bspline_vk._core: the compiled half of the bspline_vk package. The one place where the
// library's errors become Python exceptions: bspline::Error is ValueError (bad data, options,
// samples outside the domain under extrapolate='error'), vulkan::VulkanError is
// bspline_vk.VulkanError, a RuntimeError carrying the failure and the VkResult's name.
#include <pybind11/pybind11.h>

#include <string>

#include "bspline/basis.hpp"
#include "bspline/error.hpp"
#include "bspline/spline.hpp"
#include "bspline/vulkan/context.hpp"
#include "devices.hpp"
#include "py_batch.hpp"
#include "py_spline.hpp"

namespace py = pybind11;
namespace vk = bspline::vulkan;

namespace {

const char* failure_name(vk::Failure failure) {
  switch (failure) {
    case vk::Failure::no_loader: return "no_loader";
    case vk::Failure::no_device: return "no_device";
    case vk::Failure::unsupported: return "unsupported";
    case vk::Failure::out_of_memory: return "out_of_memory";
    case vk::Failure::device_lost: return "device_lost";
    case vk::Failure::vulkan: return "vulkan";
  }
  return "vulkan";
}

// bspline_vk.VulkanError (a translator is a plain function: it finds the type here; the module
// attribute holds the reference).
PyObject* vulkan_error_type = nullptr;

void translate_errors() {
  py::register_exception_translator([](std::exception_ptr thrown) {
    try {
      if (thrown) std::rethrow_exception(thrown);
    } catch (const bspline::Error& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const vk::VulkanError& e) {
      const std::string result = e.result() == VK_SUCCESS ? "" : std::string(vk::result_name(e.result()));
      std::string message = e.what();
      if (!result.empty() && message.find(result) == std::string::npos) message += " (" + result + ")";
      const auto vulkan_error = py::reinterpret_borrow<py::object>(vulkan_error_type);
      py::object error = vulkan_error(message);
      error.attr("failure") = failure_name(e.failure());
      error.attr("result") = result.empty() ? py::object(py::none()) : py::object(py::str(result));
      PyErr_SetObject(vulkan_error.ptr(), error.ptr());
    }
  });
}

}  // namespace

PYBIND11_MODULE(_core, module) {
  module.doc() = "bspline-vk's compiled core: fits, CPU evaluation, Vulkan sampling (use bspline_vk).";
  py::object vulkan_error = py::reinterpret_steal<py::object>(
      PyErr_NewExceptionWithDoc("bspline_vk.VulkanError",
                                "A Vulkan device failed: .failure names how ('no_loader', 'no_device', "
                                "'unsupported', 'out_of_memory', 'device_lost', 'vulkan'), .result the VkResult.",
                                PyExc_RuntimeError, nullptr));
  module.attr("VulkanError") = vulkan_error;
  vulkan_error_type = vulkan_error.ptr();
  translate_errors();
  bspline::python::bind_spline(module);
  bspline::python::bind_batch(module);
  module.def("devices", &bspline::python::list_devices,
             "The Vulkan devices (what `bspline devices` lists): one dict each, with 'device' the name "
             "sample(device=...) takes.");
  module.attr("max_degree") = bspline::max_degree;
}
