// One curve's request settled against its spline, the only place the Vulkan side checks order,
// range, mode and layout; the record the shader reads is made from it (record_of), and the
// specialization constants from a dispatch's jobs (specialization).
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>

#include "bspline/spline.hpp"
#include "curve_record.hpp"

namespace bspline::vulkan::detail {

// A spline as the device holds it: its shape and where its knots and coefficients start in the
// shared buffers.
struct DeviceCurve {
  int degree = 0;
  std::size_t dimension = 0, intervals = 0, knot_base = 0, coefficient_base = 0;
  SamplingDomain domain;
};

// The samples asked of one curve: `count` uniform ones over [a, b] (numpy.linspace's rule), or
// the explicit `positions` (count = positions.size()).
struct SampleRequest {
  std::size_t count = 0;
  double a = 0, b = 0;
  std::optional<std::span<const double>> positions;
};

// Where a curve's samples go, in elements from the dispatch's target_base.
struct CurvePlacement {
  std::size_t output_base = 0, stride = 1, tangent_base = 0, sample_start = 0;
};

struct CurveJob {
  const DeviceCurve* curve = nullptr;
  std::size_t samples = 0;
  double range_a = 0, range_b = 0, step = 0;  // the uniform grid (0 with explicit positions)
  bool explicit_positions = false;
  std::uint32_t mode = BSPLINE_MODE_EXTEND;  // Extrapolation::error is checked here, then extends
  CurvePlacement placement;
};

// Settles `request` for `curve`: bspline::check_sampling (order, mode, and under
// Extrapolation::error the grid's ends or every position), and tangents only with order 0.
// Throws Error(parameter) or Error(domain), in the library's words.
CurveJob make_curve_job(const DeviceCurve& curve, const SampleRequest& request, int order,
                        std::optional<Extrapolation> mode, bool tangents);

// The record of `job` in the shader's precision.
template <typename Real>
CurveRecord<Real> record_of(const CurveJob& job);

// What a dispatch is specialized for, beyond its jobs.
struct DispatchShape {
  int order = 0;
  bool tangents = false, batch = false, cpu_device = false;
  std::int32_t workgroup = 64, run = 1, lanes = 1;
  std::size_t dispatch_samples = 0;  // the dispatch's sample indices (a batch's with its gaps)
  std::size_t target_base = 0;       // element index of the target in the bound output range
};
// The specialization constants for `jobs` (one, or a batch's) with `shape`.
Specialization specialization(std::span<const CurveJob> jobs, const DispatchShape& shape);

// The shader's LANES: invocations that interleave their runs (see shaders/evaluate.comp), the
// device's subgroup size where it divides the workgroup and the job has at least that many
// samples per knot interval; else 1. Sparser, a lane's every sample would lie in another span.
std::int32_t interleaved_lanes(std::uint32_t subgroup_size, std::uint32_t workgroup_size, std::size_t samples,
                               std::size_t intervals);

}  // namespace bspline::vulkan::detail
