#include "curve_job.hpp"

#include <algorithm>
#include <string>

#include "bspline/error.hpp"

namespace bspline::vulkan::detail {
namespace {

// The shader's WALK (knots a run steps past before it searches): 32 for uniform grids with at
// least a sample per four intervals, which skip a few knots where the knots are irregular; 1
// for sparser grids and explicit positions, which may jump anywhere.
std::int32_t walk_knots(bool explicit_positions, std::size_t samples, std::size_t intervals) {
  return explicit_positions || samples * 4 < intervals ? 1 : 32;
}

// The shader's WIDE_INDEX: 0 where every sample index fits in a uint below 0xffffffff (all bits
// set being the shader's "none"), else 1.
std::int32_t wide_index(std::size_t samples) { return samples > 0xffffffffu ? 1 : 0; }

// Whether a single-curve job takes evaluate.comp's VEC4_BLOCKS module, where each lane takes 4
// consecutive samples and stores them as one vector, which halves lavapipe's cost of storing:
// only for what it handles (d = 1, no tangents, an increasing uniform grid inside the domain,
// values packed from an element index that is a multiple of 4, interleaved lanes, runs of
// whole blocks); only on CPU devices, whose lanes are a SIMD vector's (a GPU's subgroup stores
// neighbouring values in one transaction already); and only for dense jobs (at least 2 windows
// of 4 x lanes samples per knot interval), where a window seldom holds two knots.
bool vec4_blocks(const CurveJob& job, const DispatchShape& shape) {
  const DeviceCurve& curve = *job.curve;
  const bool form = !shape.batch && !shape.tangents && !job.explicit_positions && curve.dimension == 1 &&
                    job.placement.stride == 1 && (shape.target_base + job.placement.output_base) % 4 == 0 &&
                    shape.lanes > 1 && shape.run % 4 == 0;
  const bool grid =
      job.range_a < job.range_b && job.range_a >= curve.domain.begin && job.range_b <= curve.domain.end;
  const bool dense = job.samples >= 8 * static_cast<std::size_t>(shape.lanes) * curve.intervals;
  return shape.cpu_device && form && grid && dense;
}

}  // namespace

CurveJob make_curve_job(const DeviceCurve& curve, const SampleRequest& request, int order,
                        std::optional<Extrapolation> mode, bool tangents) {
  if (tangents && order != 0) {
    throw Error(ErrorKind::parameter,
                "tangents come with the positions (derivative order 0), not order " + std::to_string(order));
  }
  CurveJob job;
  job.curve = &curve;
  job.explicit_positions = request.positions.has_value();
  job.samples = job.explicit_positions ? request.positions->size() : request.count;
  const double ends[2] = {request.a, request.b};
  const std::span<const double> checked =
      job.explicit_positions ? *request.positions : std::span<const double>(ends, job.samples > 0 ? 2 : 0);
  const Extrapolation how = check_sampling(curve.domain, order, mode, checked);
  job.mode = how == Extrapolation::error ? BSPLINE_MODE_EXTEND : static_cast<std::uint32_t>(how);
  if (!job.explicit_positions) {
    job.range_a = request.a;
    job.range_b = request.b;
    job.step = job.samples > 1 ? (request.b - request.a) / static_cast<double>(job.samples - 1) : 0.0;
  }
  job.placement.stride = curve.dimension;
  return job;
}

template <typename Real>
CurveRecord<Real> record_of(const CurveJob& job) {
  const DeviceCurve& curve = *job.curve;
  const std::uint64_t last = job.samples > 1 ? job.samples - 1 : ~std::uint64_t{0};
  CurveRecord<Real> r{};
  r.range_a = static_cast<Real>(job.range_a);
  r.range_b = static_cast<Real>(job.range_b);
  r.step = static_cast<Real>(job.step);
  r.domain_a = static_cast<Real>(curve.domain.begin);
  r.domain_b = static_cast<Real>(curve.domain.end);
  r.degree = static_cast<std::uint32_t>(curve.degree);
  r.dimension = static_cast<std::uint32_t>(curve.dimension);
  r.intervals = static_cast<std::uint32_t>(curve.intervals);
  r.knot_base = static_cast<std::uint32_t>(curve.knot_base);
  r.coefficient_base = static_cast<std::uint32_t>(curve.coefficient_base);
  r.periodic = curve.domain.periodic ? 1u : 0u;
  r.extrapolation = job.mode;
  r.output_base = static_cast<std::uint32_t>(job.placement.output_base);
  r.stride = static_cast<std::uint32_t>(job.placement.stride);
  r.tangent_base = static_cast<std::uint32_t>(job.placement.tangent_base);
  r.sample_start = static_cast<std::uint32_t>(job.placement.sample_start);
  r.samples = static_cast<std::uint32_t>(job.samples);
  r.last_lo = static_cast<std::uint32_t>(last);
  r.last_hi = static_cast<std::uint32_t>(last >> 32);
  return r;
}
template CurveRecord<float> record_of<float>(const CurveJob&);
template CurveRecord<double> record_of<double>(const CurveJob&);

Specialization specialization(std::span<const CurveJob> jobs, const DispatchShape& shape) {
  const DeviceCurve& first = *jobs.front().curve;
  bool one_degree = true, one_dimension = true, one_mode = true, any_explicit = false, any_periodic = false;
  int max_degree = 1;
  std::size_t max_dimension = 1, samples = 0, intervals = 0;
  for (const CurveJob& job : jobs) {
    one_degree = one_degree && job.curve->degree == first.degree;
    one_dimension = one_dimension && job.curve->dimension == first.dimension;
    one_mode = one_mode && job.mode == jobs.front().mode;
    any_explicit = any_explicit || job.explicit_positions;
    any_periodic = any_periodic || job.curve->domain.periodic;
    max_degree = std::max(max_degree, job.curve->degree);
    max_dimension = std::max(max_dimension, job.curve->dimension);
    samples += job.samples;
    intervals += job.curve->intervals;
  }
  Specialization s;
  s.degree = one_degree ? first.degree : 0;
  s.dimension = one_dimension ? static_cast<std::int32_t>(first.dimension) : 0;
  s.derivative = shape.order;
  s.workgroup = shape.workgroup;
  s.run = shape.run;
  s.max_degree = max_degree;
  s.max_dimension = static_cast<std::int32_t>(max_dimension);
  s.batch = shape.batch ? 1 : 0;
  s.tangents = shape.tangents ? 1 : 0;
  s.lanes = shape.lanes;
  s.explicit_positions = any_explicit ? 1 : 0;
  // Uniform grids, the dense jobs, get a pipeline per mode (lavapipe would run every mode's
  // code otherwise); explicit t reads the mode (a pipeline per mode would multiply pipelines).
  s.extrapolation = one_mode && !any_explicit ? static_cast<std::int32_t>(jobs.front().mode) : -1;
  s.walk = walk_knots(any_explicit, samples, intervals);
  s.wide_index = wide_index(shape.dispatch_samples);
  s.any_periodic = any_periodic ? 1 : 0;
  s.vec4_blocks = jobs.size() == 1 && vec4_blocks(jobs.front(), shape) ? 1 : 0;
  return s;
}

std::int32_t interleaved_lanes(std::uint32_t subgroup_size, std::uint32_t workgroup_size, std::size_t samples,
                               std::size_t intervals) {
  const bool dense = samples >= static_cast<std::size_t>(subgroup_size) * intervals;
  return dense && subgroup_size > 1 && workgroup_size % subgroup_size == 0 ? static_cast<std::int32_t>(subgroup_size)
                                                                           : 1;
}

}  // namespace bspline::vulkan::detail
