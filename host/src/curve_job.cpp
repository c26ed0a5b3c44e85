#include "curve_job.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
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

// The shader's RUN for a job on a CPU device. lavapipe (gallivm) stops every loop of an
// invocation once the invocation has taken 65535 loop iterations in all, and the rest of its
// samples come out wrong without a word. Its compiler unrolls the innermost loops over degrees;
// this estimate counts the other loops' iterations per sample: the sample itself (components,
// basis levels), the span steps (one after each search; on grids, by the knots a lane's next
// sample lies past, in three classes with a margin for irregular knots, so that a curve's jobs
// share few pipelines), each step's loads (coefficients, knots, widths, reciprocals) and the
// search. The run is the largest power of two (1 .. `run`) that stays under half the limit.
// A batch's curves are aligned to its runs: Batch::plan takes the same run, from job_run().
std::int32_t bounded_run(std::int32_t run, std::int32_t walk, std::int32_t lanes, int degree, std::size_t dimension,
                         bool tangents, std::size_t samples, std::size_t intervals) {
  const double n = degree, d = static_cast<double>(dimension), both = tangents ? 2.0 : 1.0;
  const double search = 2.0 * std::log2(static_cast<double>(intervals) + 1.0) + 4.0;
  const double step = (n + 1.0) * d * both + 8.0 * n + 4.0;
  const double sample = (d + n + 4.0) * both;
  const double crossed = static_cast<double>(lanes) * static_cast<double>(intervals) / std::max<double>(1.0, samples);
  const double steps = walk == 1 || crossed <= 0.25 ? 1.0 : (crossed <= 1.0 ? 2.5 : 8.5);
  const double per_sample = sample + steps * step + (walk == 1 ? search : 0.0);
  std::int32_t fitted = run;
  while (fitted > 1 && static_cast<double>(fitted) * per_sample > 32767.0) fitted /= 2;
  return fitted;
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
  const bool grid = job.range_a < job.range_b && job.range_a >= curve.domain.begin && job.range_b <= curve.domain.end;
  const bool dense = job.samples >= 8 * static_cast<std::size_t>(shape.lanes) * curve.intervals;
  return shape.cpu_device && form && grid && dense;
}

// The shader's VECTOR_STORE where every curve has d = 2, 3 or 4 components: the values per
// element of a vector view of the output whose elements hold the samples' values (2, 4: d's
// vectors; for d = 3, 4: vec3 padded to vec4, std430's, and 3: packed vec3, which needs
// scalarBlockLayout), where each sample's values start at a multiple of it (each curve's output
// and tangent bases and its stride; the target's, at_target). lavapipe stores a vector's
// components in one pass over a SIMD vector's lanes, which for d = 3 costs about a third of
// three passes. Else 0: one store per value.
std::int32_t vector_store(std::span<const CurveJob> jobs, const DispatchShape& shape, bool one_dimension) {
  const std::size_t d = jobs.front().curve->dimension;
  if (!one_dimension || d < 2 || d > 4) return 0;
  auto aligned = [&](std::size_t width) {
    return std::all_of(jobs.begin(), jobs.end(), [&](const CurveJob& job) {
      const CurvePlacement& p = job.placement;
      return p.output_base % width == 0 && p.stride % width == 0 && (!shape.tangents || p.tangent_base % width == 0);
    });
  };
  const std::size_t first = d == 3 ? 4 : d;
  if (aligned(first)) return static_cast<std::int32_t>(first);
  return d == 3 && shape.scalar_layout && aligned(3) ? 3 : 0;
}

// The spline the shader evaluates (ShaderSpline): float32 takes f^(order)'s, and for orders
// above n the zero spline of degree 0 over the real knots.
ShaderSpline shader_spline(const DeviceCurve& curve, int order, bool tangents, Precision precision) {
  if (precision == Precision::f64) {
    return {.degree = curve.degree,
            .order = order,
            .window = curve.windows[0],
            .knot_base = curve.knot_base,
            .coefficient_base = curve.order_base[0]};
  }
  const std::size_t k = std::min(static_cast<std::size_t>(order), curve.window_count - 1);
  // Tangents bind windows 0 and 1 together (f and f'), which lie one after the other.
  const Window window = tangents ? Window{curve.windows[0].begin, curve.windows[1].end} : curve.windows[k];
  return {.degree = std::max(curve.degree - order, 0),
          .order = 0,
          .window = window,
          .knot_base = curve.knot_base + static_cast<std::size_t>(std::min(order, curve.degree)),
          .coefficient_base = curve.order_base[k] - window.begin,
          .tangent_coefficient_base = tangents ? curve.order_base[1] - window.begin : 0,
          .end_base = curve.end_base[k] - window.begin};
}

