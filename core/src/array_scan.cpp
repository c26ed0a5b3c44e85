#include "array_scan.hpp"

#include <bit>
#include <cstdint>
#include <limits>

#include "vector_clones.hpp"

namespace bspline {

BSPLINE_VECTOR_CLONES
MagnitudeScan scan_magnitudes(std::span<const double> v) {
  // Over the bit patterns with the sign cleared, integer order is the order of |v|, and NaN and
  // infinity lie above every finite value: one integer maximum (which vectorizes, where a
  // floating-point one must keep its order for NaN) answers both questions.
  std::int64_t largest = 0;
  for (const double x : v) {
    const std::int64_t bits = std::bit_cast<std::int64_t>(x) & INT64_MAX;
    largest = bits > largest ? bits : largest;
  }
  return {std::bit_cast<double>(largest),
          largest < std::bit_cast<std::int64_t>(std::numeric_limits<double>::infinity())};
}

BSPLINE_VECTOR_CLONES
bool gaps_at_least(std::span<const double> v, double min_gap) {
  unsigned bad = 0;
  for (std::size_t i = 1; i < v.size(); ++i) bad |= !(v[i] - v[i - 1] >= min_gap) ? 1u : 0u;
  return bad == 0;
}

}  // namespace bspline
