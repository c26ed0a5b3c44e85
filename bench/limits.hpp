// The algorithmic limits bench_core measures the CPU path against, in the same run:
//   thomas_natural_cubic  the classic natural cubic spline's fit (the tridiagonal system in the
//                         second derivatives of GSL's cspline and Numerical Recipes' spline),
//                         solved by the Thomas algorithm: the least work any cubic fit can do;
//   store_doubles         a loop that only stores doubles: the write bound of one core, which
//                         no evaluation writing as many values can beat.
#pragma once

#include <cstddef>
#include <span>
#include <vector>

namespace bench {

// The second derivatives M_0..M_m of the natural cubic spline through (t_i, p_i) (M_0 = M_m = 0):
// h_{i-1} M_{i-1} + 2 (h_{i-1} + h_i) M_i + h_i M_{i+1} = 6 (s_i - s_{i-1}), s_i the slope of
// interval i, by one forward sweep and one back substitution. Allocates its result and its one
// scratch array, as a library call returning them would.
inline std::vector<double> thomas_natural_cubic(std::span<const double> t, std::span<const double> p) {
  const std::size_t m = t.size() - 1;
  std::vector<double> second(m + 1, 0.0);  // the right-hand side, then the solution
  std::vector<double> upper(m + 1, 0.0);   // the eliminated super-diagonal
  double previous_h = t[1] - t[0];
  double previous_slope = (p[1] - p[0]) / previous_h;
  double previous_upper = 0.0;
  for (std::size_t i = 1; i < m; ++i) {
    const double h = t[i + 1] - t[i];
    const double slope = (p[i + 1] - p[i]) / h;
    const double pivot = 2.0 * (previous_h + h) - previous_h * previous_upper;
    previous_upper = h / pivot;
    upper[i] = previous_upper;
    second[i] = (6.0 * (slope - previous_slope) - previous_h * second[i - 1]) / pivot;
    previous_h = h;
    previous_slope = slope;
  }
  for (std::size_t i = m - 1; i >= 1; --i) second[i] -= upper[i] * second[i + 1];
  return second;
}

// Stores value, value + 1, ... into out (a distinct value each, so the loop is a store stream
// rather than one memset); the compiler vectorizes it to the core's widest stores.
inline void store_doubles(std::span<double> out, double value) {
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = value + static_cast<double>(i);
  asm volatile("" : : "r"(out.data()) : "memory");  // the stores are observed
}

}  // namespace bench
