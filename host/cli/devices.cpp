// bspline devices: what the Vulkan loader reports, with the limits that shape the evaluator.
#include <cstdio>

#include "bspline/vulkan/context.hpp"
#include "commands.hpp"

namespace bspline::cli {

void run_devices() {
  const std::vector<vulkan::DeviceInfo> devices = vulkan::Context::list_devices();
  if (devices.empty()) std::puts("no Vulkan devices");
  for (const vulkan::DeviceInfo& d : devices) {
    std::printf("gpu:%u  %s\n", d.index, d.name.c_str());
    std::printf("  type %s, Vulkan %s, float64 %s\n", std::string(vulkan::type_name(d.type)).c_str(),
                vulkan::api_version_text(d.api_version).c_str(), d.float64 ? "yes" : "no");
    std::printf(
        "  maxStorageBufferRange %llu, maxComputeWorkGroupCount.x %u, maxComputeWorkGroupSize.x %u, "
        "maxComputeWorkGroupInvocations %u\n",
        static_cast<unsigned long long>(d.max_storage_buffer_range), d.max_workgroup_count_x, d.max_workgroup_size_x,
        d.max_workgroup_invocations);
    std::printf("  device-local memory %.1f GiB\n", static_cast<double>(d.device_local_bytes) / (1 << 30));
    std::printf("  subgroupSize %u\n", d.subgroup_size);
  }
}

}  // namespace bspline::cli
