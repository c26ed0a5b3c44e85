// evaluate.comp's VEC4_BLOCKS (the module built with BSPLINE_VEC4_BLOCKS): each lane of a team
// takes BLOCK consecutive samples of a window of BLOCK * LANES and stores them as one vector.
// Included by evaluate.comp after the functions it uses (the span search and cache, the basis
// functions and evaluate_run); on its own it is no shader.
#ifndef BSPLINE_VEC4_BLOCKS_GLSL
#define BSPLINE_VEC4_BLOCKS_GLSL

// The first sample of the invocation's team (first_sample: its own first, lane l's being the
// team's + l), and how many whole windows of the team's run lie before the dispatch's end.
uint team_of(uint first_sample) { return first_sample - gl_LocalInvocationID.x % uint(LANES); }
uint whole_windows(uint team) {
  return team >= job.count ? 0u : min(uint(RUN / BLOCK), (job.count - team) / uint(BLOCK * LANES));
}

#ifndef BSPLINE_FLOAT64
// float32's blocks up to degree 3 take each cached span's polynomial in Taylor form about the
// span's middle, piece[k] = f^(k)(mid) / k!, so that a sample costs n multiply-adds (Horner's
// rule in y = x - mid) instead of de Boor's n (n + 1) / 2 combinations; a span's conversion,
// computed once for the samples of all its windows, costs about what de Boor takes for a few of
// them. The conversion computes only with the cache's local numbers: f^(k)'s coefficients by
// differencing those of f^(k-1) over the cached reciprocals (the triangle's level n - k + 1,
// whose widths each hold the span, so that a difference's rounding times |y|^k <= (h / 2)^k
// stays a few ulps of the coefficients), each evaluated at mid by de Boor's algorithm, whose
// combinations are convex there. Horner's rounding is a few ulps of sum |piece[k]| |y|^k, which
// for |y| <= h / 2 is at most Chebyshev's (1 + sqrt 2)^n / 2 times the piece's largest value on
// the span: 7 for the cubic, 41 for the quintic. Above degree 3, where spans between much
// narrower neighbours approach that, each sample takes de Boor's algorithm instead.
// (float64 keeps the basis triangle: its bits are the CPU's.)
const bool TAYLOR_PIECES = DEGREE <= 3;
REAL piece[BASIS];
REAL piece_next[BASIS];
REAL middle, middle_next;  // the spans' middles in their frames

// De Boor's weights at x for the cache `next` picks (n: the cache's degree), by the width q of
// their knot difference: alpha[q (q - 1) / 2 + i] = (x - l_{j+1+i-q}) / (l_{j+1+i} - l_{j+1+i-q}),
// the reciprocals' indices. They serve the splines of every degree p <= n on the span.
void de_boor_weights(REAL x, int n, bool next, out REAL alpha[INVERSES]) {
  for (int q = 1; q <= MAX_DEGREE; ++q) {
    for (int i = 0; i < MAX_DEGREE; ++i) {
      if (q > n || i >= q) continue;
      const int k = q * (q - 1) / 2 + i;
      precise REAL weight = (x - cached_knot(next, n + i - q)) * cached_inverse(next, k);
      alpha[k] = weight;
    }
  }
}

// De Boor's algorithm with those weights for the spline of degree p <= n whose coefficients on
// the span are d[0..p]: d[p] becomes the value. Level l's weights are those of width p + 1 - l.
void de_boor(int p, REAL alpha[INVERSES], inout REAL d[BASIS]) {
  for (int l = 1; l <= MAX_DEGREE; ++l) {
    if (l > p) continue;
    const int q = p + 1 - l;
    const int level = q * (q - 1) / 2;
    for (int r = MAX_DEGREE; r >= 1; --r) {  // r = p .. l, downwards: d[r - 1] is still level l - 1's
      if (r > p || r < l) continue;
      d[r] = d[r - 1] + alpha[level + r - l] * (d[r] - d[r - 1]);
    }
  }
}

