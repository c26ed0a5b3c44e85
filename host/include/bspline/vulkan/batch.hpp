// Many splines in shared device buffers, evaluated in one dispatch: e.g. thousands of animation
// curves of different degree and dimension, each with its own sample count and range. A plan
// fixes the requests and their layout once (its table is uploaded once); recording it every
// frame then allocates nothing.
#pragma once

#include <vulkan/vulkan.h>

#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <vector>

#include "bspline/spline.hpp"
#include "bspline/vulkan/context.hpp"
#include "bspline/vulkan/evaluator.hpp"

namespace bspline::vulkan {

// One curve's samples: `count` uniform samples over [a, b] (default: its domain), both ends
// included, numpy.linspace's rule.
struct CurveRequest {
  std::size_t count = 0;
  std::optional<double> a, b;
};

// Where each curve's samples lie, in bytes from the start of the target (record) or in values
// from the start of the result (Batch::evaluate, packed doubles).
struct BatchPlacement {
  std::vector<VkDeviceSize> positions;  // per curve: its first sample's first value
  std::vector<VkDeviceSize> tangents;   // per curve: its first tangent (empty without tangents)
  std::vector<VkDeviceSize> stride;     // per curve: from one sample to the next
  VkDeviceSize end = 0;                 // one past the last byte (or value) written
};

class Batch;

// A fixed set of requests for one Batch: layout, derivative order and extrapolation. Movable;
// must not outlive its Batch, and must not be destroyed while a command buffer that recorded
// it is pending.
class BatchPlan {
 public:
  BatchPlan(BatchPlan&&) noexcept;
  BatchPlan& operator=(BatchPlan&&) noexcept;
  ~BatchPlan();

  // Offsets relative to the target's offset (add it for absolute positions).
  const BatchPlacement& placement() const noexcept;
  std::size_t samples() const noexcept;

 private:
  friend class Batch;
  struct State;
  explicit BatchPlan(std::unique_ptr<State> state);
  std::unique_ptr<State> state_;
};

class Batch {
 public:
  // Uploads every spline (knots and coefficients into two shared buffers). Throws as
  // Evaluator's constructor does, and Error(parameter) for an empty batch.
  Batch(const Context& context, std::span<const Spline> splines, Precision precision, EvaluatorOptions options = {});
  Batch(Batch&&) noexcept;
  Batch& operator=(Batch&&) noexcept;
  ~Batch();

  std::size_t size() const noexcept;

  // One request per spline, in the splines' order. Layout as for Evaluator::record (each
  // curve's block starts aligned to its stride); tangents only with order 0. Throws
  // Error(parameter) for a wrong number of requests, a mode the curve cannot take (periodic on
  // an open curve), tangents with order != 0, or more samples or bytes than one dispatch can
  // take; Error(domain) under Extrapolation::error for a range outside a curve's domain. The
  // messages of one curve's problems start "curve <index>: ".
  BatchPlan plan(std::span<const CurveRequest> requests, Layout layout = Layout::std430, bool tangents = false,
                 int order = 0, std::optional<Extrapolation> mode = {});

  // Records the plan's single dispatch into the caller's command buffer, writing target
  // (buffer, offset: a multiple of the value size) as plan.placement() says, with the barriers
  // asked for (see RecordBarriers). The command buffer must be recording, outside a render
  // pass. Call forget(buffer) before destroying a buffer recorded into.
  void record(VkCommandBuffer command, BatchPlan& plan, VkBuffer buffer, VkDeviceSize offset = 0,
              const RecordBarriers& barriers = {});
  void forget(VkBuffer buffer);

  // record() on the batch's own command buffer, submitted and waited for: the samples are then
  // in `buffer` for any later use on this device or the host.
  void evaluate_into(BatchPlan& plan, VkBuffer buffer, VkDeviceSize offset = 0);

  // The plan's samples in one dispatch on the batch's own queue, as doubles: curve i's
  // samples are `values[placement.positions[i] + s * d_i + k]` (packed, placement in values).
  std::vector<double> evaluate(std::span<const CurveRequest> requests, int order = 0,
                               std::optional<Extrapolation> mode = {}, BatchPlacement* placement = nullptr);

  double pipeline_seconds() const noexcept;
  // The samples one invocation evaluates (EvaluatorOptions::samples_per_invocation, resolved).
  std::uint32_t samples_per_invocation() const noexcept;

 private:
  friend struct BatchPlan::State;  // a plan points to its batch
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace bspline::vulkan
