// The spline file written by `bspline fit` and read by `bspline sample --spline`:
// {"degree":3,"dimension":1,"domain":[t0,tm],"boundary":"natural","periodic":false,
//  "knots":[...],"coefficients":[[c_0 components],...,[c_{m+n-1}]]}, numbers with 17
// significant digits so that reading it back gives the same spline bit for bit.
#pragma once

#include <string>

#include "bspline/spline.hpp"

namespace bspline::cli {

std::string spline_to_json(const Spline& spline);

// Parses a spline file; throws Error(data) naming the file and the offending key or element.
Spline spline_from_json(const std::string& path, const std::string& text);

// Appends a double with 17 significant digits (printf's %.17g).
void append_number(std::string& out, double value);

}  // namespace bspline::cli
