#version 450
// RUN consecutive samples per invocation: f^(DERIVATIVE)(t) = sum_r c_{j-n+r} N_{j-n+r}(t). The span search,
// the reciprocals and the basis triangle are the loops of core/include/bspline/span.hpp and
// basis.hpp, with the same names and the same order of operations, so the CPU is this
// shader's oracle in float64. `precise` keeps the compiler from fusing multiply-adds the CPU does
// not fuse. float32 evaluates in each span's own frame (shaders/position.glsl) and takes
// derivatives as splines of lower degree (shaders/interface.h), so DERIVATIVE is 0 there; its
// vec4 blocks (one component) take each span's Taylor piece up to degree 3, and de Boor's
// algorithm above, from the same cache (vec4_blocks.glsl).
// One curve comes from the push constants; a batch (BATCH = 1) from the curve table, each
// invocation finding its first sample's curve by bisection over the curves' sample_start
// (each curve's samples begin a run: the samples between curves are gaps, skipped).
// Built with BSPLINE_VEC4_BLOCKS (vec4_blocks.glsl), dense single curves of d = 1 store each
// lane's four consecutive samples as one vector; built with BSPLINE_SCALAR_STORES, samples of
// d = 3 may be stored as one packed vec3 (VECTOR_STORE).
#extension GL_GOOGLE_include_directive : require
#ifdef BSPLINE_SCALAR_STORES
#extension GL_EXT_scalar_block_layout : require
#endif
#include "common.glsl"

// 0 for DEGREE or DIMENSION: each curve's own (batches that mix them), up to the MAX_ bounds.
layout(constant_id = BSPLINE_SPEC_DEGREE) const int DEGREE = 3;
layout(constant_id = BSPLINE_SPEC_DIMENSION) const int DIMENSION = 1;
layout(constant_id = BSPLINE_SPEC_DERIVATIVE) const int DERIVATIVE = 0;
// Consecutive samples per invocation (the host sets 512 on CPU devices, 32 on GPUs): like the
// CPU loop, a run reuses its span's knots and reciprocals and steps to the next span, which on
// SIMD-on-CPU devices (lavapipe) saves most of the gathers.
layout(constant_id = BSPLINE_SPEC_RUN) const int RUN = 1;
layout(constant_id = BSPLINE_SPEC_MAX_DEGREE) const int MAX_DEGREE = 3;
layout(constant_id = BSPLINE_SPEC_MAX_DIMENSION) const int MAX_DIMENSION = 1;
layout(constant_id = BSPLINE_SPEC_BATCH) const int BATCH = 0;
layout(constant_id = BSPLINE_SPEC_TANGENTS) const int TANGENTS = 0;  // 1: also f' (DERIVATIVE = 0), at tangent_base
// Invocations that interleave their runs: lane l of a team of LANES takes samples l, l + LANES,
// ... of the team's LANES * RUN consecutive ones. With LANES the device's SIMD width (its
// subgroup size), the lanes of one SIMD vector evaluate neighbouring samples, which share a
// span and leave it together. 1: each invocation takes RUN consecutive samples.
layout(constant_id = BSPLINE_SPEC_LANES) const int LANES = 1;
layout(constant_id = BSPLINE_SPEC_EXPLICIT) const int EXPLICIT = 0;  // 1: t from positions[], 0: the uniform grid
// The extrapolation mode of every sample (EXTEND .. PERIODIC), or -1: each curve's own (batches,
// and explicit positions). A specialization for uniform grids, because lavapipe runs every
// mode's code for every sample otherwise.
layout(constant_id = BSPLINE_SPEC_EXTRAPOLATION) const int EXTRAPOLATION = -1;
// Knots a run may step past (next_span) without a sample in them before it searches instead.
// On lavapipe a lane that leaves the span loop to search idles until the vector's other lanes
// leave it too, so sorted grids that skip a few knots (irregular knots) walk; the host sets 1
// (search after one step) for explicit positions and sparse grids.
layout(constant_id = BSPLINE_SPEC_WALK) const int WALK = 1;
// 1 where a job's sample indices may pass 2^32 - 1 (64-bit indices, as two uints); 0: they fit
// in one uint, and each sample skips the high word's carry, conversion and comparison.
layout(constant_id = BSPLINE_SPEC_WIDE_INDEX) const int WIDE_INDEX = 1;
// 0 where no curve is periodic: the seam's comparison (t_m takes t_0's value) is left out.
layout(constant_id = BSPLINE_SPEC_ANY_PERIODIC) const int ANY_PERIODIC = 1;
// Where DIMENSION is 2, 3 or 4 and each sample's values (and tangents) start at a multiple of
// it: the values per element of the output's vector view that stores a sample's values as one
// vector (lavapipe stores a vector's components in one pass over the lanes, not one pass each):
// values2, values4, and for d = 3 values3 (packed, 3: the module built with
// BSPLINE_SCALAR_STORES, for scalarBlockLayout; without it, 3 is 0) or values3_std430 (4).
// 0: one store per value.
layout(constant_id = BSPLINE_SPEC_VECTOR_STORE) const int VECTOR_STORE = 0;
#ifdef BSPLINE_SCALAR_STORES
const int STORE_WIDTH = VECTOR_STORE;
#else
const int STORE_WIDTH = VECTOR_STORE == 3 ? 0 : VECTOR_STORE;
#endif
// VEC4_BLOCKS (the module built with BSPLINE_VEC4_BLOCKS): each lane takes BLOCK consecutive
// samples of its team's window of BLOCK * LANES and stores them as one vector (values4), which
// lavapipe writes in one pass over the lanes instead of BLOCK. A window whose samples lie in two
// neighbouring spans is evaluated in one pass, each sample taking its span's cached data
// (evaluate_block); other windows one sample at a time. The host picks this module for one
// curve, d = 1, an increasing uniform grid inside the domain, and dense samples, on CPU
// devices. A define, not a specialization constant: lavapipe spends about 35 ms of each
// pipeline's creation on the block code even where a constant leaves it out.
// float32 evaluates its end spans' pieces in Taylor form (near_an_end).
#ifdef BSPLINE_FLOAT64
const bool TAYLOR_ENDS = false;
#else
const bool TAYLOR_ENDS = true;
#endif
#ifdef BSPLINE_VEC4_BLOCKS
const int VEC4_BLOCKS = 1;
#else
const int VEC4_BLOCKS = 0;
#endif
const int BLOCK = 4;

