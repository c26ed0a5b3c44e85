#include "bspline/vulkan/buffer.hpp"

#include <volk.h>

#include <utility>

#include "bspline/detail/memory.hpp"

namespace bspline::vulkan {

Buffer::Buffer(const Context& context, VkDeviceSize size, VkBufferUsageFlags usage, bool host_visible)
    : size_(size) {
  const VolkDeviceTable& vk = context.table();
  const VkDevice device = context.device();
  VkBufferCreateInfo info{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
  info.size = size;
  info.usage = usage;
  info.sharingMode = VK_SHARING_MODE_EXCLUSIVE;
  VkBuffer buffer = VK_NULL_HANDLE;
  check(vk.vkCreateBuffer(device, &info, nullptr, &buffer), "vkCreateBuffer");
  buffer_ = Owned<VkBuffer>(device, buffer, vk.vkDestroyBuffer);
  VkMemoryRequirements requirements;
  vk.vkGetBufferMemoryRequirements(device, buffer, &requirements);
  VkMemoryAllocateInfo allocate{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
  allocate.allocationSize = requirements.size;
  allocate.memoryTypeIndex =
      host_visible ? context.memory_type(requirements.memoryTypeBits,
                                         VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT,
                                         VK_MEMORY_PROPERTY_HOST_CACHED_BIT)
                   : context.memory_type(requirements.memoryTypeBits, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT, 0);
  VkDeviceMemory memory = VK_NULL_HANDLE;
  check(vk.vkAllocateMemory(device, &allocate, nullptr, &memory), "vkAllocateMemory");
  memory_ = Owned<VkDeviceMemory>(device, memory, vk.vkFreeMemory);
  check(vk.vkBindBufferMemory(device, buffer, memory, 0), "vkBindBufferMemory");
  if (host_visible) {
    check(vk.vkMapMemory(device, memory, 0, VK_WHOLE_SIZE, 0, &mapped_), "vkMapMemory");
    // Drivers whose device memory is plain host memory (lavapipe) map it in 4 KiB pages;
    // first touched in huge pages instead, a chunk's buffers fault far less often.
    bspline::detail::advise_huge_pages(mapped_, static_cast<std::size_t>(requirements.size));
  }
}

void Buffer::swap(Buffer& other) noexcept {
  memory_.swap(other.memory_);
  buffer_.swap(other.buffer_);
  std::swap(size_, other.size_);
  std::swap(mapped_, other.mapped_);
}

}  // namespace bspline::vulkan
