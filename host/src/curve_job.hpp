// One curve's request settled against its spline, the only place the Vulkan side checks order,
// range, mode and layout; the record the shader reads is made from it (record_of), and the
// specialization constants from a dispatch's jobs (specialization).
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>

#include "bspline/spline.hpp"
#include "bspline/vulkan/evaluator.hpp"
#include "curve_record.hpp"
#include "device_splines.hpp"

namespace bspline::vulkan::detail {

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

// The spline the shader evaluates for a job: float64 the curve itself and the order (the
// shader differences, as the CPU does); float32 the spline of f^(order), of degree n - order
// (shaders/interface.h), at order 0.
struct ShaderSpline {
  int degree = 0, order = 0;
  Window window;  // of the coefficient buffer to bind (device_splines.hpp); the bases count from it
  std::size_t knot_base = 0, coefficient_base = 0;
  std::size_t tangent_coefficient_base = 0;  // float32 with tangents: f''s
  std::size_t end_base = 0;                  // float32: the end pieces (shaders/interface.h)
};

struct CurveJob {
  const DeviceCurve* curve = nullptr;
  ShaderSpline shader;
  std::size_t samples = 0;
  double range_a = 0, range_b = 0, step = 0;  // the uniform grid (0 with explicit positions)
  bool explicit_positions = false;
  std::uint32_t mode = BSPLINE_MODE_EXTEND;  // Extrapolation::error is checked here, then extends
  std::uint32_t lattice = 0;                 // float32 grids at the double t: their flags (interface.h)
  CurvePlacement placement;
};

// Settles `request` for `curve` in `precision`: bspline::check_sampling (order, mode, and under
// Extrapolation::error the grid's ends or every position), tangents only with order 0, and in
// float32 what it cannot carry (values or positions beyond float's range, knots closer than
// float resolves, periodic samples millions of periods away). Throws Error(parameter) or
// Error(domain), in the library's words.
CurveJob make_curve_job(const DeviceCurve& curve, const SampleRequest& request, int order,
                        std::optional<Extrapolation> mode, bool tangents, Precision precision);

// The record of `job` in the shader's precision for a dispatch whose samples start at index
// `first` of the job (float32 places its grid from there).
template <typename Real>
CurveRecord<Real> record_of(const CurveJob& job, std::size_t first);

// float32's explicit positions: the pairs of t - origin (float64: t), written to `to`.
void copy_positions(Precision precision, double origin, std::span<const double> t, void* to);

// What a dispatch is specialized for, beyond its jobs.
struct DispatchShape {
  bool tangents = false, batch = false, cpu_device = false;
  bool scalar_layout = false;  // the device has scalarBlockLayout enabled (packed vec3 stores)
  std::int32_t workgroup = 64, run = 1, lanes = 1;
  std::size_t dispatch_samples = 0;  // the dispatch's sample indices (a batch's with its gaps)
  std::size_t target_base = 0;       // element index of the target in the bound output range
};
// The specialization constants for `jobs` (one, or a batch's) with `shape`.
Specialization specialization(std::span<const CurveJob> jobs, const DispatchShape& shape);
// `constants` (made for a target at element 0) for a dispatch into a target at element
// `target_base`: without vector stores where that base breaks their alignment.
Specialization at_target(Specialization constants, std::size_t target_base);
// Their RUN: shape.run, shortened on CPU devices where an invocation's loops would pass
// lavapipe's limit of loop iterations (see curve_job.cpp).
std::int32_t job_run(std::span<const CurveJob> jobs, const DispatchShape& shape);

// The shader's LANES: invocations that interleave their runs (see shaders/evaluate.comp), the
// device's subgroup size where it divides the workgroup and the job has at least that many
// samples per knot interval (uniform grids on CPU devices: 8 times as many); else 1. Sparser,
// a lane's every sample would lie in another span.
std::int32_t interleaved_lanes(std::uint32_t subgroup_size, std::uint32_t workgroup_size, std::size_t samples,
                               std::size_t intervals, bool cpu_device, bool uniform_grid);

}  // namespace bspline::vulkan::detail
