#include "bspline/vulkan/context.hpp"

#include "bspline/error.hpp"
#include "pipeline_store.hpp"

#include <dlfcn.h>
#include <volk.h>

#include <algorithm>
#include <cctype>
#include <memory>
#include <utility>

namespace bspline::vulkan {
namespace {

// Opens the loader and hands its vkGetInstanceProcAddr to volk. The library stays loaded for
// the process: volk's global function pointers point into it.
void load_loader(const std::string& path) {
  void* library = ::dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (library == nullptr) {
    const char* reason = ::dlerror();
    throw VulkanError(Failure::no_loader,
                      "no Vulkan loader: cannot load " + path + (reason ? std::string(": ") + reason : ""));
  }
  auto get_instance_proc_addr = reinterpret_cast<PFN_vkGetInstanceProcAddr>(::dlsym(library, "vkGetInstanceProcAddr"));
  if (get_instance_proc_addr == nullptr) {
    throw VulkanError(Failure::no_loader, "no Vulkan loader: " + path + " has no vkGetInstanceProcAddr");
  }
  volkInitializeCustom(get_instance_proc_addr);
}

VKAPI_ATTR VkBool32 VKAPI_CALL on_debug_message(VkDebugUtilsMessageSeverityFlagBitsEXT severity,
                                                VkDebugUtilsMessageTypeFlagsEXT,
                                                const VkDebugUtilsMessengerCallbackDataEXT* data, void* user) {
  auto* sink = static_cast<std::function<void(Severity, std::string_view)>*>(user);
  if (sink != nullptr && *sink) {
    const Severity level = (severity & VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT)     ? Severity::error
                           : (severity & VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT) ? Severity::warning
                                                                                          : Severity::info;
    (*sink)(level, data->pMessage != nullptr ? data->pMessage : "");
  }
  return VK_FALSE;
}

bool has_layer(const char* name) {
  std::uint32_t count = 0;
  vkEnumerateInstanceLayerProperties(&count, nullptr);
  std::vector<VkLayerProperties> layers(count);
  vkEnumerateInstanceLayerProperties(&count, layers.data());
  return std::any_of(layers.begin(), layers.end(),
                     [&](const VkLayerProperties& l) { return std::string_view(l.layerName) == name; });
}

VkInstance create_instance(bool validation, std::function<void(Severity, std::string_view)>* sink,
                           VkDebugUtilsMessengerCreateInfoEXT* messenger_info) {
  VkApplicationInfo app{VK_STRUCTURE_TYPE_APPLICATION_INFO};
  app.pApplicationName = "bspline";
  app.pEngineName = "bspline-vk";
  app.apiVersion = VK_API_VERSION_1_1;
  VkInstanceCreateInfo info{VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO};
  info.pApplicationInfo = &app;
  const char* layer = "VK_LAYER_KHRONOS_validation";
  const char* extension = VK_EXT_DEBUG_UTILS_EXTENSION_NAME;
  VkValidationFeatureEnableEXT enables[] = {VK_VALIDATION_FEATURE_ENABLE_SYNCHRONIZATION_VALIDATION_EXT};
  VkValidationFeaturesEXT features{VK_STRUCTURE_TYPE_VALIDATION_FEATURES_EXT};
  if (validation) {
    if (!has_layer(layer)) {
      throw VulkanError(Failure::unsupported,
                        "validation requested but VK_LAYER_KHRONOS_validation is not installed "
                        "(Debian: vulkan-validationlayers)");
    }
    info.enabledLayerCount = 1;
    info.ppEnabledLayerNames = &layer;
    info.enabledExtensionCount = 1;
    info.ppEnabledExtensionNames = &extension;
    // The messenger rides on vkCreateInstance's pNext so that it hears that call too.
    *messenger_info = VkDebugUtilsMessengerCreateInfoEXT{VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CREATE_INFO_EXT};
    messenger_info->messageSeverity =
        VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
    messenger_info->messageType = VK_DEBUG_UTILS_MESSAGE_TYPE_GENERAL_BIT_EXT |
                                  VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT |
                                  VK_DEBUG_UTILS_MESSAGE_TYPE_PERFORMANCE_BIT_EXT;
    messenger_info->pfnUserCallback = on_debug_message;
    messenger_info->pUserData = sink;
    features.enabledValidationFeatureCount = 1;
    features.pEnabledValidationFeatures = enables;
    features.pNext = messenger_info;
    info.pNext = &features;
  }
  VkInstance instance = VK_NULL_HANDLE;
  const VkResult result = vkCreateInstance(&info, nullptr, &instance);
  if (result == VK_ERROR_INCOMPATIBLE_DRIVER) {
    throw VulkanError(Failure::no_device, "no Vulkan device: the loader found no driver (VK_ERROR_INCOMPATIBLE_DRIVER)",
                      result);
  }
  check(result, "vkCreateInstance");
  volkLoadInstanceOnly(instance);
  return instance;
}

// Whether the device offers VK_EXT_scalar_block_layout with its scalarBlockLayout feature.
bool has_scalar_block_layout(VkPhysicalDevice device) {
  std::uint32_t count = 0;
  if (vkEnumerateDeviceExtensionProperties(device, nullptr, &count, nullptr) != VK_SUCCESS) return false;
  std::vector<VkExtensionProperties> extensions(count);
  if (vkEnumerateDeviceExtensionProperties(device, nullptr, &count, extensions.data()) != VK_SUCCESS) return false;
  const bool listed = std::any_of(extensions.begin(), extensions.end(), [](const VkExtensionProperties& e) {
    return std::string_view(e.extensionName) == VK_EXT_SCALAR_BLOCK_LAYOUT_EXTENSION_NAME;
  });
  if (!listed || vkGetPhysicalDeviceFeatures2 == nullptr) return false;
  VkPhysicalDeviceScalarBlockLayoutFeaturesEXT scalar{
      VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_SCALAR_BLOCK_LAYOUT_FEATURES_EXT};
  VkPhysicalDeviceFeatures2 features2{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2};
  features2.pNext = &scalar;
  vkGetPhysicalDeviceFeatures2(device, &features2);
  return scalar.scalarBlockLayout == VK_TRUE;
}

DeviceInfo describe(VkPhysicalDevice device, std::uint32_t index) {
  VkPhysicalDeviceProperties properties;
  vkGetPhysicalDeviceProperties(device, &properties);
  VkPhysicalDeviceFeatures features;
  vkGetPhysicalDeviceFeatures(device, &features);
  VkPhysicalDeviceMemoryProperties memory;
  vkGetPhysicalDeviceMemoryProperties(device, &memory);
  DeviceInfo info;
  info.index = index;
  info.name = properties.deviceName;
  info.type = properties.deviceType;
  info.api_version = properties.apiVersion;
  info.float64 = features.shaderFloat64 == VK_TRUE;
  info.max_storage_buffer_range = properties.limits.maxStorageBufferRange;
  info.min_storage_buffer_offset_alignment = properties.limits.minStorageBufferOffsetAlignment;
  info.max_workgroup_count_x = properties.limits.maxComputeWorkGroupCount[0];
  info.max_workgroup_size_x = properties.limits.maxComputeWorkGroupSize[0];
  info.max_workgroup_invocations = properties.limits.maxComputeWorkGroupInvocations;
  if (vkGetPhysicalDeviceProperties2 != nullptr && properties.apiVersion >= VK_API_VERSION_1_1) {
    VkPhysicalDeviceSubgroupProperties subgroup{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_SUBGROUP_PROPERTIES};
    VkPhysicalDeviceProperties2 properties2{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2};
    properties2.pNext = &subgroup;
    vkGetPhysicalDeviceProperties2(device, &properties2);
    info.subgroup_size = std::max(subgroup.subgroupSize, 1u);
    info.scalar_block_layout = has_scalar_block_layout(device);
  }
  for (std::uint32_t h = 0; h < memory.memoryHeapCount; ++h) {
    if (memory.memoryHeaps[h].flags & VK_MEMORY_HEAP_DEVICE_LOCAL_BIT) {
      info.device_local_bytes = std::max(info.device_local_bytes, memory.memoryHeaps[h].size);
    }
  }
  return info;
}

std::vector<VkPhysicalDevice> physical_devices(VkInstance instance) {
  std::uint32_t count = 0;
  check(vkEnumeratePhysicalDevices(instance, &count, nullptr), "vkEnumeratePhysicalDevices");
  std::vector<VkPhysicalDevice> devices(count);
  check(vkEnumeratePhysicalDevices(instance, &count, devices.data()), "vkEnumeratePhysicalDevices");
  devices.resize(count);
  return devices;
}

std::size_t choose(const std::vector<DeviceInfo>& infos, const std::string& selector) {
  if (infos.empty()) throw VulkanError(Failure::no_device, "no Vulkan device: the loader reports none");
  if (selector.empty() || selector == "auto") {
    for (VkPhysicalDeviceType preferred : {VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU, VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU,
                                           VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU, VK_PHYSICAL_DEVICE_TYPE_CPU}) {
      for (std::size_t i = 0; i < infos.size(); ++i) {
        if (infos[i].type == preferred) return i;
      }
    }
    return 0;
  }
  if (std::all_of(selector.begin(), selector.end(), [](unsigned char c) { return std::isdigit(c); })) {
    const unsigned long index = std::stoul(selector);
    if (index >= infos.size()) {
      throw VulkanError(Failure::no_device, "no Vulkan device " + selector + ": there are " +
                                                std::to_string(infos.size()) + " (see bspline devices)");
    }
    return index;
  }
  for (std::size_t i = 0; i < infos.size(); ++i) {
    if (infos[i].name.find(selector) != std::string::npos) return i;
  }
  throw VulkanError(Failure::no_device, "no Vulkan device named like '" + selector + "' (see bspline devices)");
}

}  // namespace

std::string_view result_name(VkResult result) {
  switch (result) {
    case VK_SUCCESS:
      return "VK_SUCCESS";
    case VK_NOT_READY:
      return "VK_NOT_READY";
    case VK_TIMEOUT:
      return "VK_TIMEOUT";
    case VK_ERROR_OUT_OF_HOST_MEMORY:
      return "VK_ERROR_OUT_OF_HOST_MEMORY";
    case VK_ERROR_OUT_OF_DEVICE_MEMORY:
      return "VK_ERROR_OUT_OF_DEVICE_MEMORY";
    case VK_ERROR_INITIALIZATION_FAILED:
      return "VK_ERROR_INITIALIZATION_FAILED";
    case VK_ERROR_DEVICE_LOST:
      return "VK_ERROR_DEVICE_LOST";
    case VK_ERROR_LAYER_NOT_PRESENT:
      return "VK_ERROR_LAYER_NOT_PRESENT";
    case VK_ERROR_EXTENSION_NOT_PRESENT:
      return "VK_ERROR_EXTENSION_NOT_PRESENT";
    case VK_ERROR_FEATURE_NOT_PRESENT:
      return "VK_ERROR_FEATURE_NOT_PRESENT";
    case VK_ERROR_INCOMPATIBLE_DRIVER:
      return "VK_ERROR_INCOMPATIBLE_DRIVER";
    case VK_ERROR_TOO_MANY_OBJECTS:
      return "VK_ERROR_TOO_MANY_OBJECTS";
    default:
      return "VkResult";
  }
}

void check(VkResult result, const char* what) {
  if (result == VK_SUCCESS) return;
  const std::string message = std::string(what) + " failed: " + std::string(result_name(result)) + " (" +
                              std::to_string(static_cast<int>(result)) + ")";
  switch (result) {
    case VK_ERROR_OUT_OF_HOST_MEMORY:
    case VK_ERROR_OUT_OF_DEVICE_MEMORY:
      throw VulkanError(Failure::out_of_memory, message, result);
    case VK_ERROR_DEVICE_LOST:
      throw VulkanError(Failure::device_lost, message, result);
    default:
      throw VulkanError(Failure::vulkan, message, result);
  }
}

std::string_view type_name(VkPhysicalDeviceType type) {
  switch (type) {
    case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU:
      return "discrete GPU";
    case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU:
      return "integrated GPU";
    case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU:
      return "virtual GPU";
    case VK_PHYSICAL_DEVICE_TYPE_CPU:
      return "CPU";
    default:
      return "other";
  }
}

std::string api_version_text(std::uint32_t version) {
  return std::to_string(VK_API_VERSION_MAJOR(version)) + "." + std::to_string(VK_API_VERSION_MINOR(version)) + "." +
         std::to_string(VK_API_VERSION_PATCH(version));
}

std::vector<DeviceInfo> Context::list_devices(const ContextOptions& options) {
  load_loader(options.loader);
  const VkInstance created = create_instance(false, nullptr, nullptr);  // loads vkDestroyInstance
  const OwnedRoot<VkInstance> instance(created, vkDestroyInstance);
  const std::vector<VkPhysicalDevice> devices = physical_devices(instance.get());
  std::vector<DeviceInfo> infos;
  for (std::uint32_t i = 0; i < devices.size(); ++i) infos.push_back(describe(devices[i], i));
  return infos;
}

Context::Context(const ContextOptions& options) {
  load_loader(options.loader);
  if (options.validation) message_sink_ = std::make_unique<MessageSink>(options.on_message);
  VkDebugUtilsMessengerCreateInfoEXT messenger_info{};
  instance_ = create_instance(options.validation, message_sink_.get(), &messenger_info);
  // volk's instance-level pointers are global, and the next instance anyone creates reloads
  // them: the owners keep this instance's own.
  owned_instance_ = OwnedRoot<VkInstance>(
      instance_, reinterpret_cast<PFN_vkDestroyInstance>(vkGetInstanceProcAddr(instance_, "vkDestroyInstance")));
  if (options.validation) {
    VkDebugUtilsMessengerEXT messenger = VK_NULL_HANDLE;
    check(vkCreateDebugUtilsMessengerEXT(instance_, &messenger_info, nullptr, &messenger),
          "vkCreateDebugUtilsMessengerEXT");
    messenger_ = Owned<VkDebugUtilsMessengerEXT, VkInstance>(
        instance_, messenger,
        reinterpret_cast<PFN_vkDestroyDebugUtilsMessengerEXT>(
            vkGetInstanceProcAddr(instance_, "vkDestroyDebugUtilsMessengerEXT")));
  }
  const std::vector<VkPhysicalDevice> devices = physical_devices(instance_);
  std::vector<DeviceInfo> infos;
  for (std::uint32_t i = 0; i < devices.size(); ++i) infos.push_back(describe(devices[i], i));
  const std::size_t chosen = choose(infos, options.device);
  physical_device_ = devices[chosen];
  info_ = infos[chosen];
  vkGetPhysicalDeviceMemoryProperties(physical_device_, &memory_);
  create_device();
}

// The device with one compute queue, its function table, and the queue.
void Context::create_device() {
  std::uint32_t family_count = 0;
  vkGetPhysicalDeviceQueueFamilyProperties(physical_device_, &family_count, nullptr);
  std::vector<VkQueueFamilyProperties> families(family_count);
  vkGetPhysicalDeviceQueueFamilyProperties(physical_device_, &family_count, families.data());
  const auto compute = std::find_if(families.begin(), families.end(), [](const VkQueueFamilyProperties& f) {
    return (f.queueFlags & VK_QUEUE_COMPUTE_BIT) != 0;
  });
  if (compute == families.end()) {
    throw VulkanError(Failure::unsupported, "Vulkan device '" + info_.name + "' has no compute queue");
  }
  queue_family_ = static_cast<std::uint32_t>(compute - families.begin());
  const float priority = 1.0f;
  VkDeviceQueueCreateInfo queue_info{VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO};
  queue_info.queueFamilyIndex = queue_family_;
  queue_info.queueCount = 1;
  queue_info.pQueuePriorities = &priority;
  VkPhysicalDeviceFeatures features{};
  features.shaderFloat64 = info_.float64 ? VK_TRUE : VK_FALSE;
  VkDeviceCreateInfo device_info{VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO};
  device_info.queueCreateInfoCount = 1;
  device_info.pQueueCreateInfos = &queue_info;
  device_info.pEnabledFeatures = &features;
  VkPhysicalDeviceScalarBlockLayoutFeaturesEXT scalar{
      VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_SCALAR_BLOCK_LAYOUT_FEATURES_EXT};
  const char* scalar_extension = VK_EXT_SCALAR_BLOCK_LAYOUT_EXTENSION_NAME;
  if (info_.scalar_block_layout) {
    scalar.scalarBlockLayout = VK_TRUE;
    device_info.pNext = &scalar;
    device_info.enabledExtensionCount = 1;
    device_info.ppEnabledExtensionNames = &scalar_extension;
  }
  table_ = std::make_unique<VolkDeviceTable>();
  check(vkCreateDevice(physical_device_, &device_info, nullptr, &device_), "vkCreateDevice");
  volkLoadDeviceTable(table_.get(), device_);
  owned_device_ = OwnedRoot<VkDevice>(device_, table_->vkDestroyDevice, table_->vkDeviceWaitIdle);
  table_->vkGetDeviceQueue(device_, queue_family_, 0, &queue_);
  pipelines_ = std::make_unique<detail::PipelineStore>(device_, *table_, info_.scalar_block_layout);
}

Context::Context(const AdoptedDevice& adopted) : adopted_(true) {
  if (adopted.get_instance_proc_addr == nullptr) {
    throw VulkanError(Failure::unsupported, "adopting a device needs the renderer's vkGetInstanceProcAddr");
  }
  if (adopted.instance == VK_NULL_HANDLE || adopted.physical_device == VK_NULL_HANDLE ||
      adopted.device == VK_NULL_HANDLE || adopted.queue == VK_NULL_HANDLE) {
    throw VulkanError(Failure::unsupported, "adopting a device needs its instance, physical device, device and queue");
  }
  // volk's instance-level pointers now lead to the renderer's loader; this context calls
  // them only here, and device functions through its own table.
  volkInitializeCustom(adopted.get_instance_proc_addr);
  volkLoadInstanceOnly(adopted.instance);
  instance_ = adopted.instance;
  physical_device_ = adopted.physical_device;
  device_ = adopted.device;
  queue_ = adopted.queue;
  queue_family_ = adopted.queue_family;
  info_ = describe(physical_device_, 0);
  info_.float64 = info_.float64 && adopted.float64;
  info_.scalar_block_layout = info_.scalar_block_layout && adopted.scalar_block_layout;
  vkGetPhysicalDeviceMemoryProperties(physical_device_, &memory_);
  std::uint32_t family_count = 0;
  vkGetPhysicalDeviceQueueFamilyProperties(physical_device_, &family_count, nullptr);
  std::vector<VkQueueFamilyProperties> families(family_count);
  vkGetPhysicalDeviceQueueFamilyProperties(physical_device_, &family_count, families.data());
  if (queue_family_ >= family_count || (families[queue_family_].queueFlags & VK_QUEUE_COMPUTE_BIT) == 0) {
    throw VulkanError(Failure::unsupported, "the adopted queue family " + std::to_string(queue_family_) + " of '" +
                                                info_.name + "' has no compute");
  }
  table_ = std::make_unique<VolkDeviceTable>();
  volkLoadDeviceTable(table_.get(), device_);
  pipelines_ = std::make_unique<detail::PipelineStore>(device_, *table_, info_.scalar_block_layout);
}

Context::Context(Context&& other) noexcept = default;
Context::~Context() = default;

std::uint32_t Context::memory_type(std::uint32_t allowed, VkMemoryPropertyFlags required,
                                   VkMemoryPropertyFlags preferred) const {
  for (VkMemoryPropertyFlags want : {required | preferred, required}) {
    for (std::uint32_t i = 0; i < memory_.memoryTypeCount; ++i) {
      if ((allowed & (1u << i)) && (memory_.memoryTypes[i].propertyFlags & want) == want) return i;
    }
  }
  throw VulkanError(Failure::unsupported, "Vulkan device '" + info_.name + "' has no suitable memory type");
}

std::optional<Context> open_named_device(const std::string& name, std::string* absent) {
  if (name == "cpu") return std::nullopt;
  const bool indexed = name.starts_with("gpu:") && name.size() > 4;
  if (name != "auto" && name != "gpu" && !indexed) {
    throw Error(ErrorKind::parameter, "device '" + name + "': expected 'auto', 'cpu', 'gpu' or 'gpu:N'");
  }
  ContextOptions options;
  options.device = indexed ? name.substr(4) : "auto";
  try {
    return std::optional<Context>(std::in_place, options);
  } catch (const VulkanError& e) {
    const bool none = e.failure() == Failure::no_loader || e.failure() == Failure::no_device;
    if (name != "auto" || !none) throw;
    if (absent) *absent = e.what();
    return std::nullopt;
  }
}

bool auto_prefers_cpu(const DeviceInfo& device, bool float32_requested) {
  return device.type == VK_PHYSICAL_DEVICE_TYPE_CPU && !float32_requested;
}

}  // namespace bspline::vulkan
