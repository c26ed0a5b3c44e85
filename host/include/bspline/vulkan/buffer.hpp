// A VkBuffer with its own memory: host-visible (mapped, coherent) or device-local.
#pragma once

#include <vulkan/vulkan.h>

#include <cstddef>

#include "bspline/vulkan/context.hpp"

namespace bspline::vulkan {

class Buffer {
 public:
  Buffer() = default;
  // host_visible: mapped, coherent memory (preferring cached, for reading back); otherwise
  // device-local memory, reached through staging copies. Throws VulkanError.
  Buffer(const Context& context, VkDeviceSize size, VkBufferUsageFlags usage, bool host_visible);
  Buffer(Buffer&& other) noexcept;
  Buffer& operator=(Buffer&& other) noexcept;
  Buffer(const Buffer&) = delete;
  Buffer& operator=(const Buffer&) = delete;
  ~Buffer();

  VkBuffer handle() const noexcept { return buffer_; }
  VkDeviceSize size() const noexcept { return size_; }
  void* mapped() const noexcept { return mapped_; }  // nullptr unless host-visible

 private:
  void release() noexcept;
  const Context* context_ = nullptr;
  VkBuffer buffer_ = VK_NULL_HANDLE;
  VkDeviceMemory memory_ = VK_NULL_HANDLE;
  VkDeviceSize size_ = 0;
  void* mapped_ = nullptr;
};

}  // namespace bspline::vulkan
