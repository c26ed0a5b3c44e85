// The PNG plot's Vulkan device: an instance and a device of its own with a graphics and compute
// queue, reached through the CLI's own volk (beside the library's, whose symbols are local to
// it), and the objects the renderer makes on it, each owned by bspline::vulkan::Owned. Include
// after <volk.h> (VK_NO_PROTOTYPES).
#pragma once

#include <volk.h>

#include <cstddef>
#include <cstdint>

#include "bspline/vulkan/owned.hpp"

namespace bspline::cli {

using vulkan::Owned;
using vulkan::OwnedRoot;

// A host-visible, coherent buffer, mapped.
struct HostBuffer {
  Owned<VkDeviceMemory> memory;  // freed after the buffer
  Owned<VkBuffer> buffer;
  void* mapped = nullptr;
};

class PlotDevice {
 public:
  // A device with a queue that does graphics and compute: discrete, else integrated, else any.
  // Throws vulkan::VulkanError (no_loader, no_device, or the failed call).
  PlotDevice();

  VkInstance instance() const noexcept { return instance_.get(); }
  VkPhysicalDevice physical() const noexcept { return physical_; }
  VkDevice device() const noexcept { return device_.get(); }
  std::uint32_t family() const noexcept { return family_; }
  VkQueue queue() const noexcept { return queue_; }
  bool wide_lines() const noexcept { return wide_lines_; }

  HostBuffer host_buffer(VkDeviceSize size, VkBufferUsageFlags usage) const;
  // Device memory of a type among `requirements` with all of `want`, not yet bound.
  Owned<VkDeviceMemory> allocate(VkMemoryRequirements requirements, VkMemoryPropertyFlags want) const;
  Owned<VkShaderModule> shader(const std::uint32_t* code, std::size_t size) const;

 private:
  void choose_physical_device();
  OwnedRoot<VkInstance> instance_;
  VkPhysicalDevice physical_ = VK_NULL_HANDLE;
  std::uint32_t family_ = 0;
  bool wide_lines_ = false;
  VkPhysicalDeviceMemoryProperties memory_{};
  OwnedRoot<VkDevice> device_;  // waits for idle, then destroyed before the instance
  VkQueue queue_ = VK_NULL_HANDLE;
};

}  // namespace bspline::cli
