#include "kernel.hpp"

#include <algorithm>
#include <chrono>
#include <iterator>
#include <utility>

#include "evaluate_blocks_f32.h"
#include "evaluate_blocks_f64.h"
#include "evaluate_f32.h"
#include "evaluate_f64.h"
#include "write_only_f32.h"
#include "write_only_f64.h"

namespace bspline::vulkan::detail {
namespace {

// shaders/common.glsl's `Job` block in the shader's precision.
template <typename Real>
struct PushConstants {
  Real range_a, range_b, step, domain_a, domain_b;
  std::uint32_t degree, dimension, intervals, knot_base, coefficient_base, periodic, extrapolation, output_base, stride,
      tangent_base, sample_start, total_lo, total_hi, count, first_lo, first_hi, explicit_positions, curves;
};
static_assert(sizeof(PushConstants<double>) <= 128, "Vulkan guarantees 128 bytes of push constants");

template <typename Real>
PushConstants<Real> convert(const JobConstants& j) {
  return {static_cast<Real>(j.range_a),
          static_cast<Real>(j.range_b),
          static_cast<Real>(j.step),
          static_cast<Real>(j.domain_a),
          static_cast<Real>(j.domain_b),
          j.degree,
          j.dimension,
          j.intervals,
          j.knot_base,
          j.coefficient_base,
          j.periodic,
          j.extrapolation,
          j.output_base,
          j.stride,
          j.tangent_base,
          j.sample_start,
          j.total_lo,
          j.total_hi,
          j.count,
          j.first_lo,
          j.first_hi,
          j.explicit_positions,
          j.curves};
}

constexpr std::uint32_t binding_count = 6;
constexpr std::uint32_t sets_per_pool = 8;

}  // namespace

std::array<std::uint32_t, curve_ints> ints_row(const JobConstants& j) {
  return {j.degree,      j.dimension, j.intervals,    j.knot_base,    j.coefficient_base, j.periodic, j.extrapolation,
          j.output_base, j.stride,    j.tangent_base, j.sample_start, j.total_lo,         j.total_hi};
}

std::array<double, curve_reals> reals_row(const JobConstants& j) {
  return {j.range_a, j.range_b, j.step, j.domain_a, j.domain_b};
}

void copy_as(Precision precision, std::span<const double> from, void* to) {
  if (precision == Precision::f64) {
    std::copy(from.begin(), from.end(), static_cast<double*>(to));
  } else {
    float* out = static_cast<float*>(to);
    for (std::size_t i = 0; i < from.size(); ++i) out[i] = static_cast<float>(from[i]);
  }
}

Buffer upload(const Context& context, Precision precision, std::span<const double> data) {
  const std::size_t real_size = precision == Precision::f64 ? 8 : 4;
  Buffer buffer(context, std::max<VkDeviceSize>(data.size() * real_size, 16), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, true);
  copy_as(precision, data, buffer.mapped());
  return buffer;
}

void record_barrier(const VolkDeviceTable& vk, VkCommandBuffer command, const std::optional<Barrier>& barrier,
                    bool before) {
  if (!barrier) return;
  VkMemoryBarrier memory{VK_STRUCTURE_TYPE_MEMORY_BARRIER};
  const VkPipelineStageFlags compute = VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT;
  if (before) {
    memory.srcAccessMask = barrier->access;
    memory.dstAccessMask = VK_ACCESS_SHADER_WRITE_BIT;
    vk.vkCmdPipelineBarrier(command, barrier->stage, compute, 0, 1, &memory, 0, nullptr, 0, nullptr);
  } else {
    memory.srcAccessMask = VK_ACCESS_SHADER_WRITE_BIT;
    memory.dstAccessMask = barrier->access;
    vk.vkCmdPipelineBarrier(command, compute, barrier->stage, 0, 1, &memory, 0, nullptr, 0, nullptr);
  }
}

void run_once(const Context& context, VkCommandBuffer command, VkFence fence,
              const std::function<void(VkCommandBuffer, const RecordBarriers&)>& body) {
  const VolkDeviceTable& vk = context.table();
  const VkDevice device = context.device();
  check(vk.vkResetCommandBuffer(command, 0), "vkResetCommandBuffer");
  VkCommandBufferBeginInfo begin{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
  begin.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
  check(vk.vkBeginCommandBuffer(command, &begin), "vkBeginCommandBuffer");
  const Barrier anything{
      VK_PIPELINE_STAGE_ALL_COMMANDS_BIT | VK_PIPELINE_STAGE_HOST_BIT,
      VK_ACCESS_MEMORY_READ_BIT | VK_ACCESS_MEMORY_WRITE_BIT | VK_ACCESS_HOST_READ_BIT | VK_ACCESS_HOST_WRITE_BIT};
  try {
    body(command, {anything, anything});
  } catch (...) {
    vk.vkEndCommandBuffer(command);
    throw;
  }
  check(vk.vkEndCommandBuffer(command), "vkEndCommandBuffer");
  check(vk.vkResetFences(device, 1, &fence), "vkResetFences");
  VkSubmitInfo submit{VK_STRUCTURE_TYPE_SUBMIT_INFO};
  submit.commandBufferCount = 1;
  submit.pCommandBuffers = &command;
  check(vk.vkQueueSubmit(context.queue(), 1, &submit, fence), "vkQueueSubmit");
  check(vk.vkWaitForFences(device, 1, &fence, VK_TRUE, UINT64_MAX), "vkWaitForFences");
}

Kernel::Kernel(const Context& context, Precision precision, vulkan::Kernel shader)
    : context_(&context), precision_(precision) {
  const VolkDeviceTable& vk = context.table();
  const VkDevice device = context.device();
  try {
    const bool f64 = precision == Precision::f64;
    const bool write_only = shader == vulkan::Kernel::write_only;
    const std::uint32_t* code =
        write_only ? (f64 ? write_only_f64 : write_only_f32) : (f64 ? evaluate_f64 : evaluate_f32);
    const std::size_t code_size = write_only ? (f64 ? sizeof write_only_f64 : sizeof write_only_f32)
                                             : (f64 ? sizeof evaluate_f64 : sizeof evaluate_f32);
    VkShaderModuleCreateInfo module_info{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO};
    module_info.codeSize = code_size;
    module_info.pCode = code;
    check(vk.vkCreateShaderModule(device, &module_info, nullptr, &module_), "vkCreateShaderModule");
    if (!write_only) {  // evaluate.comp with BSPLINE_VEC4_BLOCKS
      module_info.codeSize = f64 ? sizeof evaluate_blocks_f64 : sizeof evaluate_blocks_f32;
      module_info.pCode = f64 ? evaluate_blocks_f64 : evaluate_blocks_f32;
      check(vk.vkCreateShaderModule(device, &module_info, nullptr, &blocks_module_), "vkCreateShaderModule");
    }

    VkDescriptorSetLayoutBinding bindings[binding_count];
    for (std::uint32_t b = 0; b < binding_count; ++b) {
      bindings[b] = {b, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1, VK_SHADER_STAGE_COMPUTE_BIT, nullptr};
    }
    VkDescriptorSetLayoutCreateInfo set_info{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
    set_info.bindingCount = binding_count;
    set_info.pBindings = bindings;
    check(vk.vkCreateDescriptorSetLayout(device, &set_info, nullptr, &set_layout_), "vkCreateDescriptorSetLayout");
    VkPushConstantRange range{
        VK_SHADER_STAGE_COMPUTE_BIT, 0,
        static_cast<std::uint32_t>(f64 ? sizeof(PushConstants<double>) : sizeof(PushConstants<float>))};
    VkPipelineLayoutCreateInfo layout_info{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
    layout_info.setLayoutCount = 1;
    layout_info.pSetLayouts = &set_layout_;
    layout_info.pushConstantRangeCount = 1;
    layout_info.pPushConstantRanges = &range;
    check(vk.vkCreatePipelineLayout(device, &layout_info, nullptr, &pipeline_layout_), "vkCreatePipelineLayout");
  } catch (...) {
    release();
    throw;
  }
}

Kernel::Kernel(Kernel&& other) noexcept
    : context_(std::exchange(other.context_, nullptr)),
      precision_(other.precision_),
      module_(std::exchange(other.module_, VK_NULL_HANDLE)),
      blocks_module_(std::exchange(other.blocks_module_, VK_NULL_HANDLE)),
      set_layout_(std::exchange(other.set_layout_, VK_NULL_HANDLE)),
      pipeline_layout_(std::exchange(other.pipeline_layout_, VK_NULL_HANDLE)),
      pools_(std::exchange(other.pools_, {})),
      sets_left_(other.sets_left_),
      pipelines_(std::exchange(other.pipelines_, {})),
      pipeline_seconds_(other.pipeline_seconds_) {}

Kernel::~Kernel() { release(); }

void Kernel::release() noexcept {
  if (context_ == nullptr || context_->device() == VK_NULL_HANDLE) return;
  const VolkDeviceTable& vk = context_->table();
  const VkDevice device = context_->device();
  for (const auto& [constants, pipeline] : pipelines_) vk.vkDestroyPipeline(device, pipeline, nullptr);
  pipelines_.clear();
  for (VkDescriptorPool pool : pools_) vk.vkDestroyDescriptorPool(device, pool, nullptr);  // frees its sets
  pools_.clear();
  if (pipeline_layout_ != VK_NULL_HANDLE) vk.vkDestroyPipelineLayout(device, pipeline_layout_, nullptr);
  if (set_layout_ != VK_NULL_HANDLE) vk.vkDestroyDescriptorSetLayout(device, set_layout_, nullptr);
  if (module_ != VK_NULL_HANDLE) vk.vkDestroyShaderModule(device, module_, nullptr);
  if (blocks_module_ != VK_NULL_HANDLE) vk.vkDestroyShaderModule(device, blocks_module_, nullptr);
  pipeline_layout_ = VK_NULL_HANDLE;
  set_layout_ = VK_NULL_HANDLE;
  module_ = VK_NULL_HANDLE;
  blocks_module_ = VK_NULL_HANDLE;
}

VkPipeline Kernel::pipeline(const Specialization& constants) {
  const auto found = pipelines_.find(constants);
  if (found != pipelines_.end()) return found->second;
  const auto start = std::chrono::steady_clock::now();
  const std::int32_t values[] = {
      constants.degree,   constants.dimension,  constants.derivative,         constants.workgroup,
      constants.run,      constants.max_degree, constants.max_dimension,      constants.batch,
      constants.tangents, constants.lanes,      constants.explicit_positions, constants.extrapolation,
      constants.walk,     constants.wide_index, constants.any_periodic};
  constexpr std::uint32_t count = std::size(values);
  VkSpecializationMapEntry entries[count];
  for (std::uint32_t i = 0; i < count; ++i) entries[i] = {i, i * 4, 4};
  VkSpecializationInfo specialization{count, entries, sizeof values, values};
  VkComputePipelineCreateInfo info{VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO};
  info.stage = {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO};
  info.stage.stage = VK_SHADER_STAGE_COMPUTE_BIT;
  info.stage.module = constants.vec4_blocks != 0 && blocks_module_ != VK_NULL_HANDLE ? blocks_module_ : module_;
  info.stage.pName = "main";
  info.stage.pSpecializationInfo = &specialization;
  info.layout = pipeline_layout_;
  VkPipeline pipeline = VK_NULL_HANDLE;
  check(vk().vkCreateComputePipelines(device(), VK_NULL_HANDLE, 1, &info, nullptr, &pipeline),
        "vkCreateComputePipelines");
  pipelines_[constants] = pipeline;
  pipeline_seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return pipeline;
}

VkDescriptorSet Kernel::allocate_set() {
  if (sets_left_ == 0) {
    VkDescriptorPoolSize size{VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, binding_count * sets_per_pool};
    VkDescriptorPoolCreateInfo pool_info{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
    pool_info.maxSets = sets_per_pool;
    pool_info.poolSizeCount = 1;
    pool_info.pPoolSizes = &size;
    VkDescriptorPool pool = VK_NULL_HANDLE;
    check(vk().vkCreateDescriptorPool(device(), &pool_info, nullptr, &pool), "vkCreateDescriptorPool");
    pools_.push_back(pool);
    sets_left_ = sets_per_pool;
  }
  VkDescriptorSetAllocateInfo allocate{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO};
  allocate.descriptorPool = pools_.back();
  allocate.descriptorSetCount = 1;
  allocate.pSetLayouts = &set_layout_;
  VkDescriptorSet set = VK_NULL_HANDLE;
  check(vk().vkAllocateDescriptorSets(device(), &allocate, &set), "vkAllocateDescriptorSets");
  --sets_left_;
  return set;
}

void Kernel::write_set(VkDescriptorSet set, const Bindings& bindings) const {
  VkWriteDescriptorSet writes[binding_count];
  for (std::uint32_t b = 0; b < binding_count; ++b) {
    writes[b] = {VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
    writes[b].dstSet = set;
    writes[b].dstBinding = b;
    writes[b].descriptorCount = 1;
    writes[b].descriptorType = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
    writes[b].pBufferInfo = &bindings[b];
  }
  vk().vkUpdateDescriptorSets(device(), binding_count, writes, 0, nullptr);
}

void Kernel::record_dispatch(VkCommandBuffer command, const Specialization& constants, VkDescriptorSet set,
                             const JobConstants& job) {
  const VolkDeviceTable& table = vk();
  table.vkCmdBindPipeline(command, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline(constants));
  table.vkCmdBindDescriptorSets(command, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline_layout_, 0, 1, &set, 0, nullptr);
  if (precision_ == Precision::f64) {
    const auto push = convert<double>(job);
    table.vkCmdPushConstants(command, pipeline_layout_, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof push, &push);
  } else {
    const auto push = convert<float>(job);
    table.vkCmdPushConstants(command, pipeline_layout_, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof push, &push);
  }
  const std::size_t per_group = static_cast<std::size_t>(constants.workgroup) * static_cast<std::size_t>(constants.run);
  const auto groups = static_cast<std::uint32_t>((job.count + per_group - 1) / per_group);
  table.vkCmdDispatch(command, groups, 1, 1);
}

}  // namespace bspline::vulkan::detail
