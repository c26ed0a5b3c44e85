// float32's double grid (shaders/interface.h's lattice flags): the CPU's grid point t_i = fl(fl(i * step) + a)
// (bspline/grid.hpp, numpy.linspace's rule) computed exactly, with integers. Where doubles are
// sparse beside the knot intervals, the double t differs from the exact a + i * step by up to
// half of double's spacing q there, which float resolves inside an interval; and a grid's
// points often lie exactly halfway between two doubles (its ends multiples of q, an even
// number of steps between them), where only double's own rounding of i * step decides. So the
// product is formed exactly (85 bits, from 32-bit words) and rounded to 53 bits, then a + p to
// a multiple of q (a is one, and the host takes every t in one binade), ties to even in t.
// The record then holds a - t_0 and the step as the 64 bits of their doubles. Included by
// evaluate.comp in its float32 build, after pairs.glsl. A module of its own (evaluate_grid_f32,
// built with BSPLINE_DOUBLE_GRID), not a specialization constant: lavapipe spends about 35 ms
// of each pipeline's creation on this code even where a constant leaves it out. The other
// modules get only the names position.glsl reads, double_grid a constant false there.
#ifndef BSPLINE_DOUBLE_GRID_GLSL
#define BSPLINE_DOUBLE_GRID_GLSL

#ifndef BSPLINE_DOUBLE_GRID
const bool double_grid = false;
void read_double_grid(CurveRecord curve) {}
vec2 grid_point(uint g) { return vec2(0.0); }
#else

// 64-bit unsigned integers as uvec2 (low word, high word).
uvec2 add64(uvec2 a, uvec2 b) {
  uint carry;
  const uint low = uaddCarry(a.x, b.x, carry);
  return uvec2(low, a.y + b.y + carry);
}
uvec2 sub64(uvec2 a, uvec2 b) {  // a >= b
  uint borrow;
  const uint low = usubBorrow(a.x, b.x, borrow);
  return uvec2(low, a.y - b.y - borrow);
}
bool less64(uvec2 a, uvec2 b) { return a.y < b.y || (a.y == b.y && a.x < b.x); }
uvec2 shift_left64(uvec2 a, int s) {  // 0 <= s < 64
  if (s == 0) return a;
  if (s >= 32) return uvec2(0u, a.x << uint(s - 32));
  return uvec2(a.x << uint(s), (a.y << uint(s)) | (a.x >> uint(32 - s)));
}
uvec2 shift_right64(uvec2 a, int s) {  // 0 <= s < 64
  if (s == 0) return a;
  if (s >= 32) return uvec2(a.y >> uint(s - 32), 0u);
  return uvec2((a.x >> uint(s)) | (a.y << uint(32 - s)), a.y >> uint(s));
}

// A double from its bits (low word, high word): ± mantissa 2^unit, the mantissa below 2^53.
struct Double {
  bool negative;
  uvec2 mantissa;
  int unit;
};
Double decode_double(vec2 bits_as_floats) {
  const uvec2 bits = floatBitsToUint(bits_as_floats);
  const int biased = int((bits.y >> 20) & 0x7ffu);
  Double x;
  x.negative = (bits.y >> 31) != 0u;
  x.mantissa = uvec2(bits.x, (bits.y & 0xfffffu) | (biased != 0 ? 0x100000u : 0u));
  x.unit = max(biased, 1) - 1075;
  return x;
}

// The grid of the curve an invocation takes (read_double_grid): whether it is one (a batch's
// other curves are not), its step, a - t_0 in units of q (below 2^47: the host's condition),
// q's exponent and whether t_0 / q is odd.
bool double_grid = false;
Double grid_step;
bool grid_start_negative = false;
uvec2 grid_start = uvec2(0u);
int lattice_exponent = 0;
bool origin_odd = false;
uint grid_sample_start = 0u;  // the curve's first sample among the dispatch's
uint grid_last = 0u;          // the index of its last sample, which lies at range_b
vec2 grid_end = vec2(0.0);    // range_b

