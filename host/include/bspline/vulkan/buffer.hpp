// A VkBuffer with its own memory: host-visible (mapped, coherent) or device-local. Movable, not
// copyable; a moved-from Buffer is empty.
#pragma once

#include <vulkan/vulkan.h>

#include <cstddef>
#include <utility>

#include "bspline/vulkan/context.hpp"
#include "bspline/vulkan/owned.hpp"

namespace bspline::vulkan {

class Buffer {
 public:
  Buffer() = default;
  // host_visible: mapped, coherent memory (preferring cached, for reading back); otherwise
  // device-local memory, reached through staging copies. Throws VulkanError.
  Buffer(const Context& context, VkDeviceSize size, VkBufferUsageFlags usage, bool host_visible);
  Buffer(Buffer&& other) noexcept : Buffer() { swap(other); }
  Buffer& operator=(Buffer&& other) noexcept {
    Buffer(std::move(other)).swap(*this);
    return *this;
  }

  VkBuffer handle() const noexcept { return buffer_.get(); }
  VkDeviceSize size() const noexcept { return size_; }
  void* mapped() const noexcept { return mapped_; }  // nullptr unless host-visible
  void swap(Buffer& other) noexcept;

 private:
  Owned<VkDeviceMemory> memory_;  // freed after the buffer is destroyed (which unmaps it)
  Owned<VkBuffer> buffer_;
  VkDeviceSize size_ = 0;
  void* mapped_ = nullptr;
};

}  // namespace bspline::vulkan
