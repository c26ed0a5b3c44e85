// Small builders the test files share (problems to solve, not references: see oracles.hpp).
#pragma once

#include <algorithm>
#include <cstddef>
#include <string>
#include <vector>

#include "bspline/boundary.hpp"
#include "bspline/grid.hpp"

namespace helpers {

// Whether this is the sanitizer build (BSPLINE_SANITIZE). It checks memory and undefined
// behaviour, which the largest sweeps' biggest cases (million-point domains, every dimension)
// exercise no differently from their others, at a cost that would make CI's run half as long
// again: those sweeps leave such cases to the normal build, and say so in what they print.
#ifdef BSPLINE_TESTS_SANITIZED
inline constexpr bool sanitizer_build = true;
#else
inline constexpr bool sanitizer_build = false;
#endif

// The degrees first..last a sweep takes: all of them, or in the sanitizer build the two ends and
// the multiples of 3 between (1..7: 1, 3, 6, 7; 8..15: 8, 9, 12, 15), odd and even degrees both,
// whose code paths are the others' with other loop counts.
inline std::vector<int> sweep_degrees(int first, int last) {
  std::vector<int> degrees;
  for (int degree = first; degree <= last; ++degree) {
    if (!sanitizer_build || degree == first || degree == last || degree % 3 == 0) degrees.push_back(degree);
  }
  return degrees;
}

// The degrees first..last that sweep_degrees leaves out, as text ("2, 4, 5"; empty outside the
// sanitizer build), for the sweeps' printed notes.
inline std::string degrees_left_out(int first, int last) {
  const std::vector<int> taken = sweep_degrees(first, last);
  std::string text;
  for (int degree = first; degree <= last; ++degree) {
    if (std::find(taken.begin(), taken.end(), degree) != taken.end()) continue;
    text += (text.empty() ? "" : ", ") + std::to_string(degree);
  }
  return text;
}

// The positions of the evaluators' uniform grid of `count` samples over [a, b]
// (bspline::grid_positions, the rule Spline::evaluate_grid and the device follow).
inline std::vector<double> uniform_grid(std::size_t count, double a, double b) {
  std::vector<double> t(count);
  bspline::grid_positions(0, count, a, b, t);
  return t;
}

// The values with the last point set to the first: p_m = p_0, as periodic problems need.
inline std::vector<double> closed(std::vector<double> p, std::size_t d) {
  std::copy_n(p.begin(), d, p.end() - static_cast<std::ptrdiff_t>(d));
  return p;
}

// n - 1 explicit conditions split between the ends, orders 1, 2, ... at each, with values that
// differ by order and component.
inline bspline::Boundary clamped_for(int degree, std::size_t d) {
  std::vector<bspline::EndCondition> conditions;
  for (int k = 0; k < degree - 1; ++k) {
    std::vector<double> value(d);
    for (std::size_t c = 0; c < d; ++c) value[c] = 0.25 * (k + 1) - 0.5 * static_cast<double>(c);
    conditions.push_back({k % 2 == 0 ? bspline::End::left : bspline::End::right, k / 2 + 1, value});
  }
  return bspline::Boundary::explicit_conditions(conditions);
}

}  // namespace helpers
