#include "bspline/vulkan/evaluator.hpp"

#include <algorithm>
#include <chrono>
#include <string>
#include <utility>

#include "bspline/error.hpp"
#include "kernel.hpp"

namespace bspline::vulkan {
namespace {

using Clock = std::chrono::steady_clock;
constexpr VkBufferUsageFlags storage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT;

}  // namespace

std::size_t stride_elements(Layout layout, std::size_t dimension) {
  if (layout == Layout::packed || dimension > 4) return dimension;
  return dimension == 3 ? 4 : dimension;
}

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
    knots_ = detail::upload(context, precision, spline.knots());
    coefficients_ = detail::upload(context, precision, spline.coefficients());
    kernel_ = std::make_unique<detail::Kernel>(context, precision, options.kernel);
    VkCommandPoolCreateInfo command_pool_info{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
    command_pool_info.flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT;
    command_pool_info.queueFamilyIndex = context.queue_family();
    check(vk.vkCreateCommandPool(device, &command_pool_info, nullptr, &command_pool_), "vkCreateCommandPool");

    // Chunks: within maxStorageBufferRange, maxComputeWorkGroupCount.x groups and chunk_bytes.
    const std::size_t per_sample = dimension_ * real_size_;
    options_.workgroup_size = std::clamp<std::uint32_t>(options_.workgroup_size, 1, info.max_workgroup_size_x);
    options_.samples_per_invocation = detail::samples_per_invocation(options_.samples_per_invocation, info.type, false);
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
    constexpr std::uint32_t slot_count = 2;  // one computing while the other is copied out
    for (std::uint32_t s = 0; s < slot_count; ++s) {
      auto slot = std::make_unique<Slot>();
      slot->set = kernel_->allocate_set();
      VkCommandBufferAllocateInfo command_allocate{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
      command_allocate.commandPool = command_pool_;
      command_allocate.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
      command_allocate.commandBufferCount = 1;
      check(vk.vkAllocateCommandBuffers(device, &command_allocate, &slot->command), "vkAllocateCommandBuffers");
      VkFenceCreateInfo fence_info{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
      check(vk.vkCreateFence(device, &fence_info, nullptr, &slot->fence), "vkCreateFence");
      slots_.push_back(std::move(slot));
    }
    // The chunk buffers. Out of memory: halve the chunk and try again, down to a floor; only
    // then is it reported (with the smallest size tried).
    constexpr std::size_t smallest_chunk = 4096;
    for (;;) {
      try {
        for (const auto& slot : slots_) {
          const VkDeviceSize bytes = chunk_samples_ * per_sample;
          slot->values = Buffer(context, bytes, storage | VK_BUFFER_USAGE_TRANSFER_SRC_BIT, direct);
          if (!direct) slot->staging = Buffer(context, bytes, VK_BUFFER_USAGE_TRANSFER_DST_BIT, true);
        }
        break;
      } catch (const VulkanError& error) {
        if (error.failure() != Failure::out_of_memory) throw;
        for (const auto& slot : slots_) {
          slot->values = Buffer();
          slot->staging = Buffer();
        }
        if (chunk_samples_ <= smallest_chunk) {
          throw VulkanError(Failure::out_of_memory,
                            std::string(error.what()) + ", even for chunks of " + std::to_string(chunk_samples_) +
                                " samples (" + std::to_string(chunk_samples_ * per_sample) + " bytes)",
                            error.result());
        }
        chunk_samples_ = std::max(chunk_samples_ / 2, smallest_chunk);
        ++stats_.memory_retries;
      }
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
      kernel_(std::move(other.kernel_)),
      command_pool_(std::exchange(other.command_pool_, VK_NULL_HANDLE)),
      slots_(std::exchange(other.slots_, {})),
      target_sets_(std::exchange(other.target_sets_, {})),
      spare_sets_(std::exchange(other.spare_sets_, {})),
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
  if (command_pool_ != VK_NULL_HANDLE) vk.vkDestroyCommandPool(device, command_pool_, nullptr);
  command_pool_ = VK_NULL_HANDLE;
  kernel_.reset();  // pipelines, descriptor sets and layouts
}

Evaluator::Job Evaluator::make_job(double a, double b, std::size_t total, bool explicit_positions, int order,
                                   std::optional<Extrapolation> mode) const {
  if (order < 0) throw Error(ErrorKind::parameter, "derivative order " + std::to_string(order) + " is negative");
  const Extrapolation how = mode.value_or(default_mode_);
  if (how == Extrapolation::periodic && !periodic_) {
    throw Error(ErrorKind::parameter, "periodic extrapolation needs a periodic spline (--bc periodic)");
  }
  if (how == Extrapolation::error && !explicit_positions && total > 0) {  // evaluate_at checks its t itself
    const double ends[2] = {a, b};
    require_inside(ends, domain_a_, domain_b_);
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

detail::JobConstants Evaluator::job_constants(const Job& job) const {
  detail::JobConstants constants;
  constants.range_a = job.range_a;
  constants.range_b = job.range_b;
  constants.step = job.step;
  constants.domain_a = domain_a_;
  constants.domain_b = domain_b_;
  constants.degree = static_cast<std::uint32_t>(degree_);
  constants.dimension = static_cast<std::uint32_t>(dimension_);
  constants.intervals = static_cast<std::uint32_t>(intervals_);
  constants.periodic = periodic_ ? 1u : 0u;
  constants.extrapolation = job.extrapolation;
  const std::uint64_t total64 = job.total;
  constants.total_lo = static_cast<std::uint32_t>(total64);
  constants.total_hi = static_cast<std::uint32_t>(total64 >> 32);
  return constants;
}

detail::Specialization Evaluator::specialization(const Job& job, bool tangents, std::uint32_t output_base,
                                                 std::uint32_t stride) const {
  const auto degree = static_cast<std::int32_t>(degree_);
  const auto dimension = static_cast<std::int32_t>(dimension_);
  const auto run = static_cast<std::int32_t>(options_.samples_per_invocation);
  const std::int32_t lanes =
      detail::interleaved_lanes(context_->info().subgroup_size, options_.workgroup_size, job.total, intervals_);
  const detail::BlockJob block{.cpu_device = context_->info().type == VK_PHYSICAL_DEVICE_TYPE_CPU,
                               .tangents = tangents,
                               .explicit_positions = job.explicit_positions,
                               .dimension = dimension_,
                               .stride = stride,
                               .output_base = output_base,
                               .samples = job.total,
                               .intervals = intervals_,
                               .lanes = lanes,
                               .run = run,
                               .range_a = job.range_a,
                               .range_b = job.range_b,
                               .domain_a = domain_a_,
                               .domain_b = domain_b_};
  return {degree, dimension, job.order, static_cast<std::int32_t>(options_.workgroup_size), run, degree, dimension, 0,
          tangents ? 1 : 0, lanes, job.explicit_positions ? 1 : 0,
          // Uniform grids, the dense jobs, get a pipeline per mode; explicit t reads the mode
          // (a pipeline per mode there would multiply the pipelines for little).
          job.explicit_positions ? -1 : static_cast<std::int32_t>(job.extrapolation),
          detail::walk_knots(job.explicit_positions, job.total, intervals_), detail::wide_index(job.total),
          periodic_ ? 1 : 0, detail::vec4_blocks(block)};
}

void Evaluator::evaluate_uniform(std::size_t count, double a, double b, int order, std::optional<Extrapolation> mode,
                                 const SampleSink& sink) {
  run(make_job(a, b, count, false, order, mode), {}, {.doubles = &sink});
}

void Evaluator::evaluate_uniform(std::size_t count, double a, double b, int order, std::optional<Extrapolation> mode,
                                 const FloatSampleSink& sink) {
  run(make_job(a, b, count, false, order, mode), {}, {.floats = &sink});
}

Evaluator::Job Evaluator::explicit_job(std::span<const double> t, int order, std::optional<Extrapolation> mode) const {
  if (mode.value_or(default_mode_) == Extrapolation::error) {
    require_inside(t, domain_a_, domain_b_);
    mode = Extrapolation::extend;  // checked: none is outside
  }
  return make_job(0, 0, t.size(), true, order, mode);
}

void Evaluator::evaluate_at(std::span<const double> t, int order, std::optional<Extrapolation> mode,
                            const SampleSink& sink) {
  run(explicit_job(t, order, mode), t, {.doubles = &sink});
}

void Evaluator::evaluate_at(std::span<const double> t, int order, std::optional<Extrapolation> mode,
                            const FloatSampleSink& sink) {
  run(explicit_job(t, order, mode), t, {.floats = &sink});
}

std::vector<double> Evaluator::evaluate_at(std::span<const double> t, int order, std::optional<Extrapolation> mode) {
  std::vector<double> out(t.size() * dimension_);
  evaluate_at(t, order, mode, [&](std::size_t first, std::span<const double> values) {
    std::copy(values.begin(), values.end(), out.begin() + static_cast<std::ptrdiff_t>(first * dimension_));
  });
  return out;
}

Placement Evaluator::placement(const RecordTarget& target, std::size_t count) const {
  Placement where;
  const std::size_t stride = stride_elements(target.layout, dimension_);
  where.stride = stride * real_size_;
  where.positions = target.offset;
  const VkDeviceSize block = count == 0 ? 0 : ((count - 1) * stride + dimension_) * real_size_;
  where.tangents = target.tangents ? target.offset + count * where.stride : 0;
  where.end = target.tangents ? where.tangents + block : target.offset + block;
  return where;
}

Placement Evaluator::record(VkCommandBuffer command, const RecordTarget& target, std::size_t count, double a, double b,
                            int order, std::optional<Extrapolation> mode, const RecordBarriers& barriers) {
  if (count > chunk_samples_) {
    throw Error(ErrorKind::parameter, std::to_string(count) + " samples exceed one dispatch's " +
                                          std::to_string(chunk_samples_) + " (use evaluate_uniform to stream)");
  }
  if (target.tangents && order != 0) {
    throw Error(ErrorKind::parameter,
                "tangents come with the positions (derivative order 0), not order " + std::to_string(order));
  }
  if (target.offset % real_size_ != 0) {
    throw Error(ErrorKind::parameter, "buffer offset " + std::to_string(target.offset) + " is not a multiple of " +
                                          std::to_string(real_size_) + " bytes");
  }
  const Job job = make_job(a, b, count, false, order, mode);
  const Placement where = placement(target, count);
  if (count == 0) return where;
  // The descriptor starts at the offset rounded down to the device's alignment; the shader
  // adds the rest as an element index.
  const VkDeviceSize alignment = std::max<VkDeviceSize>(context_->info().min_storage_buffer_offset_alignment, 1);
  const VkDeviceSize base = target.offset / alignment * alignment;
  const VkDeviceSize range = where.end - base;
  const auto key = std::make_tuple(target.buffer, base, range);
  auto found = target_sets_.find(key);
  if (found == target_sets_.end()) {
    VkDescriptorSet set = VK_NULL_HANDLE;
    if (!spare_sets_.empty()) {
      set = spare_sets_.back();
      spare_sets_.pop_back();
    } else {
      set = kernel_->allocate_set();
    }
    kernel_->write_set(set, {VkDescriptorBufferInfo{knots_.handle(), 0, VK_WHOLE_SIZE},
                             {coefficients_.handle(), 0, VK_WHOLE_SIZE},
                             {knots_.handle(), 0, VK_WHOLE_SIZE},
                             {target.buffer, base, range},
                             {knots_.handle(), 0, VK_WHOLE_SIZE},
                             {knots_.handle(), 0, VK_WHOLE_SIZE}});
    found = target_sets_.emplace(key, set).first;
  }
  detail::JobConstants constants = job_constants(job);
  constants.output_base = static_cast<std::uint32_t>((target.offset - base) / real_size_);
  constants.stride = static_cast<std::uint32_t>(where.stride / real_size_);
  constants.tangent_base = static_cast<std::uint32_t>((where.tangents - base) / real_size_);
  constants.count = static_cast<std::uint32_t>(count);
  detail::record_barrier(context_->table(), command, barriers.before, true);
  const detail::Specialization constants_of_job =
      specialization(job, target.tangents, constants.output_base, constants.stride);
  stats_.vec4_blocks = constants_of_job.vec4_blocks != 0;
  kernel_->record_dispatch(command, constants_of_job, found->second, constants);
  detail::record_barrier(context_->table(), command, barriers.after, false);
  stats_.pipeline_seconds = kernel_->pipeline_seconds();
  return where;
}

void Evaluator::forget(VkBuffer buffer) {
  for (auto it = target_sets_.begin(); it != target_sets_.end();) {
    if (std::get<0>(it->first) == buffer) {
      spare_sets_.push_back(it->second);
      it = target_sets_.erase(it);
    } else {
      ++it;
    }
  }
}

void Evaluator::evaluate_uniform_into(VkBuffer buffer, VkDeviceSize offset, std::size_t count, double a, double b,
                                      int order, std::optional<Extrapolation> mode, Layout layout) {
  Slot& slot = *slots_.front();
  detail::run_once(*context_, slot.command, slot.fence, [&](VkCommandBuffer command, const RecordBarriers& barriers) {
    record(command, {buffer, offset, layout, false}, count, a, b, order, mode, barriers);
  });
}

void Evaluator::run(const Job& job, std::span<const double> positions, const Sink& sink) {
  const auto start = Clock::now();
  stats_.chunks = 0;
  if (job.total == 0) return;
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
      record_and_submit(slot, job, first, count, positions);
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
  stats_.pipeline_seconds = kernel_->pipeline_seconds();
}

void Evaluator::record_and_submit(Slot& slot, const Job& job, std::size_t first, std::size_t count,
                                  std::span<const double> positions) {
  const VolkDeviceTable& vk = context_->table();
  const VkDevice device = context_->device();
  if (job.explicit_positions) {
    if (slot.positions.size() < chunk_samples_ * real_size_) {
      slot.positions = Buffer(*context_, chunk_samples_ * real_size_, storage, true);
    }
    detail::copy_as(precision_, positions.subspan(first, count), slot.positions.mapped());
  }
  const VkBuffer knots = knots_.handle();
  kernel_->write_set(slot.set, {VkDescriptorBufferInfo{knots, 0, VK_WHOLE_SIZE},
                                {coefficients_.handle(), 0, VK_WHOLE_SIZE},
                                {job.explicit_positions ? slot.positions.handle() : knots, 0, VK_WHOLE_SIZE},
                                {slot.values.handle(), 0, VK_WHOLE_SIZE},
                                {knots, 0, VK_WHOLE_SIZE},
                                {knots, 0, VK_WHOLE_SIZE}});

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
  detail::JobConstants constants = job_constants(job);
  constants.stride = static_cast<std::uint32_t>(dimension_);
  const std::uint64_t first64 = first;
  constants.count = static_cast<std::uint32_t>(count);
  constants.first_lo = static_cast<std::uint32_t>(first64);
  constants.first_hi = static_cast<std::uint32_t>(first64 >> 32);
  constants.explicit_positions = job.explicit_positions ? 1u : 0u;
  const detail::Specialization constants_of_job = specialization(job, false, constants.output_base, constants.stride);
  stats_.vec4_blocks = constants_of_job.vec4_blocks != 0;
  kernel_->record_dispatch(command, constants_of_job, slot.set, constants);
  VkMemoryBarrier after{VK_STRUCTURE_TYPE_MEMORY_BARRIER};
  after.srcAccessMask = VK_ACCESS_SHADER_WRITE_BIT;
  if (slot.staging.handle() != VK_NULL_HANDLE) {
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

namespace {

// `values` as To, in `buffer` (grown as needed).
template <typename To, typename From>
std::span<const To> convert(std::span<const From> values, bspline::detail::Vector<To>& buffer) {
  buffer.resize(values.size());
  std::copy(values.begin(), values.end(), buffer.begin());
  return {buffer.data(), values.size()};
}

}  // namespace

void Evaluator::deliver(Slot& slot, const Sink& sink) {
  const VolkDeviceTable& vk = context_->table();
  check(vk.vkWaitForFences(context_->device(), 1, &slot.fence, VK_TRUE, UINT64_MAX), "vkWaitForFences");
  slot.busy = false;
  const void* data = slot.staging.handle() != VK_NULL_HANDLE ? slot.staging.mapped() : slot.values.mapped();
  const std::size_t n = slot.count * dimension_;
  if (precision_ == Precision::f64) {
    const std::span<const double> values(static_cast<const double*>(data), n);
    if (sink.doubles) {
      (*sink.doubles)(slot.first, values);
    } else {
      (*sink.floats)(slot.first, convert(values, as_floats_));
    }
  } else {
    const std::span<const float> values(static_cast<const float*>(data), n);
    if (sink.floats) {
      (*sink.floats)(slot.first, values);
    } else {
      (*sink.doubles)(slot.first, convert(values, as_doubles_));
    }
  }
}

}  // namespace bspline::vulkan
