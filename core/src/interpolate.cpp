#include "bspline/interpolate.hpp"

#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>
#include <string>

#include "bspline/basis.hpp"
#include "bspline/error.hpp"
#include "bspline/knots.hpp"

namespace bspline {
namespace {

void validate(const Points& points, int degree, const Boundary& boundary) {
  if (degree < 1 || degree > max_degree) {
    throw Error(ErrorKind::parameter, "degree " + std::to_string(degree) + " is out of range 1.." +
                                          std::to_string(max_degree));
  }
  const std::size_t d = points.dimension;
  if (d == 0) throw Error(ErrorKind::data, "the points need at least one value column");
  const std::size_t count = points.t.size();
  if (count < 2) {
    throw Error(ErrorKind::data, "interpolation needs at least 2 points, got " + std::to_string(count));
  }
  if (points.values.size() != count * d) {
    throw Error(ErrorKind::data, std::to_string(count) + " points of dimension " + std::to_string(d) +
                                     " need " + std::to_string(count * d) + " values, got " +
                                     std::to_string(points.values.size()));
  }
  const auto& t = points.t;
  for (std::size_t i = 0; i < count; ++i) {
    if (!std::isfinite(t[i])) {
      throw Error(ErrorKind::data, "t[" + std::to_string(i) + "] = " + format_number(t[i]) + " is not finite", i);
    }
    if (i > 0 && !(t[i] > t[i - 1])) {
      throw Error(ErrorKind::data, "t[" + std::to_string(i) + "] = " + format_number(t[i]) +
                                       " is not greater than t[" + std::to_string(i - 1) + "] = " +
                                       format_number(t[i - 1]) + " (t must increase strictly)", i);
    }
    if (i > 0 && !std::isfinite(t[i] - t[0])) {
      throw Error(ErrorKind::data, "t[" + std::to_string(i) + "] = " + format_number(t[i]) +
                                       ": the range of t overflows", i);
    }
    for (std::size_t k = 0; k < d; ++k) {
      const double v = points.values[i * d + k];
      if (!std::isfinite(v)) {
        throw Error(ErrorKind::data, "p[" + std::to_string(i) + "]" +
                                         (d > 1 ? "[" + std::to_string(k) + "]" : std::string()) +
                                         " = " + format_number(v) + " is not finite", i);
      }
    }
  }
  for (const EndCondition& c : boundary.conditions) {
    for (double v : c.value) {
      if (!std::isfinite(v)) throw Error(ErrorKind::parameter, "an end condition value is not finite: " + format_number(v));
    }
  }
  if (boundary.kind == Boundary::Kind::periodic) {
    const std::size_t m = count - 1;
    for (std::size_t k = 0; k < d; ++k) {
      const double first = points.values[k];
      const double last = points.values[m * d + k];
      if (first != last) {
        throw Error(ErrorKind::data, "periodic interpolation needs p[" + std::to_string(m) + "] = p[0], but p[" +
                                         std::to_string(m) + "]" + (d > 1 ? "[" + std::to_string(k) + "]" : std::string()) +
                                         " = " + format_number(last) + " and p[0]" +
                                         (d > 1 ? "[" + std::to_string(k) + "]" : std::string()) + " = " +
                                         format_number(first), m);
      }
    }
  }
}

// Derivative conditions at one end, as matrix rows: the derivatives of the basis at t_end.
void add_condition_rows(CollocationSystem& system, const std::vector<EndCondition>& conditions,
                        std::size_t first_row, std::size_t span, double t_end, int degree,
                        std::size_t dimension) {
  std::array<double, max_degree + 1> N;
  const std::size_t first_column = span - static_cast<std::size_t>(degree);
  std::size_t row = first_row;
  for (const EndCondition& c : conditions) {
    basis_functions(system.knots, degree, span, t_end, c.order, N);
    for (int r = 0; r <= degree; ++r) {
      if (N[static_cast<std::size_t>(r)] == 0.0) continue;  // structural zeros lie outside the band
      const auto offset = static_cast<int>(static_cast<std::ptrdiff_t>(first_column + static_cast<std::size_t>(r)) -
                                           static_cast<std::ptrdiff_t>(row));
      system.matrix.at(row, offset) = N[static_cast<std::size_t>(r)];
    }
    for (std::size_t k = 0; k < dimension; ++k) system.rhs[row * dimension + k] = c.value[k];
    ++row;
  }
}

CollocationSystem assemble_open(const Points& points, int degree, const std::vector<EndCondition>& conditions) {
  const std::size_t m = points.t.size() - 1;
  const auto n = static_cast<std::size_t>(degree);
  const std::size_t d = points.dimension;
  const auto split = std::find_if(conditions.begin(), conditions.end(),
                                  [](const EndCondition& c) { return c.end == End::right; });
  const std::vector<EndCondition> left(conditions.begin(), split);
  const std::vector<EndCondition> right(split, conditions.end());
  const std::size_t a = left.size();

  // Band widths from the rows' nonzero columns: point row a + i holds columns i .. i+n-1
  // (N_{i+n} vanishes at its own first knot t_i); a left row of order k < n columns 0..n-1
  // (order n: 0..n); a right row columns m..m+n-1 (order n: m-1..m+n-1).
  int lower = static_cast<int>(a);
  int upper = static_cast<int>(n) - 1 - static_cast<int>(a);
  for (std::size_t r = 0; r < a; ++r) {
    lower = std::max(lower, static_cast<int>(r));
    upper = std::max(upper, static_cast<int>(left[r].order < degree ? n - 1 : n) - static_cast<int>(r));
  }
  for (std::size_t k = 0; k < right.size(); ++k) {
    lower = std::max(lower, static_cast<int>(a + 1 + k) + (right[k].order < degree ? 0 : 1));
  }
  CollocationSystem system{make_knots(points.t, degree, false), BandedMatrix(m + n, lower, upper),
                           std::vector<double>((m + n) * d), 0};
  add_condition_rows(system, left, 0, n, points.t[0], degree, d);
  std::array<double, max_degree + 1> N;
  for (std::size_t i = 0; i <= m; ++i) {
    const std::size_t row = a + i;
    const std::size_t span = i < m ? i + n : m + n - 1;
    basis_functions(system.knots, degree, span, points.t[i], 0, N);
    // Columns span-n .. span; of these i .. i+n-1 are nonzero (offsets -a .. n-1-a).
    const std::size_t skip = i < m ? 0 : 1;
    for (std::size_t r = 0; r < n; ++r) {
      system.matrix.at(row, static_cast<int>(r) - static_cast<int>(a)) = N[r + skip];
    }
    std::copy_n(points.values.data() + i * d, d, system.rhs.data() + row * d);
  }
  add_condition_rows(system, right, a + m + 1, m + n - 1, points.t[m], degree, d);
  return system;
}

CollocationSystem assemble_periodic(const Points& points, int degree) {
  const std::size_t m = points.t.size() - 1;
  const auto n = static_cast<std::size_t>(degree);
  const std::size_t d = points.dimension;
  // Row i holds N_i .. N_{i+n-1} at t_i; shifting the unknowns by s centres that band.
  const int s = (degree - 1) / 2;
  CollocationSystem system{make_knots(points.t, degree, true), BandedMatrix(m, s, degree - 1 - s, true),
                           std::vector<double>(m * d), static_cast<std::size_t>(s)};
  std::array<double, max_degree + 1> N;
  for (std::size_t i = 0; i < m; ++i) {
    basis_functions(system.knots, degree, i + n, points.t[i], 0, N);
    for (std::size_t r = 0; r < n; ++r) system.matrix.at(i, static_cast<int>(r) - s) = N[r];
    std::copy_n(points.values.data() + i * d, d, system.rhs.data() + i * d);
  }
  return system;
}

}  // namespace

CollocationSystem assemble(const Points& points, int degree, const Boundary& boundary) {
  validate(points, degree, boundary);
  const std::vector<EndCondition> conditions = resolve_conditions(boundary, degree, points.dimension);
  return boundary.kind == Boundary::Kind::periodic ? assemble_periodic(points, degree)
                                                   : assemble_open(points, degree, conditions);
}

Spline interpolate(const Points& points, int degree, const Boundary& boundary) {
  CollocationSystem system = assemble(points, degree, boundary);
  const std::size_t d = points.dimension;
  const std::size_t size = system.matrix.size();
  solve_banded(std::move(system.matrix), system.rhs, d);
  for (std::size_t i = 0; i < system.rhs.size(); ++i) {
    if (!std::isfinite(system.rhs[i])) {
      throw Error(ErrorKind::numerical, "the interpolation system is too ill-conditioned: coefficient " +
                                            std::to_string(i / d) + " came out " + format_number(system.rhs[i]));
    }
  }
  std::vector<double> coefficients;
  if (boundary.kind == Boundary::Kind::periodic) {
    const std::size_t m = size;
    const auto n = static_cast<std::size_t>(degree);
    coefficients.resize((m + n) * d);
    for (std::size_t q = 0; q < m; ++q) {
      std::copy_n(system.rhs.data() + q * d, d, coefficients.data() + (q + system.shift) % m * d);
    }
    for (std::size_t k = 0; k < n; ++k) {
      std::copy_n(coefficients.data() + (m + k) % m * d, d, coefficients.data() + (m + k) * d);
    }
  } else {
    coefficients = std::move(system.rhs);
  }
  return Spline(degree, d, std::move(system.knots), std::move(coefficients), boundary);
}

}  // namespace bspline
