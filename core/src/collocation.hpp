// The collocation system of seed step 4: the problem after validation, its rows in system
// order (end conditions and points), the open system's rows as the banded elimination takes
// them, the periodic unknowns' mapping to coefficients, and the residual d - A c. Internal to
// the core: interpolate() assembles and solves through it.
#pragma once

#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>
#include <optional>
#include <string>

#include "array_scan.hpp"
#include "bspline/basis.hpp"
#include "bspline/error.hpp"
#include "bspline/interpolate.hpp"
#include "bspline/knots.hpp"
#include "point_bases.hpp"
#include "validate_points.hpp"

namespace bspline::collocation {

// The problem after validation: the points, the degree, and the end conditions split by end.
struct Problem {
  Points points;
  Validated checked;
  int degree;
  bool periodic;
  std::vector<EndCondition> left, right;

  std::size_t intervals() const { return points.t.size() - 1; }
  std::size_t size() const { return periodic ? intervals() : intervals() + static_cast<std::size_t>(degree); }
};

Problem make_problem(const Points& points, int degree, const Boundary& boundary);

// Periodic unknowns are shifted by s so that the band [N_i .. N_{i+n-1}] of row i is centred.
inline int periodic_shift(int degree) { return (degree - 1) / 2; }

// Every knot interval must be at least the smallest normal double, so that the basis
// reciprocals 1 / (l_{j+1} - l_j) stay finite. t is strictly increasing, but its gaps may be
// subnormal, and the periodic extension t_k + (t_m - t_0) may round two knots together.
void require_resolvable_knots(const Problem& problem, std::span<const double> knots);

// One row of A c = d: the derivative `order` of the basis at t on knot span `span` (coefficients
// span-n .. span) equals `target` (one value per dimension); a jump row (not-a-knot) takes that
// minus the same on the span before, t being the knot between them (coefficients span-n-1 ..
// span).
struct Row {
  std::size_t span;
  double t;
  int order;
  const double* target;
  bool jump = false;
};

// The row of an end condition (see EndCondition::across for the jump rows).
inline Row condition_row(const Problem& problem, const EndCondition& c) {
  const std::size_t m = problem.intervals();
  const auto n = static_cast<std::size_t>(problem.degree);
  if (c.across > 0) {
    const std::size_t knot = c.end == End::left ? static_cast<std::size_t>(c.across) : m - c.across;
    return Row{knot + n, problem.points.t[knot], c.order, c.value.data(), true};
  }
  return c.end == End::left ? Row{n, problem.points.t[0], c.order, c.value.data()}
                            : Row{m + n - 1, problem.points.t[m], c.order, c.value.data()};
}

// Row `row`'s entries: values[q] multiplies coefficient first + q for q < count (n + 1, or
// n + 2 for a jump row); returns first.
inline std::size_t row_entries(std::span<const double> knots, int degree, const Row& row,
                               std::array<double, max_degree + 2>& values, std::size_t& count) {
  const auto n = static_cast<std::size_t>(degree);
  std::array<double, max_degree + 1> N;
  basis_functions(knots, degree, row.span, row.t, row.order, N);
  if (!row.jump) {
    std::copy_n(N.begin(), n + 1, values.begin());
    count = n + 1;
    return row.span - n;
  }
  std::array<double, max_degree + 1> before;
  basis_functions(knots, degree, row.span - 1, row.t, row.order, before);
  for (std::size_t q = 0; q <= n + 1; ++q) values[q] = (q >= 1 ? N[q - 1] : 0.0) - (q <= n ? before[q] : 0.0);
  count = n + 2;
  return row.span - n - 1;
}

// Row r in system order: open systems the left conditions, the m + 1 points, the right
// conditions (seed step 4); periodic systems the points t_0 .. t_{m-1} (t_m repeats t_0).
inline Row row_at(const Problem& problem, std::size_t r) {
  const std::size_t m = problem.intervals();
  const auto n = static_cast<std::size_t>(problem.degree);
  const std::size_t a = problem.left.size();
  const std::size_t point_rows = problem.periodic ? m : m + 1;
  if (r < a) return condition_row(problem, problem.left[r]);
  if (r < a + point_rows) {
    const std::size_t i = r - a;
    return Row{i < m ? i + n : m + n - 1, problem.points.t[i], 0,
               problem.points.values.data() + i * problem.points.dimension};
  }
  return condition_row(problem, problem.right[r - a - point_rows]);
}

// A jump row narrowed to the columns of an order-1 condition row at its end, by row
// operations with the point rows (the same solution, a band no wider than natural's): at the
// left end its columns past n - 1 are eliminated, last first, each with the point row that ends
// there; at the right end its columns before m, first first, with the point row that begins
// there. values holds the row over columns first .. first + count - 1 (row_entries'); returns
// the new first column, with count updated, and calls subtracted(i, factor) for each point row
// i taken `factor` times, so that the caller changes a right-hand side alike.
template <typename Subtracted>
std::size_t narrow_jump_row(const Problem& problem, std::span<const double> knots, const EndCondition& c,
                            std::array<double, max_degree + 2>& values, std::size_t first, std::size_t& count,
                            Subtracted&& subtracted) {
  const int degree = problem.degree;
  const auto n = static_cast<std::size_t>(degree);
  const std::size_t m = problem.intervals();
  const std::size_t low = c.end == End::left ? 0 : m, high = low + n - 1;  // the columns to keep
  const std::size_t window_first = std::min(first, low);
  std::array<double, 2 * max_degree + 3> row{};  // columns window_first ..
  for (std::size_t q = 0; q < count; ++q) row[first + q - window_first] = values[q];
  const std::size_t window_last = std::max(first + count - 1, high);
  std::array<double, max_degree + 1> N;
  auto eliminate = [&](std::size_t q, std::size_t i, std::size_t pivot) {  // column q with point row i
    basis_functions(knots, degree, i + n, problem.points.t[i], 0, N);
    const double factor = row[q - window_first] / N[pivot];
    for (std::size_t s = 0; s < n; ++s) row[i + s - window_first] -= factor * N[s];
    row[q - window_first] = 0.0;
    subtracted(i, factor);
  };
  if (c.end == End::left) {
    for (std::size_t q = window_last; q > high; --q) eliminate(q, q - n + 1, n - 1);
  } else {
    for (std::size_t q = window_first; q < low; ++q) eliminate(q, q, 0);
  }
  for (std::size_t q = 0; q < n; ++q) values[q] = row[low + q - window_first];
  count = n;
  return low;
}

// The end condition of row r (r not a point row).
inline const EndCondition& condition_of(const Problem& problem, std::size_t r) {
  const std::size_t a = problem.left.size();
  return r < a ? problem.left[r] : problem.right[r - a - problem.intervals() - 1];
}

// Visits the rows in system order (the point rows only if include_points).
template <typename Visit>
void for_each_row(const Problem& problem, Visit&& visit, bool include_points = true) {
  const std::size_t a = problem.left.size();
  const std::size_t points_end = problem.size() - problem.right.size();
  for (std::size_t r = 0; r < problem.size(); ++r) {
    if (!include_points && r == a) r = points_end;  // straight to the right conditions
    if (r == problem.size()) break;
    visit(r, row_at(problem, r));
  }
}

// Where the nonzeros of an open system's rows may lie: a left row of order k < n holds columns
// 0 .. n-1 (order n: 0 .. n; a jump, narrowed: 0 .. n-1); point row a + i columns i .. i+n-1
// (N_{i+n} vanishes at its own first knot t_i, and N_{m-1} at t_m); a right row m .. m+n-1
// (order n: m-1 .. m+n-1; a jump, narrowed: m .. m+n-1). First columns are lowered to those of
// any later row, so that they never decrease.
class OpenRowColumns {
 public:
  explicit OpenRowColumns(const Problem& problem)
      : a_(problem.left.size()), m_(problem.intervals()), n_(static_cast<std::size_t>(problem.degree)) {
    for (std::size_t r = 0; r < a_; ++r) {
      const EndCondition& c = problem.left[r];
      left_[r] = {0, c.across > 0 || c.order < problem.degree ? n_ - 1 : n_};
    }
    bottom_first_ = m_;
    for (std::size_t k = problem.right.size(); k-- > 0;) {
      const EndCondition& c = problem.right[k];
      const std::size_t first = c.across > 0 || c.order < problem.degree ? m_ : m_ - 1;
      bottom_first_ = std::min(bottom_first_, first);
      right_[k] = {bottom_first_, m_ + n_ - 1};
    }
  }

