// The Vulkan devices of the process: `device="auto" | "cpu" | "gpu" | "gpu:N"` as the CLI reads
// it, each device opened once (creating an instance loads the drivers: tens of milliseconds)
// and shared by every spline and batch that samples on it.
#pragma once

#include <pybind11/pybind11.h>

#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <utility>

#include "bspline/vulkan/context.hpp"
#include "bspline/vulkan/evaluator.hpp"

namespace bspline::python {

namespace py = pybind11;

// One opened device. Its queue is shared by every evaluator made on it: whoever submits holds
// `queue` (Vulkan's rule for VkQueue), which also serializes use of those evaluators.
struct Device {
  explicit Device(vulkan::Context&& opened) : context(std::move(opened)) {}
  vulkan::Context context;
  std::mutex queue;
};

// The devices opened so far, by the name they were asked for.
class DeviceCache {
 public:
  // The device for `device`, opened on first use by vulkan::open_named_device; nullptr for
  // "cpu", and for "auto" where there is none. Throws what open_named_device throws.
  std::shared_ptr<Device> open(const std::string& device);

 private:
  std::mutex mutex_;
  std::map<std::string, std::shared_ptr<Device>> opened_;
  std::map<std::string, std::string> absent_;  // "auto": why there is no device
};

// The process's cache, made on first use and kept to the process's end: its devices outlive
// every evaluator made on them, whatever order the interpreter's shutdown frees objects in.
DeviceCache& device_cache();

// Precision of a sample request: "f32" / "float32", "f64" / "float64", or None (nullopt).
std::optional<vulkan::Precision> parse_precision(py::handle precision);

// bv.devices(): what `bspline devices` lists, one dict per device.
py::list list_devices();

}  // namespace bspline::python
