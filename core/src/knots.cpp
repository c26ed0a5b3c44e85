#include "bspline/knots.hpp"

#include <cassert>
#include <cstdint>

namespace bspline {

void fill_knots(std::span<const double> t, int degree, bool periodic, std::span<double> knots) {
  assert(t.size() >= 2 && degree >= 0);
  const std::size_t m = t.size() - 1;
  const std::size_t n = static_cast<std::size_t>(degree);
  assert(knots.size() == knot_count(m, degree));

  for (std::size_t i = 0; i <= m; ++i) knots[n + i] = t[i];
  if (periodic) {
    const double period = t[m] - t[0];
    const auto im = static_cast<std::int64_t>(m);
    for (std::size_t k = 1; k <= n; ++k) {
      // Left: index -k; right: index m + k. Floor division handles m < n (several wraps).
      const std::int64_t left = -static_cast<std::int64_t>(k);
      const std::int64_t left_wraps = (left - (im - 1)) / im;  // floor(left / m), left < 0
      knots[n - k] = t[static_cast<std::size_t>(left - left_wraps * im)] + static_cast<double>(left_wraps) * period;
      const std::int64_t right = im + static_cast<std::int64_t>(k);
      const std::int64_t right_wraps = right / im;
      knots[n + m + k] =
          t[static_cast<std::size_t>(right - right_wraps * im)] + static_cast<double>(right_wraps) * period;
    }
  } else {
    const double first_step = t[1] - t[0];
    const double last_step = t[m] - t[m - 1];
    for (std::size_t k = 1; k <= n; ++k) {
      knots[n - k] = t[0] - static_cast<double>(k) * first_step;
      knots[n + m + k] = t[m] + static_cast<double>(k) * last_step;
    }
  }
}

std::vector<double> make_knots(std::span<const double> t, int degree, bool periodic) {
  std::vector<double> knots(knot_count(t.size() - 1, degree));
  fill_knots(t, degree, periodic, knots);
  return knots;
}

}  // namespace bspline