// The Taylor piece of the span in the cache, of width `width`, about its middle: into
// piece_next and middle_next (the pieces' stepping keeps the cache at the newest span).
void take_piece(int n, REAL width) {
  const REAL mid = width * REAL(0.5);
  REAL alpha[INVERSES];
  de_boor_weights(mid, n, false, alpha);
  REAL d[BASIS];  // f^(k)'s coefficients divided by n! / (n - k)!
  for (int r = 0; r <= MAX_DEGREE; ++r) {
    if (r <= n) d[r] = c[r];
  }
  precise REAL binomial = REAL(1);  // C(n, k): an integer below 2^24, so exact
  for (int k = 0; k <= MAX_DEGREE; ++k) {
    if (k > n) continue;
    const int p = n - k;
    REAL at_mid[BASIS];  // (arrays sized by specialization constants: element by element)
    for (int r = 0; r <= MAX_DEGREE; ++r) at_mid[r] = d[r];
    de_boor(p, alpha, at_mid);
    piece_next[k] = binomial * at_mid[p];
    binomial = binomial * REAL(p) / REAL(k + 1);
    for (int i = 0; i < MAX_DEGREE; ++i) {
      if (i < p) d[i] = (d[i + 1] - d[i]) * inverse[p * (p - 1) / 2 + i];
    }
  }
  middle_next = mid;
}

// With Taylor pieces the blocks read only the two spans' pieces and widths, so the caches do
// not swap: the span cache steps on to `j_next` in place and gives the second piece, the first
// taking the one before (span j_next - 1). The anchor must lie in span j_next - 1's frame.
void step_pieces(CurveRecord curve, uint j_next, int n) {
  for (int k = 0; k < BASIS; ++k) piece[k] = piece_next[k];
  middle = middle_next;
  const REAL width = span_width_next;
  next_span(curve, j_next, n, 1);
  span_width_next = span_width;
  span_width = width;
  span_reach = span_width + span_width_next;
  take_piece(n, span_width_next);
  next_frame_anchor();  // the anchor, in span j's frame, in span j_next's too
}

// float32's value at y, the position less the origin of the cache `next` picks (its middle, or
// above degree 3 its frame's origin, l_j): by Horner's rule on its piece, or by de Boor's
// algorithm on the cache.
REAL block_value(REAL y, int n, bool next) {
  if (!TAYLOR_PIECES) {
    REAL d[BASIS];
    for (int r = 0; r <= MAX_DEGREE; ++r) {
      if (r <= n) d[r] = cached_coefficient(next, r);
    }
    REAL alpha[INVERSES];
    de_boor_weights(y, n, next, alpha);
    de_boor(n, alpha, d);
    return d[n];
  }
  REAL value = next ? piece_next[n] : piece[n];
  for (int q = 1; q <= MAX_DEGREE; ++q) {
    const int k = n - q;
    if (k >= 0) value = fma(value, y, next ? piece_next[k] : piece[k]);
  }
  return value;
}
#endif

// The _next cache as a copy of the span cache (span j), or the span cache as a copy of _next:
// what their samples read. Element by element: arrays sized by specialization constants cannot
// be assigned at once. (float32's widths and remainders are not the caches' but the stepping's:
// after the first step they describe the _next cache's span, and left_remainder the span
// cache's; the fewer values a step writes, the faster it is on lavapipe.)
void copy_cache_to_next() {
  for (int k = 0; k < LAMBDAS; ++k) lambda_next[k] = lambda[k];
  for (int k = 0; k < COEFFICIENTS; ++k) c_next[k] = c[k];
  for (int k = 0; k < INVERSES; ++k) inverse_next[k] = inverse[k];
#ifndef BSPLINE_FLOAT64
  span_width_next = span_width;
#endif
}
void copy_next_to_cache() {
  for (int k = 0; k < LAMBDAS; ++k) lambda[k] = lambda_next[k];
  for (int k = 0; k < COEFFICIENTS; ++k) c[k] = c_next[k];
  for (int k = 0; k < INVERSES; ++k) inverse[k] = inverse_next[k];
#ifndef BSPLINE_FLOAT64
  span_width = span_width_next;
#endif
}