#ifndef BSPLINE_FLOAT64
#include "pairs.glsl"
#include "double_grid.glsl"
#endif
#include "span_cache.glsl"
#include "position.glsl"

// Curve `index` of a batch's table, or the push constants' one curve.
CurveRecord load_curve(uint index) {
  if (BATCH == 0) return job.curve;
  return curves[index];
}

// The batch curve holding dispatch sample g of this workgroup: the last one whose
// sample_start <= g, between the workgroup's first curve and the next workgroup's.
uint curve_of(uint g) {
  uint lo = group_first_curve[gl_WorkGroupID.x];
  uint hi = min(group_first_curve[gl_WorkGroupID.x + 1u] + 1u, job.curves);
  while (hi - lo > 1u) {
    const uint mid = lo + (hi - lo) / 2u;
    if (curves[mid].sample_start <= g) {
      lo = mid;
    } else {
      hi = mid;
    }
  }
  return lo;
}

// One past the batch curve's last sample (none for one curve: the largest uint). The host
// starts each curve at a run's first sample, so the samples between two curves are gaps.
uint curve_end(CurveRecord curve) { return BATCH != 0 ? curve.sample_start + curve.samples : 0xffffffffu; }

// The dispatch sample that is an invocation's s-th (first_sample: its first, from
// first_sample_of_invocation): LANES apart, or with VEC4_BLOCKS, BLOCK consecutive ones of each
// window of BLOCK * LANES (lane l's from l * BLOCK).
uint sample_of(uint first_sample, int s) {
  if (VEC4_BLOCKS == 0) return first_sample + uint(s * LANES);
  const uint lane = gl_LocalInvocationID.x % uint(LANES);
  return first_sample + lane * uint(BLOCK - 1) + uint(s / BLOCK) * uint(BLOCK * LANES) + uint(s % BLOCK);
}

