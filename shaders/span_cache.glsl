// evaluate.comp's span search and span cache: what the samples of one knot span share, read or
// computed once per span. float64 holds the knots themselves, as core/include/bspline/span.hpp
// does, so that its results are the CPU's bit for bit; float32 holds them in the span's own
// frame (t - lambda_j, from the host's widths), so that the basis triangle works with small,
// local numbers whatever the magnitude of t. Included by evaluate.comp after its constants.
#ifndef BSPLINE_SPAN_CACHE_GLSL
#define BSPLINE_SPAN_CACHE_GLSL

// Knot `index` <= t, and t < knot `index`: the search's two comparisons (float32: of pairs).
#ifdef BSPLINE_FLOAT64
bool knot_at_or_below(uint index, POINT t) { return knots[index] <= t; }
bool below_knot(POINT t, uint index) { return t < knots[index]; }
#else
bool knot_at_or_below(uint index, POINT t) { return pair_less_equal(knot_pair(index), t); }
bool below_knot(POINT t, uint index) { return pair_less(t, knot_pair(index)); }
#endif

// find_span(): galloping from the hint, then bisection, over the curve's knots (base: its
// first); t_m and beyond -> the last real span.
uint find_span(POINT t, uint hint, uint base, uint first, uint last) {
  uint lo = clamp(hint, first, last);
  uint hi;
  if (below_knot(t, base + lo)) {
    hi = lo;
    uint step = 1u;
    for (;;) {
      if (hi - first <= step) {
        lo = first;
        break;
      }
      const uint probe = hi - step;
      if (knot_at_or_below(base + probe, t)) {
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
      if (below_knot(t, base + probe)) {
        hi = probe;
        break;
      }
      lo = probe;
      step *= 2u;
    }
  }
  while (hi - lo > 1u) {
    const uint mid = lo + (hi - lo) / 2u;
    if (knot_at_or_below(base + mid, t)) {
      lo = mid;
    } else {
      hi = mid;
    }
  }
  return lo;
}

// What a span's samples share, cached: its knots lambda[k] = l_{j-n+1+k}, k = 0..2n-1
// (lambda[n-1] is l_j; float32: l_{j-n+1+k} - l_j), its n+1 coefficients of d components, and
// the reciprocals inverse[p(p-1)/2 + r] = 1 / (l_{j+r+1} - l_{j+r+1-p}). float32 also keeps
// the widths around l_j (widths[k] = l_{j-n+2+k} - l_{j-n+1+k}, from which its frame's knots are
// summed; degree 0: widths[0], the span's own), the remainders of those from l_j on
// (remainders[i] of widths[q - 1 + i], q = max(n, 1): the host's double width less the float,
// by which the anchor moves from frame to frame) and that of the width before them
// (left_remainder), and with TANGENTS the n coefficients of f'. Each invocation's own (private)
// variables, which load_span fills and next_span moves on in place.
const int RECIPROCALS = MAX_DEGREE * (MAX_DEGREE + 1) / 2;
const int LAMBDAS = 2 * MAX_DEGREE;
const int COEFFICIENTS = (MAX_DEGREE + 1) * MAX_DIMENSION;
const int INVERSES = RECIPROCALS > 0 ? RECIPROCALS : 1;
const int WIDTHS = 2 * MAX_DEGREE - 1;
const int REMAINDERS = MAX_DEGREE;
const int BASIS = MAX_DEGREE + 1;  // the nonzero basis functions at most
REAL lambda[LAMBDAS];
REAL c[COEFFICIENTS];
REAL inverse[INVERSES];
REAL remainders[REMAINDERS];  // (float64 leaves these two unused)
REAL left_remainder;
#ifndef BSPLINE_FLOAT64
REAL span_width;  // l_{j+1} - l_j
REAL span_reach;  // where the cached spans end in the frame: span_width (with _next: l_{j+2} - l_j)
REAL widths[WIDTHS];
REAL c_tangent[COEFFICIENTS];
#endif
#ifdef BSPLINE_VEC4_BLOCKS
// VEC4_BLOCKS: the same for the span after the cached one (j + 1), but for the widths and
// remainders, which follow the spans the blocks step (vec4_blocks.glsl). (d = 1, no tangents.)
REAL lambda_next[LAMBDAS];
REAL c_next[COEFFICIENTS];
REAL inverse_next[INVERSES];
#ifndef BSPLINE_FLOAT64
REAL span_width_next;
#endif
#endif

// What load_span and next_span read and compute, in one place so both give the same values:
// where span j's coefficients start, and reciprocal (p, r) from the cached knots.
uint span_coefficients(uint base, uint j, int n, int d) { return base + (j - uint(n)) * uint(d); }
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
REAL span_reciprocal(int n, int p, int r) { return REAL(1) / (lambda[n + r] - lambda[n + r - p]); }

// The cache's half width q = max(n, 1) around l_j: float64 caches 2q knots (degree 0: l_j and
// l_{j+1}, which only bound the span: its basis reads none), float32 2q - 1 widths.
int cached_half(int n) { return max(n, 1); }

#ifdef BSPLINE_FLOAT64
REAL span_knot(CurveRecord curve, uint j, int n, int k) {
  return knots[curve.knot_base + j - uint(cached_half(n)) + 1u + uint(k)];
}
// Where span j begins and ends in the cache's frame (float64: t itself).
REAL span_begin(int n) { return lambda[cached_half(n) - 1]; }
REAL span_end(int n) { return lambda[cached_half(n)]; }
#else
REAL span_begin(int n) { return REAL(0); }
REAL span_end(int n) { return span_width; }

// Span j's own knots, l_{j-n+1+k} - l_j, summed outwards from l_j over the host's widths.
void frame_knots(int n) {
  for (int k = 0; k < LAMBDAS; ++k) {
    if (k == n - 1) lambda[k] = REAL(0);
    if (k >= n && k < 2 * n) lambda[k] = lambda[k - 1] + widths[k - 1];
  }
  for (int i = 0; i < LAMBDAS; ++i) {
    const int k = n - 2 - i;
    if (k >= 0) lambda[k] = lambda[k + 1] - widths[k];
  }
}
// The widths float32 caches, q = cached_half(n), the k-th from knot record j - q + 1 + k (degree
// 0, the derivative of order n or a zero spline above it, caches its span's own); the span's
// width is widths[q - 1].
void set_span_width(int n) {
  span_width = widths[cached_half(n) - 1];
  span_reach = span_width;
}
#endif

// Fills the cache for span j of `curve` (degree n, dimension d).
void load_span(CurveRecord curve, uint j, int n, int d) {
#ifdef BSPLINE_FLOAT64
  for (int k = 0; k < 2 * MAX_DEGREE; ++k) {
    if (k < 2 * cached_half(n)) lambda[k] = span_knot(curve, j, n, k);
  }
#else
  const int q = cached_half(n);
  for (int k = 0; k < WIDTHS; ++k) {
    const uint i = j - uint(q) + 1u + uint(k);
    if (k < q - 1) {  // before l_j: the width alone
      widths[k] = width_record(curve.knot_base + i).x;
    } else if (k < 2 * q - 1) {
      const vec2 record = width_record(curve.knot_base + i);
      widths[k] = record.x;
      remainders[k - q + 1] = record.y;
    }
  }
  set_span_width(n);
  frame_knots(n);
  if (TANGENTS != 0) {
    const uint t_base = span_coefficients(curve.tangent_coefficient_base, j, n, d);
    for (int k = 0; k < COEFFICIENTS; ++k) {
      if (k < n * d) c_tangent[k] = coefficients[t_base + uint(k)];
    }
  }
#endif
  const uint c_base = span_coefficients(curve.coefficient_base, j, n, d);
  for (int k = 0; k < (MAX_DEGREE + 1) * MAX_DIMENSION; ++k) {
    if (k < (n + 1) * d) c[k] = coefficients[c_base + uint(k)];
  }
  for (int p = 1; p <= MAX_DEGREE; ++p) {
    for (int r = 0; r < MAX_DEGREE; ++r) {
      if (p <= n && r < p) inverse[p * (p - 1) / 2 + r] = span_reciprocal(n, p, r);
    }
  }
}

// Turns span j - 1's cache into span j's: what the two share moves down one place, and only
// one knot (float32: one width and its remainder, and the frame summed again), d coefficients
// and one reciprocal per level are read or computed (by load_span's functions, so the same
// values). Sorted samples take this step at every knot they pass, load_span only after a search.
void next_span(CurveRecord curve, uint j, int n, int d) {
#ifdef BSPLINE_FLOAT64
  for (int k = 0; k < 2 * MAX_DEGREE; ++k) {
    if (k < 2 * cached_half(n) - 1) {
      lambda[k] = lambda[k + 1];
    } else if (k == 2 * cached_half(n) - 1) {
      lambda[k] = span_knot(curve, j, n, k);
    }
  }
#else
  const int q = cached_half(n);
  const vec2 record = width_record(curve.knot_base + j + uint(q) - 1u);  // the width that enters, and its remainder
  for (int k = 0; k < WIDTHS; ++k) {
    if (k < 2 * q - 2) {
      widths[k] = widths[k + 1];
    } else if (k == 2 * q - 2) {
      widths[k] = record.x;
    }
  }
  left_remainder = remainders[0];
  for (int i = 0; i < REMAINDERS; ++i) {
    if (i < q - 1) {
      remainders[i] = remainders[i + 1];
    } else if (i == q - 1) {
      remainders[i] = record.y;
    }
  }
  set_span_width(n);
  frame_knots(n);
  if (TANGENTS != 0) {
    const uint t_base = span_coefficients(curve.tangent_coefficient_base, j, n, d);
    for (int k = 0; k < COEFFICIENTS; ++k) {
      if (k < (n - 1) * d) {
        c_tangent[k] = c_tangent[k + d];
      } else if (k < n * d) {
        c_tangent[k] = coefficients[t_base + uint(k)];
      }
    }
  }
#endif
  const uint c_base = span_coefficients(curve.coefficient_base, j, n, d);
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
        inverse[level + r] = span_reciprocal(n, p, r);
      }
    }
  }
}

#endif
