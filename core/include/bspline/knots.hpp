// Seed step 1: the knot vector lambda_0 .. lambda_{m+2n}.
#pragma once

#include <cstddef>
#include <span>
#include <vector>

namespace bspline {

// Number of knots of a degree-n spline over m intervals: m + 2n + 1.
constexpr std::size_t knot_count(std::size_t intervals, int degree) {
  return intervals + 2 * static_cast<std::size_t>(degree) + 1;
}

// Writes the knot vector for the parameters t_0 < ... < t_m into `knots`.
//   open (periodic = false): n extra knots at each end, spaced like the first / last interval:
//     t_{-k} = t_0 - k (t_1 - t_0),  t_{m+k} = t_m + k (t_m - t_{m-1}),  k = 1..n
//   periodic: the knots continue with the period P = t_m - t_0:
//     t_{i} = t_{i mod m} + floor(i / m) P  for every integer i, so t_{-k} = t_{m-k} - P.
// Preconditions (asserted; validated by interpolate()): t.size() >= 2, t strictly increasing,
// degree >= 0, knots.size() == knot_count(t.size() - 1, degree).
void fill_knots(std::span<const double> t, int degree, bool periodic, std::span<double> knots);

// The same, allocating the result.
std::vector<double> make_knots(std::span<const double> t, int degree, bool periodic);

}  // namespace bspline