// How many of an invocation's samples (sample_of) lie before `end`, at most RUN.
int samples_before(uint first_sample, uint end) {
  if (VEC4_BLOCKS == 0) {
    return end <= first_sample ? 0 : int(min(uint(RUN), (end - first_sample + uint(LANES) - 1u) / uint(LANES)));
  }
  const uint lane = gl_LocalInvocationID.x % uint(LANES);
  const uint team = first_sample - lane;
  if (end <= team) return 0;
  const uint window = uint(BLOCK * LANES);
  const uint whole = (end - team) / window;
  const int part = clamp(int((end - team) % window) - int(lane) * BLOCK, 0, BLOCK);
  return whole >= uint(RUN / BLOCK) ? RUN : min(RUN, int(whole) * BLOCK + part);
}

// basis_functions(): the triangle for x in the span of the cache `next` picks, value levels then
// derivative levels. With TANGENTS, T gets the first derivatives' basis: float64 runs the last
// level both ways (N the values, T the derivatives of the same functions); float32 keeps the
// degree n - 1 functions of the level before, which f' takes with its own coefficients.
void basis_functions(REAL x, int n, bool next, precise out REAL N[BASIS], precise out REAL T[BASIS]) {
  N[0] = REAL(1);
  const int value_levels = n - DERIVATIVE;
  for (int p = 1; p <= MAX_DEGREE; ++p) {
    if (p > n) continue;
    const int level = p * (p - 1) / 2;
    if (TANGENTS != 0 && p == n) {
#ifdef BSPLINE_FLOAT64
      precise REAL saved = REAL(0);
      for (int r = 0; r < MAX_DEGREE; ++r) {
        if (r >= p) continue;
        precise REAL temp = REAL(p) * N[r] * cached_inverse(next, level + r);
        T[r] = saved - temp;
        saved = temp;
      }
      T[p] = saved;
#else
      for (int r = 0; r < MAX_DEGREE; ++r) {
        if (r < p) T[r] = N[r];
      }
#endif
    }
    precise REAL saved = REAL(0);
    if (p <= value_levels) {
      for (int r = 0; r < MAX_DEGREE; ++r) {
        if (r >= p) continue;
        precise REAL temp = N[r] * cached_inverse(next, level + r);
        N[r] = saved + (cached_knot(next, n + r) - x) * temp;
        saved = (x - cached_knot(next, n + r - p)) * temp;
      }
    } else {
      for (int r = 0; r < MAX_DEGREE; ++r) {
        if (r >= p) continue;
        precise REAL temp = REAL(p) * N[r] * cached_inverse(next, level + r);
        N[r] = saved - temp;
        saved = temp;
      }
    }
    N[p] = saved;
  }
}

// Component k of f' from basis_functions' T: float64 the spline's coefficients, float32 those
// of f' (n of them, over the degree n - 1 functions).
REAL tangent_sum(int n, int d, int k, REAL T[BASIS]) {
  precise REAL tangent = REAL(0);
  for (int r = 0; r <= MAX_DEGREE; ++r) {
#ifdef BSPLINE_FLOAT64
    if (r <= n) tangent += c[r * d + k] * T[r];
#else
    if (r < n) tangent += c_tangent[r * d + k] * T[r];
#endif
  }
  return tangent;
}


