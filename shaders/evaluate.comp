#version 450
// RUN consecutive samples per invocation: f^(DERIVATIVE)(t) = sum_r c_{j-n+r} N_{j-n+r}(t). The span search,
// the reciprocals and the basis triangle are the loops of core/include/bspline/span.hpp and
// basis.hpp, with the same names and the same order of operations, so the CPU is this
// shader's oracle. `precise` keeps the compiler from fusing multiply-adds the CPU does not fuse.
// One curve comes from the push constants; a batch (BATCH = 1) from the curve table, each
// invocation finding its first sample's curve by bisection over the curves' sample_start
// (each curve's samples begin a run: the samples between curves are gaps, skipped).
// Built with BSPLINE_VEC4_BLOCKS (vec4_blocks.glsl), dense single curves of d = 1 store each
// lane's four consecutive samples as one vector.
#extension GL_GOOGLE_include_directive : require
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
// VEC4_BLOCKS (the module built with BSPLINE_VEC4_BLOCKS): each lane takes BLOCK consecutive
// samples of its team's window of BLOCK * LANES and stores them as one vector (values4), which
// lavapipe writes in one pass over the lanes instead of BLOCK. A window whose samples lie in two
// neighbouring spans is evaluated in one pass, each sample taking its span's cached data
// (evaluate_block); other windows one sample at a time. The host picks this module for one
// curve, d = 1, an increasing uniform grid inside the domain, and dense samples, on CPU
// devices. A define, not a specialization constant: lavapipe spends about 35 ms of each
// pipeline's creation on the block code even where a constant leaves it out.
#ifdef BSPLINE_VEC4_BLOCKS
const int VEC4_BLOCKS = 1;
#else
const int VEC4_BLOCKS = 0;
#endif
const int BLOCK = 4;

const int RECIPROCALS = MAX_DEGREE * (MAX_DEGREE + 1) / 2;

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

// find_span(): galloping from the hint, then bisection, over the curve's knots (base: its
// first); t_m and beyond -> the last real span.
uint find_span(REAL t, uint hint, uint base, uint first, uint last) {
  uint lo = clamp(hint, first, last);
  uint hi;
  if (t < knots[base + lo]) {
    hi = lo;
    uint step = 1u;
    for (;;) {
      if (hi - first <= step) {
        lo = first;
        break;
      }
      const uint probe = hi - step;
      if (knots[base + probe] <= t) {
        lo = probe;
        break;
      }
      hi = probe;
      step *= 2u;
    }
  } else {
    uint step = 1u;
    for (;;) {
      if (lo + step > last) {
        hi = last + 1u;
        break;
      }
      const uint probe = lo + step;
      if (t < knots[base + probe]) {
        hi = probe;
        break;
      }
      lo = probe;
      step *= 2u;
    }
  }
  while (hi - lo > 1u) {
    const uint mid = lo + (hi - lo) / 2u;
    if (knots[base + mid] <= t) {
      lo = mid;
    } else {
      hi = mid;
    }
  }
  return lo;
}

REAL not_a_number() {
#ifdef BSPLINE_FLOAT64
  return packDouble2x32(uvec2(0u, 0x7ff80000u));
#else
  return uintBitsToFloat(0x7fc00000u);
#endif
}

