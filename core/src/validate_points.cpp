#include "validate_points.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "bspline/basis.hpp"
#include "bspline/error.hpp"

namespace bspline {

Validated validate_interpolation(const Points& points, int degree, const Boundary& boundary) {
  if (degree < 1 || degree > max_degree) {
    throw Error(ErrorKind::parameter,
                "degree " + std::to_string(degree) + " is out of range 1.." + std::to_string(max_degree));
  }
  const std::size_t d = points.dimension;
  if (d == 0) throw Error(ErrorKind::data, "the points need at least one value column");
  const std::size_t count = points.t.size();
  if (count < 2) {
    throw Error(ErrorKind::data, "interpolation needs at least 2 points, got " + std::to_string(count));
  }
  if (points.values.size() != count * d) {
    throw Error(ErrorKind::data, std::to_string(count) + " points of dimension " + std::to_string(d) + " need " +
                                     std::to_string(count * d) + " values, got " +
                                     std::to_string(points.values.size()));
  }
  const auto& t = points.t;
  // Gaps of at least the smallest normal double between finite ends: finite, strictly increasing,
  // and (checked again with the knots) resolvable; gaps that are only subnormal are named there.
  const MagnitudeScan p_scan = scan_magnitudes(points.values);
  const bool normal_gaps = gaps_at_least(t, std::numeric_limits<double>::min());
  const bool all_fine =
      std::isfinite(t.front()) && std::isfinite(t.back() - t.front()) && p_scan.all_finite && normal_gaps;
  for (std::size_t i = 0; i < (all_fine ? 0 : count); ++i) {  // only to name what is wrong
    if (!std::isfinite(t[i])) {
      throw Error(ErrorKind::data, "t[" + std::to_string(i) + "] = " + format_number(t[i]) + " is not finite", i);
    }
    if (i > 0 && !(t[i] > t[i - 1])) {
      throw Error(ErrorKind::data,
                  "t[" + std::to_string(i) + "] = " + format_number(t[i]) + " is not greater than t[" +
                      std::to_string(i - 1) + "] = " + format_number(t[i - 1]) + " (t must increase strictly)",
                  i);
    }
    if (i > 0 && !std::isfinite(t[i] - t[0])) {
      throw Error(ErrorKind::data,
                  "t[" + std::to_string(i) + "] = " + format_number(t[i]) + ": the range of t overflows", i);
    }
    for (std::size_t k = 0; k < d; ++k) {
      const double v = points.values[i * d + k];
      if (!std::isfinite(v)) {
        throw Error(ErrorKind::data,
                    "p[" + std::to_string(i) + "]" + (d > 1 ? "[" + std::to_string(k) + "]" : std::string()) + " = " +
                        format_number(v) + " is not finite",
                    i);
      }
    }
  }
  if (boundary.kind == Boundary::Kind::periodic && degree % 2 == 0 && (count - 1) % 2 == 0) {
    // sum (-1)^i N_i vanishes at every knot of a periodic spline of even degree over an even
    // number of intervals: the system is singular whatever the spacing.
    throw Error(ErrorKind::data, "periodic interpolation of even degree " + std::to_string(degree) +
                                     " is singular when the number of intervals is even (here " +
                                     std::to_string(count - 1) + "): use an odd degree, or add or remove a point");
  }
  const std::size_t free_orders = static_cast<std::size_t>(degree + 1) / 2;  // k for n = 2k - 1
  if (boundary.kind == Boundary::Kind::natural && degree % 2 == 1 && count < free_orders) {
    throw Error(ErrorKind::data, "natural end conditions of degree " + std::to_string(degree) + " need at least " +
                                     std::to_string(free_orders) + " points, got " + std::to_string(count) +
                                     " (fewer leave the spline undetermined)");
  }
  for (const EndCondition& c : boundary.conditions) {
    for (double v : c.value) {
      if (!std::isfinite(v))
        throw Error(ErrorKind::parameter, "an end condition value is not finite: " + format_number(v));
    }
  }
  if (boundary.kind == Boundary::Kind::periodic) {
    // p_m may differ from p_0 by rounding (sin over linspace(0, 2 pi, m + 1) ends at -2.4e-16):
    // 4 units of 2^-52 of the component's max |p|. The fit never reads p_m (t_m repeats t_0).
    const std::size_t m = count - 1;
    for (std::size_t k = 0; k < d; ++k) {
      const double first = points.values[k];
      const double last = points.values[m * d + k];
      if (first == last) continue;
      double largest = 0.0;
      for (std::size_t i = 0; i <= m; ++i) largest = std::max(largest, std::abs(points.values[i * d + k]));
      if (!(std::abs(last - first) <= 4 * 0x1p-52 * largest)) {
        throw Error(ErrorKind::data,
                    "periodic interpolation needs p[" + std::to_string(m) + "] = p[0] (to 4 * 2^-52 of max |p|), but p[" +
                        std::to_string(m) +
                        "]" + (d > 1 ? "[" + std::to_string(k) + "]" : std::string()) + " = " + format_number(last) +
                        " and p[0]" + (d > 1 ? "[" + std::to_string(k) + "]" : std::string()) + " = " +
                        format_number(first),
                    m);
      }
    }
  }
  return {points_scale(p_scan), normal_gaps};
}

}  // namespace bspline
