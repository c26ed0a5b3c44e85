#include "bspline/vulkan/evaluator.hpp"

#include <algorithm>
#include <chrono>
#include <cstring>
#include <string>
#include <utility>

#include "bspline/error.hpp"
#include "evaluate_f32.h"
#include "evaluate_f64.h"
#include "write_only_f32.h"
#include "write_only_f64.h"

namespace bspline::vulkan {
namespace {

using Clock = std::chrono::steady_clock;

// Mirrors the push-constant block of shaders/common.glsl.
template <typename Real>
struct PushConstants {
  Real range_a, range_b, step, domain_a, domain_b;
  std::uint32_t count, first_lo, first_hi, total_lo, total_hi, explicit_positions, extrapolation, intervals, periodic;
};

constexpr VkBufferUsageFlags storage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT;

template <typename Real>
void copy_as(std::span<const double> from, void* to) {
  Real* out = static_cast<Real*>(to);
  for (std::size_t i = 0; i < from.size(); ++i) out[i] = static_cast<Real>(from[i]);
}

}  // namespace

struct Evaluator::Job {
  double range_a = 0, range_b = 0, step = 0;
  std::size_t total = 0;
  bool explicit_positions = false;
  int order = 0;
  std::uint32_t extrapolation = 0;
};

struct Evaluator::Slot {
  Buffer values;  // written by the shader; host-visible, or device-local with `staging`
  Buffer staging;
  Buffer positions;  // explicit sample positions, host-visible (created on first use)
  VkDescriptorSet set = VK_NULL_HANDLE;
  VkCommandBuffer command = VK_NULL_HANDLE;
  VkFence fence = VK_NULL_HANDLE;
  bool busy = false;
  std::size_t first = 0, count = 0;
};

Evaluator::Evaluator(const Context& context, const Spline& spline, Precision precision, EvaluatorOptions options)
    : context_(&context),
      precision_(precision),
      options_(options),
      degree_(spline.degree()),
      dimension_(spline.dimension()),
      intervals_(spline.intervals()),
      domain_a_(spline.domain_begin()),
      domain_b_(spline.domain_end()),
      periodic_(spline.periodic()),
      default_mode_(spline.default_extrapolation()),
      real_size_(precision == Precision::f64 ? sizeof(double) : sizeof(float)) {
  const DeviceInfo& info = context.info();
  if (precision == Precision::f64 && !info.float64) {
    throw VulkanError(Failure::unsupported,
                      "Vulkan device '" + info.name + "' has no shaderFloat64: use --precision f32");
  }
  const VolkDeviceTable& vk = context.table();
  const VkDevice device = context.device();
  try {
    // Knots and coefficients, converted to the shader's precision.
    auto upload = [&](std::span<const double> data) {
      Buffer buffer(context, std::max<VkDeviceSize>(data.size() * real_size_, 16), storage, true);
      if (precision == Precision::f64) {
        copy_as<double>(data, buffer.mapped());
      } else {
        copy_as<float>(data, buffer.mapped());
      }
      return buffer;
    };
    knots_ = upload(spline.knots());
    coefficients_ = upload(spline.coefficients());

    const bool f64 = precision == Precision::f64;
    const bool write_only = options.kernel == Kernel::write_only;
    const std::uint32_t* code =
        write_only ? (f64 ? write_only_f64 : write_only_f32) : (f64 ? evaluate_f64 : evaluate_f32);
    const std::size_t code_size = write_only ? (f64 ? sizeof write_only_f64 : sizeof write_only_f32)
                                             : (f64 ? sizeof evaluate_f64 : sizeof evaluate_f32);
    VkShaderModuleCreateInfo module_info{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO};
    module_info.codeSize = code_size;
    module_info.pCode = code;
    check(vk.vkCreateShaderModule(device, &module_info, nullptr, &module_), "vkCreateShaderModule");

    VkDescriptorSetLayoutBinding bindings[4];
    for (std::uint32_t b = 0; b < 4; ++b) {
      bindings[b] = {b, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1, VK_SHADER_STAGE_COMPUTE_BIT, nullptr};
    }
    VkDescriptorSetLayoutCreateInfo set_info{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
    set_info.bindingCount = 4;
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

    constexpr std::uint32_t slot_count = 2;  // one computing while the other is copied out
    VkDescriptorPoolSize pool_size{VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 4 * slot_count};
    VkDescriptorPoolCreateInfo pool_info{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
    pool_info.maxSets = slot_count;
    pool_info.poolSizeCount = 1;
    pool_info.pPoolSizes = &pool_size;
    check(vk.vkCreateDescriptorPool(device, &pool_info, nullptr, &descriptor_pool_), "vkCreateDescriptorPool");
    VkCommandPoolCreateInfo command_pool_info{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
    command_pool_info.flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT;
    command_pool_info.queueFamilyIndex = context.queue_family();
    check(vk.vkCreateCommandPool(device, &command_pool_info, nullptr, &command_pool_), "vkCreateCommandPool");

    // Chunks: within maxStorageBufferRange, maxComputeWorkGroupCount.x groups and chunk_bytes.
    const std::size_t per_sample = dimension_ * real_size_;
    options_.workgroup_size = std::clamp<std::uint32_t>(options_.workgroup_size, 1, info.max_workgroup_size_x);
    options_.samples_per_invocation = std::max<std::uint32_t>(options_.samples_per_invocation, 1);
    chunk_samples_ = std::min({static_cast<std::size_t>(info.max_storage_buffer_range / per_sample),
                               static_cast<std::size_t>(info.max_workgroup_count_x) * options_.workgroup_size *
                                   options_.samples_per_invocation,
                               std::max<std::size_t>(options_.chunk_bytes / per_sample, 1)});
    if (options_.chunk_samples > 0) chunk_samples_ = std::min(chunk_samples_, options_.chunk_samples);
    chunk_samples_ = std::max<std::size_t>(chunk_samples_, 1);

    // Output straight into host-visible memory where the device has it device-local (lavapipe,
    // integrated GPUs); otherwise device-local output and a host-visible staging copy.
    bool direct = false;
    for (std::uint32_t i = 0; i < context.memory().memoryTypeCount; ++i) {
      const VkMemoryPropertyFlags flags = context.memory().memoryTypes[i].propertyFlags;
      const VkMemoryPropertyFlags want = VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT | VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT |
                                         VK_MEMORY_PROPERTY_HOST_COHERENT_BIT;
      direct = direct || (flags & want) == want;
    }
    direct = direct && !options.force_staging;
    for (std::uint32_t s = 0; s < slot_count; ++s) {
      auto slot = std::make_unique<Slot>();
      const VkDeviceSize bytes = chunk_samples_ * per_sample;
      slot->values = Buffer(context, bytes, storage | VK_BUFFER_USAGE_TRANSFER_SRC_BIT, direct);
      if (!direct) slot->staging = Buffer(context, bytes, VK_BUFFER_USAGE_TRANSFER_DST_BIT, true);
      VkDescriptorSetAllocateInfo set_allocate{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO};
      set_allocate.descriptorPool = descriptor_pool_;
      set_allocate.descriptorSetCount = 1;
      set_allocate.pSetLayouts = &set_layout_;
      check(vk.vkAllocateDescriptorSets(device, &set_allocate, &slot->set), "vkAllocateDescriptorSets");
      VkCommandBufferAllocateInfo command_allocate{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
      command_allocate.commandPool = command_pool_;
      command_allocate.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
      command_allocate.commandBufferCount = 1;
      check(vk.vkAllocateCommandBuffers(device, &command_allocate, &slot->command), "vkAllocateCommandBuffers");
      VkFenceCreateInfo fence_info{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
      check(vk.vkCreateFence(device, &fence_info, nullptr, &slot->fence), "vkCreateFence");
      slots_.push_back(std::move(slot));
    }
  } catch (...) {
    release();
    throw;
  }
}

Evaluator::Evaluator(Evaluator&& other) noexcept
    : context_(std::exchange(other.context_, nullptr)),
      precision_(other.precision_),
      options_(other.options_),
      degree_(other.degree_),
      dimension_(other.dimension_),
      intervals_(other.intervals_),
      domain_a_(other.domain_a_),
      domain_b_(other.domain_b_),
      periodic_(other.periodic_),
      default_mode_(other.default_mode_),
      real_size_(other.real_size_),
      chunk_samples_(other.chunk_samples_),
      knots_(std::move(other.knots_)),
      coefficients_(std::move(other.coefficients_)),
      module_(std::exchange(other.module_, VK_NULL_HANDLE)),
      set_layout_(std::exchange(other.set_layout_, VK_NULL_HANDLE)),
      pipeline_layout_(std::exchange(other.pipeline_layout_, VK_NULL_HANDLE)),
      descriptor_pool_(std::exchange(other.descriptor_pool_, VK_NULL_HANDLE)),
      command_pool_(std::exchange(other.command_pool_, VK_NULL_HANDLE)),
      pipelines_(std::exchange(other.pipelines_, {})),
      slots_(std::exchange(other.slots_, {})),
      stats_(other.stats_) {}

Evaluator::~Evaluator() { release(); }

void Evaluator::release() noexcept {
  if (context_ == nullptr || context_->device() == VK_NULL_HANDLE) return;
  const VolkDeviceTable& vk = context_->table();
  const VkDevice device = context_->device();
  for (const auto& slot : slots_) {
    if (slot->busy) vk.vkWaitForFences(device, 1, &slot->fence, VK_TRUE, UINT64_MAX);
    vk.vkDestroyFence(device, slot->fence, nullptr);
  }
  slots_.clear();
  for (const auto& [order, pipeline] : pipelines_) vk.vkDestroyPipeline(device, pipeline, nullptr);
  pipelines_.clear();
  if (command_pool_ != VK_NULL_HANDLE) vk.vkDestroyCommandPool(device, command_pool_, nullptr);
  if (descriptor_pool_ != VK_NULL_HANDLE) vk.vkDestroyDescriptorPool(device, descriptor_pool_, nullptr);
  if (pipeline_layout_ != VK_NULL_HANDLE) vk.vkDestroyPipelineLayout(device, pipeline_layout_, nullptr);
  if (set_layout_ != VK_NULL_HANDLE) vk.vkDestroyDescriptorSetLayout(device, set_layout_, nullptr);
  if (module_ != VK_NULL_HANDLE) vk.vkDestroyShaderModule(device, module_, nullptr);
  command_pool_ = VK_NULL_HANDLE;
  descriptor_pool_ = VK_NULL_HANDLE;
  pipeline_layout_ = VK_NULL_HANDLE;
  set_layout_ = VK_NULL_HANDLE;
  module_ = VK_NULL_HANDLE;
}

VkPipeline Evaluator::pipeline(int order) {
  const auto found = pipelines_.find(order);
  if (found != pipelines_.end()) return found->second;
  const auto start = Clock::now();
  // Specialization constants 0..4: degree, dimension, derivative order, workgroup size, samples
  // per invocation.
  const std::int32_t constants[5] = {degree_, static_cast<std::int32_t>(dimension_), order,
                                     static_cast<std::int32_t>(options_.workgroup_size),
                                     static_cast<std::int32_t>(options_.samples_per_invocation)};
  VkSpecializationMapEntry entries[5];
  for (std::uint32_t i = 0; i < 5; ++i) entries[i] = {i, i * 4, 4};
  VkSpecializationInfo specialization{5, entries, sizeof constants, constants};
  VkComputePipelineCreateInfo info{VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO};
  info.stage = {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO};
  info.stage.stage = VK_SHADER_STAGE_COMPUTE_BIT;
  info.stage.module = module_;
  info.stage.pName = "main";
  info.stage.pSpecializationInfo = &specialization;
  info.layout = pipeline_layout_;
  VkPipeline pipeline = VK_NULL_HANDLE;
  check(context_->table().vkCreateComputePipelines(context_->device(), VK_NULL_HANDLE, 1, &info, nullptr, &pipeline),
        "vkCreateComputePipelines");
  pipelines_[order] = pipeline;
  stats_.pipeline_seconds += std::chrono::duration<double>(Clock::now() - start).count();
  return pipeline;
}

Evaluator::Job Evaluator::make_job(double a, double b, std::size_t total, bool explicit_positions, int order,
                                   std::optional<Extrapolation> mode) const {
  if (order < 0) throw Error(ErrorKind::parameter, "derivative order " + std::to_string(order) + " is negative");
  const Extrapolation how = mode.value_or(default_mode_);
  if (how == Extrapolation::periodic && !periodic_) {
    throw Error(ErrorKind::parameter, "periodic extrapolation needs a periodic spline (--bc periodic)");
  }
  Job job;
  job.range_a = a;
  job.range_b = b;
  job.step = total > 1 ? (b - a) / static_cast<double>(total - 1) : 0.0;
  job.total = total;
  job.explicit_positions = explicit_positions;
  job.order = order;
  job.extrapolation = how == Extrapolation::error ? 0u : static_cast<std::uint32_t>(how);  // checked on the host
  return job;
}

void Evaluator::evaluate_uniform(std::size_t count, double a, double b, int order, std::optional<Extrapolation> mode,
                                 const SampleSink& sink) {
  const Job job = make_job(a, b, count, false, order, mode);
  const double ends[2] = {a, b};
  if (mode.value_or(default_mode_) == Extrapolation::error && count > 0) require_inside(ends, domain_a_, domain_b_);
  run(job, {}, sink);
}

void Evaluator::evaluate_at(std::span<const double> t, int order, std::optional<Extrapolation> mode,
                            const SampleSink& sink) {
  const Job job = make_job(0, 0, t.size(), true, order, mode);
  if (mode.value_or(default_mode_) == Extrapolation::error) require_inside(t, domain_a_, domain_b_);
  run(job, t, sink);
}

std::vector<double> Evaluator::evaluate_at(std::span<const double> t, int order, std::optional<Extrapolation> mode) {
  std::vector<double> out(t.size() * dimension_);
  evaluate_at(t, order, mode, [&](std::size_t first, std::span<const double> values) {
    std::copy(values.begin(), values.end(), out.begin() + static_cast<std::ptrdiff_t>(first * dimension_));
  });
  return out;
}

void Evaluator::evaluate_uniform_into(VkBuffer buffer, VkDeviceSize offset, std::size_t count, double a, double b,
                                      int order, std::optional<Extrapolation> mode) {
  if (count > chunk_samples_) {
    throw Error(ErrorKind::parameter, std::to_string(count) + " samples exceed one dispatch's " +
                                          std::to_string(chunk_samples_) + " (use evaluate_uniform to stream)");
  }
  const Job job = make_job(a, b, count, false, order, mode);
  const double ends[2] = {a, b};
  if (mode.value_or(default_mode_) == Extrapolation::error && count > 0) require_inside(ends, domain_a_, domain_b_);
  if (count == 0) return;
  Slot& slot = *slots_.front();
  const VkDescriptorBufferInfo destination{buffer, offset, count * dimension_ * real_size_};
  record_and_submit(slot, job, 0, count, {}, &destination);
  slot.busy = false;
  check(context_->table().vkWaitForFences(context_->device(), 1, &slot.fence, VK_TRUE, UINT64_MAX), "vkWaitForFences");
}

void Evaluator::run(const Job& job, std::span<const double> positions, const SampleSink& sink) {
  const auto start = Clock::now();
  stats_.chunks = 0;
  if (job.total == 0) return;
  pipeline(job.order);  // created (and timed) on first use: part of the first chunk's latency
  const VolkDeviceTable& vk = context_->table();
  std::size_t next_slot = 0;
  bool first_delivered = false;
  auto deliver_timed = [&](Slot& slot) {
    deliver(slot, sink);
    if (!first_delivered) {
      stats_.first_chunk_seconds = std::chrono::duration<double>(Clock::now() - start).count();
      first_delivered = true;
    }
  };
  try {
    for (std::size_t first = 0; first < job.total; first += chunk_samples_) {
      Slot& slot = *slots_[next_slot];
      next_slot = (next_slot + 1) % slots_.size();
      if (slot.busy) deliver_timed(slot);  // the other slot's chunk computes meanwhile
      const std::size_t count = std::min(chunk_samples_, job.total - first);
      record_and_submit(slot, job, first, count, positions, nullptr);
      ++stats_.chunks;
    }
    for (std::size_t k = 0; k < slots_.size(); ++k) {  // drain, oldest first
      Slot& slot = *slots_[(next_slot + k) % slots_.size()];
      if (slot.busy) deliver_timed(slot);
    }
  } catch (...) {
    for (const auto& slot : slots_) {  // leave nothing in flight
      if (slot->busy) vk.vkWaitForFences(context_->device(), 1, &slot->fence, VK_TRUE, UINT64_MAX);
      slot->busy = false;
    }
    throw;
  }
}

void Evaluator::record_and_submit(Slot& slot, const Job& job, std::size_t first, std::size_t count,
                                  std::span<const double> positions, const VkDescriptorBufferInfo* destination) {
  const VolkDeviceTable& vk = context_->table();
  const VkDevice device = context_->device();
  if (job.explicit_positions) {
    if (slot.positions.size() < chunk_samples_ * real_size_) {
      slot.positions = Buffer(*context_, chunk_samples_ * real_size_, storage, true);
    }
    const std::span<const double> chunk = positions.subspan(first, count);
    if (precision_ == Precision::f64) {
      copy_as<double>(chunk, slot.positions.mapped());
    } else {
      copy_as<float>(chunk, slot.positions.mapped());
    }
  }
  const VkDescriptorBufferInfo buffers[4] = {
      {knots_.handle(), 0, VK_WHOLE_SIZE},
      {coefficients_.handle(), 0, VK_WHOLE_SIZE},
      {job.explicit_positions ? slot.positions.handle() : knots_.handle(), 0, VK_WHOLE_SIZE},
      destination != nullptr ? *destination : VkDescriptorBufferInfo{slot.values.handle(), 0, VK_WHOLE_SIZE}};
  VkWriteDescriptorSet writes[4];
  for (std::uint32_t b = 0; b < 4; ++b) {
    writes[b] = {VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
    writes[b].dstSet = slot.set;
    writes[b].dstBinding = b;
    writes[b].descriptorCount = 1;
    writes[b].descriptorType = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
    writes[b].pBufferInfo = &buffers[b];
  }
  vk.vkUpdateDescriptorSets(device, 4, writes, 0, nullptr);

  VkCommandBuffer command = slot.command;
  check(vk.vkResetCommandBuffer(command, 0), "vkResetCommandBuffer");
  VkCommandBufferBeginInfo begin{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
  begin.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
  check(vk.vkBeginCommandBuffer(command, &begin), "vkBeginCommandBuffer");
  // Order this chunk's writes after the earlier chunks' uses of the same buffers.
  VkMemoryBarrier before{VK_STRUCTURE_TYPE_MEMORY_BARRIER};
  before.srcAccessMask = VK_ACCESS_SHADER_WRITE_BIT | VK_ACCESS_TRANSFER_READ_BIT | VK_ACCESS_TRANSFER_WRITE_BIT;
  before.dstAccessMask = VK_ACCESS_SHADER_WRITE_BIT | VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_TRANSFER_WRITE_BIT;
  vk.vkCmdPipelineBarrier(command, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_TRANSFER_BIT,
                          VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_TRANSFER_BIT, 0, 1, &before, 0,
                          nullptr, 0, nullptr);
  vk.vkCmdBindPipeline(command, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline(job.order));
  vk.vkCmdBindDescriptorSets(command, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline_layout_, 0, 1, &slot.set, 0, nullptr);
  auto push = [&](auto real) {
    using Real = decltype(real);
    const std::uint64_t first64 = first;
    const std::uint64_t total64 = job.total;
    const PushConstants<Real> constants{static_cast<Real>(job.range_a),
                                        static_cast<Real>(job.range_b),
                                        static_cast<Real>(job.step),
                                        static_cast<Real>(domain_a_),
                                        static_cast<Real>(domain_b_),
                                        static_cast<std::uint32_t>(count),
                                        static_cast<std::uint32_t>(first64),
                                        static_cast<std::uint32_t>(first64 >> 32),
                                        static_cast<std::uint32_t>(total64),
                                        static_cast<std::uint32_t>(total64 >> 32),
                                        job.explicit_positions ? 1u : 0u,
                                        job.extrapolation,
                                        static_cast<std::uint32_t>(intervals_),
                                        periodic_ ? 1u : 0u};
    vk.vkCmdPushConstants(command, pipeline_layout_, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof constants, &constants);
  };
  if (precision_ == Precision::f64) {
    push(double{});
  } else {
    push(float{});
  }
  const std::size_t per_group = static_cast<std::size_t>(options_.workgroup_size) * options_.samples_per_invocation;
  const auto groups = static_cast<std::uint32_t>((count + per_group - 1) / per_group);
  vk.vkCmdDispatch(command, groups, 1, 1);
  VkMemoryBarrier after{VK_STRUCTURE_TYPE_MEMORY_BARRIER};
  after.srcAccessMask = VK_ACCESS_SHADER_WRITE_BIT;
  if (destination != nullptr) {  // the caller's buffer: available to any later use on the device or host
    after.dstAccessMask = VK_ACCESS_MEMORY_READ_BIT | VK_ACCESS_MEMORY_WRITE_BIT | VK_ACCESS_HOST_READ_BIT;
    vk.vkCmdPipelineBarrier(command, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT,
                            VK_PIPELINE_STAGE_ALL_COMMANDS_BIT | VK_PIPELINE_STAGE_HOST_BIT, 0, 1, &after, 0, nullptr,
                            0, nullptr);
  } else if (slot.staging.handle() != VK_NULL_HANDLE) {
    after.dstAccessMask = VK_ACCESS_TRANSFER_READ_BIT;
    vk.vkCmdPipelineBarrier(command, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT, 0, 1, &after,
                            0, nullptr, 0, nullptr);
    const VkBufferCopy region{0, 0, count * dimension_ * real_size_};
    vk.vkCmdCopyBuffer(command, slot.values.handle(), slot.staging.handle(), 1, &region);
    after.srcAccessMask = VK_ACCESS_TRANSFER_WRITE_BIT;
    after.dstAccessMask = VK_ACCESS_HOST_READ_BIT;
    vk.vkCmdPipelineBarrier(command, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_HOST_BIT, 0, 1, &after, 0,
                            nullptr, 0, nullptr);
  } else {
    after.dstAccessMask = VK_ACCESS_HOST_READ_BIT;
    vk.vkCmdPipelineBarrier(command, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_PIPELINE_STAGE_HOST_BIT, 0, 1, &after, 0,
                            nullptr, 0, nullptr);
  }
  check(vk.vkEndCommandBuffer(command), "vkEndCommandBuffer");
  check(vk.vkResetFences(device, 1, &slot.fence), "vkResetFences");
  VkSubmitInfo submit{VK_STRUCTURE_TYPE_SUBMIT_INFO};
  submit.commandBufferCount = 1;
  submit.pCommandBuffers = &command;
  check(vk.vkQueueSubmit(context_->queue(), 1, &submit, slot.fence), "vkQueueSubmit");
  slot.busy = true;
  slot.first = first;
  slot.count = count;
}

void Evaluator::deliver(Slot& slot, const SampleSink& sink) {
  const VolkDeviceTable& vk = context_->table();
  check(vk.vkWaitForFences(context_->device(), 1, &slot.fence, VK_TRUE, UINT64_MAX), "vkWaitForFences");
  slot.busy = false;
  const void* data = slot.staging.handle() != VK_NULL_HANDLE ? slot.staging.mapped() : slot.values.mapped();
  const std::size_t n = slot.count * dimension_;
  if (precision_ == Precision::f64) {
    sink(slot.first, std::span<const double>(static_cast<const double*>(data), n));
  } else {
    converted_.resize(n);
    const float* values = static_cast<const float*>(data);
    for (std::size_t i = 0; i < n; ++i) converted_[i] = values[i];
    sink(slot.first, converted_);
  }
}

}  // namespace bspline::vulkan
