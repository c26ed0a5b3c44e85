// Seed steps 2 and 3: the n + 1 basis functions that are nonzero on one knot span, and their
// derivatives, by the Cox-de Boor triangle. shaders/evaluate.comp runs the same loop.
#pragma once

#include <array>
#include <cassert>
#include <cstddef>
#include <span>
#include <type_traits>
#include <utility>

namespace bspline {

inline constexpr int max_degree = 15;

// Calls f.template operator()<D>() with D = degree for 1 <= degree <= max_degree, else with
// D = 0: the hot loops take the degree as a compile-time constant (like the shader's
// specialization constant), so the compiler unrolls the triangle.
template <typename F>
void with_fixed_degree(int degree, F&& f) {
  [&]<int... D>(std::integer_sequence<int, D...>) {
    const bool fixed = ((degree == D + 1 ? (f.template operator()<D + 1>(), true) : false) || ...);
    if (!fixed) f.template operator()<0>();
  }
  (std::make_integer_sequence<int, max_degree>{});
}

// The reciprocal knot differences of one span j, the only divisions of the triangle:
// inverse[p(p-1)/2 + r] = 1 / (l_{j+r+1} - l_{j+r+1-p}), p = 1..n, r = 0..p-1. They depend on
// the span alone, so dense samples compute them once per span.
inline constexpr std::size_t reciprocal_count(int degree) {
  return static_cast<std::size_t>(degree) * static_cast<std::size_t>(degree + 1) / 2;
}
using SpanReciprocals = std::array<double, reciprocal_count(max_degree)>;

// Fills `inverse` for span j = span. Preconditions: those of basis_functions.
// FixedDegree > 0 (equal to degree) lets the compiler unroll the loops; the arithmetic is the same.
template <int FixedDegree = 0>
inline void span_reciprocals(std::span<const double> knots, int runtime_degree, std::size_t span,
                             SpanReciprocals& inverse) {
  const int degree = FixedDegree > 0 ? FixedDegree : runtime_degree;
  assert(degree == runtime_degree && degree >= 0 && degree <= max_degree);
  assert(span >= static_cast<std::size_t>(degree) && span + degree + 1 < knots.size());
  const double* lambda = knots.data() + span;
  std::size_t i = 0;
  for (int p = 1; p <= degree; ++p) {
    for (int r = 0; r < p; ++r) inverse[i++] = 1.0 / (lambda[r + 1] - lambda[r + 1 - p]);
  }
}

// Brings `inverse`, which holds the reciprocals of span `cached`, to span `span`: nothing if
// it is the same span, a shift and one division per level for the next span (those of
// consecutive spans overlap), else span_reciprocals(). Updates `cached`. Same values as
// span_reciprocals() in every case.
template <int FixedDegree = 0>
[[gnu::always_inline]] inline void update_span_reciprocals(std::span<const double> knots, int runtime_degree,
                                                           std::size_t span, std::size_t& cached,
                                                           SpanReciprocals& inverse) {
  const int degree = FixedDegree > 0 ? FixedDegree : runtime_degree;
  if (span == cached) return;
  if (span != cached + 1) {
    span_reciprocals<FixedDegree>(knots, degree, span, inverse);
    cached = span;
    return;
  }
  const double* lambda = knots.data() + span;
  double* level = inverse.data();
  for (int p = 1; p <= degree; level += p, ++p) {
    for (int r = 0; r + 1 < p; ++r) level[r] = level[r + 1];
    level[p - 1] = 1.0 / (lambda[p] - lambda[0]);
  }
  cached = span;
}

// The triangle of basis_functions_with (below) over accessors: lambda[k] is l_{j+k} and
// level_of(p)[r] level p's reciprocal r, each a double or a Value of one per lane (lanes in
// different spans, each given its own span's knots and reciprocals: the arithmetic per lane is
// the same). Preconditions: those of basis_functions_with. Always inlined, so that it runs on
// the vectors of the SIMD build that calls it.
// Where t lies, as far as the caller knows it (every lane), which leaves out operations whose
// results are exact: the same bits, fewer operations.
//   in_span: the caller keeps only lanes whose t lies in [lambda[0], lambda[1]) (and is not
//     NaN). There every value level's first term (lambda[1] - t) N[0] / (...) is >= +0, so
//     adding it to the zero before it gives itself, and the addition is left out.
//   first_knot: t == lambda[0] (the fit's point rows: t_i is its span's first knot), so also
//     in_span. There t - lambda[0] is +0, so each level's last function N[p] is +0 and, at the
//     next level, N[p] / (...) times anything is +0 too: those products and sums are left out
//     (a cubic's 18 multiplications become 11).
enum class TrianglePoint { anywhere, in_span, first_knot };
template <int FixedDegree = 0, TrianglePoint Where = TrianglePoint::anywhere, typename Knots, typename Levels,
          typename Value>
[[gnu::always_inline]] inline void basis_triangle(int runtime_degree, const Knots& lambda, const Levels& level_of,
                                                  const Value& t, int order, Value* N) {
  constexpr bool InSpan = Where != TrianglePoint::anywhere;
  constexpr bool FirstKnot = Where == TrianglePoint::first_knot;
  const int degree = FixedDegree > 0 ? FixedDegree : runtime_degree;
  const Value zero{};  // 0 in every lane
  if (order > degree) {
    for (int r = 0; r <= degree; ++r) N[r] = zero;
    return;
  }
  N[0] = zero + 1.0;
  const int value_levels = degree - order;
  // Unrolled whatever the degree (FixedDegree's loops have constant bounds): GCC's own size
  // limit keeps the larger triangles of vectors (degree 5 and up) as loops, whose indexing then
  // goes through memory. The same operations in the same order either way.
#pragma GCC unroll 16
  for (int p = 1; p <= degree; ++p) {
    const auto& level = level_of(p);
    // N[r] holds N_{j-p+1+r}^{p-1}, whose support is [lambda[r+1-p], lambda[r+1]).
    Value saved = zero;
    if (p <= value_levels) {
#pragma GCC unroll 16
      for (int r = 0; r < p; ++r) {
        if (FirstKnot && r > 0 && r == p - 1) {  // N[r], level p - 1's last, is +0
          N[r] = saved;
          saved = zero;
          continue;
        }
        const Value temp = N[r] * level[r];
        N[r] = InSpan && r == 0 ? (lambda[1] - t) * temp : saved + (lambda[r + 1] - t) * temp;
        saved = FirstKnot && r == p - 1 ? zero : (t - lambda[r + 1 - p]) * temp;
      }
    } else {
#pragma GCC unroll 16
      for (int r = 0; r < p; ++r) {
        const Value temp = static_cast<double>(p) * N[r] * level[r];
        N[r] = saved - temp;
        saved = temp;
      }
    }
    N[p] = saved;
  }
}

// Writes N_{j-n}^n(t) .. N_j^n(t) (order = 0) or their derivatives of the given order into
// out[0..n], for j = span and that span's reciprocals. The triangle climbs from N_j^0 = 1 one
// degree at a time; the first n - order levels use the value recurrence (seed step 2),
//   N_i^p = (t - l_i) / (l_{i+p} - l_i) N_i^{p-1} + (l_{i+p+1} - t) / (l_{i+p+1} - l_{i+1}) N_{i+1}^{p-1},
// and the last `order` levels the derivative recurrence (seed step 3),
//   D N_i^p = p (D N_i^{p-1} / (l_{i+p} - l_i) - D N_{i+1}^{p-1} / (l_{i+p+1} - l_{i+1})).
// t may lie outside [l_j, l_{j+1}): the result then continues that span's polynomial piece.
// Orders above n give zeros. No allocation.
// `level(p)` points at level p's reciprocals (the p values of SpanReciprocals' level p), so
// they may come from a table shared by many spans (see the fit's point rows).
// Preconditions (asserted): 0 <= degree <= max_degree, order >= 0, span >= degree,
// span + degree + 1 < knots.size(), out.size() >= degree + 1, distinct knots where divided by.
// FixedDegree > 0 (equal to degree) lets the compiler unroll the loops; the arithmetic is the same.
// Value is double, or a vector of doubles (GCC's vector_size) holding several samples of the
// one span: every lane then gets exactly the value that double would give it. t comes by
// reference: a vector passed by value changes registers between target_clones variants.
template <int FixedDegree = 0, typename Levels, typename Value>
inline void basis_functions_with(std::span<const double> knots, int runtime_degree, std::size_t span,
                                 const Levels& level_of, const Value& t, int order,
                                 std::span<std::type_identity_t<Value>> out) {
  const int degree = FixedDegree > 0 ? FixedDegree : runtime_degree;
  assert(degree == runtime_degree && degree >= 0 && degree <= max_degree && order >= 0);
  assert(span >= static_cast<std::size_t>(degree) && span + degree + 1 < knots.size());
  assert(out.size() > static_cast<std::size_t>(degree));
  const double* lambda = knots.data() + span;  // lambda[k] = l_{j+k}, k in [-n, n+1]
  basis_triangle<FixedDegree>(degree, lambda, level_of, t, order, out.data());
}

// The same with the span's reciprocals in a SpanReciprocals.
template <int FixedDegree = 0>
inline void basis_functions(std::span<const double> knots, int runtime_degree, std::size_t span,
                            const SpanReciprocals& inverse, double t, int order, std::span<double> out) {
  const auto level_of = [&](int p) { return inverse.data() + static_cast<std::size_t>(p * (p - 1) / 2); };
  basis_functions_with<FixedDegree>(knots, runtime_degree, span, level_of, t, order, out);
}

// The same for a one-off evaluation: computes the span's reciprocals first.
inline void basis_functions(std::span<const double> knots, int degree, std::size_t span, double t, int order,
                            std::span<double> out) {
  SpanReciprocals inverse;
  span_reciprocals(knots, degree, span, inverse);
  basis_functions(knots, degree, span, inverse, t, order, out);
}

// Writes every derivative order 0..max_order of the nonzero basis functions:
// out[k * (degree + 1) + r] = d^k/dt^k N_{span-degree+r}^degree(t). Orders above degree are 0.
// Preconditions: those of basis_functions, and out.size() >= (max_order + 1) * (degree + 1).
inline void basis_derivatives(std::span<const double> knots, int degree, std::size_t span, double t, int max_order,
                              std::span<double> out) {
  assert(max_order >= 0);
  const std::size_t width = static_cast<std::size_t>(degree) + 1;
  assert(out.size() >= (static_cast<std::size_t>(max_order) + 1) * width);
  for (int k = 0; k <= max_order; ++k) {
    basis_functions(knots, degree, span, t, k, out.subspan(static_cast<std::size_t>(k) * width, width));
  }
}

}  // namespace bspline
