// The compute shader as one evaluator or batch uses it: its program (modules, layouts and
// pipelines, shared by the context: pipeline_store.hpp), the push constants, and descriptor
// sets from pools that grow. Internal to host/src (it includes volk.h).
#pragma once

#include <volk.h>

#include <array>
#include <compare>
#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <span>
#include <vector>

#include "bspline/vulkan/buffer.hpp"
#include "bspline/vulkan/context.hpp"
#include "bspline/vulkan/evaluator.hpp"
#include "bspline/vulkan/owned.hpp"
#include "curve_job.hpp"
#include "curve_record.hpp"
#include "pipeline_store.hpp"

namespace bspline::vulkan::detail {

// The buffers of a descriptor set, in the order of the BSPLINE_BINDING_* numbers.
using Bindings = std::array<VkDescriptorBufferInfo, BSPLINE_BINDING_COUNT>;

// One dispatch: its constants, and its push constants' fields. `single`: the one curve whose
// record the push constants carry (null for a batch, which reads its table).
struct Dispatch {
  Specialization constants;
  const CurveJob* single = nullptr;
  std::size_t count = 0;  // samples in this dispatch
  std::size_t first = 0;  // the index of its first sample in the whole job
  std::size_t target_base = 0;
  std::size_t curves = 0;
};

class Kernel {
 public:
  Kernel(const Context& context, Precision precision, Shader shader);

  // The pipeline for these constants, created on first use in the context (its time added to
  // this kernel's pipeline_seconds()).
  VkPipeline pipeline(const Specialization& constants);
  // A descriptor set of the layout, from pools that grow; it lives as long as the Kernel.
  VkDescriptorSet allocate_set();
  void write_set(VkDescriptorSet set, const Bindings& bindings) const;
  // Binds, pushes and dispatches enough groups for dispatch.count samples.
  void record_dispatch(VkCommandBuffer command, VkDescriptorSet set, const Dispatch& dispatch);

  const VolkDeviceTable& vk() const noexcept { return context_->table(); }
  VkDevice device() const noexcept { return context_->device(); }
  Precision precision() const noexcept { return precision_; }
  std::size_t real_size() const noexcept { return precision_ == Precision::f64 ? 8 : 4; }
  double pipeline_seconds() const noexcept { return pipeline_seconds_; }

 private:
  template <typename Real>
  void push(VkCommandBuffer command, const Dispatch& dispatch) const;

  const Context* context_;
  Precision precision_;
  Program* program_;  // the context's
  std::vector<Owned<VkDescriptorPool>> pools_;  // destroying a pool frees its sets
  std::uint32_t sets_left_ = 0;                 // in pools_.back()
  double pipeline_seconds_ = 0;
};

// Writes doubles into mapped memory as the shader's reals.
void copy_as(Precision precision, std::span<const double> from, void* to);

// A host-visible storage buffer holding `data` as the shader's reals (at least 16 bytes).
Buffer upload(const Context& context, Precision precision, std::span<const double> data);

// Records `body` into `command` (reset first) between barriers that order it after any earlier
// use of memory and before any later one (device or host), submits it on the context's queue
// with `fence`, and waits.
void run_once(const Context& context, VkCommandBuffer command, VkFence fence,
              const std::function<void(VkCommandBuffer, const RecordBarriers&)>& body);

// The barrier of RecordBarriers::before / after around the compute writes (none if absent).
void record_barrier(const VolkDeviceTable& vk, VkCommandBuffer command, const std::optional<Barrier>& barrier,
                    bool before);

}  // namespace bspline::vulkan::detail
