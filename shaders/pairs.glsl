// Float pairs for float32's positions: hi + lo, the two floats' exact sum, carries about 48 bits
// of a point relative to the curve's origin (shaders/interface.h). The operations are the
// error-free transformations of double-float arithmetic (Knuth's TwoSum, products of 12-bit
// pieces, which floats hold exactly), `precise` so that the compiler neither fuses nor
// reassociates them. Included by evaluate.comp in its float32 build only.
#ifndef BSPLINE_PAIRS_GLSL
#define BSPLINE_PAIRS_GLSL

// a + b as (s, e): s = fl(a + b) and e its rounding error, exactly.
vec2 two_sum(float a, float b) {
  precise float s = a + b;
  precise float v = s - a;
  precise float e = (a - (s - v)) + (b - v);
  return vec2(s, e);
}

// The pair whose hi is its rounded sum (|lo| at most half an ulp of hi): what comparisons need.
vec2 normalized(float hi, float lo) { return two_sum(hi, lo); }

// Adds `term` to the unevaluated sum.x + sum.y, keeping the rounding error of sum.x in sum.y.
void add_term(inout vec2 sum, float term) {
  const vec2 t = two_sum(sum.x, term);
  precise float e = sum.y + t.y;
  sum = vec2(t.x, e);
}

vec2 pair_sum(vec2 a, vec2 b) {
  const vec2 s = two_sum(a.x, b.x);
  precise float e = s.y + (a.y + b.y);
  return normalized(s.x, e);
}

// Comparisons of normalized pairs.
bool pair_less(vec2 a, vec2 b) { return a.x < b.x || (a.x == b.x && a.y < b.y); }
bool pair_less_equal(vec2 a, vec2 b) { return a.x < b.x || (a.x == b.x && a.y <= b.y); }
bool pair_equal(vec2 a, vec2 b) { return a.x == b.x && a.y == b.y; }

// Adds piece * s1 and piece * s0 to the sum: products of a 12-bit integer piece (times a power
// of 2) and a 12-bit float piece, which floats hold exactly.
void add_products(inout vec2 sum, float piece, float s1, float s0) {
  precise float high = piece * s1;
  precise float low = piece * s0;
  add_term(sum, high);
  add_term(sum, low);
}

// k * s for any k < 2^32: k in three pieces of 12 bits (times powers of 2) and s.x in two of
// 12, whose products floats hold exactly, summed without loss; k * s.lo only rounds in the tail.
vec2 pair_multiple(vec2 s, uint k) {
  const float s1 = uintBitsToFloat(floatBitsToUint(s.x) & 0xfffff000u);
  precise float s0 = s.x - s1;
  vec2 sum = vec2(0.0);
  add_products(sum, float(k >> 24u) * 16777216.0, s1, s0);
  add_products(sum, float((k >> 12u) & 0xfffu) * 4096.0, s1, s0);
  add_products(sum, float(k & 0xfffu), s1, s0);
  precise float tail = sum.y + float(k) * s.y;
  return normalized(sum.x, tail);
}

#endif