  // Where point row i's column i lies among its slots (0 unless a right row of order n
  // lowered its first column).
  std::size_t point_offset(std::size_t i) const { return i > bottom_first_ ? i - bottom_first_ : 0; }

  ColumnRange operator()(std::size_t r) const {
    if (r < a_) return left_[r];
    if (r <= a_ + m_) return {std::min(r - a_, bottom_first_), r - a_ + n_ - 1};
    return right_[r - a_ - m_ - 1];
  }

 private:
  std::size_t a_, m_, n_;
  std::size_t bottom_first_;  // the least first column of the right rows (m if none)
  std::array<ColumnRange, max_degree> left_{}, right_{};
};

// The knot vector of the problem (seed step 1), checked to be resolvable.
detail::Vector<double> problem_knots(const Problem& problem);

inline Error overflow_error(std::size_t r, double t) {
  // Only a basis that broke down (overflow in a derivative row) puts a nonzero off its columns.
  return Error(ErrorKind::numerical, "the interpolation system overflows at row " + std::to_string(r) +
                                         " (t = " + format_number(t) +
                                         "): the spacing of t is too small "
                                         "for this degree and these end conditions");
}

// The rows of an open system, as BandedLU builds them (see BandedRows).
template <int Degree>
class OpenRows {
 public:
  OpenRows(const Problem& problem, std::span<const double> knots)
      : problem_(problem),
        knots_(knots),
        columns_(problem),
        left_rows_(problem.left.size()),
        intervals_(problem.intervals()) {}

