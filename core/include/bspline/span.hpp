// Evaluation step 1: the knot interval lambda_j <= t < lambda_{j+1} that holds t.
#pragma once

#include <cassert>
#include <cstddef>
#include <span>

namespace bspline {

// Returns the span j of t among the real intervals j = degree .. knots.size() - degree - 2
// (those between t_0 and t_m): lambda_j <= t < lambda_{j+1}. t = t_m, and anything beyond,
// belongs to the last real interval (so f(t_m) = p_m); anything below t_0 to the first.
// A NaN t returns some valid span (its values come out NaN).
//
// `hint` is where to start (usually the previous sample's span): the search gallops away from
// it and then bisects, so its cost is O(log |j - hint|): O(1) for dense sorted samples,
// O(log m) at worst. It holds no state: the caller passes the hint in and keeps the result.
// Preconditions (asserted): knots strictly increasing over the real intervals,
// knots.size() >= 2 * degree + 2.
inline std::size_t find_span(std::span<const double> knots, int degree, double t, std::size_t hint) {
  assert(knots.size() >= 2 * static_cast<std::size_t>(degree) + 2);
  const std::size_t first = static_cast<std::size_t>(degree);
  const std::size_t last = knots.size() - first - 2;
  std::size_t lo = hint < first ? first : (hint > last ? last : hint);
  std::size_t hi;  // the answer lies in [lo, hi)
  if (t < knots[lo]) {
    hi = lo;  // invariant: t < knots[hi]
    std::size_t step = 1;
    for (;;) {
      if (hi - first <= step) {
        lo = first;
        break;
      }
      const std::size_t probe = hi - step;
      if (knots[probe] <= t) {
        lo = probe;
        break;
      }
      hi = probe;
      step *= 2;
    }
  } else {
    std::size_t step = 1;  // invariant: knots[lo] <= t
    for (;;) {
      if (lo + step > last) {
        hi = last + 1;
        break;
      }
      const std::size_t probe = lo + step;
      if (t < knots[probe]) {
        hi = probe;
        break;
      }
      lo = probe;
      step *= 2;
    }
  }
  while (hi - lo > 1) {
    const std::size_t mid = lo + (hi - lo) / 2;
    if (knots[mid] <= t) {
      lo = mid;
    } else {
      hi = mid;
    }
  }
  return lo;
}

}  // namespace bspline
