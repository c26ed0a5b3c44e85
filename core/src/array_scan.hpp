// Internal: branch-free passes over the big arrays, for validation. Each answers "is all of it
// fine?" at memory speed; only when it is not does the caller walk the array again, element by
// element, to name the first bad one in its message.
#pragma once

#include <cstddef>
#include <span>

namespace bspline {

struct MagnitudeScan {
  double largest = 0.0;  // max |v| (meaningful when all_finite)
  bool all_finite = true;
};

// max |v| and whether every value is finite (no NaN, no infinity).
MagnitudeScan scan_magnitudes(std::span<const double> v);

// Whether v[i] - v[i-1] >= min_gap for every i >= 1 (false where a difference is NaN). With
// min_gap = the smallest subnormal this is "strictly increasing" for finite values.
bool gaps_at_least(std::span<const double> v, double min_gap);

}  // namespace bspline
