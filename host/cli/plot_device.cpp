#include "plot_device.hpp"

#include <algorithm>
#include <vector>

#include "bspline/vulkan/context.hpp"

namespace bspline::cli {
namespace {

using vulkan::check;
using vulkan::Failure;
using vulkan::VulkanError;

}  // namespace

PlotDevice::PlotDevice() {
  if (volkInitialize() != VK_SUCCESS) throw VulkanError(Failure::no_loader, "no Vulkan loader (libvulkan.so.1)");
  VkApplicationInfo app{VK_STRUCTURE_TYPE_APPLICATION_INFO};
  app.pApplicationName = "bspline plot";
  app.apiVersion = VK_API_VERSION_1_1;
  VkInstanceCreateInfo info{VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO};
  info.pApplicationInfo = &app;
  VkInstance instance = VK_NULL_HANDLE;
  const VkResult created = vkCreateInstance(&info, nullptr, &instance);
  if (created == VK_ERROR_INCOMPATIBLE_DRIVER) throw VulkanError(Failure::no_device, "no Vulkan driver", created);
  check(created, "vkCreateInstance");
  volkLoadInstance(instance);
  instance_ = OwnedRoot<VkInstance>(instance, vkDestroyInstance);
  choose_physical_device();

  VkPhysicalDeviceFeatures supported;
  vkGetPhysicalDeviceFeatures(physical_, &supported);
  VkPhysicalDeviceFeatures enabled{};
  enabled.wideLines = supported.wideLines;
  wide_lines_ = supported.wideLines == VK_TRUE;
  vkGetPhysicalDeviceMemoryProperties(physical_, &memory_);
  const float priority = 1;
  VkDeviceQueueCreateInfo queue_info{VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO};
  queue_info.queueFamilyIndex = family_;
  queue_info.queueCount = 1;
  queue_info.pQueuePriorities = &priority;
  VkDeviceCreateInfo device_info{VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO};
  device_info.queueCreateInfoCount = 1;
  device_info.pQueueCreateInfos = &queue_info;
  device_info.pEnabledFeatures = &enabled;
  VkDevice device = VK_NULL_HANDLE;
  check(vkCreateDevice(physical_, &device_info, nullptr, &device), "vkCreateDevice");
  volkLoadDevice(device);
  device_ = OwnedRoot<VkDevice>(device, vkDestroyDevice, vkDeviceWaitIdle);
  vkGetDeviceQueue(device, family_, 0, &queue_);
}

void PlotDevice::choose_physical_device() {
  std::uint32_t count = 0;
  check(vkEnumeratePhysicalDevices(instance(), &count, nullptr), "vkEnumeratePhysicalDevices");
  std::vector<VkPhysicalDevice> devices(count);
  check(vkEnumeratePhysicalDevices(instance(), &count, devices.data()), "vkEnumeratePhysicalDevices");
  int best_rank = -1;
  for (VkPhysicalDevice device : devices) {
    VkPhysicalDeviceProperties properties;
    vkGetPhysicalDeviceProperties(device, &properties);
    std::uint32_t families = 0;
    vkGetPhysicalDeviceQueueFamilyProperties(device, &families, nullptr);
    std::vector<VkQueueFamilyProperties> family_properties(families);
    vkGetPhysicalDeviceQueueFamilyProperties(device, &families, family_properties.data());
    const VkQueueFlags want = VK_QUEUE_GRAPHICS_BIT | VK_QUEUE_COMPUTE_BIT;
    for (std::uint32_t f = 0; f < families; ++f) {
      if ((family_properties[f].queueFlags & want) != want) continue;
      const int rank = properties.deviceType == VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU     ? 3
                       : properties.deviceType == VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU ? 2
                                                                                         : 1;
      if (rank > best_rank) {
        best_rank = rank;
        physical_ = device;
        family_ = f;
      }
      break;
    }
  }
  if (physical_ == VK_NULL_HANDLE) {
    throw VulkanError(Failure::no_device, "no Vulkan device with a graphics and compute queue for the PNG plot");
  }
}

Owned<VkDeviceMemory> PlotDevice::allocate(VkMemoryRequirements requirements, VkMemoryPropertyFlags want) const {
  std::uint32_t type = memory_.memoryTypeCount;
  for (std::uint32_t i = 0; i < memory_.memoryTypeCount && type == memory_.memoryTypeCount; ++i) {
    if ((requirements.memoryTypeBits >> i & 1) && (memory_.memoryTypes[i].propertyFlags & want) == want) type = i;
  }
  if (type == memory_.memoryTypeCount) throw VulkanError(Failure::unsupported, "no suitable memory type for the plot");
  VkMemoryAllocateInfo allocate{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
  allocate.allocationSize = requirements.size;
  allocate.memoryTypeIndex = type;
  VkDeviceMemory memory = VK_NULL_HANDLE;
  check(vkAllocateMemory(device(), &allocate, nullptr, &memory), "vkAllocateMemory");
  return Owned<VkDeviceMemory>(device(), memory, vkFreeMemory);
}

HostBuffer PlotDevice::host_buffer(VkDeviceSize size, VkBufferUsageFlags usage) const {
  VkBufferCreateInfo info{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
  info.size = std::max<VkDeviceSize>(size, 16);
  info.usage = usage;
  VkBuffer buffer = VK_NULL_HANDLE;
  check(vkCreateBuffer(device(), &info, nullptr, &buffer), "vkCreateBuffer");
  HostBuffer result;
  result.buffer = Owned<VkBuffer>(device(), buffer, vkDestroyBuffer);
  VkMemoryRequirements requirements;
  vkGetBufferMemoryRequirements(device(), buffer, &requirements);
  result.memory = allocate(requirements, VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT);
  check(vkBindBufferMemory(device(), buffer, result.memory.get(), 0), "vkBindBufferMemory");
  check(vkMapMemory(device(), result.memory.get(), 0, VK_WHOLE_SIZE, 0, &result.mapped), "vkMapMemory");
  return result;
}

Owned<VkShaderModule> PlotDevice::shader(const std::uint32_t* code, std::size_t size) const {
  VkShaderModuleCreateInfo info{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO};
  info.codeSize = size;
  info.pCode = code;
  VkShaderModule module = VK_NULL_HANDLE;
  check(vkCreateShaderModule(device(), &info, nullptr, &module), "vkCreateShaderModule");
  return Owned<VkShaderModule>(device(), module, vkDestroyShaderModule);
}

}  // namespace bspline::cli
