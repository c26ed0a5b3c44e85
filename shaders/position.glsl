// evaluate.comp's sample positions: where sample g of a curve lies after the extrapolation rule,
// in the frame of the cached span (shaders/span_cache.glsl). float64 works with t itself, as the
// CPU does. float32 works in the span's frame, t - l_j, from float pairs: the first sample after
// a search or a step to the next span is placed exactly (`exact_position`: the grid's index
// times the step, or the explicit t, as pairs); the samples after it in the same span by adding
// their index difference times the step to it, one float operation as cheap as float64's grid
// formula, and exact to a few units of float's rounding of the span's width. Included by
// evaluate.comp after the span cache.
#ifndef BSPLINE_POSITION_GLSL
#define BSPLINE_POSITION_GLSL

REAL not_a_number() {
#ifdef BSPLINE_FLOAT64
  return packDouble2x32(uvec2(0u, 0x7ff80000u));
#else
  return uintBitsToFloat(0x7fc00000u);
#endif
}

uint mode_of(CurveRecord curve) { return EXTRAPOLATION >= 0 ? uint(EXTRAPOLATION) : curve.extrapolation; }

// Whether sample g is the curve's last, which lies at range_b exactly.
bool is_last(CurveRecord curve, uint local) {
  const uint lo = job.first_lo + local;
  if (WIDE_INDEX == 0) return lo == curve.last_lo;
  const uint hi = job.first_hi + (lo < local ? 1u : 0u);  // carry
  return lo == curve.last_lo && hi == curve.last_hi;
}

#ifdef BSPLINE_FLOAT64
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
  const uint mode = mode_of(curve);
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

// Sample g's position in the cache's frame: t (never `unplaced`: see float32's).
REAL span_position(CurveRecord curve, uint g, uint j, uint last_span, out bool outside, out bool unplaced) {
  unplaced = false;
  return sample_position(curve, g, outside);
}
// The same where the caller knows it lies in the cached spans (vec4 blocks), and after the
// cache moved to the next span (t does not move).
REAL block_position(CurveRecord curve, uint g) {
  bool outside;
  return sample_position(curve, g, outside);
}
REAL advance_anchor(CurveRecord curve, uint g) { return block_position(curve, g); }
// The same after the cache moved to another span: t does not move.
REAL rebase(CurveRecord curve, uint g, REAL x, inout bool outside) { return x; }

// Searches sample g's span, loads it into the cache unless it is there, and gives its position.
uint locate(CurveRecord curve, uint g, int n, int d, uint first_span, uint last_span, inout uint cached_span,
            out REAL x, out bool outside) {
  x = sample_position(curve, g, outside);
  // The span, searched from where t would lie if the knots were uniform.
  const REAL guess = (x - curve.domain_a) * (REAL(curve.intervals) / (curve.domain_b - curve.domain_a));
  const uint j = find_span(x, guess > REAL(0) ? first_span + uint(min(guess, REAL(curve.intervals - 1u))) : first_span,
                           curve.knot_base, first_span, last_span);
  if (j != cached_span) load_span(curve, j, n, d);
  cached_span = j;
  return j;
}

#else

// Sample g of `curve` as a pair (t - t_0) after the extrapolation rule (the seam of a periodic
// spline taken to t_0); `outside`: it gets NaN (Extrapolation::nan); `moved`: clamped or
// replaced, so that its neighbours do not follow it by the step.
vec2 exact_position(CurveRecord curve, uint g, out bool outside, out bool moved) {
  const vec2 a = curve.domain_a;
  const vec2 b = curve.domain_b;
  const uint local = g - curve.sample_start;
  vec2 x;
  if (EXPLICIT != 0) {
    x = positions[g];
  } else if (is_last(curve, local)) {
    x = curve.range_b;
  } else {
    x = pair_sum(curve.range_a, pair_multiple(curve.step, local));
  }
  outside = false;
  moved = false;
  const uint mode = mode_of(curve);
  if (mode != EXTEND && !(pair_less_equal(a, x) && pair_less_equal(x, b))) {  // outside, or NaN
    if (mode == NAN_OUTSIDE) {
      outside = true;
      moved = true;
      x = a;  // any position: its value is replaced
    } else if (mode == CLAMP) {
      moved = true;
      x = pair_less(x, a) ? a : (pair_less(b, x) ? b : x);
    } else if (mode == PERIODIC) {  // x - (whole periods), as pairs
      const vec2 period = pair_sum(b, -a);
      const vec2 r = pair_sum(x, -a);
      const float whole = floor(r.x / period.x);
      const vec2 shift = pair_multiple(period, uint(abs(whole)));
      x = pair_sum(r, whole < 0.0 ? shift : -shift);
      if (pair_less(x, vec2(0.0))) x = pair_sum(x, period);
      if (pair_less_equal(period, x)) x = pair_sum(x, -period);
      x = pair_sum(a, x);
    }
  }
  if (ANY_PERIODIC != 0 && curve.periodic != 0u && pair_equal(x, b)) x = a;  // exact periodicity at the seam
  return x;
}

