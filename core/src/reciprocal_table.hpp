// Internal: the reciprocal knot differences of a block of consecutive spans, for the fit's
// point rows (see ReciprocalTable).
#pragma once

#include <algorithm>
#include <array>
#include <cassert>
#include <cstddef>
#include <span>

#include "bspline/basis.hpp"

namespace bspline {

// out[q] = 1 / (lambda[q + p] - lambda[q]), q < count. Compiled for the widest vectors the
// processor has (chosen at load time): divisions are correctly rounded, so every width gives
// the same values, and a block's divisions are most of the point rows' arithmetic.
void reciprocal_differences(const double* lambda, std::size_t count, std::size_t p, double* out);

// The reciprocals 1 / (l_{i+p} - l_i) of a block of consecutive spans, level by level. One
// loop of divisions per block (which the compiler vectorizes) instead of a few scalar ones per
// row, and no value handed from row to row through memory (the stores and wider loads of a
// per-row cache stall the processor). Same operands, so the same values as SpanReciprocals.
template <int Degree>
class ReciprocalTable {
 public:
  static constexpr std::size_t block = 64;  // spans a refill holds

  // Level p's reciprocals for span j (see basis_functions_with), j <= last_span; refills the
  // table when j is outside it.
  auto levels(std::span<const double> knots, int degree, std::size_t j, std::size_t last_span) {
    if (j < first_ || j >= end_) refill(knots, degree, j, last_span);
    return held_levels(degree, j);
  }
  // Makes spans j and j + 1 (where j + 1 <= last_span) both held, so that the levels of one
  // stay valid while those of the other are asked for.
  void hold_pair(std::span<const double> knots, int degree, std::size_t j, std::size_t last_span) {
    if (j < first_ || j + 1 >= end_) refill(knots, degree, j, last_span);
  }
  // levels() of a span held (asserted).
  auto held_levels(int degree, std::size_t j) const {
    assert(j >= first_ && j < end_);
    const std::size_t offset = j - first_ + static_cast<std::size_t>(degree);
    return [this, offset](int p) {
      return table_.data() + static_cast<std::size_t>(p - 1) * stride + offset - static_cast<std::size_t>(p);
    };
  }

 private:
  static constexpr std::size_t stride = block + max_degree;

  // Row p-1, entry q: 1 / (l_{i+p} - l_i) for i = first - n + 1 + q, the spans first .. end-1.
  void refill(std::span<const double> knots, int runtime_degree, std::size_t j, std::size_t last_span) {
    const int degree = Degree > 0 ? Degree : runtime_degree;
    const auto n = static_cast<std::size_t>(degree);
    first_ = j;
    end_ = std::min(j + block, last_span + 1);
    const std::size_t count = end_ - first_ + n - 1;
    const double* lambda = knots.data() + first_ - n + 1;
    for (int p = 1; p <= degree; ++p) {
      reciprocal_differences(lambda, count, static_cast<std::size_t>(p),
                             table_.data() + static_cast<std::size_t>(p - 1) * stride);
    }
  }

  std::array<double, max_degree * stride> table_;
  std::size_t first_ = 1, end_ = 0;
};

}  // namespace bspline
