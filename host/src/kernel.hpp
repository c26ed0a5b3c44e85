// What the evaluator and the batch share: the compute shader, its descriptor set layout (the
// six bindings of shaders/common.glsl), pipeline layout and push constants, pipelines cached
// by their specialization constants, and descriptor sets from pools that grow. Internal to
// host/src (it includes volk.h).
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

namespace bspline::vulkan::detail {

// The specialization constants of shaders/evaluate.comp (ids 0..14; write_only.comp reads
// dimension, run and lanes), and vec4_blocks: 1 for the module built with BSPLINE_VEC4_BLOCKS.
struct Specialization {
  std::int32_t degree = 0, dimension = 0, derivative = 0, workgroup = 64, run = 1, max_degree = 1, max_dimension = 1,
               batch = 0, tangents = 0, lanes = 1, explicit_positions = 0, extrapolation = -1, walk = 1, wide_index = 1,
               any_periodic = 1, vec4_blocks = 0;
  auto operator<=>(const Specialization&) const = default;
};

// The shader's LANES: invocations that interleave their runs (see shaders/evaluate.comp), the
// device's subgroup size where it divides the workgroup and the job has at least that many
// samples per knot interval; else 1. Sparser, a lane's every sample would lie in another span,
// where running its own consecutive samples it mostly steps to the next one.
inline std::int32_t interleaved_lanes(std::uint32_t subgroup_size, std::uint32_t workgroup_size, std::size_t samples,
                                      std::size_t intervals) {
  const bool dense = samples >= static_cast<std::size_t>(subgroup_size) * intervals;
  return dense && subgroup_size > 1 && workgroup_size % subgroup_size == 0 ? static_cast<std::int32_t>(subgroup_size)
                                                                           : 1;
}

// The shader's RUN (samples per invocation) for EvaluatorOptions::samples_per_invocation, 0
// being automatic. Where the device is a CPU (lavapipe), all of an invocation's code runs for
// every lane: a single curve's long run spends its one span search over 512 sorted samples
// (1.3x the rate of 32 at 100 samples per interval). A batch keeps 32 there, which measured
// best for it (longer runs spread a SIMD vector's lanes over several curves), and a GPU wants
// many invocations in flight and keeps 32.
inline std::uint32_t samples_per_invocation(std::uint32_t requested, VkPhysicalDeviceType type, bool batch) {
  if (requested > 0) return requested;
  return type == VK_PHYSICAL_DEVICE_TYPE_CPU && !batch ? 512 : 32;
}

// The shader's WALK (knots a run steps past before it searches): 32 for uniform grids with at
// least a sample per four intervals, which skip a few knots where the knots are irregular; 1
// for sparser grids and explicit positions, which may jump anywhere.
inline std::int32_t walk_knots(bool explicit_positions, std::size_t samples, std::size_t intervals) {
  return explicit_positions || samples * 4 < intervals ? 1 : 32;
}

// The shader's WIDE_INDEX: 0 where every sample index of a job of `samples` fits in a uint
// below 0xffffffff (all bits set being the shader's "none"), else 1.
inline std::int32_t wide_index(std::size_t samples) { return samples > 0xffffffffu ? 1 : 0; }

// Whether a job takes evaluate.comp's VEC4_BLOCKS module (1), where each lane takes 4
// consecutive samples and stores them as one vector, which halves lavapipe's cost of storing.
// Only for what evaluate_blocks handles: one curve of dimension 1 with no tangents, an
// increasing uniform grid inside the domain, values packed from an element index that is a
// multiple of 4, interleaved lanes and runs of whole blocks; only on CPU devices, where lanes
// are a SIMD vector's (a GPU's subgroup stores neighbouring values in one transaction already);
// and only for dense jobs (at least 2 windows of 4 x lanes samples per knot interval), where a
// window seldom holds two knots.
struct BlockJob {
  bool cpu_device = false, tangents = false, explicit_positions = false;
  std::size_t dimension = 0, stride = 0, output_base = 0, samples = 0, intervals = 0;
  std::int32_t lanes = 1, run = 1;
  double range_a = 0, range_b = 0, domain_a = 0, domain_b = 0;
};
inline std::int32_t vec4_blocks(const BlockJob& job) {
  const bool shape = !job.tangents && !job.explicit_positions && job.dimension == 1 && job.stride == 1 &&
                     job.output_base % 4 == 0 && job.lanes > 1 && job.run % 4 == 0;
  const bool grid = job.range_a < job.range_b && job.range_a >= job.domain_a && job.range_b <= job.domain_b;
  const bool dense = job.samples >= 8 * static_cast<std::size_t>(job.lanes) * job.intervals;
  return job.cpu_device && shape && grid && dense ? 1 : 0;
}

// The push constants (shaders/common.glsl, `Job`), as doubles; converted to the shader's
// precision when pushed.
struct JobConstants {
  double range_a = 0, range_b = 0, step = 0, domain_a = 0, domain_b = 0;
  std::uint32_t degree = 0, dimension = 0, intervals = 0, knot_base = 0, coefficient_base = 0, periodic = 0,
                extrapolation = 0, output_base = 0, stride = 0, tangent_base = 0, sample_start = 0, total_lo = 0,
                total_hi = 0, count = 0, first_lo = 0, first_hi = 0, explicit_positions = 0, curves = 0;
};

// The batch table's rows (CURVE_INTS uints and CURVE_REALS reals per curve).
constexpr std::size_t curve_ints = 13;
constexpr std::size_t curve_reals = 5;
constexpr std::size_t sample_start_field = 10;  // a row's sample_start, among its ints (SAMPLE_START_FIELD)
// One curve's row, from the fields of `job` (the same names as the push constants).
std::array<std::uint32_t, curve_ints> ints_row(const JobConstants& job);
std::array<double, curve_reals> reals_row(const JobConstants& job);

// Bindings 0..5: knots, coefficients, positions, values, curve ints, curve reals.
using Bindings = std::array<VkDescriptorBufferInfo, 6>;

class Kernel {
 public:
  Kernel(const Context& context, Precision precision, vulkan::Kernel shader);
  Kernel(Kernel&& other) noexcept;
  Kernel& operator=(Kernel&&) = delete;
  Kernel(const Kernel&) = delete;
  Kernel& operator=(const Kernel&) = delete;
  ~Kernel();