// The last sample placed exactly in the cached span's frame, from which the next ones follow by
// the step (index all bits set: none).
uint anchor_sample = 0xffffffffu;
REAL anchor_position = REAL(0);
vec2 anchor_point = vec2(0.0);  // the anchor's pair, t - t_0

// Sample g, at u in the cached span's frame and at the pair x, becomes the anchor (grids only;
// none where the rule moved it).
void set_anchor(uint g, REAL u, vec2 x, bool moved) {
  if (EXPLICIT != 0) return;
  anchor_sample = moved ? 0xffffffffu : g;
  anchor_position = u;
  anchor_point = x;
}

// Sample g's position in the cached span's frame, t - l_j, placed exactly (and made the anchor
// where its neighbours may follow it).
REAL exact_span_position(CurveRecord curve, uint g, out bool outside) {
  bool moved;
  const vec2 x = exact_position(curve, g, outside, moved);
  const REAL u = pair_difference(x, span_left);
  set_anchor(g, u, x, moved);
  return u;
}

// Sample g's position in the cached span's frame, from the anchor by the step: one
// multiply-add, all a sample costs. `unplaced` where that does not hold (the sample leaves the
// cached spans, is the grid's last or explicit, or the anchor moved): the caller then places it
// with rebase(), outside its loop over samples (lavapipe would run the exact placement for
// every sample otherwise, taken or not).
REAL span_position(CurveRecord curve, uint g, uint j, uint last_span, out bool outside, out bool unplaced) {
  outside = false;
  precise REAL u = REAL(int(g - anchor_sample)) * curve.step.x + anchor_position;
  unplaced = EXPLICIT != 0 || anchor_sample == 0xffffffffu || is_last(curve, g - curve.sample_start) ||
             !(u >= REAL(0) && (u < span_reach || (j == last_span && mode_of(curve) == EXTEND)));
  return u;
}
// The same where the caller knows it lies in the cached spans (vec4 blocks: a uniform grid
// inside the domain, its windows' ends checked).
REAL block_position(CurveRecord curve, uint g) {
  precise REAL u = REAL(int(g - anchor_sample)) * curve.step.x + anchor_position;
  return u;
}
// Makes sample g, at most 2^24 samples on from the anchor on a grid inside the domain, the
// anchor, placed in the cached span's frame from the anchor's pair by its index difference
// (vec4 blocks, after a step to the next span): the pair arithmetic of a third of rebase's.
REAL advance_anchor(CurveRecord curve, uint g) {
  anchor_point = pair_sum(anchor_point, pair_multiple_small(curve.step, g - anchor_sample));
  anchor_sample = g;
  anchor_position = pair_difference(anchor_point, span_left);
  return anchor_position;
}
// Sample g placed exactly in the cached span's frame (after the cache moved to another span, or
// where span_position left it unplaced). A uniform grid that extends (a specialization: no rule
// moves its samples) steps from the anchor's pair instead, a third of the work.
REAL rebase(CurveRecord curve, uint g, REAL x, inout bool outside) {
  if (EXPLICIT == 0 && EXTRAPOLATION == int(EXTEND) && anchor_sample != 0xffffffffu) return advance_anchor(curve, g);
  return exact_span_position(curve, g, outside);
}

// Searches sample g's span, loads it into the cache unless it is there, and gives its position.
uint locate(CurveRecord curve, uint g, int n, int d, uint first_span, uint last_span, inout uint cached_span,
            out REAL x, out bool outside) {
  bool moved;
  const vec2 t = exact_position(curve, g, outside, moved);
  // The span, searched from where t would lie if the knots were uniform.
  const REAL guess = (t.x - curve.domain_a.x) * (REAL(curve.intervals) / (curve.domain_b.x - curve.domain_a.x));
  const uint j = find_span(t, guess > REAL(0) ? first_span + uint(min(guess, REAL(curve.intervals - 1u))) : first_span,
                           curve.knot_base, first_span, last_span);
  if (j != cached_span) load_span(curve, j, n, d);
  cached_span = j;
  x = pair_difference(t, span_left);
  set_anchor(g, x, t, moved);
  return j;
}

#endif

#endif
