// The PNG plot's renderer: an offscreen graphics pipeline on a device of its own (PlotDevice),
// lent to the evaluator by adoption. The compute shader fills the curve's vertex buffer, whose
// samples also frame the figure; a render pass then draws the axes, the curve as a line strip
// and the point markers over it.
#include <volk.h>  // first: the CLI's volk, VK_NO_PROTOTYPES

#include <png.h>

#include <algorithm>
#include <string>
#include <vector>

#include "bspline/vulkan/context.hpp"
#include "bspline/vulkan/evaluator.hpp"
#include "plot.hpp"
#include "plot_device.hpp"
#include "plot_frag.h"
#include "plot_vert.h"

namespace bspline::cli {
namespace {

using vulkan::check;

// shaders/plot.vert's push constants.
struct Draw {
  float transform[4];
  float color[4];
  float grid_a, grid_step;
  std::uint32_t source;
};
constexpr std::uint32_t source_grid = 0, source_values = 1;

struct PipelineParts {
  VkShaderModule vertex, fragment;
  VkPipelineLayout layout;
  VkRenderPass render_pass;
  VkExtent2D extent;
  float line_width;
};

// One pipeline of the plot's shaders: vertices of `stride` bytes read as `format`.
Owned<VkPipeline> pipeline(const PlotDevice& device, const PipelineParts& parts, VkPrimitiveTopology topology,
                           std::uint32_t stride, VkFormat format) {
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
  check(vkCreateGraphicsPipelines(device.device(), VK_NULL_HANDLE, 1, &info, nullptr, &result),
        "vkCreateGraphicsPipelines");
  return Owned<VkPipeline>(device.device(), result, vkDestroyPipeline);
}

// One subpass writing a colour attachment, which it leaves for the copy out.
Owned<VkRenderPass> make_render_pass(VkDevice vk, VkFormat format) {
  VkAttachmentDescription attachment{};
  attachment.format = format;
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
  return Owned<VkRenderPass>(vk, render_pass, vkDestroyRenderPass);
}

// The colour target, its render pass and framebuffer: cleared to white, left ready to be
// copied out.
struct Target {
  Owned<VkDeviceMemory> memory;
  Owned<VkImage> image;
  Owned<VkImageView> view;
  Owned<VkRenderPass> render_pass;
  Owned<VkFramebuffer> framebuffer;
};

Target make_target(const PlotDevice& device, VkExtent2D extent) {
  const VkDevice vk = device.device();
  Target target;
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
  target.image = Owned<VkImage>(vk, image, vkDestroyImage);
  VkMemoryRequirements requirements;
  vkGetImageMemoryRequirements(vk, image, &requirements);
  target.memory = device.allocate(requirements, 0);
  check(vkBindImageMemory(vk, image, target.memory.get(), 0), "vkBindImageMemory");
  VkImageViewCreateInfo view_info{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
  view_info.image = image;
  view_info.viewType = VK_IMAGE_VIEW_TYPE_2D;
  view_info.format = image_info.format;
  view_info.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
  VkImageView view = VK_NULL_HANDLE;
  check(vkCreateImageView(vk, &view_info, nullptr, &view), "vkCreateImageView");
  target.view = Owned<VkImageView>(vk, view, vkDestroyImageView);
  target.render_pass = make_render_pass(vk, image_info.format);
  VkFramebufferCreateInfo framebuffer_info{VK_STRUCTURE_TYPE_FRAMEBUFFER_CREATE_INFO};
  framebuffer_info.renderPass = target.render_pass.get();
  framebuffer_info.attachmentCount = 1;
  framebuffer_info.pAttachments = &view;
  framebuffer_info.width = extent.width;
  framebuffer_info.height = extent.height;
  framebuffer_info.layers = 1;
  VkFramebuffer framebuffer = VK_NULL_HANDLE;
  check(vkCreateFramebuffer(vk, &framebuffer_info, nullptr, &framebuffer), "vkCreateFramebuffer");
  target.framebuffer = Owned<VkFramebuffer>(vk, framebuffer, vkDestroyFramebuffer);
  return target;
}

// The two pipelines of the figure (the curve's line strip, the overlay's and markers'
// triangles) and their layout.
struct Pipelines {
  Owned<VkPipelineLayout> layout;
  Owned<VkPipeline> line, triangles;
};

Pipelines make_pipelines(const PlotDevice& device, const Target& target, VkExtent2D extent, std::uint32_t stride,
                         bool function_of_t) {
  const VkDevice vk = device.device();
  const VkPushConstantRange push_range{VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, 0, sizeof(Draw)};
  VkPipelineLayoutCreateInfo layout_info{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
  layout_info.pushConstantRangeCount = 1;
  layout_info.pPushConstantRanges = &push_range;
  VkPipelineLayout layout = VK_NULL_HANDLE;
  check(vkCreatePipelineLayout(vk, &layout_info, nullptr, &layout), "vkCreatePipelineLayout");
  Pipelines result;
  result.layout = Owned<VkPipelineLayout>(vk, layout, vkDestroyPipelineLayout);
  const Owned<VkShaderModule> vertex = device.shader(plot_vert, sizeof plot_vert);
  const Owned<VkShaderModule> fragment = device.shader(plot_frag, sizeof plot_frag);
  const PipelineParts parts{vertex.get(), fragment.get(), layout, target.render_pass.get(), extent,
                            device.wide_lines() ? 2.0f : 1.0f};
  result.line = pipeline(device, parts, VK_PRIMITIVE_TOPOLOGY_LINE_STRIP, stride,
                         function_of_t ? VK_FORMAT_R32_SFLOAT : VK_FORMAT_R32G32_SFLOAT);
  result.triangles = pipeline(device, parts, VK_PRIMITIVE_TOPOLOGY_TRIANGLE_LIST, 8, VK_FORMAT_R32G32_SFLOAT);
  return result;
}

// A host-visible vertex buffer holding `vertices`.
HostBuffer vertex_buffer(const PlotDevice& device, const std::vector<std::array<float, 2>>& vertices) {
  HostBuffer buffer = device.host_buffer(vertices.size() * 8, VK_BUFFER_USAGE_VERTEX_BUFFER_BIT);
  std::copy(vertices.begin(), vertices.end(), static_cast<std::array<float, 2>*>(buffer.mapped));
  return buffer;
}

// What a figure's draw pass reads: the curve's samples and the overlay's and markers' triangles.
struct Scene {
  VkBuffer curve, overlay, markers;
  std::uint32_t overlay_count, marker_count;
};

// Records the render pass: axes and labels in black, the curve in blue (data to pixels to NDC),
// the markers in red over it; then the copy of the image into `readback`.
void record_figure(VkCommandBuffer command, const Figure& figure, const Target& target, const Pipelines& pipelines,
                   const Scene& scene, VkBuffer readback) {
  const VkExtent2D extent{static_cast<std::uint32_t>(figure.width), static_cast<std::uint32_t>(figure.height)};
  VkClearValue white{};
  white.color = {{1, 1, 1, 1}};
  VkRenderPassBeginInfo pass_begin{VK_STRUCTURE_TYPE_RENDER_PASS_BEGIN_INFO};
  pass_begin.renderPass = target.render_pass.get();
  pass_begin.framebuffer = target.framebuffer.get();
  pass_begin.renderArea = {{0, 0}, extent};
  pass_begin.clearValueCount = 1;
  pass_begin.pClearValues = &white;
  vkCmdBeginRenderPass(command, &pass_begin, VK_SUBPASS_CONTENTS_INLINE);
  const float w = static_cast<float>(extent.width), h = static_cast<float>(extent.height);
  const Draw pixels_black{{2 / w, -1, 2 / h, -1}, {0, 0, 0, 1}, 0, 0, source_values};
  const VkDeviceSize zero = 0;
  auto draw = [&](const Owned<VkPipeline>& with, VkBuffer vertices, std::uint32_t count, const Draw& constants) {
    if (count == 0) return;
    vkCmdBindPipeline(command, VK_PIPELINE_BIND_POINT_GRAPHICS, with.get());
    vkCmdPushConstants(command, pipelines.layout.get(), VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, 0,
                       sizeof constants, &constants);
    vkCmdBindVertexBuffers(command, 0, 1, &vertices, &zero);
    vkCmdDraw(command, count, 1, 0, 0);
  };
  draw(pipelines.triangles, scene.overlay, scene.overlay_count, pixels_black);
  // Data to pixels: px = left + (x - x_min) kx, py = top + (y_max - y) ky; then to NDC.
  const double kx = (figure.right - figure.left) / (figure.x_max - figure.x_min);
  const double ky = (figure.bottom - figure.top) / (figure.y_max - figure.y_min);
  const Draw curve_blue{{static_cast<float>(2 * kx / w), static_cast<float>(2 * (figure.left - figure.x_min * kx) / w - 1),
                         static_cast<float>(-2 * ky / h), static_cast<float>(2 * (figure.top + figure.y_max * ky) / h - 1)},
                        {0.12f, 0.37f, 0.75f, 1},
                        static_cast<float>(figure.t_begin),
                        static_cast<float>((figure.t_end - figure.t_begin) / static_cast<double>(figure.count - 1)),
                        figure.function_of_t ? source_grid : source_values};
  draw(pipelines.line, scene.curve, static_cast<std::uint32_t>(figure.count), curve_blue);
  Draw markers_red = pixels_black;
  markers_red.color[0] = 0.82f;
  markers_red.color[1] = 0.19f;
  markers_red.color[2] = 0.13f;
  draw(pipelines.triangles, scene.markers, scene.marker_count, markers_red);
  vkCmdEndRenderPass(command);
  const VkBufferImageCopy region{0, 0, 0, {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1}, {0, 0, 0}, {extent.width, extent.height, 1}};
  vkCmdCopyImageToBuffer(command, target.image.get(), VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, readback, 1, &region);
  VkMemoryBarrier to_host{VK_STRUCTURE_TYPE_MEMORY_BARRIER};
  to_host.srcAccessMask = VK_ACCESS_TRANSFER_WRITE_BIT;
  to_host.dstAccessMask = VK_ACCESS_HOST_READ_BIT;
  vkCmdPipelineBarrier(command, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_HOST_BIT, 0, 1, &to_host, 0, nullptr,
                       0, nullptr);
}

// Records `body` into a one-time command buffer, submits it on the device's queue and waits.
template <typename Body>
void submit_and_wait(const PlotDevice& device, Body&& body) {
  const VkDevice vk = device.device();
  VkCommandPoolCreateInfo pool_info{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
  pool_info.queueFamilyIndex = device.family();
  VkCommandPool pool_handle = VK_NULL_HANDLE;
  check(vkCreateCommandPool(vk, &pool_info, nullptr, &pool_handle), "vkCreateCommandPool");
  const Owned<VkCommandPool> pool(vk, pool_handle, vkDestroyCommandPool);
  VkCommandBufferAllocateInfo allocate{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
  allocate.commandPool = pool.get();
  allocate.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
  allocate.commandBufferCount = 1;
  VkCommandBuffer command = VK_NULL_HANDLE;
  check(vkAllocateCommandBuffers(vk, &allocate, &command), "vkAllocateCommandBuffers");
  VkCommandBufferBeginInfo begin{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
  begin.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
  check(vkBeginCommandBuffer(command, &begin), "vkBeginCommandBuffer");
  body(command);
  check(vkEndCommandBuffer(command), "vkEndCommandBuffer");
  VkFenceCreateInfo fence_info{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
  VkFence fence_handle = VK_NULL_HANDLE;
  check(vkCreateFence(vk, &fence_info, nullptr, &fence_handle), "vkCreateFence");
  const Owned<VkFence> fence(vk, fence_handle, vkDestroyFence);
  VkSubmitInfo submit{VK_STRUCTURE_TYPE_SUBMIT_INFO};
  submit.commandBufferCount = 1;
  submit.pCommandBuffers = &command;
  check(vkQueueSubmit(device.queue(), 1, &submit, fence_handle), "vkQueueSubmit");
  check(vkWaitForFences(vk, 1, &fence_handle, VK_TRUE, UINT64_MAX), "vkWaitForFences");
}

void png_write(png_structp png, png_bytep data, png_size_t length) {
  static_cast<std::string*>(png_get_io_ptr(png))->append(reinterpret_cast<const char*>(data), length);
}

}  // namespace

PngPlot render_png_plot(const Spline& spline, const PointTable& table, std::size_t count) {
  const PlotDevice device;  // first: destroyed after everything made on it
  // The curve's samples, by the evaluator on the renderer's device, into the vertex buffer.
  vulkan::Context context(vulkan::AdoptedDevice{vkGetInstanceProcAddr, device.instance(), device.physical(),
                                                device.device(), device.family(), device.queue()});
  vulkan::Evaluator evaluator(context, spline, vulkan::Precision::f32);
  const vulkan::Placement placement =
      evaluator.placement({VK_NULL_HANDLE, 0, vulkan::Layout::std430, false}, count);
  const HostBuffer curve =
      device.host_buffer(placement.end, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_VERTEX_BUFFER_BIT);
  const double a = spline.domain_begin(), b = spline.domain_end();
  evaluator.evaluate_uniform_into(curve.buffer.get(), 0, count, a, b, 0, {}, vulkan::Layout::std430);
  const auto* samples = static_cast<const float*>(curve.mapped);
  const std::size_t stride = placement.stride / sizeof(float);
  PngPlot plot;
  plot.figure = make_figure(table, spline.dimension(), a, b, count,
                            [&](std::size_t i, std::size_t k) { return double{samples[i * stride + k]}; });
  const Figure& figure = plot.figure;

  const VkExtent2D extent{static_cast<std::uint32_t>(figure.width), static_cast<std::uint32_t>(figure.height)};
  const std::vector<std::array<float, 2>> overlay_vertices = overlay_triangles(figure);
  const std::vector<std::array<float, 2>> marker_vertices = marker_triangles(figure);
  const HostBuffer overlay = vertex_buffer(device, overlay_vertices);
  const HostBuffer markers = vertex_buffer(device, marker_vertices);
  const HostBuffer readback =
      device.host_buffer(VkDeviceSize{extent.width} * extent.height * 4, VK_BUFFER_USAGE_TRANSFER_DST_BIT);
  const Target target = make_target(device, extent);
  const Pipelines pipelines =
      make_pipelines(device, target, extent, static_cast<std::uint32_t>(placement.stride), figure.function_of_t);
  const Scene scene{curve.buffer.get(), overlay.buffer.get(), markers.buffer.get(),
                    static_cast<std::uint32_t>(overlay_vertices.size()),
                    static_cast<std::uint32_t>(marker_vertices.size())};
  submit_and_wait(device, [&](VkCommandBuffer command) {
    record_figure(command, figure, target, pipelines, scene, readback.buffer.get());
  });
  plot.image.width = figure.width;
  plot.image.height = figure.height;
  const auto* bytes = static_cast<const std::uint8_t*>(readback.mapped);
  plot.image.rgba.assign(bytes, bytes + static_cast<std::size_t>(figure.width) * figure.height * 4);
  return plot;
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
