// evaluate.comp's sample positions: where sample g of a curve lies after the extrapolation rule,
// in the frame of the cached span (shaders/span_cache.glsl). float64 works with t itself, as the
// CPU does. float32 works in the span's frame, t - l_j, from float pairs: a sample after a search
// (or one a rule moves, or an explicit t) is placed exactly (`exact_position`: the grid's index
// times the step, or the explicit t, as pairs) and becomes the anchor; the grid's samples after
// it follow from the anchor by their index difference times the step, a few float operations,
// exact to about a unit of float's rounding of the span's width. The anchor's position is a pair
// that moves with the cache from span to span (`follow_frame`: less the width it leaves, as a
// pair from the host), so it keeps its digits over any number of spans. Included by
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
bool is_periodic(CurveRecord curve) { return (curve.flags & BSPLINE_FLAG_PERIODIC) != 0u; }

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
  if (ANY_PERIODIC != 0 && x == b && is_periodic(curve)) x = a;  // exact periodicity at the seam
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
// The BLOCK consecutive samples from `first` the same way, one by one, in the frames of the
// span cache and the _next cache (vec4 blocks; float64: both t, whatever the origins).
void block_positions(CurveRecord curve, uint first, REAL origin, REAL origin_next, out REAL x[BLOCK],
                     out REAL x_next[BLOCK]) {
  for (int i = 0; i < BLOCK; ++i) x[i] = block_position(curve, first + uint(i));
  x_next = x;
}
// The cache moves on from span j, and sample g in its new span: t does not move (float32's
// frame does).
void split_step(CurveRecord curve) {}
void follow_frame(REAL remainder) {}
void next_frame_anchor() {}
REAL interior_position(CurveRecord curve, uint g, uint j, REAL x) { return x; }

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
  } else if (double_grid) {
    x = grid_point(g);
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
  if (ANY_PERIODIC != 0 && is_periodic(curve) && pair_equal(x, b)) x = a;  // exact periodicity at the seam
  return x;
}

// The last sample placed exactly, from which the next ones follow by the step: its index (all
// bits set: none) and its position in the cached span's frame as a pair (hi + lo), which
// follows the cache from span to span (follow_frame) without being placed again.
uint anchor_sample = 0xffffffffu;
REAL anchor_position = REAL(0);
REAL anchor_low = REAL(0);
// The grid's step as step_high + step_low, step_high with few enough bits that its product with
// any index difference of an invocation's samples (less than LANES * RUN) is exact in a float.
REAL step_high = REAL(0);
REAL step_low = REAL(0);

// A double grid's curve (shaders/double_grid.glsl): every grid sample at the CPU's double t,
// each placed in its frame from its own exact t - t_0 and the frame's origin l_j - t_0
// (frame_knot, which follows the anchor's frame), not from the anchor.
vec2 frame_knot = vec2(0.0);

// Splits `curve`'s step for span_position, or reads its double grid (once per curve an
// invocation takes).
void split_step(CurveRecord curve) {
  read_double_grid(curve);
  const int bits = findMSB(LANES * RUN - 1) + 1;  // of the largest index difference
  step_high = uintBitsToFloat(floatBitsToUint(curve.step.x) & (0xffffffffu << uint(bits)));
  precise REAL rest = curve.step.x - step_high;
  step_low = rest + curve.step.y;
}

// Sample g, at the pair u in the cached span's frame, becomes the anchor (grids only; none where
// the rule moved it).
void set_anchor(uint g, vec2 u, bool moved) {
  if (EXPLICIT != 0) return;
  anchor_sample = moved ? 0xffffffffu : g;
  anchor_position = u.x;
  anchor_low = u.y;
}

// Sample g (at the pair t, t - t_0) in span j's frame, t - l_j, and made the anchor where its
// neighbours may follow it: the hi parts' difference is exact where they are close (Sterbenz),
// so the position keeps its digits however large t and the knot are.
REAL place_in_span(CurveRecord curve, uint g, uint j, vec2 t, bool moved) {
  const vec2 knot = knot_pair(curve.knot_base + j);
  const vec2 u = pair_sum(t, -knot);
  set_anchor(g, u, moved);
  if (double_grid) frame_knot = knot;
  return u.x;
}

// The cache leaves its span for the next: the anchor's position moves into the new frame, less
// the span's width as a pair (span_width and its remainder, as the caller has it cached).
void follow_frame(REAL remainder) {
  const vec2 moved = pair_sum(vec2(anchor_position, anchor_low), -vec2(span_width, remainder));
  anchor_position = moved.x;
  anchor_low = moved.y;
  if (double_grid) frame_knot = pair_sum(frame_knot, vec2(span_width, remainder));
}

