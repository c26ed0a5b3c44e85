// Evaluator's streaming into host memory: chunks of a job's samples in two output buffers, one
// computing while the other is handed to the caller's sink, so that memory stays bounded
// whatever the number of samples. The chunk size respects the device's limits
// (maxStorageBufferRange, the groups of one dispatch) and EvaluatorOptions, and halves where the
// device runs out of memory.
#pragma once

#include <cstddef>
#include <memory>
#include <span>
#include <vector>

#include "bspline/detail/memory.hpp"
#include "bspline/vulkan/buffer.hpp"
#include "bspline/vulkan/evaluator.hpp"
#include "bspline/vulkan/owned.hpp"
#include "dispatcher.hpp"

namespace bspline::vulkan::detail {

// EvaluatorStats, and how the last job stored its samples (for tests): vec4 blocks, or each
// sample's values as a vector of vector_store (0: value by value).
struct Stats : EvaluatorStats {
  bool vec4_blocks = false;
  int vector_store = 0;
  // Notes how a job with these constants stores its samples.
  void note_stores(const Specialization& constants) {
    vec4_blocks = constants.vec4_blocks != 0;
    vector_store = constants.vector_store;
  }
};

// The caller's sink: one of the two.
struct Sink {
  explicit Sink(const SampleSink& sink) : doubles(&sink) {}
  explicit Sink(const FloatSampleSink& sink) : floats(&sink) {}
  const SampleSink* doubles = nullptr;
  const FloatSampleSink* floats = nullptr;
};

class ChunkStream {
 public:
  // staged: output through a device-local buffer and a staging copy even where device-local
  // memory is host-visible (tests take that path on lavapipe). Throws VulkanError(out_of_memory)
  // where even the smallest chunk cannot be allocated.
  ChunkStream(Dispatcher& dispatcher, bool staged, Stats& stats);
  ChunkStream(const ChunkStream&) = delete;  // it points to its dispatcher and stats
  ChunkStream& operator=(const ChunkStream&) = delete;
  ~ChunkStream();  // waits for the chunks in flight

  std::size_t chunk_samples() const noexcept { return chunk_samples_; }

  // Evaluates `job` (positions: its explicit t, if it has them) chunk by chunk into `sink`, in
  // order. Leaves nothing in flight, also when it throws.
  void run(const CurveJob& job, std::span<const double> positions, const Sink& sink);

 private:
  struct Slot {
    Buffer values;  // written by the shader; host-visible, or device-local with `staging`
    Buffer staging;
    Buffer positions;  // explicit sample positions, host-visible (created on first use)
    VkDescriptorSet set = VK_NULL_HANDLE;
    VkCommandBuffer command = VK_NULL_HANDLE;
    Owned<VkFence> fence;
    bool busy = false;
    std::size_t first = 0, count = 0;
  };
  void allocate_chunks(bool direct);
  void submit(Slot& slot, const Dispatch& dispatch, std::span<const double> positions);
  std::size_t bytes_per_sample() const noexcept {
    return dispatcher_->curves().front().dimension * dispatcher_->real_size();
  }
  void record_copy_out(const Slot& slot, std::size_t count) const;
  void deliver(Slot& slot, const Sink& sink);
  void wait_all() noexcept;

  Dispatcher* dispatcher_;
  Stats* stats_;
  std::size_t chunk_samples_ = 0;
  std::vector<std::unique_ptr<Slot>> slots_;
  // A chunk's values converted for the sink, where its precision is not the device's (huge pages).
  bspline::detail::Vector<double> as_doubles_;
  bspline::detail::Vector<float> as_floats_;
};

}  // namespace bspline::vulkan::detail
