// Evaluates a spline on a Vulkan device: the knots and coefficients are uploaded once, then
// samples are computed by shaders/evaluate.comp in chunks that respect the device's limits
// (maxStorageBufferRange, maxComputeWorkGroupCount) and stream to the caller in order, the
// copy-out of one chunk overlapping the compute of the next. Memory stays bounded whatever
// the number of samples.
#pragma once

#include <vulkan/vulkan.h>

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <vector>

#include "bspline/spline.hpp"
#include "bspline/vulkan/context.hpp"

namespace bspline::vulkan {

enum class Precision { f32, f64 };

struct EvaluatorOptions {
  std::size_t chunk_samples = 0;      // 0: as large as the limits and `chunk_bytes` allow
  std::size_t chunk_bytes = 8 << 20;  // per output buffer (two are in flight)
  std::uint32_t workgroup_size = 64;
  // Consecutive samples one invocation evaluates; 0: 512 on CPU devices (lavapipe), 32 elsewhere.
  std::uint32_t samples_per_invocation = 0;
};

// Receives consecutive chunks, in order: the index of the chunk's first sample and its values
// (count x dimension, row-major, as doubles whatever the precision).
using SampleSink = std::function<void(std::size_t first, std::span<const double> values)>;
// The same as floats: with Precision::f32 the device's own results, handed over without a
// copy (converted from doubles with Precision::f64).
using FloatSampleSink = std::function<void(std::size_t first, std::span<const float> values)>;

struct EvaluatorStats {
  double pipeline_seconds = 0;     // creating compute pipelines (first use of a derivative order)
  double first_chunk_seconds = 0;  // from the last job's start to its first chunk delivered
  std::size_t chunks = 0;          // in the last job
  std::size_t memory_retries = 0;  // chunk sizes halved because the device ran out of memory
};

// How samples lie in a device buffer written by record() (and by Batch):
// - packed: sample i's d values at elements i*d .. i*d+d-1 (a vertex attribute of d floats);
// - std430: at element i*stride with stride 1, 2, 4, 4 for d = 1, 2, 3, 4: what a shader reads
//   as `layout(std430) readonly buffer P { vec3 p[]; }` (vec3 padded to 16 bytes), or a vertex
//   attribute with that stride. Dimensions above 4 are packed only.
// With tangents, the first derivatives follow the positions, in the same layout.
enum class Layout { packed, std430 };

// Elements (floats or doubles) from one sample to the next.
std::size_t stride_elements(Layout layout, std::size_t dimension);

// Where record() put its samples, in bytes from the start of the caller's buffer.
struct Placement {
  VkDeviceSize positions = 0;  // the first sample's first value
  VkDeviceSize tangents = 0;   // the first tangent (0 without tangents)
  VkDeviceSize stride = 0;     // from one sample to the next
  VkDeviceSize end = 0;        // one past the last byte written
};

struct RecordTarget {
  VkBuffer buffer = VK_NULL_HANDLE;  // with VK_BUFFER_USAGE_STORAGE_BUFFER_BIT
  VkDeviceSize offset = 0;           // a multiple of the value size (4 for f32, 8 for f64)
  Layout layout = Layout::std430;
  bool tangents = false;  // also f' after the positions (derivative order 0 only)
};

// A stage and access of the caller's use of the buffer, for a barrier record() adds.
struct Barrier {
  VkPipelineStageFlags stage = 0;
  VkAccessFlags access = 0;
};
// before: the caller's earlier use of the range (e.g. the last frame's vertex reads), ordered
// before the compute writes; after: the caller's next use (e.g. VK_PIPELINE_STAGE_VERTEX_INPUT_BIT
// with VK_ACCESS_VERTEX_ATTRIBUTE_READ_BIT), ordered after them. Without them the caller
// records both: src VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT / VK_ACCESS_SHADER_WRITE_BIT after.
struct RecordBarriers {
  std::optional<Barrier> before;
  std::optional<Barrier> after;
};

namespace detail {
struct TestingAccess;  // tests' and benchmarks' knobs (host/testing), not part of the API
}  // namespace detail

class Evaluator {
 public:
  // Uploads the spline. Throws VulkanError(unsupported) for f64 on a device without
  // shaderFloat64, and VulkanError for any failed Vulkan call.
  Evaluator(const Context& context, const Spline& spline, Precision precision, EvaluatorOptions options = {});
  Evaluator(Evaluator&&) noexcept;
  Evaluator& operator=(Evaluator&&) noexcept;
  ~Evaluator();