  std::size_t size() const { return problem_.size(); }
  ColumnRange columns(std::size_t r) const { return columns_(r); }
  // Inlined into the elimination loop, like its steps (see BandedLU::eliminate).
  [[gnu::always_inline]] void fill(std::size_t r, std::span<double> entries, std::span<double> rhs) {
    const std::size_t i = r - left_rows_;
    if (r < left_rows_ || i >= intervals_) [[unlikely]] {
      fill_end_row(r, entries, rhs);
      return;
    }
    // Point row i < m, the bulk: span i + n, t_i its first knot, where N_{i+n} vanishes.
    // (Element by element, here and below: std::copy_n of a few doubles is a call to memmove.)
    const std::size_t n = degree();
    const double* basis = bases_.row(knots_, problem_.points.t, static_cast<int>(n), i, intervals_ - 1);
    if (basis[n] != 0.0) throw overflow_error(r, problem_.points.t[i]);  // NaN: the basis broke down
    double* row = entries.data() + columns_.point_offset(i);
    for (std::size_t q = 0; q < n; ++q) row[q] = basis[q];
    const double* value = problem_.points.values.data() + i * rhs.size();
    for (std::size_t k = 0; k < rhs.size(); ++k) rhs[k] = value[k];
  }

 private:
  std::size_t degree() const { return static_cast<std::size_t>(Degree > 0 ? Degree : problem_.degree); }

  // The condition rows and the last point row, off the hot path.
  [[gnu::noinline]] void fill_end_row(std::size_t r, std::span<double> entries, std::span<double> rhs) {
    std::array<double, max_degree + 2> N;
    const Row row = row_at(problem_, r);
    std::size_t count = 0;
    std::size_t first_coefficient = row_entries(knots_, static_cast<int>(degree()), row, N, count);
    std::copy(row.target, row.target + rhs.size(), rhs.begin());
    if (row.jump) {
      const std::size_t d = rhs.size();
      const double* p = problem_.points.values.data();
      first_coefficient = narrow_jump_row(problem_, knots_, condition_of(problem_, r), N, first_coefficient, count,
                                          [&](std::size_t i, double factor) {
                                            for (std::size_t k = 0; k < d; ++k) rhs[k] -= factor * p[i * d + k];
                                          });
    }
    const ColumnRange range = columns(r);
    for (std::size_t k = 0; k < count; ++k) {
      const double value = N[k];
      if (value == 0.0) continue;  // the structural zeros are exact and lie outside the columns
      const std::size_t column = first_coefficient + k;
      if (column < range.first || column > range.last) throw overflow_error(r, row.t);
      entries[column - range.first] = value;
    }
  }

  const Problem& problem_;
  std::span<const double> knots_;
  OpenRowColumns columns_;
  std::size_t left_rows_, intervals_;
  PointRowBases<Degree> bases_;  // the point rows but the last
};

// The whole system, assembled (periodic systems are solved from it; open ones only for tests).
CollocationSystem build_system(const Problem& problem);

// A periodic spline's coefficients c_0 .. c_{m+n-1} from the unknowns: unshifted, and the
// last n repeating the first n.
void unknowns_to_coefficients(const Problem& problem, std::span<const double> x, detail::Vector<double>& c);

// d - A c for the spline with coefficients c, row by row (into `residual` when it is not
// empty, the jump rows' narrowed as the factorization holds them), and the worst relative
// miss: point rows against max |p|, condition rows against their own magnitude. NaN if
// anything overflowed.
double residual(const Problem& problem, std::span<const double> knots, std::span<const double> c,
                std::span<double> residual, bool include_points = true);

}  // namespace bspline::collocation