// Where the blocks' second span (j + 1) begins and ends in the first's frame: float64's frame is
// t for both; float32's starts at l_j.
#ifdef BSPLINE_FLOAT64
REAL next_begin(int n) { return lambda_next[cached_half(n) - 1]; }
REAL next_end(int n) { return lambda_next[cached_half(n)]; }
#else
REAL next_begin(int n) { return span_width; }
REAL next_end(int n) { return span_reach; }
#endif

// With both caches holding the same span, the _next cache becomes span `j_next` (the one after):
// next_span steps the span cache on (and the widths with it), and the two swap. The anchor must
// lie in span j's frame already (float32's positions in the _next frame follow from it).
void step_next_cache(CurveRecord curve, uint j_next, int n) {
  next_span(curve, j_next, n, 1);
  for (int k = 0; k < LAMBDAS; ++k) {
    const REAL kept = lambda_next[k];
    lambda_next[k] = lambda[k];
    lambda[k] = kept;
  }
  for (int k = 0; k < COEFFICIENTS; ++k) {
    const REAL kept = c_next[k];
    c_next[k] = c[k];
    c[k] = kept;
  }
  for (int k = 0; k < INVERSES; ++k) {
    const REAL kept = inverse_next[k];
    inverse_next[k] = inverse[k];
    inverse[k] = kept;
  }
#ifndef BSPLINE_FLOAT64
  const REAL width = span_width_next;
  span_width_next = span_width;
  span_width = width;
  span_reach = span_width + span_width_next;
#endif
  next_frame_anchor();  // the anchor, in span j's frame, in the new _next cache's too
}

// The blocks' two spans become span j_next - 1 (from the _next cache, or with Taylor pieces
// the newer piece) and j_next.
void step_caches(CurveRecord curve, uint j_next, int n) {
#ifndef BSPLINE_FLOAT64
  if (TAYLOR_PIECES) {
    step_pieces(curve, j_next, n);
    return;
  }
#endif
  copy_next_to_cache();
  step_next_cache(curve, j_next, n);
}
// The blocks' first two spans, j (in the span cache) and j + 1.
void first_caches(CurveRecord curve, uint j, int n) {
#ifndef BSPLINE_FLOAT64
  if (TAYLOR_PIECES) {
    span_width_next = span_width;
    take_piece(n, span_width);  // span j's, which step_pieces makes the first
    step_pieces(curve, j + 1u, n);
    return;
  }
#endif
  copy_cache_to_next();
  step_next_cache(curve, j + 1u, n);
}

// VEC4_BLOCKS: this lane's BLOCK samples from `first`, each in span j (the cache) or j + 1
// (the _next cache) as it lies, stored as one vector: float64 by the basis triangle, float32 by
// its span's Taylor piece (or de Boor's algorithm).
void evaluate_block(CurveRecord curve, uint first, int n, uint j, uint last_span) {
  REAL v[BLOCK];
  REAL positions_of_block[BLOCK];
  REAL in_next_frame[BLOCK];
#ifdef BSPLINE_FLOAT64
  const REAL origin = REAL(0), origin_next = REAL(0), next_begins = next_begin(n);
#else
  const REAL origin = TAYLOR_PIECES ? middle : REAL(0), origin_next = TAYLOR_PIECES ? middle_next : REAL(0);
  const REAL next_begins = next_begin(n) - origin;  // (exact: the middle is half the width)
#endif
  block_positions(curve, first, origin, origin_next, positions_of_block, in_next_frame);
  for (int i = 0; i < BLOCK; ++i) {
    const REAL x = positions_of_block[i];
    bool next = x >= next_begins;  // past l_{j+1}
#ifdef BSPLINE_FLOAT64
    REAL N[BASIS];
    REAL T[BASIS];
    basis_functions(next ? in_next_frame[i] : x, n, next, N, T);
    precise REAL sum = REAL(0);
    for (int r = 0; r <= MAX_DEGREE; ++r) {
      if (r <= n) sum += cached_coefficient(next, r) * N[r];
    }
    v[i] = DERIVATIVE > n ? REAL(0) : sum;  // (inside the domain: never NaN)
#else
    v[i] = block_value(next ? in_next_frame[i] : x, n, next);  // (float32's DERIVATIVE is 0)
#endif
  }
  values4[(curve.output_base + first - curve.sample_start) / uint(BLOCK)] = REAL4(v[0], v[1], v[2], v[3]);
}

