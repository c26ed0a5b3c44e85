#include "bspline/derivative.hpp"

#include <cassert>
#include <cstddef>

namespace bspline {

std::vector<double> derivative_coefficients(const Spline& spline, int order) {
  assert(order >= 0 && order <= spline.degree());
  const std::span<const double> knots = spline.knots();
  const std::size_t n = static_cast<std::size_t>(spline.degree());
  const std::size_t d = spline.dimension();
  std::vector<double> c(spline.coefficients().begin(), spline.coefficients().end());
  std::size_t rows = spline.coefficient_count();
  for (std::size_t q = 1; q <= static_cast<std::size_t>(order); ++q) {
    const double p = static_cast<double>(n - q + 1);  // the degree being differentiated
    for (std::size_t i = 0; i + 1 < rows; ++i) {
      const double scale = p / (knots[i + n + 1] - knots[i + q]);
      for (std::size_t k = 0; k < d; ++k) c[i * d + k] = (c[(i + 1) * d + k] - c[i * d + k]) * scale;
    }
    --rows;
  }
  c.resize(rows * d);
  return c;
}

}  // namespace bspline
