// The derivative of a B-spline as a B-spline (de Boor, "A Practical Guide to Splines", X (15);
// SciPy's BSpline.derivative): d^k f / dt^k of f = sum_i c_i N_i^n over the knots lambda_0 ..
// lambda_{m+2n} is sum_i c^(k)_i N_i^(n-k) over lambda_k .. lambda_{m+2n-k}, with
//   c^(q)_i = (n - q + 1) (c^(q-1)_{i+1} - c^(q-1)_i) / (lambda_{i+n+1} - lambda_{i+q}).
// Its coefficients are differences of the spline's, divided by knot differences, in double (or
// long double): the float32 Vulkan shader evaluates them as a spline of degree n - k instead of
// differencing float32 numbers itself.
#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include "bspline/spline.hpp"

namespace bspline {

// The coefficients c^(order) of d^order f / dt^order: (m + n - order) rows of dimension()
// values, row-major, for 0 <= order <= degree() (order 0: the spline's own). A periodic
// spline's derivative is periodic: its last n - order rows repeat its first. Precondition:
// 0 <= order <= spline.degree() (asserted).
std::vector<double> derivative_coefficients(const Spline& spline, int order);

// The same for a degree-`degree` spline of `dimension` over `knots` (which may repeat knots, as
// clamped_form's do, as long as no difference lambda_{i+n+1} - lambda_{i+q} it divides by is
// zero: true of increasing knots and of clamped ends), differenced in Real (double or long
// double: the float32 upload differences in long double, since each order's rounding is
// amplified by the next orders' differences). Precondition (asserted): 0 <= order <= degree,
// coefficients.size() == (knots.size() - degree - 1) * dimension.
template <typename Real>
std::vector<Real> derivative_coefficients(std::span<const double> knots, int degree, std::size_t dimension,
                                          std::span<const Real> coefficients, int order);
extern template std::vector<double> derivative_coefficients(std::span<const double>, int, std::size_t,
                                                            std::span<const double>, int);
extern template std::vector<long double> derivative_coefficients(std::span<const double>, int, std::size_t,
                                                                 std::span<const long double>, int);

// One step of the same: c holds c^(order - 1) (rows of dimension) and is overwritten with
// c^(order), one row fewer. For a caller that wants every order in turn. Preconditions
// (asserted): 1 <= order <= degree, c.size() == (knots.size() - degree - order) * dimension.
template <typename Real>
void differentiate_coefficients(std::span<const double> knots, int degree, std::size_t dimension, std::vector<Real>& c,
                                int order);
extern template void differentiate_coefficients(std::span<const double>, int, std::size_t, std::vector<double>&, int);
extern template void differentiate_coefficients(std::span<const double>, int, std::size_t, std::vector<long double>&,
                                                int);

}  // namespace bspline
