// A renderer-like host that links libvulkan and calls Vulkan through its prototypes, beside
// bspline::vulkan (whose volk symbols must stay local): it owns the instance (validation and
// synchronization validation, its messenger from vkCreateInstance on), the device, the queue,
// the command buffers and the buffers; the library adopts the device and records into the
// host's command buffers. Results must equal the standalone evaluator's, and the validation
// layer must say nothing.
#include <gtest/gtest.h>
#include <vulkan/vulkan.h>  // with prototypes: this host links libvulkan

#include <cstring>
#include <string>
#include <vector>

#include "bspline/batch.hpp"
#include "bspline/interpolate.hpp"
#include "bspline/vulkan/batch.hpp"
#include "bspline/vulkan/context.hpp"
#include "bspline/vulkan/evaluator.hpp"
#include "helpers.hpp"
#include "oracles.hpp"

using namespace bspline;
using namespace bspline::vulkan;

namespace {

std::vector<std::string> messages;

VKAPI_ATTR VkBool32 VKAPI_CALL on_message(VkDebugUtilsMessageSeverityFlagBitsEXT, VkDebugUtilsMessageTypeFlagsEXT,
                                          const VkDebugUtilsMessengerCallbackDataEXT* data, void*) {
  messages.emplace_back(data->pMessage);
  return VK_FALSE;
}

void ok(VkResult result, const char* what) { ASSERT_EQ(result, VK_SUCCESS) << what; }

// The host's own objects, made with libvulkan's prototypes.
struct Host {
  VkInstance instance = VK_NULL_HANDLE;
  VkDebugUtilsMessengerEXT messenger = VK_NULL_HANDLE;
  VkPhysicalDevice physical = VK_NULL_HANDLE;
  VkDevice device = VK_NULL_HANDLE;
  std::uint32_t family = 0;
  VkQueue queue = VK_NULL_HANDLE;
  VkCommandPool pool = VK_NULL_HANDLE;
  VkCommandBuffer command = VK_NULL_HANDLE;
  VkFence fence = VK_NULL_HANDLE;
  bool float64 = false;