#ifndef BSPLINE_FLOAT64
// float32 near and past the ends: whether x (span j's frame) lies in the outer half of an end
// span or beyond it, and that end piece's component k in Taylor form about its end in units of
// the span's width (shaders/interface.h), by Horner's rule, with its derivative (the tangent).
// There the basis triangle would cancel digits: past the end its functions grow with
// alternating signs, and near it they weigh the coefficients of the extension knots' functions,
// which end conditions can make large.
bool near_an_end(REAL x, uint j, uint first_span, uint last_span) {
  return (j == first_span && x < span_width * REAL(0.5)) || (j == last_span && x > span_width * REAL(0.5));
}
// The Taylor coefficients of end span j's piece (the left end's, or at the last span the
// right's), read once for the span's samples: taylor[i * d + k], order i of component k.
REAL taylor[COEFFICIENTS];
void load_end_piece(CurveRecord curve, uint j, uint last_span, int n, int d) {
  const uint base = curve.end_base + (j == last_span ? uint((n + 1) * d) : 0u);
  for (int k = 0; k < COEFFICIENTS; ++k) {
    if (k < (n + 1) * d) taylor[k] = coefficients[base + uint(k)];
  }
}
REAL end_piece(REAL x, uint j, uint last_span, int n, int d, int k, out REAL slope) {
  const bool right = j == last_span;
  precise REAL s = (right ? x - span_width : x) / span_width;
  precise REAL value = REAL(0);
  precise REAL derivative = REAL(0);
  for (int q = 0; q <= MAX_DEGREE; ++q) {
    const int i = MAX_DEGREE - q;
    if (i > n) continue;
    derivative = derivative * s + value;
    value = value * s + taylor[i * d + k];
  }
  slope = derivative / span_width;
  return value;
}
#endif

// Sample g of `curve` at x (the cache's frame) in span j: its d values (NaN outside, zero above
// the degree, else the sum) and with TANGENTS its first derivatives; end_span: j is an end span
// (float32 may take its Taylor piece).
void write_sample(CurveRecord curve, uint g, REAL x, bool outside, uint j, uint first_span, uint last_span, int n,
                  int d, uint target_base, bool end_span) {
  REAL N[BASIS];
  REAL T[BASIS];
  basis_functions(x, n, false, N, T);
  const uint local = g - curve.sample_start;
  const uint out_base = target_base + curve.output_base + local * curve.stride;
  const uint tangent_out = target_base + curve.tangent_base + local * curve.stride;
#ifndef BSPLINE_FLOAT64
  const bool beyond = end_span && near_an_end(x, j, first_span, last_span);
#endif
  REAL4 packed = REAL4(0);  // STORE_WIDTH: the d values, and their tangents
  REAL4 packed_slope = REAL4(0);
  for (int k = 0; k < MAX_DIMENSION; ++k) {
    if (k >= d) continue;
    precise REAL sum = REAL(0);
    for (int r = 0; r <= MAX_DEGREE; ++r) {
      if (r <= n) sum += c[r * d + k] * N[r];
    }
    REAL tangent = TANGENTS != 0 ? tangent_sum(n, d, k, T) : REAL(0);
#ifndef BSPLINE_FLOAT64
    if (beyond) sum = end_piece(x, j, last_span, n, d, k, tangent);
#endif
    const REAL value = outside ? not_a_number() : (DERIVATIVE > n ? REAL(0) : sum);
    const REAL slope = outside ? not_a_number() : tangent;
    if (STORE_WIDTH == 0) {
      values[out_base + uint(k)] = value;
      if (TANGENTS != 0) values[tangent_out + uint(k)] = slope;
    } else if (k < 4) {
      packed[k] = value;
      packed_slope[k] = slope;
    }
  }
  const uint out_vector = out_base / uint(max(STORE_WIDTH, 1));
  const uint tangent_vector = tangent_out / uint(max(STORE_WIDTH, 1));
  if (STORE_WIDTH == 2) {
    values2[out_vector] = packed.xy;
    if (TANGENTS != 0) values2[tangent_vector] = packed_slope.xy;
  }
#ifdef BSPLINE_SCALAR_STORES
  if (STORE_WIDTH == 3) {
    values3[out_vector] = packed.xyz;
    if (TANGENTS != 0) values3[tangent_vector] = packed_slope.xyz;
  }
#endif
  if (STORE_WIDTH == 4 && DIMENSION == 3) {
    values3_std430[out_vector] = packed.xyz;
    if (TANGENTS != 0) values3_std430[tangent_vector] = packed_slope.xyz;
  }
  if (STORE_WIDTH == 4 && DIMENSION == 4) {
    values4[out_vector] = packed;
    if (TANGENTS != 0) values4[tangent_vector] = packed_slope;
  }
}

// Whether span j holds x (its frame's position), or x gets NaN (outside): the last span
// holds everything past it.
bool span_holds(REAL x, bool outside, uint j, uint last_span, int n) {
  return outside || (x >= span_begin(n) && (x < span_end(n) || j == last_span));
}

