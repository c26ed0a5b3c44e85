#include "bspline/interpolate.hpp"

#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>
#include <limits>
#include <optional>
#include <string>

#include "array_scan.hpp"
#include "bspline/basis.hpp"
#include "bspline/error.hpp"
#include "bspline/knots.hpp"
#include "reciprocal_table.hpp"
#include "validate_points.hpp"

namespace bspline {
namespace {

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

Problem make_problem(const Points& points, int degree, const Boundary& boundary) {
  const Validated checked = validate_interpolation(points, degree, boundary);
  Problem problem{points, checked, degree, boundary.kind == Boundary::Kind::periodic, {}, {}};
  for (EndCondition& c : resolve_conditions(boundary, degree, points.dimension)) {
    (c.end == End::left ? problem.left : problem.right).push_back(std::move(c));
  }
  return problem;
}

// Periodic unknowns are shifted by s so that the band [N_i .. N_{i+n-1}] of row i is centred.
int periodic_shift(int degree) { return (degree - 1) / 2; }

// Every knot interval must be at least the smallest normal double, so that the basis
// reciprocals 1 / (l_{j+1} - l_j) stay finite. t is strictly increasing, but its gaps may be
// subnormal, and the periodic extension t_k + (t_m - t_0) may round two knots together.
void require_resolvable_knots(const Problem& problem, std::span<const double> knots) {
  const auto& t = problem.points.t;
  if (!std::isfinite(knots.front()) || !std::isfinite(knots.back())) {
    throw Error(ErrorKind::data, "the knots beyond the ends of t overflow (" + format_number(knots.front()) + ", " +
                                     format_number(knots.back()) +
                                     "): t lies too close to the largest double for this degree");
  }
  // The interior knots are t itself, whose gaps validation has seen; the n + 1 knots at each
  // end are the extension.
  const std::size_t end = static_cast<std::size_t>(problem.degree) + 1;
  const double least = std::numeric_limits<double>::min();
  if (problem.checked.normal_gaps ? gaps_at_least(knots.first(end), least) && gaps_at_least(knots.last(end), least)
                                  : gaps_at_least(knots, least)) {
    return;
  }
  for (std::size_t j = 1; j < knots.size(); ++j) {
    if (knots[j] - knots[j - 1] >= std::numeric_limits<double>::min()) continue;
    // The interior knots are t itself: a gap of t's own is what the message names first.
    for (std::size_t i = 1; i < t.size(); ++i) {
      if (t[i] - t[i - 1] >= std::numeric_limits<double>::min()) continue;
      throw Error(ErrorKind::data,
                  "t[" + std::to_string(i) + "] - t[" + std::to_string(i - 1) +
                      "] = " + format_number(t[i] - t[i - 1]) +
                      " is below the smallest normal double (2.2e-308): the basis would divide by it",
                  i);
    }
    throw Error(ErrorKind::data, std::string(problem.periodic ? "the periodic extension of t by its period "
                                                              : "the extension of t beyond its ends by ") +
                                     format_number(problem.periodic ? t.back() - t.front() : t[1] - t[0]) +
                                     " merges two knots near " + format_number(knots[j]) +
                                     " in double precision (the intervals of t are too small for its magnitude)");
  }
}

// One row of A c = d: the derivative `order` of the basis at t on knot span `span` (coefficients
// span-n .. span) equals `target` (one value per dimension).
struct Row {
  std::size_t span;
  double t;
  int order;
  const double* target;
};

// Row r in system order: open systems the left conditions, the m + 1 points, the right
// conditions (seed step 4); periodic systems the points t_0 .. t_{m-1} (t_m repeats t_0).
inline Row row_at(const Problem& problem, std::size_t r) {
  const std::size_t m = problem.intervals();
  const auto n = static_cast<std::size_t>(problem.degree);
  const std::size_t a = problem.left.size();
  const std::size_t point_rows = problem.periodic ? m : m + 1;
  if (r < a) return Row{n, problem.points.t[0], problem.left[r].order, problem.left[r].value.data()};
  if (r < a + point_rows) {
    const std::size_t i = r - a;
    return Row{i < m ? i + n : m + n - 1, problem.points.t[i], 0,
               problem.points.values.data() + i * problem.points.dimension};
  }
  const EndCondition& c = problem.right[r - a - point_rows];
  return Row{m + n - 1, problem.points.t[m], c.order, c.value.data()};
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
// 0 .. n-1 (order n: 0 .. n); point row a + i columns i .. i+n-1 (N_{i+n} vanishes at its own
// first knot t_i, and N_{m-1} at t_m); a right row m .. m+n-1 (order n: m-1 .. m+n-1). First
// columns are lowered to those of any later row, so that they never decrease.
class OpenRowColumns {
 public:
  explicit OpenRowColumns(const Problem& problem)
      : a_(problem.left.size()), m_(problem.intervals()), n_(static_cast<std::size_t>(problem.degree)) {
    for (std::size_t r = 0; r < a_; ++r) left_[r] = {0, problem.left[r].order < problem.degree ? n_ - 1 : n_};
    bottom_first_ = m_;
    for (std::size_t k = problem.right.size(); k-- > 0;) {
      bottom_first_ = std::min(bottom_first_, problem.right[k].order < problem.degree ? m_ : m_ - 1);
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

// The basis row r of the system, for Degree (> 0: a compile-time constant the loops unroll
// on). The span reciprocals are cached between consecutive rows, which mostly share a span or
// follow one another.
template <int Degree>
class RowBasis {
 public:
  RowBasis(const Problem& problem, std::span<const double> knots) : problem_(problem), knots_(knots) {}

  // The row, with N[k] for coefficient row.span - n + k.
  Row compute(std::size_t r, std::array<double, max_degree + 1>& N) {
    const Row row = row_at(problem_, r);
    compute(row.span, row.t, row.order, N);
    return row;
  }
  // The basis of order `order` at t on span `span`.
  void compute(std::size_t span, double t, int order, std::array<double, max_degree + 1>& N) {
    const int degree = Degree > 0 ? Degree : problem_.degree;
    update_span_reciprocals<Degree>(knots_, degree, span, cached_span_, inverse_);
    basis_functions<Degree>(knots_, degree, span, inverse_, t, order, N);
  }

 private:
  const Problem& problem_;
  std::span<const double> knots_;
  SpanReciprocals inverse_{};
  std::size_t cached_span_ = std::numeric_limits<std::size_t>::max() - 1;
};

Error overflow_error(std::size_t r, double t) {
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
      : problem_(problem), knots_(knots), columns_(problem), basis_(problem, knots) {}

  std::size_t size() const { return problem_.size(); }
  ColumnRange columns(std::size_t r) const { return columns_(r); }
  // Inlined into the elimination loop, like its steps (see BandedLU::eliminate).
  [[gnu::always_inline]] void fill(std::size_t r, std::span<double> entries, std::span<double> rhs) {
    const std::size_t i = r - problem_.left.size();
    if (r < problem_.left.size() || i >= problem_.intervals()) [[unlikely]] {
      fill_end_row(r, entries, rhs);
      return;
    }
    // Point row i < m, the bulk: span i + n, t_i its first knot, where N_{i+n} vanishes.
    const std::size_t n = degree();
    const std::size_t m = problem_.intervals();
    const auto levels = reciprocals_.levels(knots_, static_cast<int>(n), i + n, m - 1 + n);
    const std::size_t offset = columns_.point_offset(i);
    // Straight into the row's slots where N_{i+n}'s (zero) slot exists: a copy through a
    // local array would store values one by one and load them in pairs, which stalls.
    std::array<double, max_degree + 1> N;
    const bool direct = offset + n < entries.size();
    const std::span<double> out = direct ? entries.subspan(offset, n + 1) : std::span<double>(N);
    basis_functions_with<Degree>(knots_, static_cast<int>(n), i + n, levels, problem_.points.t[i], 0, out);
    if (out[n] != 0.0) throw overflow_error(r, problem_.points.t[i]);  // NaN: the basis broke down
    if (!direct) std::copy_n(N.data(), n, entries.data() + offset);
    std::copy_n(problem_.points.values.data() + i * problem_.points.dimension, rhs.size(), rhs.data());
  }

 private:
  std::size_t degree() const { return static_cast<std::size_t>(Degree > 0 ? Degree : problem_.degree); }

  // The condition rows and the last point row, off the hot path.
  [[gnu::noinline]] void fill_end_row(std::size_t r, std::span<double> entries, std::span<double> rhs) {
    std::array<double, max_degree + 1> N;
    const Row row = basis_.compute(r, N);
    const ColumnRange range = columns(r);
    const std::size_t first_coefficient = row.span - degree();
    for (std::size_t k = 0; k <= degree(); ++k) {
      const double value = N[k];
      if (value == 0.0) continue;  // the structural zeros are exact and lie outside the columns
      const std::size_t column = first_coefficient + k;
      if (column < range.first || column > range.last) throw overflow_error(r, row.t);
      entries[column - range.first] = value;
    }
    std::copy(row.target, row.target + rhs.size(), rhs.begin());
  }

  const Problem& problem_;
  std::span<const double> knots_;
  OpenRowColumns columns_;
  RowBasis<Degree> basis_;               // the condition rows and the last point row
  ReciprocalTable<Degree> reciprocals_;  // the other point rows
};

detail::Vector<double> problem_knots(const Problem& problem) {
  detail::Vector<double> knots(knot_count(problem.intervals(), problem.degree));
  fill_knots(problem.points.t, problem.degree, problem.periodic, knots);
  require_resolvable_knots(problem, knots);
  return knots;
}

CollocationSystem build_system(const Problem& problem) {
  const int n = problem.degree;
  const std::size_t d = problem.points.dimension;
  const std::size_t size = problem.size();
  int lower = periodic_shift(n);
  int upper = n - 1 - lower;
  if (!problem.periodic) {
    lower = upper = 0;
    const OpenRowColumns columns(problem);
    for (std::size_t r = 0; r < size; ++r) {
      const ColumnRange range = columns(r);
      lower = std::max(lower, static_cast<int>(r - range.first));
      upper = std::max(upper, static_cast<int>(range.last) - static_cast<int>(r));
    }
  }
  CollocationSystem system{problem_knots(problem), BandedMatrix(size, lower, upper, problem.periodic),
                           detail::Vector<double>(size * d),
                           problem.periodic ? static_cast<std::size_t>(periodic_shift(n)) : 0};
  with_fixed_degree(n, [&]<int Degree>() {
    const int degree = Degree > 0 ? Degree : n;
    std::span<double> rhs(system.rhs);
    if (!problem.periodic) {
      OpenRows<Degree> rows(problem, system.knots);
      std::array<double, 2 * max_degree + 2> entries;
      for (std::size_t r = 0; r < size; ++r) {
        const ColumnRange range = rows.columns(r);
        entries.fill(0.0);
        rows.fill(r, entries, rhs.subspan(r * d, d));
        for (std::size_t c = range.first; c <= range.last; ++c) {
          system.matrix.at(r, static_cast<int>(c) - static_cast<int>(r)) = entries[c - range.first];
        }
      }
      return;
    }
    // Periodic: N[k] multiplies unknown (row + k - s) mod m, the row's band offset k - s.
    RowBasis<Degree> basis(problem, system.knots);
    std::array<double, max_degree + 1> N;
    for (std::size_t r = 0; r < size; ++r) {
      const Row row = basis.compute(r, N);
      for (int k = 0; k <= degree; ++k) {
        if (N[static_cast<std::size_t>(k)] == 0.0) continue;
        const int offset = k - periodic_shift(degree);
        if (offset < -lower || offset > upper) throw overflow_error(r, row.t);
        system.matrix.at(r, offset) = N[static_cast<std::size_t>(k)];
      }
      std::copy_n(row.target, d, rhs.data() + r * d);
    }
  });
  return system;
}

// A periodic spline's coefficients c_0 .. c_{m+n-1} from the unknowns: unshifted, and the
// last n repeating the first n.
void unknowns_to_coefficients(const Problem& problem, std::span<const double> x, detail::Vector<double>& c) {
  const std::size_t d = problem.points.dimension;
  const std::size_t m = problem.intervals();
  const auto n = static_cast<std::size_t>(problem.degree);
  const auto s = static_cast<std::size_t>(periodic_shift(problem.degree));
  c.resize((m + n) * d);
  for (std::size_t q = 0; q < m; ++q) std::copy_n(x.data() + q * d, d, c.data() + (q + s) % m * d);
  for (std::size_t k = 0; k < n; ++k) std::copy_n(c.data() + (m + k) % m * d, d, c.data() + (m + k) * d);
}

// d - A c for the spline with coefficients c, row by row (into `residual` when it is not
// empty), and the worst relative miss: point rows against max |p|, condition rows against
// their own magnitude. NaN if anything overflowed.
double residual(const Problem& problem, std::span<const double> knots, std::span<const double> c,
                std::span<double> residual, bool include_points = true) {
  const int n = problem.degree;
  const std::size_t d = problem.points.dimension;
  const double largest_p =  // the scale of the point rows, if visited
      include_points ? problem.checked.point_scale : std::numeric_limits<double>::min();
  double worst = 0.0;
  std::array<double, max_degree + 1> N;
  for_each_row(
      problem,
      [&](std::size_t row, const Row& r) {
        basis_functions(knots, n, r.span, r.t, r.order, N);
        const double* cj = c.data() + (r.span - static_cast<std::size_t>(n)) * d;
        for (std::size_t k = 0; k < d; ++k) {
          double value = 0.0;
          double magnitude = std::abs(r.target[k]);
          for (std::size_t q = 0; q <= static_cast<std::size_t>(n); ++q) {
            value += N[q] * cj[q * d + k];
            magnitude += std::abs(N[q] * cj[q * d + k]);
          }
          const double miss = r.target[k] - value;
          if (!residual.empty()) residual[row * d + k] = miss;
          const double scale = r.order == 0 ? largest_p : std::max(magnitude, std::numeric_limits<double>::min());
          const double relative = std::abs(miss) / scale;
          worst = std::isnan(relative) || std::isnan(worst) ? std::numeric_limits<double>::quiet_NaN()
                                                            : std::max(worst, relative);
        }
      },
      include_points);
  return worst;
}

}  // namespace

CollocationSystem assemble(const Points& points, int degree, const Boundary& boundary) {
  return build_system(make_problem(points, degree, boundary));
}

namespace {

Spline interpolate_as_given(const Points& points, int degree, const Boundary& boundary);

constexpr double fail_miss = 1e-10;  // a relative miss of the points above this is an error

// The same problem over u = (t - t_0) / (t_m - t_0): B-spline coefficients do not change under
// an affine map of the knots, and derivative conditions of order k scale by (t_m - t_0)^k.
// Used when t's scale is so small or large that the derivative rows over- or underflow.
Spline interpolate_normalized(const Points& points, int degree, const Boundary& boundary) {
  const double t0 = points.t.front();
  const double length = points.t.back() - t0;
  std::vector<double> u(points.t.size());
  for (std::size_t i = 0; i < u.size(); ++i) u[i] = (points.t[i] - t0) / length;
  u.back() = 1.0;
  Boundary scaled = boundary;
  for (EndCondition& condition : scaled.conditions) {
    for (double& v : condition.value) v *= std::pow(length, condition.order);
  }
  const Spline unit = interpolate_as_given({u, points.values, points.dimension}, degree, scaled);
  detail::Vector<double> knots(knot_count(points.t.size() - 1, degree));
  fill_knots(points.t, degree, boundary.kind == Boundary::Kind::periodic, knots);
  Spline spline(degree, points.dimension, knots, unit.coefficients(), boundary);
  // The unit solve met the points over u; the knots over t round differently, so the points
  // are checked again where the user will evaluate (the conditions' rows over t are what
  // could not be formed, which is why this path exists).
  std::vector<double> at_points(points.values.size());
  spline.evaluate(points.t, at_points);
  const double largest_p = points_scale(scan_magnitudes(points.values));
  double worst = 0.0;
  for (std::size_t i = 0; i < at_points.size(); ++i) {
    worst = std::max(worst, std::abs(at_points[i] - points.values[i]));  // NaN stays out: checked below
    if (!std::isfinite(at_points[i])) worst = INFINITY;
  }
  if (!(worst / largest_p <= fail_miss)) {
    throw Error(ErrorKind::numerical,
                "the interpolation system is too ill-conditioned for these points: over t's "
                "scale the spline misses them by " +
                    format_number(worst / largest_p) + " (relative)");
  }
  return spline;
}

bool extreme_scale(std::span<const double> t) {
  const double length = t.back() - t.front();
  return length < 1e-60 || length > 1e60;
}

}  // namespace

Spline interpolate(const Points& points, int degree, const Boundary& boundary) {
  try {
    return interpolate_as_given(points, degree, boundary);
  } catch (const Error& error) {
    // Exact as given wherever it works (bit for bit like other solvers); rescaled only when
    // the scale of t broke the derivative rows.
    if (error.kind() != ErrorKind::numerical || !extreme_scale(points.t)) throw;
    return interpolate_normalized(points, degree, boundary);
  }
}

namespace {

Spline interpolate_as_given(const Points& points, int degree, const Boundary& boundary) {
  // A miss above `refine` gets up to `max_refinements` steps of iterative refinement (while
  // they help); one still above `fail` is an error: the system is too ill-conditioned for
  // these points to be met.
  constexpr int max_refinements = 3;
  constexpr double refine = 1e-14;
  constexpr double guaranteed = 1e-12;  // what an a-priori bound must show to skip the residual
  constexpr double fail = fail_miss;
  const Problem problem = make_problem(points, degree, boundary);
  const std::size_t d = points.dimension;
  const BandedLU::RowRange point_rows{problem.left.size(), problem.left.size() + problem.intervals() + 1};
  // Open systems are built row by row inside the elimination; periodic ones are cyclic and
  // assembled first. Either way x is solved on the way.
  detail::Vector<double> knots;
  detail::Vector<double> x;
  std::optional<BandedSolver> factored;
  if (problem.periodic) {
    CollocationSystem system = build_system(problem);
    knots = std::move(system.knots);
    x = std::move(system.rhs);
    factored.emplace(std::move(system.matrix), x, d);
  } else {
    knots = problem_knots(problem);
    x.resize(problem.size() * d);
    with_fixed_degree(degree, [&]<int Degree>() {
      OpenRows<Degree> rows(problem, knots);
      factored.emplace(BandedLU::from_rows(rows, x, d, point_rows));  // their residual bound rides along
    });
  }
  const BandedSolver& solver = *factored;
  // Open systems solve for the coefficients themselves; periodic ones for a shifted subset.
  detail::Vector<double> periodic_coefficients;
  auto coefficients_of = [&](const detail::Vector<double>& unknowns,
                             detail::Vector<double>& storage) -> std::span<const double> {
    if (!problem.periodic) return unknowns;
    unknowns_to_coefficients(problem, unknowns, storage);
    return storage;
  };
  // Fast path: when the a-priori bound shows every point is met to `guaranteed` relative to
  // max |p|, only the n - 1 condition rows are checked explicitly.
  double miss = std::numeric_limits<double>::quiet_NaN();
  bool certified = false;
  // Small systems always get one refinement step (it is cheap there and buys the last ulp).
  const std::size_t small_system = 10000;
  if (const auto scale = solver.residual_scale(point_rows.first, point_rows.last); scale && x.size() > small_system) {
    const MagnitudeScan x_scan = scan_magnitudes(x);
    const double largest_x = x_scan.all_finite ? x_scan.largest : INFINITY;  // NaN fails too
    const double bound = *scale * largest_x / problem.checked.point_scale;
    const double condition_miss = residual(problem, knots, x, {}, false);
    certified = bound <= guaranteed && condition_miss <= refine;
    if (certified) miss = std::max(bound, condition_miss);
  }
  if (std::isnan(miss)) miss = residual(problem, knots, coefficients_of(x, periodic_coefficients), {});
  detail::Vector<double> correction;
  for (int step = 0;
       !certified && step < max_refinements && (!(miss <= refine) || (step == 0 && x.size() <= small_system)); ++step) {
    correction.resize(x.size());
    residual(problem, knots, coefficients_of(x, periodic_coefficients), correction);
    solver.solve(correction, d);
    detail::Vector<double> refined = x;
    for (std::size_t i = 0; i < x.size(); ++i) refined[i] += correction[i];
    detail::Vector<double> refined_storage;
    const double refined_miss = residual(problem, knots, coefficients_of(refined, refined_storage), {});
    if (!(refined_miss < miss) && !std::isnan(miss)) break;  // no longer improving
    x = std::move(refined);
    miss = refined_miss;
  }
  if (!(miss <= fail)) {
    throw Error(ErrorKind::numerical,
                std::isnan(miss)
                    ? std::string("the interpolation system is too ill-conditioned: the coefficients overflow")
                    : "the interpolation system is too ill-conditioned for these points: the spline misses "
                      "them by " +
                          format_number(miss) + " (relative) even after refinement" +
                          (degree % 2 == 0 ? "; even degrees interpolating at the knots are prone to this, "
                                             "an odd degree is not"
                                           : ""));
  }
  if (problem.periodic) coefficients_of(x, periodic_coefficients);
  return Spline(detail::Checked(), degree, d, std::move(knots),
                problem.periodic ? std::move(periodic_coefficients) : std::move(x), boundary);
}

}  // namespace

}  // namespace bspline