// Sample g of `curve`: its position after the extrapolation rule (the seam of a periodic
// spline taken to t_0), or `outside` when it gets NaN (Extrapolation::nan).
REAL sample_position(CurveRecord curve, uint g, out bool outside) {
  const REAL a = curve.domain_a;
  const REAL b = curve.domain_b;
  const uint local = g - curve.sample_start;
  // The sample position, as the CPU computes it (numpy.linspace's rule for the grid).
  precise REAL x;
  if (EXPLICIT != 0) {  // a specialization: lavapipe would run the load even where not taken
    x = positions[g];
  } else {
    const uint lo = job.first_lo + local;
    if (WIDE_INDEX != 0) {
      const uint hi = job.first_hi + (lo < local ? 1u : 0u);  // carry
      const REAL index = REAL(hi) * REAL(4294967296.0) + REAL(lo);
      x = lo == curve.last_lo && hi == curve.last_hi ? curve.range_b : index * curve.step + curve.range_a;
    } else {  // the same value: REAL(0) * 2^32 + REAL(lo) is REAL(lo)
      x = lo == curve.last_lo ? curve.range_b : REAL(lo) * curve.step + curve.range_a;
    }
  }
  outside = false;
  const uint mode = EXTRAPOLATION >= 0 ? uint(EXTRAPOLATION) : curve.extrapolation;
  if (mode != EXTEND && !(x >= a && x <= b)) {  // outside, or NaN
    if (mode == NAN_OUTSIDE) {
      outside = true;
      x = a;  // any position: its value is replaced
    } else if (mode == CLAMP) {
      x = x < a ? a : (x > b ? b : x);
    } else if (mode == PERIODIC) {
      const REAL period = b - a;
      precise REAL r = x - a;
      r = r - period * trunc(r / period);  // fmod
      x = a + r;
      if (x < a) x += period;
    }
  }
  if (ANY_PERIODIC != 0 && x == b && curve.periodic != 0u) x = a;  // exact periodicity at the seam
  return x;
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

// What a span's samples share, cached: its knots lambda[k] = l_{j-n+1+k}, k = 0..2n-1
// (lambda[n-1] is l_j), its n+1 coefficients of d components, and span_reciprocals():
// inverse[p(p-1)/2 + r] = 1 / (l_{j+r+1} - l_{j+r+1-p}). Each invocation's own (private)
// variables, which load_span fills and next_span shifts in place.
const int LAMBDAS = 2 * MAX_DEGREE;
const int COEFFICIENTS = (MAX_DEGREE + 1) * MAX_DIMENSION;
const int INVERSES = RECIPROCALS > 0 ? RECIPROCALS : 1;
const int BASIS = MAX_DEGREE + 1;  // the nonzero basis functions at most
REAL lambda[LAMBDAS];
REAL c[COEFFICIENTS];
REAL inverse[INVERSES];
#ifdef BSPLINE_VEC4_BLOCKS
// VEC4_BLOCKS: the same for the span after the cached one (j + 1).
REAL lambda_next[LAMBDAS];
REAL c_next[COEFFICIENTS];
REAL inverse_next[INVERSES];
#endif

// What load_span and next_span read and compute, in one place so both give the same values:
// knot k of span j's cache, where span j's coefficients start, and reciprocal (p, r) from the
// cached knots.
REAL span_knot(CurveRecord curve, uint j, int n, int k) { return knots[curve.knot_base + j - uint(n) + 1u + uint(k)]; }
uint span_coefficients(CurveRecord curve, uint j, int n, int d) { return curve.coefficient_base + (j - uint(n)) * uint(d); }
// The cache of span j (next false) or of span j + 1 (next true, VEC4_BLOCKS).
#ifdef BSPLINE_VEC4_BLOCKS
REAL cached_knot(bool next, int k) { return next ? lambda_next[k] : lambda[k]; }
REAL cached_coefficient(bool next, int k) { return next ? c_next[k] : c[k]; }
REAL cached_inverse(bool next, int k) { return next ? inverse_next[k] : inverse[k]; }
#else
REAL cached_knot(bool next, int k) { return lambda[k]; }
REAL cached_coefficient(bool next, int k) { return c[k]; }
REAL cached_inverse(bool next, int k) { return inverse[k]; }
#endif
REAL span_reciprocal(bool next, int n, int p, int r) {
  return REAL(1) / (cached_knot(next, n + r) - cached_knot(next, n + r - p));
}

// Fills the cache for span j of `curve` (degree n, dimension d).
void load_span(CurveRecord curve, uint j, int n, int d) {
  for (int k = 0; k < 2 * MAX_DEGREE; ++k) {
    if (k < 2 * n) lambda[k] = span_knot(curve, j, n, k);
  }
  const uint c_base = span_coefficients(curve, j, n, d);
  for (int k = 0; k < (MAX_DEGREE + 1) * MAX_DIMENSION; ++k) {
    if (k < (n + 1) * d) c[k] = coefficients[c_base + uint(k)];
  }
  for (int p = 1; p <= MAX_DEGREE; ++p) {
    for (int r = 0; r < MAX_DEGREE; ++r) {
      if (p <= n && r < p) inverse[p * (p - 1) / 2 + r] = span_reciprocal(false, n, p, r);
    }
  }
}

// Turns span j - 1's cache into span j's: what the two share moves down one place,
// and only one knot, d coefficients and one reciprocal per level are read or computed (by
// load_span's functions, so the same values). Sorted samples take this step at every knot
// they pass, load_span only after a search.
void next_span(CurveRecord curve, uint j, int n, int d) {
  for (int k = 0; k < 2 * MAX_DEGREE; ++k) {
    if (k < 2 * n - 1) {
      lambda[k] = lambda[k + 1];
    } else if (k == 2 * n - 1) {
      lambda[k] = span_knot(curve, j, n, k);
    }
  }
  const uint c_base = span_coefficients(curve, j, n, d);
  for (int k = 0; k < (MAX_DEGREE + 1) * MAX_DIMENSION; ++k) {
    if (k < n * d) {
      c[k] = c[k + d];
    } else if (k < (n + 1) * d) {
      c[k] = coefficients[c_base + uint(k)];
    }
  }
  for (int p = 1; p <= MAX_DEGREE; ++p) {
    const int level = p * (p - 1) / 2;
    for (int r = 0; r < MAX_DEGREE; ++r) {
      if (p > n || r >= p) continue;
      if (r < p - 1) {
        inverse[level + r] = inverse[level + r + 1];
      } else {
        inverse[level + r] = span_reciprocal(false, n, p, r);
      }
    }
  }
}

// basis_functions(): the triangle for x in the span of the cache `next` picks, value levels then
// derivative levels. With TANGENTS the last level is run both ways: N the values, T the
// first derivatives.
void basis_functions(REAL x, int n, bool next, precise out REAL N[BASIS], precise out REAL T[BASIS]) {
  N[0] = REAL(1);
  const int value_levels = n - DERIVATIVE;
  for (int p = 1; p <= MAX_DEGREE; ++p) {
    if (p > n) continue;
    const int level = p * (p - 1) / 2;
    if (TANGENTS != 0 && p == n) {
      precise REAL saved = REAL(0);
      for (int r = 0; r < MAX_DEGREE; ++r) {
        if (r >= p) continue;
        precise REAL temp = REAL(p) * N[r] * cached_inverse(next, level + r);
        T[r] = saved - temp;
        saved = temp;
      }
      T[p] = saved;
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


// Samples s_begin .. s_end - 1 of an invocation's RUN (sample_of), one at a time.
void evaluate_run(uint first_sample, int s_begin, int s_end) {
  if (first_sample >= job.count) return;
  uint curve_index = BATCH != 0 ? curve_of(first_sample) : 0u;
  CurveRecord curve = load_curve(curve_index);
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
      REAL x = sample_position(curve, g, outside);

      // The span, searched from where t would lie if the knots were uniform.
      const REAL guess = (x - curve.domain_a) * (REAL(curve.intervals) / (curve.domain_b - curve.domain_a));
      uint j = find_span(x, guess > REAL(0) ? first_span + uint(min(guess, REAL(curve.intervals - 1u))) : first_span,
                         curve.knot_base, first_span, last_span);
      if (j != cached_span) load_span(curve, j, n, d);
      cached_span = j;

      bool run_done = false;
      bool inside = true;  // x lies in span j (or gets NaN): the search's span holds it
      for (int walked = 0;;) {  // one span per pass
        for (; inside;) {  // one sample per pass, x in span j (or NaN)
          REAL N[BASIS];
          REAL T[BASIS];
          basis_functions(x, n, false, N, T);

          // NaN outside (Extrapolation::nan), else zero above the degree, else the sum.
          const uint local = g - curve.sample_start;
          const uint out_base = target_base + curve.output_base + local * curve.stride;
          const uint tangent_out = target_base + curve.tangent_base + local * curve.stride;
          for (int k = 0; k < MAX_DIMENSION; ++k) {
            if (k >= d) continue;
            precise REAL sum = REAL(0);
            for (int r = 0; r <= MAX_DEGREE; ++r) {
              if (r <= n) sum += c[r * d + k] * N[r];
            }
            values[out_base + uint(k)] = outside ? not_a_number() : (DERIVATIVE > n ? REAL(0) : sum);
            if (TANGENTS != 0) {
              precise REAL tangent = REAL(0);
              for (int r = 0; r <= MAX_DEGREE; ++r) {
                if (r <= n) tangent += c[r * d + k] * T[r];
              }
              values[tangent_out + uint(k)] = outside ? not_a_number() : tangent;
            }
          }

          // The next sample, while it lies in this span (or gets NaN) on the same curve.
          ++s;
          g = sample_of(first_sample, s);
          run_done = s >= run_end;
          if (run_done) break;
          x = sample_position(curve, g, outside);
          if (!outside && !(x >= lambda[n - 1] && (x < lambda[n] || j == last_span))) break;
        }
        // The sample lies past span j: step on, up to WALK knots without a sample, else search.
        if (inside) walked = 0;
        if (run_done || j == last_span || !(x >= lambda[n]) || walked == WALK) break;
        ++walked;
        ++j;
        next_span(curve, j, n, d);
        cached_span = j;
        inside = x < lambda[n] || j == last_span;  // x >= lambda[n - 1], the knot just passed
      }
      if (run_done) break;
    }
    if (BATCH == 0 || s >= RUN) return;
    const uint g = sample_of(first_sample, s);
    if (g >= job.count) return;
    while (g >= next_start) {
      curve = load_curve(++curve_index);
      next_start = curve_end(curve);
    }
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