// Sample g's position in the cached span's frame from the anchor: k * step_high is exact, its sum
// with the anchor's hi rounds once to the (small) result, and the rest adds the low parts.
// A double grid's: from g's double t and the frame's origin.
REAL anchored_position(uint g) {
  if (double_grid) return pair_sum(grid_point(g), -frame_knot).x;
  const REAL k = REAL(int(g - anchor_sample));
  precise REAL near = k * step_high + anchor_position;
  precise REAL rest = k * step_low + anchor_low;
  precise REAL u = near + rest;
  return u;
}

// Sample g's position in span j's frame from the anchor: a few float operations, all a sample
// costs. `unplaced` where that does not hold (the sample leaves the cached spans, is the grid's
// last or explicit, or the anchor moved): the caller then places it with rebase() or
// interior_position(), outside its loop over samples (lavapipe would run the exact placement
// for every sample otherwise, taken or not).
REAL span_position(CurveRecord curve, uint g, uint j, uint last_span, out bool outside, out bool unplaced) {
  outside = false;
  const REAL u = anchored_position(g);
  // A grid that extends places its last sample from the anchor too (no rule applies to it).
  const bool last = EXTRAPOLATION != int(EXTEND) && is_last(curve, g - curve.sample_start);
  unplaced = EXPLICIT != 0 || anchor_sample == 0xffffffffu || last ||
             !(u >= REAL(0) && (u < span_reach || (j == last_span && mode_of(curve) == EXTEND)));
  return u;
}
// The same where the caller knows it lies in the cached spans (vec4 blocks: a uniform grid
// inside the domain, its windows' ends checked).
REAL block_position(CurveRecord curve, uint g) { return anchored_position(g); }
// vec4 blocks (never a double grid's: its module has none): the anchor in the _next cache's
// frame (from l_{j+1}: span j's width and remainder on), set by next_frame_anchor() each time
// the caches step (step_next_cache). In span j's frame a sample of span j + 1 would carry the
// rounding of span j's scale, which can be most of a far narrower span j + 1's digits.
vec2 next_anchor = vec2(0.0);
void next_frame_anchor() {
  next_anchor = pair_sum(vec2(anchor_position, anchor_low), -vec2(span_width, left_remainder));
}
// The BLOCK consecutive samples from `first` the same way, in the span cache's frame (x) and in
// the _next cache's (x_next), each less that frame's origin (the Taylor pieces' middles, or 0):
// the first one's hi and lo parts, and each next one i steps on (i * step_high is exact), so a
// sample costs three additions (x_next two more); about an ulp of the span's width further from
// exact than anchored_position. x_next shares x's low parts: its own differ from them by a
// constant of the block, added to its first sample's hi part, which is small for the samples
// that lie in span j + 1 (where x_next is read).
void block_positions(CurveRecord curve, uint first, REAL origin, REAL origin_next, out REAL x[BLOCK],
                     out REAL x_next[BLOCK]) {
  const REAL k = REAL(int(first - anchor_sample));
  // The step from the anchor first: that sum is small in the frame (exact where it cancels), where
  // the anchor less a narrow span's middle would round at the wide span's scale.
  precise REAL near = (k * step_high + anchor_position) - origin;
  precise REAL rest = k * step_low + anchor_low;
  precise REAL near_next = (k * step_high + next_anchor.x) - origin_next;
  precise REAL rest_next = k * step_low + next_anchor.y;
  precise REAL start_next = near_next + (rest_next - rest);
  for (int i = 0; i < BLOCK; ++i) {
    precise REAL low = rest + REAL(i) * step_low;
    precise REAL u = (near + REAL(i) * step_high) + low;
    precise REAL u_next = (start_next + REAL(i) * step_high) + low;
    x[i] = u;
    x_next[i] = u_next;
  }
}

// Sample g placed in span j's frame where span_position left it unplaced (in an end span, or
// an explicit t): from the anchor where a grid extends (a specialization: no rule moves its
// samples, and its anchor is always set), else exactly. lavapipe runs the exact
// placement wherever it is compiled in, taken or not.
REAL rebase(CurveRecord curve, uint g, uint j, REAL x, inout bool outside) {
  if (EXPLICIT == 0 && EXTRAPOLATION == int(EXTEND)) return anchored_position(g);
  bool moved;
  const vec2 t = exact_position(curve, g, outside, moved);
  return place_in_span(curve, g, j, t, moved);
}

// Sample g in the frame of the interior span j (after a step, or where the step did not place
// an explicit t): inside the domain no rule moves a sample, so a grid's follows from the anchor
// whatever the mode, and an explicit t is placed exactly without the rule. A sample outside
// the domain does not lie in span j, so the caller searches again, and locate() applies the
// rule. (Every call of exact_position is a copy of the rules' code, which lavapipe compiles for
// every pipeline, taken or not.)
REAL interior_position(CurveRecord curve, uint g, uint j, REAL x) {
  if (EXPLICIT == 0) return anchored_position(g);
  return pair_sum(positions[g], -knot_pair(curve.knot_base + j)).x;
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
  x = place_in_span(curve, g, j, t, moved);
  return j;
}

#endif

#endif
