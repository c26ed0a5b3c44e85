// The clamped form (bspline/knot_insertion.hpp) against de Boor's algorithm in long double on
// the spline's own knots and coefficients: the same function inside and past the ends, the
// same interior, end rows that are the end values, derivatives over its repeated knots that
// start at the end derivatives, and small end coefficients where the seed's knot vector makes
// them huge.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <optional>
#include <vector>

#include "bspline/derivative.hpp"
#include "bspline/interpolate.hpp"
#include "bspline/knot_insertion.hpp"
#include "helpers.hpp"
#include "oracles.hpp"

using namespace bspline;

namespace {

// The real span of x over knots l (degree n): the last l_mu <= x among mu = n .. l.size()-n-2.
std::size_t span_of(std::span<const double> l, std::size_t n, double x) {
  std::size_t mu = n;
  while (mu + 1 < l.size() - n - 1 && l[mu + 1] <= x) ++mu;
  return mu;
}

// f^(order)(x) by de Boor's algorithm on the derivative's coefficients, all in long double.
std::vector<long double> value_of(std::span<const double> l, std::size_t n, std::size_t d,
                                  const std::vector<long double>& c, int order, double x) {
  const auto k = static_cast<std::size_t>(order);
  const std::vector<long double> ck = oracle::derivative_coefficients(l, n, d, c, k);
  return oracle::de_boor(l.subspan(k), n - k, d, ck, span_of(l, n, x) - k, x);
}

struct Case {
  int degree;
  std::size_t intervals;
  Boundary boundary;
};

std::vector<Case> cases() {
  std::vector<Case> all;
  for (int degree = 1; degree <= 15; ++degree) {
    for (std::size_t m : {std::size_t{1}, std::size_t{3}, static_cast<std::size_t>(degree) + 1, std::size_t{40}}) {
      if (degree % 2 == 1) all.push_back({degree, m, Boundary::natural()});
      if (degree > 1) all.push_back({degree, m, helpers::clamped_for(degree, 2)});
    }
  }
  return all;
}

}  // namespace

