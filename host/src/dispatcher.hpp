// The one machinery behind Evaluator (one curve) and Batch (many): the splines' knots and
// coefficients on the device, the options resolved against the device's limits, the kernel,
// the descriptor sets of the buffers recorded into (cached per target, dropped by forget), a
// command pool, and a command buffer with a fence for work that is submitted and waited for.
#pragma once

#include <volk.h>

#include <cstddef>
#include <functional>
#include <map>
#include <span>
#include <tuple>
#include <vector>

#include "bspline/spline.hpp"
#include "bspline/vulkan/buffer.hpp"
#include "bspline/vulkan/context.hpp"
#include "bspline/vulkan/evaluator.hpp"
#include "bspline/vulkan/owned.hpp"
#include "curve_job.hpp"
#include "device_splines.hpp"
#include "kernel.hpp"

namespace bspline::vulkan::detail {

// Where a dispatch writes in the caller's buffer: the descriptor set binding it (from the
// offset rounded down to the device's alignment) and the element index of the offset there.
struct Target {
  VkDescriptorSet set = VK_NULL_HANDLE;
  std::size_t target_base = 0;
};

class Dispatcher {
 public:
  // Uploads the splines (device_splines.hpp) and resolves `options`
  // (a batch keeps shorter runs on CPU devices). Throws VulkanError(unsupported) for f64 on a
  // device without shaderFloat64, Error(parameter) for no splines or more than 2^32 values,
  // and VulkanError for a failed Vulkan call.
  Dispatcher(const Context& context, std::span<const Spline> splines, Precision precision, EvaluatorOptions options,
             bool batch, Shader shader = Shader::evaluate);

  const Context& context() const noexcept { return *context_; }
  Precision precision() const noexcept { return kernel_.precision(); }
  std::size_t real_size() const noexcept { return kernel_.real_size(); }
  const EvaluatorOptions& options() const noexcept { return options_; }
  std::span<const DeviceCurve> curves() const noexcept { return curves_; }
  double pipeline_seconds() const noexcept { return kernel_.pipeline_seconds(); }

  // The most samples one dispatch takes (the device's workgroup count x the samples a group
  // evaluates, and 2^32 - 1).
  std::size_t max_dispatch_samples() const noexcept;
  // Throws Error(parameter) where `samples` (`what`: "12 samples", say) exceed `limit`.
  static void check_samples(std::size_t samples, std::size_t limit, const std::string& what);
  // The shader's LANES for a dispatch of `samples` over curves of `intervals` in all (uniform_grid:
  // no explicit positions).
  std::int32_t lanes(std::size_t samples, std::size_t intervals, bool uniform_grid) const;
  // The shape of a dispatch with these settings (run, workgroup and device from the options).
  DispatchShape shape(bool tangents, std::int32_t lanes, std::size_t dispatch_samples,
                      std::size_t target_base) const;

  // Throws Error(parameter) for a buffer offset that is not a multiple of the value size.
  void check_offset(VkDeviceSize offset) const;
  // The bindings with `values`, the coefficients' `window` (a job's ShaderSpline), and where
  // given explicit positions and a batch's tables; the rest bound to the knots, which the
  // shader then does not read.
  Bindings bindings(VkDescriptorBufferInfo values, Window window, VkBuffer positions = VK_NULL_HANDLE,
                    VkBuffer curves = VK_NULL_HANDLE, VkBuffer group_curves = VK_NULL_HANDLE) const;
  // The descriptor set for writing bytes [offset, end) of `buffer` with the coefficients'
  // `window` (and a batch's tables), made once per distinct range, window and tables and
  // reused. The caller has checked the offset.
  Target target(VkBuffer buffer, VkDeviceSize offset, VkDeviceSize end, Window window,
                VkBuffer curves = VK_NULL_HANDLE, VkBuffer group_curves = VK_NULL_HANDLE);
  // Drops the sets naming `buffer` (as target or table); they are rewritten before reuse.
  void forget(VkBuffer buffer);
  // A descriptor set of the kernel's layout, for the caller to write.
  VkDescriptorSet allocate_set() { return kernel_.allocate_set(); }
  void write_set(VkDescriptorSet set, const Bindings& bindings) const { kernel_.write_set(set, bindings); }

  // The dispatch between the caller's barriers (RecordBarriers).
  void record(VkCommandBuffer command, VkDescriptorSet set, const Dispatch& dispatch, const RecordBarriers& barriers);
  // Records `body` into the dispatcher's own command buffer between barriers that order it
  // after any earlier use of memory and before any later one (device or host), submits it and
  // waits.
  void run_once(const std::function<void(VkCommandBuffer, const RecordBarriers&)>& body);

  VkCommandBuffer allocate_command();
  Owned<VkFence> create_fence() const;

 private:
  const Context* context_;
  bool batch_;  // the shader reads a curve table (BATCH), not the push constants' one curve
  EvaluatorOptions options_;
  std::vector<DeviceCurve> curves_;
  Buffer knots_, coefficients_;
  Kernel kernel_;
  Owned<VkCommandPool> command_pool_;  // its command buffers are freed with it
  VkCommandBuffer command_ = VK_NULL_HANDLE;
  Owned<VkFence> fence_;
  // (target buffer, descriptor base, range, curve table, window) -> its set; forget() moves
  // sets to spare_.
  std::map<std::tuple<VkBuffer, VkDeviceSize, VkDeviceSize, VkBuffer, std::size_t>, VkDescriptorSet> sets_;
  std::vector<VkDescriptorSet> spare_;
};

}  // namespace bspline::vulkan::detail
