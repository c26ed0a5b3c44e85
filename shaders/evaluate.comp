#version 450
// RUN consecutive samples per invocation: f^(DERIVATIVE)(t) = sum_r c_{j-n+r} N_{j-n+r}(t). The span search,
// the reciprocals and the basis triangle are the loops of core/include/bspline/span.hpp and
// basis.hpp, with the same names and the same order of operations, so the CPU is this
// shader's oracle. `precise` keeps the compiler from fusing multiply-adds the CPU does not fuse.
#extension GL_GOOGLE_include_directive : require
#include "common.glsl"

layout(constant_id = 0) const int DEGREE = 3;
layout(constant_id = 1) const int DIMENSION = 1;
layout(constant_id = 2) const int DERIVATIVE = 0;
// Consecutive samples per invocation (the host sets 32): like the CPU loop, a run reuses its span's knots and
// reciprocals, which on SIMD-on-CPU devices (lavapipe) saves most of the gathers.
layout(constant_id = 4) const int RUN = 1;

const int RECIPROCALS = DEGREE * (DEGREE + 1) / 2;

// find_span(): galloping from the hint, then bisection; t_m and beyond -> the last real span.
uint find_span(REAL t, uint hint) {
  const uint first = uint(DEGREE);
  const uint last = uint(knots.length()) - first - 2u;
  uint lo = clamp(hint, first, last);
  uint hi;
  if (t < knots[lo]) {
    hi = lo;
    uint step = 1u;
    for (;;) {
      if (hi - first <= step) {
        lo = first;
        break;
      }
      const uint probe = hi - step;
      if (knots[probe] <= t) {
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
      if (t < knots[probe]) {
        hi = probe;
        break;
      }
      lo = probe;
      step *= 2u;
    }
  }
  while (hi - lo > 1u) {
    const uint mid = lo + (hi - lo) / 2u;
    if (knots[mid] <= t) {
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

void main() {
  const uint first_sample = gl_GlobalInvocationID.x * uint(RUN);
  const REAL a = job.domain_a;
  const REAL b = job.domain_b;
  const REAL period = b - a;
  const uint first_span = uint(DEGREE);
  const REAL spans_per_unit = REAL(job.intervals) / period;
  const uint last_span = uint(knots.length()) - first_span - 2u;
  uint hint = first_span;
  uint cached_span = 0xffffffffu;  // the span whose knots, coefficients and reciprocals are cached
  REAL inverse[RECIPROCALS > 0 ? RECIPROCALS : 1];
  REAL lambda[2 * DEGREE];
  REAL c[(DEGREE + 1) * DIMENSION];
  for (int s = 0; s < RUN; ++s) {
    const uint local = first_sample + uint(s);
    if (local >= job.count) return;
    const uint out_base = local * uint(DIMENSION);

    // The sample position, as the CPU computes it (numpy.linspace's rule for the grid).
    precise REAL x;
    if (job.explicit_positions != 0u) {
      x = positions[local];
    } else {
      const uint lo = job.first_lo + local;
      const uint hi = job.first_hi + (lo < local ? 1u : 0u);  // carry
      const bool several = job.total_hi > 0u || job.total_lo > 1u;
      if (several && lo == job.total_lo - 1u && hi == job.total_hi - (job.total_lo == 0u ? 1u : 0u)) {
        x = job.range_b;
      } else {
        const REAL index = REAL(hi) * REAL(4294967296.0) + REAL(lo);
        x = index * job.step + job.range_a;
      }
    }

    if (!(x >= a && x <= b)) {  // outside, or NaN
      if (job.extrapolation == NAN_OUTSIDE) {
        for (int k = 0; k < DIMENSION; ++k) values[out_base + uint(k)] = not_a_number();
        continue;
      }
      if (job.extrapolation == CLAMP) {
        x = x < a ? a : (x > b ? b : x);
      } else if (job.extrapolation == PERIODIC) {
        precise REAL r = x - a;
        r = r - period * trunc(r / period);  // fmod
        x = a + r;
        if (x < a) x += period;
      }
    }
    if (DERIVATIVE > DEGREE) {  // above the degree: zero (outside, after the extrapolation rule)
      for (int k = 0; k < DIMENSION; ++k) values[out_base + uint(k)] = REAL(0);
      continue;
    }
    if (x == b && job.periodic != 0u) x = a;  // exact periodicity at the seam

    // The span: the previous sample's, or the next one, read from the cached knots (lambda[n-1]
    // is l_j); else a search from where t would lie if the knots were uniform.
    uint j;
    if (cached_span == hint && x >= lambda[DEGREE - 1] && (x < lambda[DEGREE] || hint == last_span)) {
      j = hint;
    } else if (cached_span == hint && hint < last_span && x >= lambda[DEGREE] && x < lambda[DEGREE + 1]) {
      j = hint + 1u;
    } else {
      const REAL guess = (x - a) * spans_per_unit;
      j = find_span(x, guess > REAL(0) ? first_span + uint(min(guess, REAL(job.intervals - 1u))) : first_span);
    }
    hint = j;

    // A new span: its knots lambda[k] = l_{j-n+1+k}, k = 0..2n-1, its coefficients, and
    // span_reciprocals(): inverse[p(p-1)/2 + r] = 1 / (l_{j+r+1} - l_{j+r+1-p}).
    if (j != cached_span) {
      for (int k = 0; k < 2 * DEGREE; ++k) lambda[k] = knots[j - first_span + 1u + uint(k)];
      const uint c_base = (j - first_span) * uint(DIMENSION);
      for (int k = 0; k < (DEGREE + 1) * DIMENSION; ++k) c[k] = coefficients[c_base + uint(k)];
      int i = 0;
      for (int p = 1; p <= DEGREE; ++p) {
        for (int r = 0; r < p; ++r) inverse[i++] = REAL(1) / (lambda[DEGREE + r] - lambda[DEGREE + r - p]);
      }
      cached_span = j;
    }

    // basis_functions(): the triangle, value levels then derivative levels.
    precise REAL N[DEGREE + 1];
    N[0] = REAL(1);
    const int value_levels = DEGREE - DERIVATIVE;
    int level = 0;
    for (int p = 1; p <= DEGREE; level += p, ++p) {
      precise REAL saved = REAL(0);
      if (p <= value_levels) {
        for (int r = 0; r < p; ++r) {
          precise REAL temp = N[r] * inverse[level + r];
          N[r] = saved + (lambda[DEGREE + r] - x) * temp;
          saved = (x - lambda[DEGREE + r - p]) * temp;
        }
      } else {
        for (int r = 0; r < p; ++r) {
          precise REAL temp = REAL(p) * N[r] * inverse[level + r];
          N[r] = saved - temp;
          saved = temp;
        }
      }
      N[p] = saved;
    }

    for (int k = 0; k < DIMENSION; ++k) {
      precise REAL sum = REAL(0);
      for (int r = 0; r <= DEGREE; ++r) sum += c[r * DIMENSION + k] * N[r];
      values[out_base + uint(k)] = sum;
    }
  }
}