// How far the samples reach past the domain, [lowest, highest] being their range (NaN aside).
double reach_outside(const SamplingDomain& domain, double lowest, double highest) {
  return std::max({domain.begin - lowest, highest - domain.end, 0.0});
}
void sample_range(const SampleRequest& request, double& lowest, double& highest) {
  lowest = std::numeric_limits<double>::infinity();
  highest = -lowest;
  if (!request.positions) {
    lowest = std::min(request.a, request.b);
    highest = std::max(request.a, request.b);
    return;
  }
  for (double t : *request.positions) {
    if (t < lowest) lowest = t;
    if (t > highest) highest = t;
  }
}

// What float32 cannot carry, refused before any work: knots beyond its range or closer than its
// pairs resolve (2^-40 of their distance from t_0, where a position inside the interval keeps
// 8 bits), samples millions of periods from a periodic domain, and values (or the extended end

void check_float32(const DeviceCurve& curve, const SampleRequest& request, int order, Extrapolation how) {
  const auto refuse = [](const std::string& what) {
    throw Error(ErrorKind::domain, "float32 cannot carry " + what + " (float64 can)");
  };
  if (!(curve.narrowest >= 1e-30 && curve.farthest_knot <= 1e30 && curve.narrowest >= 0x1p-40 * curve.farthest_knot)) {
    refuse("knots " + format_number(curve.narrowest) + " apart up to " + format_number(curve.farthest_knot) +
           " from t_0");
  }
  double lowest = 0, highest = 0;
  sample_range(request, lowest, highest);
  if (lowest > highest) return;  // no samples, or only NaN
  const double period = curve.domain.end - curve.domain.begin;
  const double outside = reach_outside(curve.domain, lowest, highest);
  if (how == Extrapolation::periodic && outside > 0x1p20 * period) {
    refuse("t = " + format_number(outside > highest - curve.domain.end ? lowest : highest) + ", " +
           format_number(outside / period) + " periods from the domain");
  }
  const int k = std::min(order, curve.degree + 1);
  const double extended = how == Extrapolation::extend ? outside : 0.0;
  const double growth = std::pow(1.0 + extended / curve.end_width, std::max(curve.degree - order, 0));
  const double bound = curve.coefficient_bound[static_cast<std::size_t>(k)] * growth;
  if (!(bound <= 0x1p124)) {
    refuse("derivative order " + std::to_string(order) + " of this spline over [" + format_number(lowest) + ", " +
           format_number(highest) + "]: its values reach about " + format_number(bound));
  }
}

// float32 grids at the double t: the record's lattice flags (shaders/interface.h) where doubles
// are so sparse at the samples' t that rounding a grid point to double (as the CPU's
// t = i * step + a does) moves it by more than 2^-28 of the narrowest knot interval, a
// difference float's resolution inside the interval would show; 0 elsewhere, where the grid's
// points are placed from an anchor, within float's resolution of the double t. The shader then
// computes each t as the CPU does (shaders/double_grid.glsl), which takes the job's t and the
// domain in one binade [2^E, 2^(E+1)) (a, b and every knot there are multiples of q = 2^(E-52)),
// q in float's normal range, sample indices below 2^32 and the grid's and the domain's
// distances from t_0 below 2^47 q (so that their pairs are exact); elsewhere the grid's points
// stay as they are (at most q / 2 from the double t).
std::uint32_t grid_lattice(const DeviceCurve& curve, const SampleRequest& request) {
  if (request.positions || request.count < 2 || request.count > 0xffffffffu) return 0;
  const double lowest = std::min({request.a, request.b, curve.domain.begin});
  const double highest = std::max({request.a, request.b, curve.domain.end});
  if (!(lowest > 0 || highest < 0)) return 0;  // 0 in between
  const double nearest = std::min(std::abs(lowest), std::abs(highest));
  const double farthest = std::max(std::abs(lowest), std::abs(highest));
  const int exponent = std::ilogb(farthest) - std::numeric_limits<double>::digits + 1;  // of q
  if (std::ilogb(nearest) != std::ilogb(farthest) || exponent < -126 || exponent > 126) return 0;
  const double q = std::ldexp(1.0, exponent);
  if (!(q > 0x1p-27 * curve.narrowest) || !((highest - lowest) / q < 0x1p47)) return 0;
  // t_0 / q is an integer below 2^53, exactly.
  const bool odd = std::fmod(std::ldexp(curve.domain.begin, -exponent), 2.0) != 0.0;
  return static_cast<std::uint32_t>(exponent + 127) << BSPLINE_LATTICE_SHIFT | (odd ? BSPLINE_FLAG_ORIGIN_ODD : 0u);
}

