// Evaluates a spline on a Vulkan device: the knots and coefficients are uploaded once, then
// samples are computed by shaders/evaluate.comp in chunks that respect the device's limits
// (maxStorageBufferRange, maxComputeWorkGroupCount) and stream to the caller in order, the
// copy-out of one chunk overlapping the compute of the next. Memory stays bounded whatever
// the number of samples.
#pragma once

#include <volk.h>

#include <cstddef>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <span>
#include <vector>

#include "bspline/spline.hpp"
#include "bspline/vulkan/buffer.hpp"
#include "bspline/vulkan/context.hpp"

namespace bspline::vulkan {

enum class Precision { f32, f64 };

// The shader a job runs: the evaluation, or (for benchmarks) one that only writes as many
// values, the device's write bound.
enum class Kernel { evaluate, write_only };

struct EvaluatorOptions {
  std::size_t chunk_samples = 0;       // 0: as large as the limits and `chunk_bytes` allow
  std::size_t chunk_bytes = 8 << 20;  // per output buffer (two are in flight)
  std::uint32_t workgroup_size = 64;
  std::uint32_t samples_per_invocation = 32;  // consecutive samples one invocation evaluates
  Kernel kernel = Kernel::evaluate;
  // Output through a device-local buffer and a staging copy even where device-local memory is
  // host-visible (as on discrete GPUs without it; lets lavapipe test that path).
  bool force_staging = false;
};

// Receives consecutive chunks, in order: the index of the chunk's first sample and its values
// (count x dimension, row-major, as doubles whatever the precision).
using SampleSink = std::function<void(std::size_t first, std::span<const double> values)>;

struct EvaluatorStats {
  double pipeline_seconds = 0;     // creating compute pipelines (first use of a derivative order)
  double first_chunk_seconds = 0;  // from the last job's start to its first chunk delivered
  std::size_t chunks = 0;          // in the last job
};

class Evaluator {
 public:
  // Uploads the spline. Throws VulkanError(unsupported) for f64 on a device without
  // shaderFloat64, and VulkanError for any failed Vulkan call.
  Evaluator(const Context& context, const Spline& spline, Precision precision, EvaluatorOptions options = {});
  Evaluator(Evaluator&&) noexcept;
  Evaluator& operator=(Evaluator&&) = delete;
  Evaluator(const Evaluator&) = delete;
  Evaluator& operator=(const Evaluator&) = delete;
  ~Evaluator();

  // d^order f / dt^order at `count` samples a + i (b - a) / (count - 1) (numpy.linspace's rule,
  // exactly b last), streamed to sink. Extrapolation as on the CPU (default: the spline's);
  // Extrapolation::error refuses (bspline::Error(domain)) before any work.
  void evaluate_uniform(std::size_t count, double a, double b, int order, std::optional<Extrapolation> mode,
                        const SampleSink& sink);
  // The same at explicit positions.
  void evaluate_at(std::span<const double> t, int order, std::optional<Extrapolation> mode, const SampleSink& sink);
  // Collects evaluate_at into a vector (t.size() x dimension).
  std::vector<double> evaluate_at(std::span<const double> t, int order = 0, std::optional<Extrapolation> mode = {});

  // The uniform samples straight into a device buffer: count x dimension values of the
  // evaluator's precision, packed, at `offset` (a multiple of minStorageBufferOffsetAlignment;
  // the buffer needs VK_BUFFER_USAGE_STORAGE_BUFFER_BIT), in one dispatch (count <=
  // chunk_samples()). Returns when they are written; they are then available to any later
  // use of the buffer on this device or the host.
  void evaluate_uniform_into(VkBuffer buffer, VkDeviceSize offset, std::size_t count, double a, double b, int order = 0,
                             std::optional<Extrapolation> mode = {});

  std::size_t chunk_samples() const noexcept { return chunk_samples_; }
  Precision precision() const noexcept { return precision_; }
  const EvaluatorStats& stats() const noexcept { return stats_; }

 private:
  struct Slot;
  struct Job;
  void release() noexcept;
  void run(const Job& job, std::span<const double> positions, const SampleSink& sink);
  VkPipeline pipeline(int order);
  void record_and_submit(Slot& slot, const Job& job, std::size_t first, std::size_t count,
                         std::span<const double> positions, const VkDescriptorBufferInfo* destination);
  void deliver(Slot& slot, const SampleSink& sink);
  Job make_job(double a, double b, std::size_t total, bool explicit_positions, int order,
               std::optional<Extrapolation> mode) const;

  const Context* context_;
  Precision precision_;
  EvaluatorOptions options_;
  int degree_;
  std::size_t dimension_;
  std::size_t intervals_;
  double domain_a_, domain_b_;
  bool periodic_;
  Extrapolation default_mode_;
  std::size_t real_size_;
  std::size_t chunk_samples_ = 0;
  Buffer knots_, coefficients_;
  VkShaderModule module_ = VK_NULL_HANDLE;
  VkDescriptorSetLayout set_layout_ = VK_NULL_HANDLE;
  VkPipelineLayout pipeline_layout_ = VK_NULL_HANDLE;
  VkDescriptorPool descriptor_pool_ = VK_NULL_HANDLE;
  VkCommandPool command_pool_ = VK_NULL_HANDLE;
  std::map<int, VkPipeline> pipelines_;  // by derivative order
  std::vector<std::unique_ptr<Slot>> slots_;
  std::vector<double> converted_;  // f32 chunk values as doubles
  EvaluatorStats stats_;
};

}  // namespace bspline::vulkan