void read_double_grid(CurveRecord curve) {
  const uint biased = (curve.flags >> BSPLINE_LATTICE_SHIFT) & 0xffu;  // q's float exponent, or 0
  double_grid = biased != 0u;
  grid_step = decode_double(curve.step);
  const Double start = decode_double(curve.range_a);  // a multiple of q
  lattice_exponent = int(biased) - 127;
  const int shift = start.unit - lattice_exponent;
  grid_start_negative = start.negative;
  grid_start = shift >= 0 ? shift_left64(start.mantissa, shift) : shift_right64(start.mantissa, min(-shift, 63));
  origin_odd = (curve.flags & BSPLINE_FLAG_ORIGIN_ODD) != 0u;
  grid_sample_start = curve.sample_start;
  grid_last = curve.last_lo;
  grid_end = curve.range_b;
}

// fl(i * step): the exact product of i and the mantissa (85 bits in three words) rounded to 53
// bits, ties to even, as `kept` 2^(unit + drop).
uvec2 rounded_product(uint i, uvec2 mantissa, out int drop) {
  uint c1, c0, d1, d0;
  umulExtended(i, mantissa.x, c1, c0);
  umulExtended(i, mantissa.y, d1, d0);
  uint carry;
  const uint w1 = uaddCarry(c1, d0, carry);
  const uint w2 = d1 + carry;
  const int top = w2 != 0u ? 64 + findMSB(w2) : (w1 != 0u ? 32 + findMSB(w1) : findMSB(c0));
  drop = max(top + 1 - 53, 0);  // at most 32
  if (drop == 0) return uvec2(c0, w1);
  uvec2 kept = drop == 32 ? uvec2(w1, w2)
                          : uvec2((c0 >> uint(drop)) | (w1 << uint(32 - drop)),
                                  (w1 >> uint(drop)) | (w2 << uint(32 - drop)));
  const uint rest = drop == 32 ? c0 : c0 & ((1u << uint(drop)) - 1u);
  const uint halfway = 1u << uint(drop - 1);
  if (rest > halfway || (rest == halfway && (kept.x & 1u) != 0u)) kept = add64(kept, uvec2(1u, 0u));
  return kept;
}

// Sample i's t - t_0 on the CPU's grid, as an exact pair.
vec2 double_grid_point(uint i) {
  int drop;
  const uvec2 product = rounded_product(i, grid_step.mantissa, drop);
  // fl(a + p) = a + q n, n = p / q rounded to an integer, ties to an even a / q + n.
  const int shift = lattice_exponent - (grid_step.unit + drop);  // p / q = product 2^-shift
  uvec2 n = uvec2(0u);
  if (shift <= 0) {
    n = shift_left64(product, -shift);
  } else if (shift <= 54) {  // beyond, p < q / 2
    n = shift_right64(product, shift);
    const uvec2 rest = sub64(product, shift_left64(n, shift));
    const uvec2 halfway = shift_left64(uvec2(1u, 0u), shift - 1);
    const bool odd = origin_odd != ((grid_start.x & 1u) != 0u) != ((n.x & 1u) != 0u);
    if (less64(halfway, rest) || (rest == halfway && odd)) n = add64(n, uvec2(1u, 0u));
  }
  // a - t_0 + p = ±grid_start q ± n q.
  bool negative = grid_start_negative;
  uvec2 sum;
  if (grid_start_negative == grid_step.negative) {
    sum = add64(grid_start, n);
  } else if (less64(n, grid_start)) {
    sum = sub64(grid_start, n);
  } else {
    sum = sub64(n, grid_start);
    negative = grid_step.negative;
  }
  // sum < 2^48: two floats of 24 bits each, times q (a power of 2) exactly.
  const float q = uintBitsToFloat(uint(lattice_exponent + 127) << 23);
  const float high = float((sum.x >> 24u) | (sum.y << 8u)) * 16777216.0 * q;
  const float low = float(sum.x & 0xffffffu) * q;
  const vec2 point = two_sum(high, low);
  return negative ? -point : point;
}

// Dispatch sample g's t - t_0 (the grid's last sample: range_b). Sample indices stay below
// 2^32 (the host's condition).
vec2 grid_point(uint g) {
  const uint i = job.first_lo + (g - grid_sample_start);
  return i == grid_last ? grid_end : double_grid_point(i);
}

#endif  // BSPLINE_DOUBLE_GRID

#endif
