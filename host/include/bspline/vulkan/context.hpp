// The Vulkan side's entry: an instance, a physical device, a device with one compute queue,
// all reached through volk (never through libvulkan's prototypes): instance-level functions by
// volk's loader, device-level ones through a VolkDeviceTable so that several devices (a
// renderer's adopted one among them) can live side by side.
//
// This header includes only <vulkan/vulkan.h>'s types: a host may include it beside its own
// Vulkan prototypes or its own volk. The library's volk symbols are local to it (see
// host/CMakeLists.txt), so they never bind to the host's Vulkan calls.
#pragma once

#include <vulkan/vulkan.h>

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "bspline/vulkan/owned.hpp"

struct VolkDeviceTable;  // volk's device function table (host/src only)

namespace bspline::vulkan {

namespace detail {
class PipelineStore;  // the compute pipelines its evaluators share (host/src only)
}  // namespace detail

// Why a Vulkan operation failed, for callers that fall back (e.g. to the CPU).
enum class Failure {
  no_loader,      // the Vulkan loader library cannot be loaded
  no_device,      // no physical device (or none that matches the selector)
  unsupported,    // the device lacks something needed (e.g. shaderFloat64 for --precision f64)
  out_of_memory,  // host or device memory exhausted
  device_lost,
  vulkan,  // any other Vulkan error
};

// The error value of this library: a Failure, the VkResult where there is one, a message.
class VulkanError : public std::runtime_error {
 public:
  VulkanError(Failure failure, const std::string& message, VkResult result = VK_SUCCESS)
      : std::runtime_error(message), failure_(failure), result_(result) {}
  Failure failure() const noexcept { return failure_; }
  VkResult result() const noexcept { return result_; }

 private:
  Failure failure_;
  VkResult result_;
};

// Throws VulkanError (naming `what` and the result) unless result is VK_SUCCESS.
void check(VkResult result, const char* what);
std::string_view result_name(VkResult result);

struct DeviceInfo {
  std::uint32_t index = 0;  // in vkEnumeratePhysicalDevices order
  std::string name;
  VkPhysicalDeviceType type = VK_PHYSICAL_DEVICE_TYPE_OTHER;
  std::uint32_t api_version = 0;
  bool float64 = false;  // shaderFloat64 (of an adopted device: enabled by its renderer)
  // scalarBlockLayout (VK_EXT_scalar_block_layout; of an adopted device: enabled by its
  // renderer), which lets 3-D samples be stored as one vector each.
  bool scalar_block_layout = false;
  VkDeviceSize max_storage_buffer_range = 0;
  VkDeviceSize min_storage_buffer_offset_alignment = 0;
  std::uint32_t max_workgroup_count_x = 0;
  std::uint32_t max_workgroup_size_x = 0;
  std::uint32_t max_workgroup_invocations = 0;
  std::uint32_t subgroup_size = 1;      // invocations that run in lockstep (lavapipe: its SIMD width)
  VkDeviceSize device_local_bytes = 0;  // the largest device-local heap
};

std::string_view type_name(VkPhysicalDeviceType type);
std::string api_version_text(std::uint32_t version);

enum class Severity { info, warning, error };

struct ContextOptions {
  // "" or "auto": a discrete GPU, else an integrated one, else any (a CPU device: lavapipe);
  // digits: that index; anything else: the first device whose name contains it.
  std::string device;
  // Enables VK_LAYER_KHRONOS_validation with synchronization validation; its messages go to
  // on_message, from vkCreateInstance on.
  bool validation = false;
  std::function<void(Severity, std::string_view)> on_message;
  // The loader library to open (tests point it elsewhere to see the no-loader error).
  std::string loader = "libvulkan.so.1";
};

// A renderer's Vulkan objects, lent to a Context (which never destroys them). The queue
// family must support compute; `float64` and `scalar_block_layout` say whether the device was
// created with shaderFloat64 and with VK_EXT_scalar_block_layout's scalarBlockLayout enabled (a
// capability of the physical device is not enough; without the latter, 3-D samples are stored
// value by value).
struct AdoptedDevice {
  PFN_vkGetInstanceProcAddr get_instance_proc_addr = nullptr;  // the renderer's loader entry
  VkInstance instance = VK_NULL_HANDLE;
  VkPhysicalDevice physical_device = VK_NULL_HANDLE;
  VkDevice device = VK_NULL_HANDLE;
  std::uint32_t queue_family = 0;
  VkQueue queue = VK_NULL_HANDLE;
  bool float64 = false;
  bool scalar_block_layout = false;
};

// Owns what it creates: instance, debug messenger, device; never what it adopts. Movable, not
// copyable. Whoever submits to the queue from other threads must synchronize with this
// Context's submissions (Vulkan's rule for VkQueue).
class Context {
 public:
  // Throws VulkanError: Failure::no_loader, no_device, or the Vulkan error of a failed call.
  explicit Context(const ContextOptions& options = {});
  // Adopts a renderer's instance, device and queue (which must outlive this Context and every
  // object made from it). Throws VulkanError(unsupported) for null handles, a missing entry
  // point or a queue family without compute.
  explicit Context(const AdoptedDevice& adopted);
  Context(Context&& other) noexcept;
  Context& operator=(Context&&) = delete;
  Context(const Context&) = delete;
  Context& operator=(const Context&) = delete;
  ~Context();  // waits for the device to be idle before destroying it

