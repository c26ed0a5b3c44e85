#include "kernel.hpp"

#include <algorithm>
#include <chrono>
#include <iterator>
#include <utility>


namespace bspline::vulkan::detail {
namespace {

constexpr std::uint32_t sets_per_pool = 8;

}  // namespace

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

Kernel::Kernel(const Context& context, Precision precision, Shader shader)
    : context_(&context), precision_(precision), program_(&context.pipelines().program(precision, shader)) {}

VkPipeline Kernel::pipeline(const Specialization& constants) { return program_->pipeline(constants, pipeline_seconds_); }

VkDescriptorSet Kernel::allocate_set() {
  if (sets_left_ == 0) {
    VkDescriptorPoolSize size{VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, BSPLINE_BINDING_COUNT * sets_per_pool};
    VkDescriptorPoolCreateInfo pool_info{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
    pool_info.maxSets = sets_per_pool;
    pool_info.poolSizeCount = 1;
    pool_info.pPoolSizes = &size;
    VkDescriptorPool pool = VK_NULL_HANDLE;
    check(vk().vkCreateDescriptorPool(device(), &pool_info, nullptr, &pool), "vkCreateDescriptorPool");
    pools_.emplace_back(device(), pool, vk().vkDestroyDescriptorPool);
    sets_left_ = sets_per_pool;
  }
  VkDescriptorSetAllocateInfo allocate{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO};
  allocate.descriptorPool = pools_.back().get();
  allocate.descriptorSetCount = 1;
  const VkDescriptorSetLayout layout = program_->set_layout();
  allocate.pSetLayouts = &layout;
  VkDescriptorSet set = VK_NULL_HANDLE;
  check(vk().vkAllocateDescriptorSets(device(), &allocate, &set), "vkAllocateDescriptorSets");
  --sets_left_;
  return set;
}

void Kernel::write_set(VkDescriptorSet set, const Bindings& bindings) const {
  VkWriteDescriptorSet writes[BSPLINE_BINDING_COUNT];
  for (std::uint32_t b = 0; b < BSPLINE_BINDING_COUNT; ++b) {
    writes[b] = {VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
    writes[b].dstSet = set;
    writes[b].dstBinding = b;
    writes[b].descriptorCount = 1;
    writes[b].descriptorType = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
    writes[b].pBufferInfo = &bindings[b];
  }
  vk().vkUpdateDescriptorSets(device(), BSPLINE_BINDING_COUNT, writes, 0, nullptr);
}

template <typename Real>
void Kernel::push(VkCommandBuffer command, const Dispatch& dispatch) const {
  PushConstants<Real> push{};
  if (dispatch.single != nullptr) {  // the shader adds target_base to a batch's records only
    push.curve = record_of<Real>(*dispatch.single, dispatch.first);
    push.curve.output_base += static_cast<std::uint32_t>(dispatch.target_base);
    push.curve.tangent_base += static_cast<std::uint32_t>(dispatch.target_base);
  }
  const std::uint64_t first = dispatch.first;
  push.count = static_cast<std::uint32_t>(dispatch.count);
  push.first_lo = static_cast<std::uint32_t>(first);
  push.first_hi = static_cast<std::uint32_t>(first >> 32);
  push.target_base = static_cast<std::uint32_t>(dispatch.target_base);
  push.curves = static_cast<std::uint32_t>(dispatch.curves);
  vk().vkCmdPushConstants(command, program_->pipeline_layout(), VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof push, &push);
}

void Kernel::record_dispatch(VkCommandBuffer command, VkDescriptorSet set, const Dispatch& dispatch) {
  const VolkDeviceTable& table = vk();
  const Specialization& constants = dispatch.constants;
  table.vkCmdBindPipeline(command, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline(constants));
  const VkPipelineLayout layout = program_->pipeline_layout();
  table.vkCmdBindDescriptorSets(command, VK_PIPELINE_BIND_POINT_COMPUTE, layout, 0, 1, &set, 0, nullptr);
  if (precision_ == Precision::f64) {
    push<double>(command, dispatch);
  } else {
    push<float>(command, dispatch);
  }
  const std::size_t per_group = static_cast<std::size_t>(constants.workgroup) * static_cast<std::size_t>(constants.run);
  const auto groups = static_cast<std::uint32_t>((dispatch.count + per_group - 1) / per_group);
  table.vkCmdDispatch(command, groups, 1, 1);
}

}  // namespace bspline::vulkan::detail
