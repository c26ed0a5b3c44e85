// Internal: the bases of the fit's point rows, a block of consecutive rows at a time. Point
// row i of an open system is the basis on span i + n at t_i, its first knot (see OpenRows).
#pragma once

#include <algorithm>
#include <array>
#include <cassert>
#include <cstddef>
#include <span>

#include "bspline/basis.hpp"
#include "reciprocal_table.hpp"

namespace bspline {

// out[q (n + 1) + r] = N_{s-n+r}(t[q]) on span s = first_span + q, q < count (n = degree),
// where levels[p - 1][q + r] is level p's reciprocal r of that span (basis_functions_with's).
// Compiled for the widest vectors the processor has; four consecutive spans go side by side,
// each lane with its own span's knots and reciprocals, so every value has the bits of
// basis_functions_with for one double. Precondition (asserted): t[q] is span s's first knot,
// knots[s], as every point row's t_i is (TrianglePoint::first_knot: N_s is +0 there).
void point_bases(const double* knots, int degree, std::size_t first_span, std::size_t count, const double* t,
                 const std::array<const double*, max_degree>& levels, double* out);

// The bases of point rows, computed for a block of rows at once (the reciprocals of the block's
// spans one vectorized loop of divisions, the bases four rows to a vector) and handed out row
// by row as the elimination builds them.
template <int Degree>
class PointRowBases {
 public:
  // N_i .. N_{i+n} at t[i] on span i + n (the last is zero unless the basis broke down), for
  // point row i <= last. Preconditions: those of basis_functions_with for span i + n.
  const double* row(std::span<const double> knots, std::span<const double> t, int degree, std::size_t i,
                    std::size_t last) {
    if (i < first_ || i >= end_) refill(knots, t, degree, i, last);
    return bases_.data() + (i - first_) * static_cast<std::size_t>(degree + 1);
  }

 private:
  void refill(std::span<const double> knots, std::span<const double> t, int runtime_degree, std::size_t i,
              std::size_t last) {
    const int degree = Degree > 0 ? Degree : runtime_degree;
    const auto n = static_cast<std::size_t>(degree);
    // The table's spans are this block's rows shifted by n: both move together.
    const auto level = reciprocals_.levels(knots, degree, i + n, last + n);
    first_ = i;
    end_ = std::min(i + ReciprocalTable<Degree>::block, last + 1);
    std::array<const double*, max_degree> levels{};
    for (int p = 1; p <= degree; ++p) levels[static_cast<std::size_t>(p - 1)] = level(p);
    point_bases(knots.data(), degree, i + n, end_ - first_, t.data() + i, levels, bases_.data());
  }

  ReciprocalTable<Degree> reciprocals_;
  std::array<double, ReciprocalTable<Degree>::block*(max_degree + 1)> bases_;
  std::size_t first_ = 1, end_ = 0;
};

}  // namespace bspline
