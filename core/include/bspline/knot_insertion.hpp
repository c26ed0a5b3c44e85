// Knot insertion (Boehm's algorithm; de Boor, "A Practical Guide to Splines", XI) and the
// clamped form it gives: the same spline on [t_0, t_m] over the knot vector whose end knots
// t_0 and t_m are each repeated n + 1 times.
//
// Why: the seed's knot vector extends n knots past each end, and end conditions can make the
// coefficients of the functions on those knots huge beside the spline's values (a degree-15
// fit with derivative conditions: around 1e11 for values around 10), so evaluating near the
// ends cancels digits. Over clamped knots the end coefficients are the end value and blossoms
// of the end pieces, no larger than the interior's. The float32 Vulkan shader evaluates this
// form.
#pragma once

#include <cstddef>
#include <vector>

#include "bspline/spline.hpp"

namespace bspline {

// A spline's knots, which may repeat, and its coefficients (rows of dimension values,
// row-major) in long double, as the insertion computed them: a derivative's differences
// (derivative_coefficients) amplify any rounding of them in between.
struct KnotsAndCoefficients {
  std::vector<double> knots;
  std::vector<long double> coefficients;
};

// The clamped form of a non-periodic spline: knots lambda_0 .. lambda_{n-1} replaced by t_0 and
// the last n by t_m, and the coefficients of the functions that changed (the first n rows and
// the last n) recomputed in long double by inserting t_0 and t_m n times each. The same number
// of knots and coefficients; the same function (to long double's rounding of the insertion):
// each end span's polynomial is unchanged, so the form extrapolates the same way too.
// Precondition (asserted): !spline.periodic().
KnotsAndCoefficients clamped_form(const Spline& spline);

}  // namespace bspline