  // Every device the loader reports (creates and destroys an instance of its own).
  static std::vector<DeviceInfo> list_devices(const ContextOptions& options = {});

  const DeviceInfo& info() const noexcept { return info_; }
  VkInstance instance() const noexcept { return instance_; }
  VkPhysicalDevice physical_device() const noexcept { return physical_device_; }
  VkDevice device() const noexcept { return device_; }
  VkQueue queue() const noexcept { return queue_; }
  std::uint32_t queue_family() const noexcept { return queue_family_; }
  bool adopted() const noexcept { return adopted_; }
  // Device-level functions (volk's table; its definition is in host/src, not installed).
  const VolkDeviceTable& table() const noexcept { return *table_; }
  // The compute pipelines every evaluator and batch of this context shares (host/src only).
  detail::PipelineStore& pipelines() const noexcept { return *pipelines_; }
  const VkPhysicalDeviceMemoryProperties& memory() const noexcept { return memory_; }

  // A memory type among `allowed` bits with all of `required`, preferring those with all of
  // `preferred`; throws VulkanError(unsupported) if none.
  std::uint32_t memory_type(std::uint32_t allowed, VkMemoryPropertyFlags required,
                            VkMemoryPropertyFlags preferred) const;

 private:
  void create_device();
  using MessageSink = std::function<void(Severity, std::string_view)>;
  // Destroyed in reverse: the device, the messenger, the instance, then the sink the messenger
  // calls. The owners are empty for what is adopted.
  std::unique_ptr<MessageSink> message_sink_;
  OwnedRoot<VkInstance> owned_instance_;
  Owned<VkDebugUtilsMessengerEXT, VkInstance> messenger_;
  std::unique_ptr<VolkDeviceTable> table_;
  OwnedRoot<VkDevice> owned_device_;
  std::unique_ptr<detail::PipelineStore> pipelines_;  // destroyed before the device
  VkInstance instance_ = VK_NULL_HANDLE;
  VkPhysicalDevice physical_device_ = VK_NULL_HANDLE;
  VkDevice device_ = VK_NULL_HANDLE;
  VkQueue queue_ = VK_NULL_HANDLE;
  std::uint32_t queue_family_ = 0;
  bool adopted_ = false;
  VkPhysicalDeviceMemoryProperties memory_{};
  DeviceInfo info_;
};

// The device a user names, as the CLI's --device and the Python module's device= read it:
// "cpu" gives none; "auto" the device ContextOptions' "auto" picks, or none where there is no
// loader or no device (the reason in *absent); "gpu" that device or its error; "gpu:N" device N.
// Throws bspline::Error(parameter) for any other name, and VulkanError where "gpu" or "gpu:N"
// (or "auto", for a failure other than an absent device) cannot be opened.
std::optional<Context> open_named_device(const std::string& name, std::string* absent = nullptr);

// Whether a job that "auto" placed on `device` should run on the core's CPU path instead: true
// where the device is a CPU implementation (lavapipe, SwiftShader: the same cores as the CPU
// path, behind a shader compiler, a start-up and copies, and so slower for every job size
// bench/run.sh measures) unless the job asks for float32 arithmetic, which only a device has.
bool auto_prefers_cpu(const DeviceInfo& device, bool float32_requested);

}  // namespace bspline::vulkan
