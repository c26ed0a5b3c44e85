#include "chunk_stream.hpp"

#include <algorithm>
#include <chrono>
#include <string>

namespace bspline::vulkan::detail {
namespace {

using Clock = std::chrono::steady_clock;
constexpr VkBufferUsageFlags storage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT;
constexpr std::uint32_t slot_count = 2;         // one computing while the other is copied out
constexpr std::size_t smallest_chunk = 4096;    // where halving on out-of-memory stops

// Output straight into host-visible memory where the device has it device-local (lavapipe,
// integrated GPUs); otherwise device-local output and a host-visible staging copy.
bool direct_output(const Context& context) {
  const VkMemoryPropertyFlags want =
      VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT | VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT;
  for (std::uint32_t i = 0; i < context.memory().memoryTypeCount; ++i) {
    if ((context.memory().memoryTypes[i].propertyFlags & want) == want) return true;
  }
  return false;
}

// `values` as To, in `buffer` (grown as needed).
template <typename To, typename From>
std::span<const To> convert(std::span<const From> values, bspline::detail::Vector<To>& buffer) {
  buffer.resize(values.size());
  std::copy(values.begin(), values.end(), buffer.begin());
  return {buffer.data(), values.size()};
}

void barrier(const VolkDeviceTable& vk, VkCommandBuffer command, VkPipelineStageFlags from, VkAccessFlags from_access,
             VkPipelineStageFlags to, VkAccessFlags to_access) {
  VkMemoryBarrier memory{VK_STRUCTURE_TYPE_MEMORY_BARRIER};
  memory.srcAccessMask = from_access;
  memory.dstAccessMask = to_access;
  vk.vkCmdPipelineBarrier(command, from, to, 0, 1, &memory, 0, nullptr, 0, nullptr);
}

}  // namespace

ChunkStream::ChunkStream(Dispatcher& dispatcher, bool staged, Stats& stats)
    : dispatcher_(&dispatcher), stats_(&stats) {
  const Context& context = dispatcher.context();
  const DeviceInfo& info = context.info();
  const EvaluatorOptions& options = dispatcher.options();
  const std::size_t per_sample = bytes_per_sample();
  chunk_samples_ = std::min({static_cast<std::size_t>(info.max_storage_buffer_range / per_sample),
                             dispatcher.max_dispatch_samples(),
                             std::max<std::size_t>(options.chunk_bytes / per_sample, 1)});
  if (options.chunk_samples > 0) chunk_samples_ = std::min(chunk_samples_, options.chunk_samples);
  chunk_samples_ = std::max<std::size_t>(chunk_samples_, 1);
  for (std::uint32_t s = 0; s < slot_count; ++s) {
    auto slot = std::make_unique<Slot>();
    slot->set = dispatcher.allocate_set();
    slot->command = dispatcher.allocate_command();
    slot->fence = dispatcher.create_fence();
    slots_.push_back(std::move(slot));
  }
  allocate_chunks(direct_output(context) && !staged);
}

ChunkStream::~ChunkStream() { wait_all(); }

// The chunk buffers. Out of memory: halve the chunk and try again, down to a floor; only then
// is it reported (with the smallest size tried).
void ChunkStream::allocate_chunks(bool direct) {
  const Context& context = dispatcher_->context();
  const std::size_t per_sample = bytes_per_sample();
  for (;;) {
    try {
      for (const auto& slot : slots_) {
        const VkDeviceSize bytes = chunk_samples_ * per_sample;
        slot->values = Buffer(context, bytes, storage | VK_BUFFER_USAGE_TRANSFER_SRC_BIT, direct);
        if (!direct) slot->staging = Buffer(context, bytes, VK_BUFFER_USAGE_TRANSFER_DST_BIT, true);
      }
      return;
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
      ++stats_->memory_retries;
    }
  }
}

void ChunkStream::wait_all() noexcept {
  const Context& context = dispatcher_->context();
  for (const auto& slot : slots_) {
    const VkFence fence = slot->fence.get();
    if (slot->busy) context.table().vkWaitForFences(context.device(), 1, &fence, VK_TRUE, UINT64_MAX);
    slot->busy = false;
  }
}

void ChunkStream::run(const CurveJob& job, std::span<const double> positions, const Sink& sink) {
  const auto start = Clock::now();
  stats_->chunks = 0;
  if (job.samples == 0) return;
  std::size_t next_slot = 0;
  bool first_delivered = false;
  auto deliver_timed = [&](Slot& slot) {
    deliver(slot, sink);
    if (!first_delivered) {
      stats_->first_chunk_seconds = std::chrono::duration<double>(Clock::now() - start).count();
      first_delivered = true;
    }
  };
  // Every chunk runs the same pipeline: the constants are the whole job's.
  const DispatchShape shape =
      dispatcher_->shape(false, dispatcher_->lanes(job.samples, job.curve->intervals, !job.explicit_positions), job.samples, 0);
  const Specialization constants = specialization({&job, 1}, shape);
  stats_->note_stores(constants);
  try {
    for (std::size_t first = 0; first < job.samples; first += chunk_samples_) {
      Slot& slot = *slots_[next_slot];
      next_slot = (next_slot + 1) % slots_.size();
      if (slot.busy) deliver_timed(slot);  // the other slot's chunk computes meanwhile
      const Dispatch dispatch{.constants = constants,
                              .single = &job,
                              .count = std::min(chunk_samples_, job.samples - first),
                              .first = first};
      submit(slot, dispatch, positions);
      ++stats_->chunks;
    }
    for (std::size_t k = 0; k < slots_.size(); ++k) {  // drain, oldest first
      Slot& slot = *slots_[(next_slot + k) % slots_.size()];
      if (slot.busy) deliver_timed(slot);
    }
  } catch (...) {
    wait_all();  // leave nothing in flight
    throw;
  }
  stats_->pipeline_seconds = dispatcher_->pipeline_seconds();
}

void ChunkStream::submit(Slot& slot, const Dispatch& dispatch, std::span<const double> positions) {
  const CurveJob& job = *dispatch.single;
  const std::size_t first = dispatch.first, count = dispatch.count;
  const Context& context = dispatcher_->context();
  const VolkDeviceTable& vk = context.table();
  if (job.explicit_positions) {  // 8 bytes a position: float64's double, float32's pair
    if (slot.positions.size() < chunk_samples_ * 8) slot.positions = Buffer(context, chunk_samples_ * 8, storage, true);
    copy_positions(dispatcher_->precision(), job.curve->domain.begin, positions.subspan(first, count),
                   slot.positions.mapped());
  }
  dispatcher_->write_set(slot.set, dispatcher_->bindings({slot.values.handle(), 0, VK_WHOLE_SIZE}, job.shader.window,
                                                         job.explicit_positions ? slot.positions.handle()
                                                                                : VK_NULL_HANDLE));
  const VkCommandBuffer command = slot.command;
  check(vk.vkResetCommandBuffer(command, 0), "vkResetCommandBuffer");
  VkCommandBufferBeginInfo begin{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
  begin.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
  check(vk.vkBeginCommandBuffer(command, &begin), "vkBeginCommandBuffer");
  // This chunk's writes after the earlier chunks' uses of the same buffers.
  const VkPipelineStageFlags stages = VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_TRANSFER_BIT;
  barrier(vk, command, stages,
          VK_ACCESS_SHADER_WRITE_BIT | VK_ACCESS_TRANSFER_READ_BIT | VK_ACCESS_TRANSFER_WRITE_BIT, stages,
          VK_ACCESS_SHADER_WRITE_BIT | VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_TRANSFER_WRITE_BIT);
  dispatcher_->record(command, slot.set, dispatch, {});
  record_copy_out(slot, count);
  check(vk.vkEndCommandBuffer(command), "vkEndCommandBuffer");
  const VkFence fence = slot.fence.get();
  check(vk.vkResetFences(context.device(), 1, &fence), "vkResetFences");
  VkSubmitInfo submit{VK_STRUCTURE_TYPE_SUBMIT_INFO};
  submit.commandBufferCount = 1;
  submit.pCommandBuffers = &command;
  check(vk.vkQueueSubmit(context.queue(), 1, &submit, fence), "vkQueueSubmit");
  slot.busy = true;
  slot.first = first;
  slot.count = count;
}

// The chunk's values made visible to the host: through the staging copy, or directly.
void ChunkStream::record_copy_out(const Slot& slot, std::size_t count) const {
  const VolkDeviceTable& vk = dispatcher_->context().table();
  const VkCommandBuffer command = slot.command;
  const VkPipelineStageFlags compute = VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT;
  if (slot.staging.handle() == VK_NULL_HANDLE) {
    barrier(vk, command, compute, VK_ACCESS_SHADER_WRITE_BIT, VK_PIPELINE_STAGE_HOST_BIT, VK_ACCESS_HOST_READ_BIT);
    return;
  }
  barrier(vk, command, compute, VK_ACCESS_SHADER_WRITE_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT,
          VK_ACCESS_TRANSFER_READ_BIT);
  const VkBufferCopy region{0, 0, count * bytes_per_sample()};
  vk.vkCmdCopyBuffer(command, slot.values.handle(), slot.staging.handle(), 1, &region);
  barrier(vk, command, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_HOST_BIT,
          VK_ACCESS_HOST_READ_BIT);
}

void ChunkStream::deliver(Slot& slot, const Sink& sink) {
  const Context& context = dispatcher_->context();
  const VkFence fence = slot.fence.get();
  check(context.table().vkWaitForFences(context.device(), 1, &fence, VK_TRUE, UINT64_MAX), "vkWaitForFences");
  slot.busy = false;
  const void* data = slot.staging.handle() != VK_NULL_HANDLE ? slot.staging.mapped() : slot.values.mapped();
  const std::size_t n = slot.count * dispatcher_->curves().front().dimension;
  if (dispatcher_->precision() == Precision::f64) {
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

}  // namespace bspline::vulkan::detail
