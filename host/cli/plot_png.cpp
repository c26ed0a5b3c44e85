// The PNG plot's renderer: an offscreen graphics pipeline with a device of its own, reached
// through the CLI's own volk (beside the library's, whose symbols are local to it), lent to
// the evaluator by adoption; the compute shader fills the curve's vertex buffer inside the
// renderer's command buffer, which then draws it as a line strip over the axes and under the
// point markers.
#include <volk.h>  // first: the CLI's volk, VK_NO_PROTOTYPES

#include <png.h>

#include <algorithm>
#include <functional>
#include <string>
#include <vector>

#include "bspline/vulkan/context.hpp"
#include "bspline/vulkan/evaluator.hpp"
#include "plot.hpp"
#include "plot_frag.h"
#include "plot_vert.h"

namespace bspline::cli {
namespace {

using vulkan::check;
using vulkan::Failure;
using vulkan::VulkanError;

// shaders/plot.vert's push constants.
struct Draw {
  float transform[4];
  float color[4];
  float grid_a, grid_step;
  std::uint32_t source;
};
constexpr std::uint32_t source_grid = 0, source_values = 1;

// The renderer's objects, destroyed in reverse order of creation (by the functions pushed
// as they are made).
class Cleanup {
 public:
  Cleanup() = default;
  Cleanup(const Cleanup&) = delete;
  Cleanup& operator=(const Cleanup&) = delete;
  ~Cleanup() {
    for (auto it = undo_.rbegin(); it != undo_.rend(); ++it) (*it)();
  }
  void push(std::function<void()> undo) { undo_.push_back(std::move(undo)); }

 private:
  std::vector<std::function<void()>> undo_;
};

struct Device {
  VkInstance instance = VK_NULL_HANDLE;
  VkPhysicalDevice physical = VK_NULL_HANDLE;
  VkDevice device = VK_NULL_HANDLE;
  std::uint32_t family = 0;
  VkQueue queue = VK_NULL_HANDLE;
  bool wide_lines = false;
  VkPhysicalDeviceMemoryProperties memory{};
};

// A device with a queue that does graphics and compute: discrete, else integrated, else any.
void create_device(Device& out, Cleanup& cleanup) {
  if (volkInitialize() != VK_SUCCESS) throw VulkanError(Failure::no_loader, "no Vulkan loader (libvulkan.so.1)");
  VkApplicationInfo app{VK_STRUCTURE_TYPE_APPLICATION_INFO};
  app.pApplicationName = "bspline plot";
  app.apiVersion = VK_API_VERSION_1_1;
  VkInstanceCreateInfo info{VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO};
  info.pApplicationInfo = &app;
  const VkResult created = vkCreateInstance(&info, nullptr, &out.instance);
  if (created == VK_ERROR_INCOMPATIBLE_DRIVER) throw VulkanError(Failure::no_device, "no Vulkan driver", created);
  check(created, "vkCreateInstance");
  volkLoadInstance(out.instance);
  cleanup.push([instance = out.instance] { vkDestroyInstance(instance, nullptr); });
  std::uint32_t count = 0;
  check(vkEnumeratePhysicalDevices(out.instance, &count, nullptr), "vkEnumeratePhysicalDevices");
  std::vector<VkPhysicalDevice> devices(count);
  check(vkEnumeratePhysicalDevices(out.instance, &count, devices.data()), "vkEnumeratePhysicalDevices");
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
        out.physical = device;
        out.family = f;
      }
      break;
    }
  }
  if (out.physical == VK_NULL_HANDLE) {
    throw VulkanError(Failure::no_device, "no Vulkan device with a graphics and compute queue for the PNG plot");
  }
  VkPhysicalDeviceFeatures supported;
  vkGetPhysicalDeviceFeatures(out.physical, &supported);
  VkPhysicalDeviceFeatures enabled{};
  enabled.wideLines = supported.wideLines;
  out.wide_lines = supported.wideLines == VK_TRUE;
  vkGetPhysicalDeviceMemoryProperties(out.physical, &out.memory);
  const float priority = 1;
  VkDeviceQueueCreateInfo queue_info{VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO};
  queue_info.queueFamilyIndex = out.family;
  queue_info.queueCount = 1;
  queue_info.pQueuePriorities = &priority;
  VkDeviceCreateInfo device_info{VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO};
  device_info.queueCreateInfoCount = 1;
  device_info.pQueueCreateInfos = &queue_info;
  device_info.pEnabledFeatures = &enabled;
  check(vkCreateDevice(out.physical, &device_info, nullptr, &out.device), "vkCreateDevice");
  volkLoadDevice(out.device);
  cleanup.push([device = out.device] {
    vkDeviceWaitIdle(device);
    vkDestroyDevice(device, nullptr);
  });
  vkGetDeviceQueue(out.device, out.family, 0, &out.queue);
}