// A double's 64 bits in a pair's place (low word first), for double_grid.glsl.
FloatPair bits_of(double x) {
  const auto bits = std::bit_cast<std::uint64_t>(x);
  return {std::bit_cast<float>(static_cast<std::uint32_t>(bits)),
          std::bit_cast<float>(static_cast<std::uint32_t>(bits >> 32))};
}

}  // namespace

CurveJob make_curve_job(const DeviceCurve& curve, const SampleRequest& request, int order,
                        std::optional<Extrapolation> mode, bool tangents, Precision precision) {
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
  if (precision == Precision::f32) check_float32(curve, request, order, how);
  job.mode = how == Extrapolation::error ? BSPLINE_MODE_EXTEND : static_cast<std::uint32_t>(how);
  job.shader = shader_spline(curve, order, tangents, precision);
  if (!job.explicit_positions) {
    job.range_a = request.a;
    job.range_b = request.b;
    job.step = job.samples > 1 ? (request.b - request.a) / static_cast<double>(job.samples - 1) : 0.0;
    if (precision == Precision::f32) job.lattice = grid_lattice(curve, request);
  }
  job.placement.stride = curve.dimension;
  return job;
}

template <typename Real>
CurveRecord<Real> record_of(const CurveJob& job, std::size_t first) {
  const DeviceCurve& curve = *job.curve;
  const std::uint64_t last = job.samples > 1 ? job.samples - 1 : ~std::uint64_t{0};
  CurveRecord<Real> r{};
  if constexpr (std::is_same_v<Real, double>) {
    r.range_a = job.range_a;
    r.range_b = job.range_b;
    r.step = job.step;
    r.domain_a = curve.domain.begin;
    r.domain_b = curve.domain.end;
  } else {  // relative to t_0, the grid from the dispatch's first sample on
    const double origin = curve.domain.begin;
    if (job.lattice != 0) {  // the CPU's grid, computed exactly from its doubles (from sample 0)
      r.range_a = bits_of(job.range_a - origin);
      r.step = bits_of(job.step);
    } else {
      r.range_a = pair_of(job.range_a - origin + static_cast<double>(first) * job.step);
      r.step = pair_of(job.step);
    }
    r.range_b = pair_of(job.range_b - origin);
    r.domain_a = pair_of(0.0);
    r.domain_b = pair_of(curve.domain.end - origin);
  }
  r.degree = static_cast<std::uint32_t>(job.shader.degree);
  r.dimension = static_cast<std::uint32_t>(curve.dimension);
  r.intervals = static_cast<std::uint32_t>(curve.intervals);
  r.knot_base = static_cast<std::uint32_t>(job.shader.knot_base);
  r.coefficient_base = static_cast<std::uint32_t>(job.shader.coefficient_base);
  r.tangent_coefficient_base = static_cast<std::uint32_t>(job.shader.tangent_coefficient_base);
  r.end_base = static_cast<std::uint32_t>(job.shader.end_base);
  r.flags = (curve.domain.periodic ? BSPLINE_FLAG_PERIODIC : 0u) | job.lattice;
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
template CurveRecord<float> record_of<float>(const CurveJob&, std::size_t);
template CurveRecord<double> record_of<double>(const CurveJob&, std::size_t);

void copy_positions(Precision precision, double origin, std::span<const double> t, void* to) {
  if (precision == Precision::f64) {
    std::copy(t.begin(), t.end(), static_cast<double*>(to));
    return;
  }
  FloatPair* out = static_cast<FloatPair*>(to);
  for (std::size_t i = 0; i < t.size(); ++i) out[i] = pair_of(t[i] - origin);
}

namespace {

// What specialization() and job_run() read of a dispatch's jobs.
struct JobTotals {
  bool one_degree = true, one_dimension = true, one_mode = true, any_explicit = false, any_periodic = false,
       any_lattice = false;
  int max_degree = 1;
  std::size_t max_dimension = 1, samples = 0, intervals = 0;
};

JobTotals totals_of(std::span<const CurveJob> jobs) {
  JobTotals t;
  const CurveJob& front = jobs.front();
  for (const CurveJob& job : jobs) {
    t.one_degree = t.one_degree && job.shader.degree == front.shader.degree;
    t.one_dimension = t.one_dimension && job.curve->dimension == front.curve->dimension;
    t.one_mode = t.one_mode && job.mode == front.mode;
    t.any_explicit = t.any_explicit || job.explicit_positions;
    t.any_periodic = t.any_periodic || job.curve->domain.periodic;
    t.any_lattice = t.any_lattice || job.lattice != 0;
    t.max_degree = std::max(t.max_degree, job.shader.degree);
    t.max_dimension = std::max(t.max_dimension, job.curve->dimension);
    t.samples += job.samples;
    t.intervals += job.curve->intervals;
  }
  return t;
}

std::int32_t run_of(const JobTotals& t, const DispatchShape& shape) {
  if (!shape.cpu_device) return shape.run;
  return bounded_run(shape.run, walk_knots(t.any_explicit, t.samples, t.intervals), shape.lanes, t.max_degree,
                     t.max_dimension, shape.tangents, t.samples, t.intervals);
}

}  // namespace

std::int32_t job_run(std::span<const CurveJob> jobs, const DispatchShape& shape) {
  return run_of(totals_of(jobs), shape);
}

Specialization specialization(std::span<const CurveJob> jobs, const DispatchShape& shape) {
  const DeviceCurve& first = *jobs.front().curve;
  const ShaderSpline& front = jobs.front().shader;
  const JobTotals t = totals_of(jobs);
  const auto [one_degree, one_dimension, one_mode, any_explicit, any_periodic, any_lattice, max_degree, max_dimension,
              samples, intervals] = t;
  DispatchShape fitted = shape;
  fitted.run = run_of(t, shape);
  const std::int32_t walk = walk_knots(any_explicit, samples, intervals);
  Specialization s;
  s.degree = one_degree ? front.degree : 0;
  s.dimension = one_dimension ? static_cast<std::int32_t>(first.dimension) : 0;
  s.derivative = front.order;
  s.workgroup = shape.workgroup;
  s.run = fitted.run;
  s.max_degree = max_degree;
  s.max_dimension = static_cast<std::int32_t>(max_dimension);
  s.batch = shape.batch ? 1 : 0;
  s.tangents = shape.tangents ? 1 : 0;
  s.lanes = shape.lanes;
  s.explicit_positions = any_explicit ? 1 : 0;
  // Uniform grids, the dense jobs, get a pipeline per mode (lavapipe would run every mode's
  // code otherwise); explicit t reads the mode (a pipeline per mode would multiply pipelines).
  s.extrapolation = one_mode && !any_explicit ? static_cast<std::int32_t>(jobs.front().mode) : -1;
  s.walk = walk;
  s.wide_index = wide_index(shape.dispatch_samples);
  s.any_periodic = any_periodic ? 1 : 0;
  s.vector_store = vector_store(jobs, shape, one_dimension);
  // float32 grids at the double t take the module that computes it, which has no vec4 blocks.
  s.double_grid = any_lattice && !any_explicit ? 1 : 0;
  s.vec4_blocks = jobs.size() == 1 && s.double_grid == 0 && vec4_blocks(jobs.front(), fitted) ? 1 : 0;
  return at_target(s, shape.target_base);
}

Specialization at_target(Specialization constants, std::size_t target_base) {
  if (constants.vector_store != 0 && target_base % static_cast<std::size_t>(constants.vector_store) != 0) {
    constants.vector_store = 0;
  }
  return constants;
}

std::int32_t interleaved_lanes(std::uint32_t subgroup_size, std::uint32_t workgroup_size, std::size_t samples,
                               std::size_t intervals, bool cpu_device, bool uniform_grid) {
  // An interleaved lane steps LANES samples at a time, so it changes span every few samples
  // where the grid is sparse; on a CPU device (lavapipe) every lane then runs the span step at
  // almost every sample, taken or not, which costs more than the stores interleaving saves
  // until about 8 samples a lane per interval (measured for uniform grids).
  const std::size_t per_lane = cpu_device && uniform_grid ? 8 : 1;
  const bool dense = samples >= per_lane * static_cast<std::size_t>(subgroup_size) * intervals;
  return dense && subgroup_size > 1 && workgroup_size % subgroup_size == 0 ? static_cast<std::int32_t>(subgroup_size)
                                                                           : 1;
}

}  // namespace bspline::vulkan::detail
