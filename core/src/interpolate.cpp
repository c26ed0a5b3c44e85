#include "bspline/interpolate.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <string>

#include "array_scan.hpp"
#include "bspline/error.hpp"
#include "bspline/knots.hpp"
#include "collocation.hpp"

namespace bspline {
using namespace collocation;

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
  // A refinement step's right-hand side is the residual d - A x itself: kept from the residual
  // that measured x's miss wherever a step is sure to follow (small systems) or did follow,
  // rather than computed again.
  detail::Vector<double> correction;
  if (std::isnan(miss)) {
    if (x.size() <= small_system) correction.resize(x.size());
    miss = residual(problem, knots, coefficients_of(x, periodic_coefficients), correction);
  }
  for (int step = 0;
       !certified && step < max_refinements && (!(miss <= refine) || (step == 0 && x.size() <= small_system)); ++step) {
    if (correction.size() != x.size()) {  // not kept
      correction.resize(x.size());
      residual(problem, knots, coefficients_of(x, periodic_coefficients), correction);
    }
    solver.solve(correction, d);
    detail::Vector<double> refined = x;
    for (std::size_t i = 0; i < x.size(); ++i) refined[i] += correction[i];
    detail::Vector<double> refined_storage;
    detail::Vector<double> refined_residual(x.size());
    const double refined_miss = residual(problem, knots, coefficients_of(refined, refined_storage), refined_residual);
    if (!(refined_miss < miss) && !std::isnan(miss)) break;  // no longer improving
    x = std::move(refined);
    if (problem.periodic) periodic_coefficients = std::move(refined_storage);
    miss = refined_miss;
    correction = std::move(refined_residual);  // the next step's right-hand side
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
  // (periodic_coefficients holds x's coefficients: periodic systems always take the residual
  // above, and a refinement that replaces x brings its own.)
  return Spline(detail::Checked(), degree, d, std::move(knots),
                problem.periodic ? std::move(periodic_coefficients) : std::move(x), boundary);
}

}  // namespace

}  // namespace bspline