// The run's next sample (s, g) and its position x: whether it lies in span j (or gets NaN) on
// the same curve. run_done: the run ends here; unplaced: the step did not place it (float32:
// place_exactly or interior_position does).
bool next_in_span(CurveRecord curve, uint first_sample, uint j, uint last_span, int n, int run_end, inout int s,
                  inout uint g, inout REAL x, inout bool outside, out bool unplaced, out bool run_done) {
  ++s;
  g = sample_of(first_sample, s);
  run_done = s >= run_end;
  unplaced = false;
  if (run_done) return false;
  x = span_position(curve, g, j, last_span, outside, unplaced);
  return !unplaced && span_holds(x, outside, j, last_span, n);
}

#ifndef BSPLINE_FLOAT64
// float32's end loop: sample g, which the step left unplaced, placed exactly in span j's frame
// (rebase); whether span j holds it.
bool place_exactly(CurveRecord curve, uint g, uint j, uint last_span, int n, inout REAL x, inout bool outside) {
  x = rebase(curve, g, j, x, outside);
  return span_holds(x, outside, j, last_span, n);
}
#endif

// The span loop of evaluate_run: sample g at x, in span j where `inside`, and the run's samples
// after it while they lie in span j or follow it from span to span (next_span), up to WALK
// knots without a sample; float32 stops before its last span (its samples are the end loop's).
void walk_spans(CurveRecord curve, uint first_sample, uint first_span, uint last_span, int n, int d, uint target_base,
                int run_end, bool inside, inout int s, inout uint g, inout REAL x, inout bool outside, inout uint j,
                inout uint cached_span, inout bool unplaced, inout bool run_done) {
  for (int walked = 0;;) {  // one span per pass
    const bool wrote = inside;
    // One sample per pass, x in span j (or NaN). A lane leaves at the break, in the pass that
    // writes its last sample here: on lavapipe a loop left only by its condition at the top
    // runs one more pass (masked, every lane's) before it sees that no lane goes on.
    for (; inside;) {
      write_sample(curve, g, x, outside, j, first_span, last_span, n, d, target_base, false);
      if (!next_in_span(curve, first_sample, j, last_span, n, run_end, s, g, x, outside, unplaced, run_done)) break;
    }
    if (EXPLICIT != 0 && unplaced) {  // float32: the explicit t the step did not place, placed exactly
      unplaced = false;
      x = interior_position(curve, g, j, x);
      inside = span_holds(x, outside, j, last_span, n);
      if (inside) continue;
    }
    // The sample lies past span j: step on, up to WALK knots without a sample, else search.
    if (wrote) walked = 0;
    const bool into_an_end = TAYLOR_ENDS && j + 1u == last_span;
    if (run_done || j == last_span || into_an_end || !(x >= span_end(n)) || walked == WALK) break;
    ++walked;
    follow_frame(remainders[0]);
    ++j;
    next_span(curve, j, n, d);
    cached_span = j;
    x = interior_position(curve, g, j, x);
    // A grid's x >= span_begin(n), the knot just passed. An explicit t, placed without the rule,
    // may lie before it too (one the rule moved past the knot), and then the loop searches.
    inside = EXPLICIT != 0 ? span_holds(x, outside, j, last_span, n) : (x < span_end(n) || j == last_span);
  }
}

