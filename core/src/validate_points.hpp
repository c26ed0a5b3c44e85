// Internal: the one validation of interpolate()'s inputs, and
// what it finds out on the way for the fit to reuse.
#pragma once

#include <algorithm>
#include <limits>

#include "array_scan.hpp"
#include "bspline/interpolate.hpp"

namespace bspline {

// The scale the point rows are measured against: max |p|, but no less than the smallest normal
// double (subnormal points carry fewer digits than the promise). p's scan must be all finite.
inline double points_scale(const MagnitudeScan& p) { return std::max(p.largest, std::numeric_limits<double>::min()); }

// What validation found out on the way.
struct Validated {
  double point_scale;  // points_scale() of the points
  bool normal_gaps;    // every t_i - t_{i-1} is at least the smallest normal double
};

// Throws Error for any bad input (degree, dimension, counts, t, p, end conditions, periodicity),
// naming the index and value; on success returns what it measured.
Validated validate_interpolation(const Points& points, int degree, const Boundary& boundary);

}  // namespace bspline