  // The pipeline for these constants, created on first use (its time added to
  // pipeline_seconds()).
  VkPipeline pipeline(const Specialization& constants);
  // A descriptor set of the layout, from pools that grow; it lives as long as the Kernel.
  VkDescriptorSet allocate_set();
  void write_set(VkDescriptorSet set, const Bindings& bindings) const;
  // Binds, pushes `job` and dispatches enough groups for job.count samples.
  void record_dispatch(VkCommandBuffer command, const Specialization& constants, VkDescriptorSet set,
                       const JobConstants& job);

  const VolkDeviceTable& vk() const noexcept { return context_->table(); }
  VkDevice device() const noexcept { return context_->device(); }
  Precision precision() const noexcept { return precision_; }
  std::size_t real_size() const noexcept { return precision_ == Precision::f64 ? 8 : 4; }
  double pipeline_seconds() const noexcept { return pipeline_seconds_; }

 private:
  void release() noexcept;
  const Context* context_;
  Precision precision_;
  VkShaderModule module_ = VK_NULL_HANDLE;
  VkShaderModule blocks_module_ = VK_NULL_HANDLE;  // evaluate.comp with BSPLINE_VEC4_BLOCKS
  VkDescriptorSetLayout set_layout_ = VK_NULL_HANDLE;
  VkPipelineLayout pipeline_layout_ = VK_NULL_HANDLE;
  std::vector<VkDescriptorPool> pools_;
  std::uint32_t sets_left_ = 0;  // in pools_.back()
  std::map<Specialization, VkPipeline> pipelines_;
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