TEST(KnotInsertion, ClampedFormIsTheSameSplineOverClampedKnots) {
  double worst_value = 0, worst_end = 0;
  int checked = 0;
  for (const Case& c : cases()) {
    const std::size_t n = static_cast<std::size_t>(c.degree), d = 2, m = c.intervals;
    const std::vector<double> t = oracle::irregular_t(m + 1, 11 + static_cast<unsigned>(m));
    std::optional<Spline> fitted;
    try {
      fitted.emplace(interpolate({t, oracle::random_values((m + 1) * d, 5), d}, c.degree, c.boundary));
    } catch (const Error&) {
      continue;  // too few points for these conditions, or too ill-conditioned: not this test's subject
    }
    const Spline& spline = *fitted;
    ++checked;
    const KnotsAndCoefficients form = clamped_form(spline);
    const std::span<const double> own = spline.knots();
    ASSERT_EQ(form.knots.size(), own.size());
    ASSERT_EQ(form.coefficients.size(), spline.coefficients().size());
    for (std::size_t i = 0; i < own.size(); ++i) {
      const double expected = i <= n ? t.front() : i + n + 1 >= own.size() ? t.back() : own[i];
      EXPECT_EQ(form.knots[i], expected) << "degree " << n << " m " << m << " knot " << i;
    }
    const std::vector<long double> c_own(spline.coefficients().begin(), spline.coefficients().end());
    for (std::size_t i = n * d; i + n * d < c_own.size(); ++i) EXPECT_EQ(form.coefficients[i], c_own[i]);  // m > n
    // The same function from an end interval before t_0 to one after t_m, every order, and the
    // end rows of each derivative its end values, to long double's rounding of the coefficients
    // as a derivative amplifies it: relative to max |c| prod_q 2 (n - q + 1) / h_min, which
    // bounds |f^(k)| by the coefficients.
    const double before = t[1] - t[0], after = t[m] - t[m - 1];
    double h_min = INFINITY;
    for (std::size_t i = 0; i + 1 < own.size(); ++i) h_min = std::min(h_min, own[i + 1] - own[i]);
    double scale = 0;
    for (long double v : c_own) scale = std::max(scale, static_cast<double>(std::fabs(v)));
    for (int order = 0; order <= c.degree; ++order) {
      if (order > 0) scale *= 2.0 * static_cast<double>(c.degree - order + 1) / h_min;
      for (int s = 0; s <= 200; ++s) {
        const double x = t.front() - before + (t.back() - t.front() + before + after) * s / 200;
        const std::vector<long double> a = value_of(own, n, d, c_own, order, x);
        const std::vector<long double> b = value_of(form.knots, n, d, form.coefficients, order, x);
        for (std::size_t k = 0; k < d; ++k)
          worst_value = std::max(worst_value, static_cast<double>(std::fabs(a[k] - b[k])) / scale);
      }
      const std::vector<long double> ck = derivative_coefficients(std::span<const double>(form.knots), c.degree, d,
                                                                  std::span(form.coefficients), order);
      const std::vector<long double> left = value_of(own, n, d, c_own, order, t.front());
      const std::vector<long double> right = value_of(own, n, d, c_own, order, t.back());
      for (std::size_t k = 0; k < d; ++k) {
        worst_end = std::max(worst_end, static_cast<double>(std::fabs(ck[k] - left[k])) / scale);
        worst_end = std::max(worst_end, static_cast<double>(std::fabs(ck[ck.size() - d + k] - right[k])) / scale);
      }
    }
  }
  EXPECT_GT(checked, 60);  // of 88: the rest have too few points for their conditions
  std::printf(
      "[ measured ] clamped form against the spline (%d splines, degrees 1..15, every order): values %.3g, "
      "end rows against the end derivatives %.3g, of the coefficients' bound on |f^(k)|\n",
      checked, worst_value, worst_end);
  EXPECT_LE(worst_value, 1e-17);
  EXPECT_LE(worst_end, 1e-17);
}

// The case that needs it: a degree-15 fit with derivative conditions, whose extension knots'
// coefficients reach 1e11 for values of 10; clamped, its end rows are a millionth of that.
TEST(KnotInsertion, ClampedEndsLoseTheHugeCoefficientsOfEndConditions) {
  const std::size_t d = 3, n = 15;
  const std::vector<double> t = oracle::irregular_t(42, 5);
  std::vector<double> p(t.size() * d);
  for (std::size_t i = 0; i < p.size(); ++i) p[i] = std::sin(0.3 * t[i / d] + static_cast<double>(i % d));
  const Spline spline = interpolate({t, p, d}, 15, helpers::clamped_for(15, d));
  const KnotsAndCoefficients form = clamped_form(spline);
  const auto end_rows_max = [&](auto&& c) {
    double largest = 0;
    for (std::size_t i = 0; i < c.size(); ++i) {
      if (i < n * d || i >= c.size() - n * d) largest = std::max(largest, static_cast<double>(std::fabs(c[i])));
    }
    return largest;
  };
  std::vector<double> values(200 * d);
  std::vector<double> at(200);
  for (std::size_t i = 0; i < at.size(); ++i) at[i] = t.front() + (t.back() - t.front()) * static_cast<double>(i) / 199;
  spline.evaluate(at, values);
  double largest = 0;
  for (double v : values) largest = std::max(largest, std::abs(v));
  const double own = end_rows_max(spline.coefficients()), clamped = end_rows_max(form.coefficients);
  std::printf("[ measured ] degree 15 with derivative conditions: end coefficients %.3g, clamped %.3g, max |f| %.3g\n",
              own, clamped, largest);
  EXPECT_GT(own, 1e6 * largest);
  EXPECT_LT(clamped, 1e-6 * own);
}
