// The derivative of a B-spline as a B-spline (de Boor, "A Practical Guide to Splines", X (15);
// SciPy's BSpline.derivative): d^k f / dt^k of f = sum_i c_i N_i^n over the knots lambda_0 ..
// lambda_{m+2n} is sum_i c^(k)_i N_i^(n-k) over lambda_k .. lambda_{m+2n-k}, with
//   c^(q)_i = (n - q + 1) (c^(q-1)_{i+1} - c^(q-1)_i) / (lambda_{i+n+1} - lambda_{i+q}).
// Its coefficients are differences of the spline's, divided by knot differences, all in double:
// the float32 Vulkan shader evaluates them as a spline of degree n - k instead of differencing
// float32 numbers itself.
#pragma once

#include <vector>

#include "bspline/spline.hpp"

namespace bspline {

// The coefficients c^(order) of d^order f / dt^order: (m + n - order) rows of dimension()
// values, row-major, for 0 <= order <= degree() (order 0: the spline's own). A periodic
// spline's derivative is periodic: its last n - order rows repeat its first. Precondition:
// 0 <= order <= spline.degree() (asserted).
std::vector<double> derivative_coefficients(const Spline& spline, int order);

}  // namespace bspline
