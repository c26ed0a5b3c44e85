// Seed steps 2 and 3: the n + 1 basis functions that are nonzero on one knot span, and their
// derivatives, by the Cox-de Boor triangle. shaders/evaluate.comp runs the same loop.
#pragma once

#include <array>
#include <cassert>
#include <cstddef>
#include <span>

namespace bspline {

inline constexpr int max_degree = 15;

// Writes N_{j-n}^n(t) .. N_j^n(t) (order = 0) or their derivatives of the given order into
// out[0..n], for j = span. The triangle climbs from N_j^0 = 1 one degree at a time; the
// first n - order levels use the value recurrence (seed step 2),
//   N_i^p = (t - l_i) / (l_{i+p} - l_i) N_i^{p-1} + (l_{i+p+1} - t) / (l_{i+p+1} - l_{i+1}) N_{i+1}^{p-1},
// and the last `order` levels the derivative recurrence (seed step 3),
//   D N_i^p = p (D N_i^{p-1} / (l_{i+p} - l_i) - D N_{i+1}^{p-1} / (l_{i+p+1} - l_{i+1})).
// t may lie outside [l_j, l_{j+1}): the result then continues that span's polynomial piece.
// Orders above n give zeros. No allocation.
// Preconditions (asserted): 0 <= degree <= max_degree, order >= 0, span >= degree,
// span + degree + 1 < knots.size(), out.size() >= degree + 1, distinct knots where divided by.
inline void basis_functions(std::span<const double> knots, int degree, std::size_t span, double t,
                            int order, std::span<double> out) {
  assert(degree >= 0 && degree <= max_degree && order >= 0);
  assert(span >= static_cast<std::size_t>(degree) && span + degree + 1 < knots.size());
  assert(out.size() > static_cast<std::size_t>(degree));
  const double* lambda = knots.data() + span;  // lambda[k] = l_{j+k}, k in [-n, n+1]
  double* N = out.data();
  if (order > degree) {
    for (int r = 0; r <= degree; ++r) N[r] = 0.0;
    return;
  }
  N[0] = 1.0;
  const int value_levels = degree - order;
  for (int p = 1; p <= degree; ++p) {
    // N[r] holds N_{j-p+1+r}^{p-1}, whose support is [lambda[r+1-p], lambda[r+1]).
    double saved = 0.0;
    if (p <= value_levels) {
      for (int r = 0; r < p; ++r) {
        const double lo = lambda[r + 1 - p];
        const double hi = lambda[r + 1];
        const double temp = N[r] / (hi - lo);
        N[r] = saved + (hi - t) * temp;
        saved = (t - lo) * temp;
      }
    } else {
      for (int r = 0; r < p; ++r) {
        const double temp = p * N[r] / (lambda[r + 1] - lambda[r + 1 - p]);
        N[r] = saved - temp;
        saved = temp;
      }
    }
    N[p] = saved;
  }
}

// Writes every derivative order 0..max_order of the nonzero basis functions:
// out[k * (degree + 1) + r] = d^k/dt^k N_{span-degree+r}^degree(t). Orders above degree are 0.
// Preconditions: those of basis_functions, and out.size() >= (max_order + 1) * (degree + 1).
inline void basis_derivatives(std::span<const double> knots, int degree, std::size_t span, double t,
                              int max_order, std::span<double> out) {
  assert(max_order >= 0);
  const std::size_t width = static_cast<std::size_t>(degree) + 1;
  assert(out.size() >= (static_cast<std::size_t>(max_order) + 1) * width);
  for (int k = 0; k <= max_order; ++k) {
    basis_functions(knots, degree, span, t, k, out.subspan(static_cast<std::size_t>(k) * width, width));
  }
}

}  // namespace bspline
