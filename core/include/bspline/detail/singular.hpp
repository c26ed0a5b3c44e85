// Internal: the one rule for calling a pivot negligible, and the message for it.
#pragma once

#include <cstddef>
#include <limits>
#include <string>

#include "bspline/error.hpp"

namespace bspline {

// A pivot at or below this, for a matrix whose largest entry is `scale` and whose rows hold
// `row_width` entries, is zero to working precision.
inline double singular_threshold(double scale, std::size_t row_width) {
  return scale * static_cast<double>(row_width) * std::numeric_limits<double>::epsilon();
}

inline Error singular_error(std::size_t pivot, std::size_t size) {
  return Error(ErrorKind::numerical, "the interpolation system (" + std::to_string(size) + " x " +
                                         std::to_string(size) + ") is singular to working precision at pivot " +
                                         std::to_string(pivot) +
                                         ": these points and conditions do not determine a unique spline");
}

}  // namespace bspline
