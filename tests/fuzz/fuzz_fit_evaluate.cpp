// Fit and evaluate on arbitrary numbers: the first bytes choose the degree, the boundary and
// the dimension; the rest are raw doubles (NaN, infinities, 1e300 and 1e-300 come easily),
// read either as t and p directly or with t built from positive gaps. A fit either fails with
// an Error or gives a spline with finite coefficients that meets every point to the
// interpolation's promise (1e-10 of max |p|), and takes finite values in its domain.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <vector>

#include "bspline/interpolate.hpp"
#include "fuzz.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 3) return 0;
  const int degree = 1 + data[0] % 15;
  const std::size_t dimension = 1 + data[1] % 3;
  const bool gaps = (data[2] & 1) != 0;
  bspline::Boundary boundary;
  switch ((data[2] >> 1) % 6) {
    case 0:
      boundary = bspline::Boundary::natural();
      break;
    case 1:
      boundary = bspline::Boundary::periodic();
      break;
    case 2:
      boundary = bspline::Boundary::not_a_knot();
      break;
    case 3:
      boundary = bspline::Boundary::clamped();
      break;
    default: {  // n - 1 first-and-higher derivative conditions, alternating ends
      std::vector<bspline::EndCondition> conditions;
      for (int k = 0; k < degree - 1; ++k) {
        conditions.push_back({k % 2 == 0 ? bspline::End::left : bspline::End::right, 1 + k / 2, {0.5 * k}});
      }
      boundary = bspline::Boundary::explicit_conditions(conditions);
    }
  }
  const std::size_t numbers = std::min<std::size_t>((size - 3) / 8, 400);
  std::vector<double> raw(numbers);
  if (numbers > 0) std::memcpy(raw.data(), data + 3, numbers * 8);
  const std::size_t rows = numbers / (1 + dimension);
  std::vector<double> t(rows), p(rows * dimension);
  double position = 0.0;
  for (std::size_t i = 0; i < rows; ++i) {
    const double first = raw[i * (1 + dimension)];
    position += std::abs(first);
    t[i] = gaps ? position : first;
    for (std::size_t k = 0; k < dimension; ++k) p[i * dimension + k] = raw[i * (1 + dimension) + 1 + k];
  }
  if (boundary.kind == bspline::Boundary::Kind::periodic && rows > 1) {  // often meet p_m = p_0
    if (data[2] & 8) std::copy(p.begin(), p.begin() + static_cast<std::ptrdiff_t>(dimension), p.end() - static_cast<std::ptrdiff_t>(dimension));
  }
  refuse_with_message([&] {
    const bspline::Spline spline = bspline::interpolate({t, p, dimension}, degree, boundary);
    for (double c : spline.coefficients()) FUZZ_REQUIRE(std::isfinite(c));
    // The interpolation's scale: max |p|, but no less than the smallest normal double
    // (subnormal points carry fewer digits than the promise).
    double largest = std::numeric_limits<double>::min();
    for (double v : p) largest = std::max(largest, std::abs(v));
    std::vector<double> at_points(p.size());
    spline.evaluate(t, at_points);
    for (std::size_t i = 0; i < p.size(); ++i) {
      FUZZ_REQUIRE(std::abs(at_points[i] - p[i]) <= 2e-10 * largest);
    }
    const double a = spline.domain_begin(), b = spline.domain_end();
    for (double s : {a, b, 0.5 * a + 0.5 * b}) {
      for (double v : spline.evaluate(s)) FUZZ_REQUIRE(std::isfinite(v));
      // Derivatives may overflow legitimately (gaps of 1e-200); they must only not crash.
      for (int order = 1; order <= degree + 1; ++order) (void)spline.evaluate(s, order);
    }
  });
  return 0;
}
