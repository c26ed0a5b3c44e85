#include "devices.hpp"

#include <vector>

#include "arrays.hpp"

namespace bspline::python {

std::shared_ptr<Device> DeviceCache::open(const std::string& device) {
  if (device == "cpu") return nullptr;
  const std::scoped_lock lock(mutex_);
  if (const auto it = opened_.find(device); it != opened_.end()) return it->second;
  if (absent_.contains(device)) return nullptr;
  std::string absent;
  std::optional<vulkan::Context> context = vulkan::open_named_device(device, &absent);
  if (!context) {
    absent_.emplace(device, absent);
    return nullptr;
  }
  auto opened = std::make_shared<Device>(std::move(*context));
  opened_.emplace(device, opened);
  return opened;
}

DeviceCache& device_cache() {
  static auto* cache = new DeviceCache;  // never destroyed (see the header)
  return *cache;
}

std::optional<vulkan::Precision> parse_precision(py::handle precision) {
  if (precision.is_none()) return std::nullopt;
  if (py::isinstance<py::str>(precision)) {
    const auto name = precision.cast<std::string>();
    if (name == "f32" || name == "float32") return vulkan::Precision::f32;
    if (name == "f64" || name == "float64") return vulkan::Precision::f64;
  }
  value_error("precision " + std::string(py::repr(precision)) + ": expected None, 'f32' or 'f64'");
}

py::list list_devices() {
  py::list devices;
  std::vector<vulkan::DeviceInfo> found;
  try {
    found = vulkan::Context::list_devices();
  } catch (const vulkan::VulkanError& e) {
    if (e.failure() != vulkan::Failure::no_loader) throw;  // no Vulkan at all: no devices
  }
  for (const vulkan::DeviceInfo& d : found) {
    py::dict info;
    info["device"] = "gpu:" + std::to_string(d.index);
    info["index"] = d.index;
    info["name"] = d.name;
    info["type"] = std::string(vulkan::type_name(d.type));
    info["api_version"] = vulkan::api_version_text(d.api_version);
    info["float64"] = d.float64;
    info["max_storage_buffer_range"] = d.max_storage_buffer_range;
    info["max_workgroup_count_x"] = d.max_workgroup_count_x;
    info["max_workgroup_size_x"] = d.max_workgroup_size_x;
    info["max_workgroup_invocations"] = d.max_workgroup_invocations;
    info["device_local_bytes"] = d.device_local_bytes;
    info["subgroup_size"] = d.subgroup_size;
    devices.append(info);
  }
  return devices;
}

}  // namespace bspline::python