std::uint32_t memory_type(const Device& device, std::uint32_t allowed, VkMemoryPropertyFlags want) {
  for (std::uint32_t i = 0; i < device.memory.memoryTypeCount; ++i) {
    if ((allowed >> i & 1) && (device.memory.memoryTypes[i].propertyFlags & want) == want) return i;
  }
  throw VulkanError(Failure::unsupported, "no suitable memory type for the plot");
}

VkDeviceMemory bind_memory(const Device& device, Cleanup& cleanup, VkMemoryRequirements requirements,
                           VkMemoryPropertyFlags want) {
  VkMemoryAllocateInfo allocate{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
  allocate.allocationSize = requirements.size;
  allocate.memoryTypeIndex = memory_type(device, requirements.memoryTypeBits, want);
  VkDeviceMemory memory = VK_NULL_HANDLE;
  check(vkAllocateMemory(device.device, &allocate, nullptr, &memory), "vkAllocateMemory");
  cleanup.push([d = device.device, memory] { vkFreeMemory(d, memory, nullptr); });
  return memory;
}

// A host-visible buffer, mapped.
VkBuffer host_buffer(const Device& device, Cleanup& cleanup, VkDeviceSize size, VkBufferUsageFlags usage,
                     void** mapped) {
  VkBufferCreateInfo info{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
  info.size = std::max<VkDeviceSize>(size, 16);
  info.usage = usage;
  VkBuffer buffer = VK_NULL_HANDLE;
  check(vkCreateBuffer(device.device, &info, nullptr, &buffer), "vkCreateBuffer");
  cleanup.push([d = device.device, buffer] { vkDestroyBuffer(d, buffer, nullptr); });
  VkMemoryRequirements requirements;
  vkGetBufferMemoryRequirements(device.device, buffer, &requirements);
  const VkDeviceMemory memory = bind_memory(
      device, cleanup, requirements, VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT);
  check(vkBindBufferMemory(device.device, buffer, memory, 0), "vkBindBufferMemory");
  check(vkMapMemory(device.device, memory, 0, VK_WHOLE_SIZE, 0, mapped), "vkMapMemory");
  return buffer;
}

VkShaderModule shader(const Device& device, Cleanup& cleanup, const std::uint32_t* code, std::size_t size) {
  VkShaderModuleCreateInfo info{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO};
  info.codeSize = size;
  info.pCode = code;
  VkShaderModule module = VK_NULL_HANDLE;
  check(vkCreateShaderModule(device.device, &info, nullptr, &module), "vkCreateShaderModule");
  cleanup.push([d = device.device, module] { vkDestroyShaderModule(d, module, nullptr); });
  return module;
}

struct PipelineParts {
  VkShaderModule vertex, fragment;
  VkPipelineLayout layout;
  VkRenderPass render_pass;
  VkExtent2D extent;
  float line_width;
};

// One pipeline of the plot's shaders: vertices of `stride` bytes read as `format`.
VkPipeline pipeline(const Device& device, Cleanup& cleanup, const PipelineParts& parts,
                    VkPrimitiveTopology topology, std::uint32_t stride, VkFormat format) {
  VkPipelineShaderStageCreateInfo stages[2] = {{VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO},
                                               {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO}};
  stages[0].stage = VK_SHADER_STAGE_VERTEX_BIT;
  stages[0].module = parts.vertex;
  stages[0].pName = "main";
  stages[1].stage = VK_SHADER_STAGE_FRAGMENT_BIT;
  stages[1].module = parts.fragment;
  stages[1].pName = "main";
  const VkVertexInputBindingDescription binding{0, stride, VK_VERTEX_INPUT_RATE_VERTEX};
  const VkVertexInputAttributeDescription attribute{0, 0, format, 0};
  VkPipelineVertexInputStateCreateInfo input{VK_STRUCTURE_TYPE_PIPELINE_VERTEX_INPUT_STATE_CREATE_INFO};
  input.vertexBindingDescriptionCount = 1;
  input.pVertexBindingDescriptions = &binding;
  input.vertexAttributeDescriptionCount = 1;
  input.pVertexAttributeDescriptions = &attribute;
  VkPipelineInputAssemblyStateCreateInfo assembly{VK_STRUCTURE_TYPE_PIPELINE_INPUT_ASSEMBLY_STATE_CREATE_INFO};
  assembly.topology = topology;
  const VkViewport viewport{0, 0, static_cast<float>(parts.extent.width), static_cast<float>(parts.extent.height), 0, 1};
  const VkRect2D scissor{{0, 0}, parts.extent};
  VkPipelineViewportStateCreateInfo viewport_state{VK_STRUCTURE_TYPE_PIPELINE_VIEWPORT_STATE_CREATE_INFO};
  viewport_state.viewportCount = 1;
  viewport_state.pViewports = &viewport;
  viewport_state.scissorCount = 1;
  viewport_state.pScissors = &scissor;
  VkPipelineRasterizationStateCreateInfo raster{VK_STRUCTURE_TYPE_PIPELINE_RASTERIZATION_STATE_CREATE_INFO};
  raster.polygonMode = VK_POLYGON_MODE_FILL;
  raster.cullMode = VK_CULL_MODE_NONE;
  raster.lineWidth = topology == VK_PRIMITIVE_TOPOLOGY_LINE_STRIP ? parts.line_width : 1.0f;
  VkPipelineMultisampleStateCreateInfo multisample{VK_STRUCTURE_TYPE_PIPELINE_MULTISAMPLE_STATE_CREATE_INFO};
  multisample.rasterizationSamples = VK_SAMPLE_COUNT_1_BIT;
  VkPipelineColorBlendAttachmentState blend{};
  blend.colorWriteMask = VK_COLOR_COMPONENT_R_BIT | VK_COLOR_COMPONENT_G_BIT | VK_COLOR_COMPONENT_B_BIT |
                         VK_COLOR_COMPONENT_A_BIT;
  VkPipelineColorBlendStateCreateInfo blending{VK_STRUCTURE_TYPE_PIPELINE_COLOR_BLEND_STATE_CREATE_INFO};
  blending.attachmentCount = 1;
  blending.pAttachments = &blend;
  VkGraphicsPipelineCreateInfo info{VK_STRUCTURE_TYPE_GRAPHICS_PIPELINE_CREATE_INFO};
  info.stageCount = 2;
  info.pStages = stages;
  info.pVertexInputState = &input;
  info.pInputAssemblyState = &assembly;
  info.pViewportState = &viewport_state;
  info.pRasterizationState = &raster;
  info.pMultisampleState = &multisample;
  info.pColorBlendState = &blending;
  info.layout = parts.layout;
  info.renderPass = parts.render_pass;
  VkPipeline result = VK_NULL_HANDLE;
  check(vkCreateGraphicsPipelines(device.device, VK_NULL_HANDLE, 1, &info, nullptr, &result),
        "vkCreateGraphicsPipelines");
  cleanup.push([d = device.device, result] { vkDestroyPipeline(d, result, nullptr); });
  return result;
}

void png_write(png_structp png, png_bytep data, png_size_t length) {
  static_cast<std::string*>(png_get_io_ptr(png))->append(reinterpret_cast<const char*>(data), length);
}

}  // namespace

Image render_image(const Spline& spline, const Figure& figure) {
  Cleanup cleanup;  // declared first: destroyed after the evaluator and context below
  Device device;
  create_device(device, cleanup);
  const VkDevice vk = device.device;
  const VkExtent2D extent{static_cast<std::uint32_t>(figure.width), static_cast<std::uint32_t>(figure.height)};

  // The evaluator on the renderer's device.
  vulkan::Context context(
      vulkan::AdoptedDevice{vkGetInstanceProcAddr, device.instance, device.physical, vk, device.family, device.queue});
  vulkan::Evaluator evaluator(context, spline, vulkan::Precision::f32);
  const vulkan::RecordTarget target{VK_NULL_HANDLE, 0, vulkan::Layout::std430, false};
  const vulkan::Placement placement = evaluator.placement(target, figure.count);
  void* curve_memory = nullptr;
  const VkBuffer curve = host_buffer(device, cleanup, placement.end,
                                     VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_VERTEX_BUFFER_BIT,
                                     &curve_memory);
  const auto overlay = overlay_triangles(figure);
  const auto markers = marker_triangles(figure);
  void* overlay_memory = nullptr;
  void* marker_memory = nullptr;
  const VkBuffer overlay_buffer =
      host_buffer(device, cleanup, overlay.size() * 8, VK_BUFFER_USAGE_VERTEX_BUFFER_BIT, &overlay_memory);
  const VkBuffer marker_buffer =
      host_buffer(device, cleanup, markers.size() * 8, VK_BUFFER_USAGE_VERTEX_BUFFER_BIT, &marker_memory);
  std::copy(overlay.begin(), overlay.end(), static_cast<std::array<float, 2>*>(overlay_memory));
  std::copy(markers.begin(), markers.end(), static_cast<std::array<float, 2>*>(marker_memory));
  void* pixels = nullptr;
  const VkBuffer readback =
      host_buffer(device, cleanup, VkDeviceSize{extent.width} * extent.height * 4, VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                  &pixels);

  // The colour target and its render pass: cleared to white, left ready to be copied out.
  VkImageCreateInfo image_info{VK_STRUCTURE_TYPE_IMAGE_CREATE_INFO};
  image_info.imageType = VK_IMAGE_TYPE_2D;
  image_info.format = VK_FORMAT_R8G8B8A8_UNORM;
  image_info.extent = {extent.width, extent.height, 1};
  image_info.mipLevels = 1;
  image_info.arrayLayers = 1;
  image_info.samples = VK_SAMPLE_COUNT_1_BIT;
  image_info.tiling = VK_IMAGE_TILING_OPTIMAL;
  image_info.usage = VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT;
  VkImage image = VK_NULL_HANDLE;
  check(vkCreateImage(vk, &image_info, nullptr, &image), "vkCreateImage");
  cleanup.push([vk, image] { vkDestroyImage(vk, image, nullptr); });
  VkMemoryRequirements image_requirements;
  vkGetImageMemoryRequirements(vk, image, &image_requirements);
  check(vkBindImageMemory(vk, image, bind_memory(device, cleanup, image_requirements, 0), 0), "vkBindImageMemory");
  VkImageViewCreateInfo view_info{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
  view_info.image = image;
  view_info.viewType = VK_IMAGE_VIEW_TYPE_2D;
  view_info.format = image_info.format;
  view_info.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
  VkImageView view = VK_NULL_HANDLE;
  check(vkCreateImageView(vk, &view_info, nullptr, &view), "vkCreateImageView");
  cleanup.push([vk, view] { vkDestroyImageView(vk, view, nullptr); });
  VkAttachmentDescription attachment{};
  attachment.format = image_info.format;
  attachment.samples = VK_SAMPLE_COUNT_1_BIT;
  attachment.loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
  attachment.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
  attachment.stencilLoadOp = VK_ATTACHMENT_LOAD_OP_DONT_CARE;
  attachment.stencilStoreOp = VK_ATTACHMENT_STORE_OP_DONT_CARE;
  attachment.initialLayout = VK_IMAGE_LAYOUT_UNDEFINED;
  attachment.finalLayout = VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL;
  const VkAttachmentReference color_reference{0, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL};
  VkSubpassDescription subpass{};
  subpass.pipelineBindPoint = VK_PIPELINE_BIND_POINT_GRAPHICS;
  subpass.colorAttachmentCount = 1;
  subpass.pColorAttachments = &color_reference;
  // The colour writes before the copy out.
  const VkSubpassDependency after{0,
                                  VK_SUBPASS_EXTERNAL,
                                  VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT,
                                  VK_PIPELINE_STAGE_TRANSFER_BIT,
                                  VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT,
                                  VK_ACCESS_TRANSFER_READ_BIT,
                                  0};
  VkRenderPassCreateInfo pass_info{VK_STRUCTURE_TYPE_RENDER_PASS_CREATE_INFO};
  pass_info.attachmentCount = 1;
  pass_info.pAttachments = &attachment;
  pass_info.subpassCount = 1;
  pass_info.pSubpasses = &subpass;
  pass_info.dependencyCount = 1;
  pass_info.pDependencies = &after;
  VkRenderPass render_pass = VK_NULL_HANDLE;
  check(vkCreateRenderPass(vk, &pass_info, nullptr, &render_pass), "vkCreateRenderPass");
  cleanup.push([vk, render_pass] { vkDestroyRenderPass(vk, render_pass, nullptr); });
  VkFramebufferCreateInfo framebuffer_info{VK_STRUCTURE_TYPE_FRAMEBUFFER_CREATE_INFO};
  framebuffer_info.renderPass = render_pass;
  framebuffer_info.attachmentCount = 1;
  framebuffer_info.pAttachments = &view;
  framebuffer_info.width = extent.width;
  framebuffer_info.height = extent.height;
  framebuffer_info.layers = 1;
  VkFramebuffer framebuffer = VK_NULL_HANDLE;
  check(vkCreateFramebuffer(vk, &framebuffer_info, nullptr, &framebuffer), "vkCreateFramebuffer");
  cleanup.push([vk, framebuffer] { vkDestroyFramebuffer(vk, framebuffer, nullptr); });

  const VkPushConstantRange push_range{VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, 0, sizeof(Draw)};
  VkPipelineLayoutCreateInfo layout_info{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
  layout_info.pushConstantRangeCount = 1;
  layout_info.pPushConstantRanges = &push_range;
  VkPipelineLayout layout = VK_NULL_HANDLE;
  check(vkCreatePipelineLayout(vk, &layout_info, nullptr, &layout), "vkCreatePipelineLayout");
  cleanup.push([vk, layout] { vkDestroyPipelineLayout(vk, layout, nullptr); });
  const PipelineParts parts{shader(device, cleanup, plot_vert, sizeof plot_vert),
                            shader(device, cleanup, plot_frag, sizeof plot_frag),
                            layout,
                            render_pass,
                            extent,
                            device.wide_lines ? 2.0f : 1.0f};
  const bool function_of_t = figure.function_of_t;
  const VkPipeline line = pipeline(device, cleanup, parts, VK_PRIMITIVE_TOPOLOGY_LINE_STRIP,
                                   static_cast<std::uint32_t>(placement.stride),
                                   function_of_t ? VK_FORMAT_R32_SFLOAT : VK_FORMAT_R32G32_SFLOAT);
  const VkPipeline triangles =
      pipeline(device, cleanup, parts, VK_PRIMITIVE_TOPOLOGY_TRIANGLE_LIST, 8, VK_FORMAT_R32G32_SFLOAT);

  VkCommandPoolCreateInfo pool_info{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
  pool_info.queueFamilyIndex = device.family;
  VkCommandPool pool = VK_NULL_HANDLE;
  check(vkCreateCommandPool(vk, &pool_info, nullptr, &pool), "vkCreateCommandPool");
  cleanup.push([vk, pool] { vkDestroyCommandPool(vk, pool, nullptr); });
  VkCommandBufferAllocateInfo allocate{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
  allocate.commandPool = pool;
  allocate.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
  allocate.commandBufferCount = 1;
  VkCommandBuffer command = VK_NULL_HANDLE;
  check(vkAllocateCommandBuffers(vk, &allocate, &command), "vkAllocateCommandBuffers");
  VkCommandBufferBeginInfo begin{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
  begin.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
  check(vkBeginCommandBuffer(command, &begin), "vkBeginCommandBuffer");

  // The compute shader fills the curve's vertices; the draw reads them as vertex input.
  evaluator.record(command, {curve, 0, vulkan::Layout::std430, false}, figure.count, figure.t_begin, figure.t_end, 0,
                   {}, {{}, vulkan::Barrier{VK_PIPELINE_STAGE_VERTEX_INPUT_BIT, VK_ACCESS_VERTEX_ATTRIBUTE_READ_BIT}});
  VkClearValue white{};
  white.color = {{1, 1, 1, 1}};
  VkRenderPassBeginInfo pass_begin{VK_STRUCTURE_TYPE_RENDER_PASS_BEGIN_INFO};
  pass_begin.renderPass = render_pass;
  pass_begin.framebuffer = framebuffer;
  pass_begin.renderArea = {{0, 0}, extent};
  pass_begin.clearValueCount = 1;
  pass_begin.pClearValues = &white;
  vkCmdBeginRenderPass(command, &pass_begin, VK_SUBPASS_CONTENTS_INLINE);
  const float w = static_cast<float>(extent.width), h = static_cast<float>(extent.height);
  const Draw pixels_black{{2 / w, -1, 2 / h, -1}, {0, 0, 0, 1}, 0, 0, source_values};
  const VkDeviceSize zero = 0;
  auto draw = [&](VkPipeline with, VkBuffer vertices, std::uint32_t count, const Draw& constants) {
    if (count == 0) return;
    vkCmdBindPipeline(command, VK_PIPELINE_BIND_POINT_GRAPHICS, with);
    vkCmdPushConstants(command, layout, VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, 0, sizeof constants,
                       &constants);
    vkCmdBindVertexBuffers(command, 0, 1, &vertices, &zero);
    vkCmdDraw(command, count, 1, 0, 0);
  };
  draw(triangles, overlay_buffer, static_cast<std::uint32_t>(overlay.size()), pixels_black);
  // Data to pixels: px = left + (x - x_min) kx, py = top + (y_max - y) ky; then to NDC.
  const double kx = (figure.right - figure.left) / (figure.x_max - figure.x_min);
  const double ky = (figure.bottom - figure.top) / (figure.y_max - figure.y_min);
  const Draw curve_blue{{static_cast<float>(2 * kx / w), static_cast<float>(2 * (figure.left - figure.x_min * kx) / w - 1),
                         static_cast<float>(-2 * ky / h), static_cast<float>(2 * (figure.top + figure.y_max * ky) / h - 1)},
                        {0.12f, 0.37f, 0.75f, 1},
                        static_cast<float>(figure.t_begin),
                        static_cast<float>((figure.t_end - figure.t_begin) / static_cast<double>(figure.count - 1)),
                        function_of_t ? source_grid : source_values};
  draw(line, curve, static_cast<std::uint32_t>(figure.count), curve_blue);
  Draw markers_red = pixels_black;
  markers_red.color[0] = 0.82f;
  markers_red.color[1] = 0.19f;
  markers_red.color[2] = 0.13f;
  draw(triangles, marker_buffer, static_cast<std::uint32_t>(markers.size()), markers_red);
  vkCmdEndRenderPass(command);
  const VkBufferImageCopy region{0, 0, 0, {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1}, {0, 0, 0}, {extent.width, extent.height, 1}};
  vkCmdCopyImageToBuffer(command, image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, readback, 1, &region);
  VkMemoryBarrier to_host{VK_STRUCTURE_TYPE_MEMORY_BARRIER};
  to_host.srcAccessMask = VK_ACCESS_TRANSFER_WRITE_BIT;
  to_host.dstAccessMask = VK_ACCESS_HOST_READ_BIT;
  vkCmdPipelineBarrier(command, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_HOST_BIT, 0, 1, &to_host, 0, nullptr,
                       0, nullptr);
  check(vkEndCommandBuffer(command), "vkEndCommandBuffer");
  VkFenceCreateInfo fence_info{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
  VkFence fence = VK_NULL_HANDLE;
  check(vkCreateFence(vk, &fence_info, nullptr, &fence), "vkCreateFence");
  cleanup.push([vk, fence] { vkDestroyFence(vk, fence, nullptr); });
  VkSubmitInfo submit{VK_STRUCTURE_TYPE_SUBMIT_INFO};
  submit.commandBufferCount = 1;
  submit.pCommandBuffers = &command;
  check(vkQueueSubmit(device.queue, 1, &submit, fence), "vkQueueSubmit");
  check(vkWaitForFences(vk, 1, &fence, VK_TRUE, UINT64_MAX), "vkWaitForFences");
  Image result;
  result.width = figure.width;
  result.height = figure.height;
  const auto* bytes = static_cast<const std::uint8_t*>(pixels);
  result.rgba.assign(bytes, bytes + static_cast<std::size_t>(figure.width) * figure.height * 4);
  return result;
}

std::string encode_png(const Image& image) {
  std::string out;
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png != nullptr ? png_create_info_struct(png) : nullptr;
  if (info == nullptr) {
    png_destroy_write_struct(&png, nullptr);
    throw std::bad_alloc();
  }
  std::vector<png_bytep> rows(static_cast<std::size_t>(image.height));
  for (int y = 0; y < image.height; ++y) {
    rows[static_cast<std::size_t>(y)] =
        const_cast<png_bytep>(image.rgba.data() + static_cast<std::size_t>(y) * image.width * 4);
  }
  if (setjmp(png_jmpbuf(png))) {  // libpng's error path (only memory can fail here)
    png_destroy_write_struct(&png, &info);
    throw std::bad_alloc();
  }
  png_set_write_fn(png, &out, png_write, nullptr);
  png_set_IHDR(png, info, static_cast<png_uint_32>(image.width), static_cast<png_uint_32>(image.height), 8,
               PNG_COLOR_TYPE_RGBA, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_set_rows(png, info, rows.data());
  png_write_png(png, info, PNG_TRANSFORM_IDENTITY, nullptr);
  png_destroy_write_struct(&png, &info);
  return out;
}

}  // namespace bspline::cli
