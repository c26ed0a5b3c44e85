#include "collocation.hpp"

namespace bspline::collocation {

Problem make_problem(const Points& points, int degree, const Boundary& boundary) {
  const Validated checked = validate_interpolation(points, degree, boundary);
  Problem problem{points, checked, degree, boundary.kind == Boundary::Kind::periodic, {}, {}};
  for (EndCondition& c : resolve_conditions(boundary, degree, points.dimension, points.t.size() - 1)) {
    (c.end == End::left ? problem.left : problem.right).push_back(std::move(c));
  }
  return problem;
}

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
    // Periodic: row r is point r, the basis on span r + n at t_r (row_at), its bases computed a
    // block of rows at a time; N[k] multiplies unknown (row + k - s) mod m, the row's band offset
    // k - s.
    PointRowBases<Degree> bases;
    const std::span<const double> t = problem.points.t;
    for (std::size_t r = 0; r < size; ++r) {
      const double* N = bases.row(system.knots, t, degree, r, size - 1);
      for (int k = 0; k <= degree; ++k) {
        if (N[k] == 0.0) continue;
        const int offset = k - periodic_shift(degree);
        if (offset < -lower || offset > upper) throw overflow_error(r, t[r]);
        system.matrix.at(r, offset) = N[k];
      }
      std::copy_n(problem.points.values.data() + r * d, d, rhs.data() + r * d);
    }
  });
  return system;
}

void unknowns_to_coefficients(const Problem& problem, std::span<const double> x, detail::Vector<double>& c) {
  const std::size_t d = problem.points.dimension;
  const std::size_t m = problem.intervals();
  const auto n = static_cast<std::size_t>(problem.degree);
  const auto s = static_cast<std::size_t>(periodic_shift(problem.degree));
  c.resize((m + n) * d);
  // Element by element (std::copy_n of d doubles is a call to memmove), and without a division
  // for each: unknown q is coefficient (q + s) mod m.
  for (std::size_t q = 0, to = s % m; q < m; ++q, to = to + 1 == m ? 0 : to + 1) {
    for (std::size_t k = 0; k < d; ++k) c[to * d + k] = x[q * d + k];
  }
  for (std::size_t k = 0; k < n * d; ++k) c[m * d + k] = c[k];
}

namespace {

// max(worst, relative), or NaN where either is.
double larger_or_nan(double worst, double relative) {
  return std::isnan(relative) || std::isnan(worst) ? std::numeric_limits<double>::quiet_NaN()
                                                   : std::max(worst, relative);
}

// The misses that residual() measures, into `residual` where it is not empty (the jump rows
// not narrowed yet): the worst relative miss of the condition rows, and the largest |miss| of
// the rows of order 0 (the points), which all measure theirs against the same largest |p|.
struct RowMisses {
  double worst_relative = 0.0;
  double largest_value_miss = 0.0;
};
template <int Degree>
RowMisses row_misses(const Problem& problem, std::span<const double> knots, std::span<const double> c,
                     std::span<double> residual, bool include_points) {
  const int n = Degree > 0 ? Degree : problem.degree;
  const std::size_t d = problem.points.dimension;
  // The point rows but an open system's last take their bases from a block at a time (the
  // bits of row_entries', as in the fit's own rows); the other rows from row_entries.
  PointRowBases<Degree> bases;
  const std::size_t a = problem.left.size();
  const std::size_t last_point = problem.intervals() - 1;
  std::array<double, max_degree + 2> N;
  RowMisses misses;
  const auto visit = [&](std::size_t row, const Row& r) {
    double* out = residual.empty() ? nullptr : residual.data() + row * d;
    // A row of order 0 over `count` entries from coefficient row cj. (A local maximum: the
    // residual's stores could alias what the lambda captures.)
    const auto value_misses = [&](const double* basis, const double* cj, auto count) __attribute__((always_inline)) {
      double row_miss = 0.0;
      for (std::size_t k = 0; k < d; ++k) {
        double value = 0.0;
        for (std::size_t q = 0; q < count; ++q) value += basis[q] * cj[q * d + k];
        const double miss = r.target[k] - value;
        if (out != nullptr) out[k] = miss;
        row_miss = larger_or_nan(row_miss, std::abs(miss));
      }
      misses.largest_value_miss = larger_or_nan(misses.largest_value_miss, row_miss);
    };
    if (row >= a && row - a <= last_point) {  // point row i: span i + n at t_i, n + 1 entries
      const std::size_t i = row - a;
      const double* basis = bases.row(knots, problem.points.t, n, i, last_point);
      if constexpr (Degree > 0) {
        value_misses(basis, c.data() + i * d, std::integral_constant<std::size_t, Degree + 1>());
      } else {
        value_misses(basis, c.data() + i * d, static_cast<std::size_t>(n) + 1);
      }
      return;
    }
    std::size_t count = 0;
    const double* cj = c.data() + row_entries(knots, n, r, N, count) * d;
    if (r.order == 0) {  // an open system's last point row
      value_misses(N.data(), cj, count);
      return;
    }
    double row_worst = 0.0;  // against each value's own magnitude
    for (std::size_t k = 0; k < d; ++k) {
      double value = 0.0;
      double magnitude = std::abs(r.target[k]);
      for (std::size_t q = 0; q < count; ++q) {
        value += N[q] * cj[q * d + k];
        magnitude += std::abs(N[q] * cj[q * d + k]);
      }
      const double miss = r.target[k] - value;
      if (out != nullptr) out[k] = miss;
      row_worst = larger_or_nan(row_worst, std::abs(miss) / std::max(magnitude, std::numeric_limits<double>::min()));
    }
    misses.worst_relative = larger_or_nan(misses.worst_relative, row_worst);
  };
  for_each_row(problem, visit, include_points);
  return misses;
}

}  // namespace

double residual(const Problem& problem, std::span<const double> knots, std::span<const double> c,
                std::span<double> residual, bool include_points) {
  const int n = problem.degree;
  const std::size_t d = problem.points.dimension;
  const double largest_p =  // the scale of the point rows, if visited
      include_points ? problem.checked.point_scale : std::numeric_limits<double>::min();
  RowMisses misses;
  with_fixed_degree(n, [&]<int Degree>() { misses = row_misses<Degree>(problem, knots, c, residual, include_points); });
  // largest_p is a positive double, so fl(|m| / largest_p) is monotonic in |m|: the largest
  // quotient is the largest |miss| divided once.
  const double worst = larger_or_nan(misses.worst_relative, misses.largest_value_miss / largest_p);
  if (!residual.empty() && include_points) {  // jump rows: as narrow_jump_row made them
    const std::size_t a = problem.left.size();
    std::array<double, max_degree + 2> N;
    for_each_row(
        problem,
        [&](std::size_t r, const Row& row) {
          if (!row.jump) return;
          std::size_t count = 0;
          const std::size_t first = row_entries(knots, n, row, N, count);
          narrow_jump_row(problem, knots, condition_of(problem, r), N, first, count, [&](std::size_t i, double factor) {
            for (std::size_t k = 0; k < d; ++k) residual[r * d + k] -= factor * residual[(a + i) * d + k];
          });
        },
        false);
  }
  return worst;
}

}  // namespace bspline::collocation

namespace bspline {

CollocationSystem assemble(const Points& points, int degree, const Boundary& boundary) {
  return collocation::build_system(collocation::make_problem(points, degree, boundary));
}

}  // namespace bspline