// VEC4_BLOCKS: the run's windows of BLOCK * LANES consecutive samples from window `w`, while
// a window's samples lie in one span or two neighbouring ones (one pass of evaluate_block
// each); returns the first window it leaves to be taken one sample at a time (evaluate_run), or
// the number of whole windows before the dispatch's end. The lanes of a team search from the
// same sample and step over the same knots, so they agree on every branch here, and on lavapipe
// no lane waits for another.
uint evaluate_blocks(uint first_sample, uint w) {
  const uint lane = gl_LocalInvocationID.x % uint(LANES);
  const uint team = team_of(first_sample);
  const uint window = uint(BLOCK * LANES);
  const CurveRecord curve = load_curve(0u);
  split_step(curve);
  const int n = DEGREE;
  const uint first_span = uint(n);
  const uint last_span = first_span + curve.intervals - 1u;
  const uint windows = whole_windows(team);
  if (w >= windows) return windows;
  bool outside;
  uint cached_span = 0xffffffffu;
  REAL x_first;
  uint j = locate(curve, team + w * window, n, 1, first_span, last_span, cached_span, x_first, outside);
  if (j < last_span) first_caches(curve, j, n);
  bool unplaced;
  REAL x_last = span_position(curve, team + w * window + window - 1u, j, last_span, outside, unplaced);
  if (unplaced || !(j < last_span && x_first >= span_begin(n) && x_first <= x_last && x_last < next_end(n))) return w;
  for (;;) {  // one span per pass
    for (;;) {  // one window per pass, its samples in span j or j + 1
      evaluate_block(curve, team + w * window + lane * uint(BLOCK), n, j, last_span);
      ++w;
      if (w == windows) return w;
      // The next window's last sample from the anchor (no rule moves a sample inside the
      // domain), unless it is the grid's last, which lies at range_b exactly.
      const uint window_last = team + w * window + window - 1u;
      if (EXTRAPOLATION != int(EXTEND) && is_last(curve, window_last - curve.sample_start)) break;
      x_last = block_position(curve, window_last);
      if (!(x_last >= span_begin(n) && x_last < next_end(n))) break;
    }
    // Window w ends past span j + 1: step on a span where it starts in span j + 1, else
    // search again (in a call of its own, after window w one sample at a time).
    REAL x_start = block_position(curve, team + w * window);
    if (!(j + 1u < last_span && x_start >= next_begin(n))) return w;
    follow_frame(left_remainder);
    ++j;  // the first span takes the second's place, and the second the one after
    step_caches(curve, j + 1u, n);
    x_start = block_position(curve, team + w * window);
    x_last = span_position(curve, team + w * window + window - 1u, j, last_span, outside, unplaced);
    if (unplaced || !(x_start <= x_last && x_last < next_end(n))) return w;
  }
  return w;
}

// Blocks from window w on (evaluate_blocks), then what main takes one sample at a time: samples
// s_begin .. s_end - 1 of the run, the window where the blocks stopped, or all past the whole
// windows. w moves past them.
void blocks_then_one_at_a_time(uint first_sample, inout uint w, out int s_begin, out int s_end) {
  const uint stop = evaluate_blocks(first_sample, w);
  s_begin = int(stop) * BLOCK;
  s_end = stop < whole_windows(team_of(first_sample)) ? s_begin + BLOCK : RUN;
  w = stop + 1u;
}

#endif