// Samples s_begin .. s_end - 1 of an invocation's RUN (sample_of), one at a time.
void evaluate_run(uint first_sample, int s_begin, int s_end) {
  if (first_sample >= job.count) return;
  uint curve_index = BATCH != 0 ? curve_of(first_sample) : 0u;
  CurveRecord curve = load_curve(curve_index);
  split_step(curve);
  uint next_start = curve_end(curve);  // where the batch's next curve (or a gap) begins
  // This run's samples on this curve: the dispatch's, and the curve's in a batch (one comparison
  // a sample instead of three).
  int run_end = min(s_end, samples_before(first_sample, min(job.count, next_start)));
  const uint none = 0xffffffffu;
  uint cached_span = none;  // the span in the cache (lambda, c, inverse)
  // Loops, outermost first: one curve per pass (batches), one span search per pass, one span per
  // pass, one sample per pass. Only the innermost reads no memory. On SIMD-on-CPU devices
  // (lavapipe) every branch of the code runs for all lanes, taken or not, so each piece of work
  // sits in the loop that needs it least often: sorted samples search once per run and then
  // step from span to span (next_span).
  // Every loop over degrees and components runs to the MAX_ bounds (specialization constants)
  // and skips what the curve does not need: unrolled, each array index is then a constant and
  // the arrays live in registers. lavapipe's compiler does not unroll a loop whose count is an
  // outer loop's variable, and its arrays then sit in memory, every access a gather.
  // A batch's records are relative to the target's start; one curve's record has it added.
  const uint target_base = BATCH != 0 ? job.target_base : 0u;
  int s = s_begin;
  for (;;) {  // one curve per pass
    // Fixed by specialization where the pipeline has one degree and dimension: constant loops.
    const int n = DEGREE > 0 ? DEGREE : int(curve.degree);
    const int d = DIMENSION > 0 ? DIMENSION : int(curve.dimension);
    const uint first_span = uint(n);
    const uint last_span = first_span + curve.intervals - 1u;
    while (s < run_end) {  // one search per pass
      uint g = sample_of(first_sample, s);
      bool outside;
      REAL x;
      uint j = locate(curve, g, n, d, first_span, last_span, cached_span, x, outside);

      bool run_done = false;
      bool unplaced = false;
      // float32's end spans, one sample per pass: their Taylor pieces, the extrapolation rules
      // and the samples a step cannot place (placed exactly). Here, once per search, and not in
      // the span loop (walk_spans), which holds the interior spans only (a step into the last
      // span searches): lavapipe runs a loop's body at least once each time it reaches the loop,
      // masked for the lanes that do not need it, and the span loop is where sorted samples
      // spend their time.
      const bool end_span = TAYLOR_ENDS && (j == first_span || j == last_span);
#ifndef BSPLINE_FLOAT64  // (float64 has no end loop: lavapipe would compile its copy of the sample's code)
      if (end_span) load_end_piece(curve, j, last_span, n, d);
      for (bool more = end_span; more;) {
        write_sample(curve, g, x, outside, j, first_span, last_span, n, d, target_base, true);
        more = next_in_span(curve, first_sample, j, last_span, n, run_end, s, g, x, outside, unplaced, run_done);
        if (unplaced) {
          unplaced = false;
          more = place_exactly(curve, g, j, last_span, n, x, outside);
        }
        if (!more) break;  // (see the sample loop in walk_spans)
      }
      if (run_done) break;
#endif
      walk_spans(curve, first_sample, first_span, last_span, n, d, target_base, run_end, !end_span, s, g, x, outside, j,
                 cached_span, unplaced, run_done);
      if (run_done) break;
    }
    if (BATCH == 0 || s >= RUN) return;
    const uint g = sample_of(first_sample, s);
    if (g >= job.count) return;
    while (g >= next_start) {
      curve = load_curve(++curve_index);
      next_start = curve_end(curve);
    }
    split_step(curve);
    run_end = min(s_end, samples_before(first_sample, min(job.count, next_start)));
    if (g < curve.sample_start) return;  // a gap: the rest of this run is one
    cached_span = none;
  }
}

#ifdef BSPLINE_VEC4_BLOCKS
#include "vec4_blocks.glsl"  // blocks_then_one_at_a_time()
#endif

void main() {
  const uint first_sample = first_sample_of_invocation(RUN, LANES);
#ifdef BSPLINE_VEC4_BLOCKS
  // Whole windows in blocks; where they stop, one window (or the rest of the run, past the
  // whole windows) one sample at a time. One call of each, so the module holds one copy of
  // evaluate_run.
  for (uint w = 0u;;) {
    int s_begin, s_end;
    blocks_then_one_at_a_time(first_sample, w, s_begin, s_end);
    evaluate_run(first_sample, s_begin, s_end);
    if (s_end >= RUN) return;
  }
#else
  evaluate_run(first_sample, 0, RUN);
#endif
}