  // d^order f / dt^order at `count` samples a + i (b - a) / (count - 1) (numpy.linspace's rule,
  // exactly b last), streamed to sink. Extrapolation as on the CPU (default: the spline's);
  // Extrapolation::error refuses (bspline::Error(domain)) before any work.
  void evaluate_uniform(std::size_t count, double a, double b, int order, std::optional<Extrapolation> mode,
                        const SampleSink& sink);
  void evaluate_uniform(std::size_t count, double a, double b, int order, std::optional<Extrapolation> mode,
                        const FloatSampleSink& sink);
  // The same at explicit positions.
  void evaluate_at(std::span<const double> t, int order, std::optional<Extrapolation> mode, const SampleSink& sink);
  void evaluate_at(std::span<const double> t, int order, std::optional<Extrapolation> mode,
                   const FloatSampleSink& sink);
  // What evaluate_uniform and evaluate_at refuse before any work (the order, the mode, and in
  // float32 what it cannot carry: values beyond its range, say), thrown without evaluating:
  // Error(parameter) or Error(domain). Lets a caller settle a job before it writes anything.
  void check_uniform(std::size_t count, double a, double b, int order, std::optional<Extrapolation> mode) const;
  void check_at(std::span<const double> t, int order, std::optional<Extrapolation> mode) const;
  // Collects evaluate_at into a vector (t.size() x dimension).
  std::vector<double> evaluate_at(std::span<const double> t, int order = 0, std::optional<Extrapolation> mode = {});

  // Records the uniform samples of evaluate_uniform into the caller's command buffer, written
  // into target.buffer as `Placement` says, with the barriers asked for. One dispatch: count <=
  // chunk_samples(). Nothing is allocated per call except, once per distinct (buffer, offset,
  // size), a descriptor set that later calls reuse; call forget(buffer) before destroying a
  // buffer recorded into (once its command buffers have completed). The command buffer must
  // be in the recording state, outside a render pass; it must complete before this evaluator
  // is destroyed. Throws Error(parameter) for tangents with order != 0 or a misaligned offset.
  Placement record(VkCommandBuffer command, const RecordTarget& target, std::size_t count, double a, double b,
                   int order = 0, std::optional<Extrapolation> mode = {}, const RecordBarriers& barriers = {});
  // Where record() would put `count` samples (no Vulkan calls).
  Placement placement(const RecordTarget& target, std::size_t count) const;
  void forget(VkBuffer buffer);

  // record() on the evaluator's own command buffer, submitted and waited for: the samples are
  // then available to any later use of the buffer on this device or the host.
  void evaluate_uniform_into(VkBuffer buffer, VkDeviceSize offset, std::size_t count, double a, double b, int order = 0,
                             std::optional<Extrapolation> mode = {}, Layout layout = Layout::packed);

  // The most samples one chunk (and one record()) takes.
  std::size_t chunk_samples() const noexcept;
  // The samples one invocation evaluates (EvaluatorOptions::samples_per_invocation, resolved).
  std::uint32_t samples_per_invocation() const noexcept;
  Precision precision() const noexcept;
  std::size_t dimension() const noexcept;
  const EvaluatorStats& stats() const noexcept;

 private:
  friend struct detail::TestingAccess;
  struct Impl;
  explicit Evaluator(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace bspline::vulkan