  void create() {
    std::uint32_t version = 0;
    ok(vkEnumerateInstanceVersion(&version), "vkEnumerateInstanceVersion");
    VkApplicationInfo app{VK_STRUCTURE_TYPE_APPLICATION_INFO};
    app.apiVersion = VK_API_VERSION_1_1;
    VkDebugUtilsMessengerCreateInfoEXT messenger_info{VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CREATE_INFO_EXT};
    messenger_info.messageSeverity =
        VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
    messenger_info.messageType = VK_DEBUG_UTILS_MESSAGE_TYPE_GENERAL_BIT_EXT |
                                 VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT |
                                 VK_DEBUG_UTILS_MESSAGE_TYPE_PERFORMANCE_BIT_EXT;
    messenger_info.pfnUserCallback = on_message;
    VkValidationFeatureEnableEXT enables[] = {VK_VALIDATION_FEATURE_ENABLE_SYNCHRONIZATION_VALIDATION_EXT};
    VkValidationFeaturesEXT features{VK_STRUCTURE_TYPE_VALIDATION_FEATURES_EXT};
    features.enabledValidationFeatureCount = 1;
    features.pEnabledValidationFeatures = enables;
    features.pNext = &messenger_info;
    const char* layer = "VK_LAYER_KHRONOS_validation";
    const char* extension = VK_EXT_DEBUG_UTILS_EXTENSION_NAME;
    VkInstanceCreateInfo info{VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO};
    info.pNext = &features;
    info.pApplicationInfo = &app;
    info.enabledLayerCount = 1;
    info.ppEnabledLayerNames = &layer;
    info.enabledExtensionCount = 1;
    info.ppEnabledExtensionNames = &extension;
    ok(vkCreateInstance(&info, nullptr, &instance), "vkCreateInstance");
    auto create_messenger = reinterpret_cast<PFN_vkCreateDebugUtilsMessengerEXT>(
        vkGetInstanceProcAddr(instance, "vkCreateDebugUtilsMessengerEXT"));
    ok(create_messenger(instance, &messenger_info, nullptr, &messenger), "vkCreateDebugUtilsMessengerEXT");
    std::uint32_t count = 1;
    VkResult enumerated = vkEnumeratePhysicalDevices(instance, &count, &physical);
    ASSERT_TRUE(enumerated == VK_SUCCESS || enumerated == VK_INCOMPLETE);
    ASSERT_EQ(count, 1u);
    VkPhysicalDeviceFeatures supported;
    vkGetPhysicalDeviceFeatures(physical, &supported);
    float64 = supported.shaderFloat64 == VK_TRUE;
    std::uint32_t families = 0;
    vkGetPhysicalDeviceQueueFamilyProperties(physical, &families, nullptr);
    std::vector<VkQueueFamilyProperties> properties(families);
    vkGetPhysicalDeviceQueueFamilyProperties(physical, &families, properties.data());
    while (family < families && !(properties[family].queueFlags & VK_QUEUE_COMPUTE_BIT)) ++family;
    ASSERT_LT(family, families);
    const float priority = 1;
    VkDeviceQueueCreateInfo queue_info{VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO};
    queue_info.queueFamilyIndex = family;
    queue_info.queueCount = 1;
    queue_info.pQueuePriorities = &priority;
    VkPhysicalDeviceFeatures enabled{};
    enabled.shaderFloat64 = supported.shaderFloat64;
    VkDeviceCreateInfo device_info{VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO};
    device_info.queueCreateInfoCount = 1;
    device_info.pQueueCreateInfos = &queue_info;
    device_info.pEnabledFeatures = &enabled;
    ok(vkCreateDevice(physical, &device_info, nullptr, &device), "vkCreateDevice");
    vkGetDeviceQueue(device, family, 0, &queue);
    VkCommandPoolCreateInfo pool_info{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
    pool_info.flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT;
    pool_info.queueFamilyIndex = family;
    ok(vkCreateCommandPool(device, &pool_info, nullptr, &pool), "vkCreateCommandPool");
    VkCommandBufferAllocateInfo allocate{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
    allocate.commandPool = pool;
    allocate.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
    allocate.commandBufferCount = 1;
    ok(vkAllocateCommandBuffers(device, &allocate, &command), "vkAllocateCommandBuffers");
    VkFenceCreateInfo fence_info{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
    ok(vkCreateFence(device, &fence_info, nullptr, &fence), "vkCreateFence");
  }

  void destroy() {
    if (device != VK_NULL_HANDLE) {
      vkDeviceWaitIdle(device);
      vkDestroyFence(device, fence, nullptr);
      vkFreeCommandBuffers(device, pool, 1, &command);
      vkDestroyCommandPool(device, pool, nullptr);
      vkDestroyDevice(device, nullptr);
    }
    if (messenger != VK_NULL_HANDLE) {
      reinterpret_cast<PFN_vkDestroyDebugUtilsMessengerEXT>(
          vkGetInstanceProcAddr(instance, "vkDestroyDebugUtilsMessengerEXT"))(instance, messenger, nullptr);
    }
    if (instance != VK_NULL_HANDLE) vkDestroyInstance(instance, nullptr);
  }

  AdoptedDevice lend() const { return {vkGetInstanceProcAddr, instance, physical, device, family, queue, float64}; }

  void begin() {
    ok(vkResetCommandBuffer(command, 0), "vkResetCommandBuffer");
    VkCommandBufferBeginInfo info{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
    info.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
    ok(vkBeginCommandBuffer(command, &info), "vkBeginCommandBuffer");
  }

  void submit_and_wait() {
    ok(vkEndCommandBuffer(command), "vkEndCommandBuffer");
    ok(vkResetFences(device, 1, &fence), "vkResetFences");
    VkSubmitInfo submit{VK_STRUCTURE_TYPE_SUBMIT_INFO};
    submit.commandBufferCount = 1;
    submit.pCommandBuffers = &command;
    ok(vkQueueSubmit(queue, 1, &submit, fence), "vkQueueSubmit");
    ok(vkWaitForFences(device, 1, &fence, VK_TRUE, UINT64_MAX), "vkWaitForFences");
  }
};

// A host-visible storage buffer of the host's, mapped.
struct HostBuffer {
  VkDevice device = VK_NULL_HANDLE;
  VkBuffer buffer = VK_NULL_HANDLE;
  VkDeviceMemory memory = VK_NULL_HANDLE;
  void* mapped = nullptr;

  HostBuffer(const Host& host, VkDeviceSize size) : device(host.device) {
    VkBufferCreateInfo info{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
    info.size = size;
    info.usage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_VERTEX_BUFFER_BIT;
    vkCreateBuffer(device, &info, nullptr, &buffer);
    VkMemoryRequirements requirements;
    vkGetBufferMemoryRequirements(device, buffer, &requirements);
    VkPhysicalDeviceMemoryProperties properties;
    vkGetPhysicalDeviceMemoryProperties(host.physical, &properties);
    const VkMemoryPropertyFlags want = VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT;
    std::uint32_t type = 0;
    while (!((requirements.memoryTypeBits >> type) & 1) || (properties.memoryTypes[type].propertyFlags & want) != want)
      ++type;
    VkMemoryAllocateInfo allocate{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
    allocate.allocationSize = requirements.size;
    allocate.memoryTypeIndex = type;
    vkAllocateMemory(device, &allocate, nullptr, &memory);
    vkBindBufferMemory(device, buffer, memory, 0);
    vkMapMemory(device, memory, 0, VK_WHOLE_SIZE, 0, &mapped);
    std::memset(mapped, 0xff, size);
  }
  ~HostBuffer() {
    vkDestroyBuffer(device, buffer, nullptr);
    vkFreeMemory(device, memory, nullptr);
  }
  template <typename Real>
  Real at(VkDeviceSize byte) const {
    Real value;
    std::memcpy(&value, static_cast<const char*>(mapped) + byte, sizeof value);
    return value;
  }
};

class Embedding : public ::testing::Test {
 protected:
  void SetUp() override {
    messages.clear();
    host.create();
  }
  void TearDown() override {
    host.destroy();
    for (const std::string& m : messages) ADD_FAILURE() << "validation: " << m;
  }
  Host host;
};

// The standalone evaluator's samples (its own instance and device) for comparison.
std::vector<double> standalone(const Spline& spline, Precision precision, std::size_t count, double a, double b,
                               int order) {
  Context context;
  Evaluator evaluator(context, spline, precision);
  std::vector<double> out;
  evaluator.evaluate_uniform(count, a, b, order, {}, [&](std::size_t, std::span<const double> values) {
    out.insert(out.end(), values.begin(), values.end());
  });
  return out;
}

}  // namespace

TEST_F(Embedding, VolkSymbolsDoNotCaptureTheHostsVulkanCalls) {
  Context context(host.lend());  // the library has initialized its volk by now
  std::uint32_t version = 0;
  EXPECT_EQ(vkEnumerateInstanceVersion(&version), VK_SUCCESS);  // libvulkan's function, not volk's pointer
  EXPECT_GE(version, VK_API_VERSION_1_1);
  EXPECT_TRUE(context.adopted());
}

TEST_F(Embedding, RecordsPositionsAndTangentsIntoTheHostsBuffer) {
  const std::vector<double> t = oracle::irregular_t(40, 5);
  const std::vector<double> p = oracle::random_values(40 * 3, 6);
  const Spline spline = interpolate({t, p, 3}, 3, Boundary::natural());
  const Precision precision = host.float64 ? Precision::f64 : Precision::f32;
  const std::size_t real = precision == Precision::f64 ? 8 : 4;
  const std::size_t count = 500;
  const std::vector<double> values = standalone(spline, precision, count, t.front(), t.back(), 0);
  const std::vector<double> tangents = standalone(spline, precision, count, t.front(), t.back(), 1);
  {
    Context context(host.lend());
    Evaluator evaluator(context, spline, precision);
    HostBuffer buffer(host, 64 + 2 * count * 4 * real);
    const RecordTarget target{buffer.buffer, 64, Layout::std430, true};
    // Two frames into the same buffer: the second orders its writes after the first's reads.
    for (int frame = 0; frame < 2; ++frame) {
      host.begin();
      const Barrier vertex_reads{VK_PIPELINE_STAGE_VERTEX_INPUT_BIT, VK_ACCESS_VERTEX_ATTRIBUTE_READ_BIT};
      const Barrier host_reads{VK_PIPELINE_STAGE_HOST_BIT, VK_ACCESS_HOST_READ_BIT};
      const Placement where =
          evaluator.record(host.command, target, count, t.front(), t.back(), 0, {}, {vertex_reads, host_reads});
      host.submit_and_wait();
      ASSERT_EQ(where.stride, 4 * real);  // vec3 padded to vec4
      ASSERT_EQ(where.positions, 64u);
      ASSERT_EQ(where.tangents, 64 + count * 4 * real);
      for (std::size_t i = 0; i < count; ++i) {
        for (std::size_t k = 0; k < 3; ++k) {
          const VkDeviceSize at = i * where.stride + k * real;
          const double value = precision == Precision::f64 ? buffer.at<double>(where.positions + at)
                                                           : buffer.at<float>(where.positions + at);
          const double tangent = precision == Precision::f64 ? buffer.at<double>(where.tangents + at)
                                                             : buffer.at<float>(where.tangents + at);
          ASSERT_EQ(value, values[i * 3 + k]) << i;
          ASSERT_EQ(tangent, tangents[i * 3 + k]) << i;
        }
      }
      EXPECT_EQ(buffer.at<std::uint32_t>(0), 0xffffffffu);  // nothing before the offset
    }
    evaluator.forget(buffer.buffer);
  }
  // The adopted device, instance and queue are still the host's, and still work.
  host.begin();
  host.submit_and_wait();
}

TEST_F(Embedding, RecordsABatchIntoTheHostsBuffer) {
  std::vector<std::vector<double>> ts, ps;
  std::vector<CurveProblem> problems;
  for (std::size_t i = 0; i < 12; ++i) {
    const std::size_t d = 2 + i % 3;
    ts.push_back(oracle::irregular_t(10 + i, 30 + static_cast<unsigned>(i)));
    ps.push_back(oracle::random_values((10 + i) * d, 60 + static_cast<unsigned>(i)));
    const int degree = i % 2 == 0 ? 3 : 5;
    problems.push_back({{ts.back(), ps.back(), d}, degree, Boundary::natural()});
  }
  const std::vector<Spline> splines = interpolate_all(problems);
  const Precision precision = host.float64 ? Precision::f64 : Precision::f32;
  const std::size_t real = precision == Precision::f64 ? 8 : 4;
  Context context(host.lend());
  Batch batch(context, splines, precision);
  std::vector<CurveRequest> requests;
  for (std::size_t i = 0; i < splines.size(); ++i) requests.push_back({100 + 10 * i, {}, {}});
  BatchPlacement packed;
  const std::vector<double> expected = batch.evaluate(requests, 0, {}, &packed);
  BatchPlan plan = batch.plan(requests, Layout::std430, false);
  HostBuffer buffer(host, 256 + plan.placement().end);
  host.begin();
  batch.record(host.command, plan, buffer.buffer, 256, {{}, Barrier{VK_PIPELINE_STAGE_HOST_BIT, VK_ACCESS_HOST_READ_BIT}});
  host.submit_and_wait();
  for (std::size_t i = 0; i < splines.size(); ++i) {
    const std::size_t d = splines[i].dimension();
    for (std::size_t s = 0; s < requests[i].count; ++s) {
      for (std::size_t k = 0; k < d; ++k) {
        const VkDeviceSize at = 256 + plan.placement().positions[i] + s * plan.placement().stride[i] + k * real;
        const double got = precision == Precision::f64 ? buffer.at<double>(at) : buffer.at<float>(at);
        ASSERT_EQ(got, expected[packed.positions[i] + s * d + k]) << "curve " << i << " sample " << s;
      }
    }
  }
  batch.forget(buffer.buffer);
}
