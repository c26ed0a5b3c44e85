// Not-a-knot and clamped ends, and periodic ends that meet up to rounding: against a dense solve
// of the conditions written out with the naive basis, and against closed forms.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

#include "bspline/error.hpp"
#include "bspline/interpolate.hpp"
#include "bspline/knots.hpp"
#include "helpers.hpp"
#include "oracles.hpp"

using namespace bspline;

namespace {

// The not-a-knot coefficients of degree n (odd) by a dense solve: the m + 1 point rows and the
// jumps of the order-n derivative (the naive recursion on each side) at t_1 .. t_{k-1} and
// t_{m-k+1} .. t_{m-1}.
std::vector<double> dense_not_a_knot(const std::vector<double>& t, const std::vector<double>& p, int n) {
  const std::vector<double> l = make_knots(t, n, false);
  const std::size_t m = t.size() - 1, size = m + static_cast<std::size_t>(n), k = static_cast<std::size_t>(n + 1) / 2;
  std::vector<double> a, b;
  auto row = [&](auto value, double rhs) {
    for (std::size_t j = 0; j < size; ++j) a.push_back(value(j));
    b.push_back(rhs);
  };
  for (std::size_t i = 0; i <= m; ++i) {
    const double x = i == m ? std::nextafter(t[m], -INFINITY) : t[i];
    row([&](std::size_t j) { return oracle::cox_de_boor(l, j, n, x); }, p[i]);
  }
  std::vector<std::size_t> knots;
  for (std::size_t q = 1; q < k; ++q) knots.push_back(q);
  for (std::size_t q = k - 1; q >= 1; --q) knots.push_back(m - q);
  for (std::size_t i : knots) {  // f^(n) is constant on each span: its values just inside
    const double right = 0.5 * (t[i] + t[i + 1]), left = 0.5 * (t[i - 1] + t[i]);
    row([&](std::size_t j) {
      return oracle::cox_de_boor_derivative(l, j, n, n, right) - oracle::cox_de_boor_derivative(l, j, n, n, left);
    }, 0.0);
  }
  return oracle::dense_solve(a, b, size, 1);
}

double largest(const std::vector<double>& v) {
  double x = 0;
  for (double e : v) x = std::max(x, std::abs(e));
  return x;
}

}  // namespace

TEST(NotAKnot, EqualsTheDenseSolveOfItsConditions) {
  for (int n : {1, 3, 5, 7}) {
    for (std::size_t count : {static_cast<std::size_t>(n + 1), std::size_t{9}, std::size_t{17}}) {
      const std::vector<double> t = oracle::irregular_t(count, 3u + count);
      const std::vector<double> p = oracle::random_values(count, 5u + count);
      const Spline s = interpolate({t, p, 1}, n, Boundary::not_a_knot());
      const std::vector<double> reference = dense_not_a_knot(t, p, n);
      for (std::size_t j = 0; j < reference.size(); ++j) {
        EXPECT_NEAR(s.coefficients()[j], reference[j], 1e-9 * largest(reference)) << "n " << n << " m+1 " << count;
      }
      EXPECT_EQ(s.boundary(), Boundary::not_a_knot());
    }
  }
}

TEST(NotAKnot, ReproducesPolynomialsOfItsDegreeAndNaturalDoesNot) {
  // Data from a cubic: not-a-knot gives that cubic everywhere, extension included; natural
  // bends it at the ends (its second derivative vanishes there, the cubic's does not).
  auto cubic = [](double x) { return 0.5 * x * x * x - 2 * x * x + x - 3; };
  const std::vector<double> t = oracle::irregular_t(12, 8);
  std::vector<double> p;
  for (double x : t) p.push_back(cubic(x));
  const Spline s = interpolate({t, p, 1}, 3, Boundary::not_a_knot());
  const Spline natural = interpolate({t, p, 1}, 3, Boundary::natural());
  double worst = 0, natural_worst = 0;
  for (double x = t.front() - 1; x <= t.back() + 1; x += 0.0137) {
    worst = std::max(worst, std::abs(s.evaluate(x)[0] - cubic(x)) / (1 + std::abs(cubic(x))));
    natural_worst = std::max(natural_worst, std::abs(natural.evaluate(x)[0] - cubic(x)) / (1 + std::abs(cubic(x))));
  }
  EXPECT_LE(worst, 1e-12);
  EXPECT_GE(natural_worst, 1e-3);
  // A quintic's data, degree 5; the cubic through exactly 4 points is that cubic.
  auto quintic = [](double x) { return std::pow(x - 2, 5) / 50 - x * x + 1; };
  std::vector<double> q;
  for (double x : t) q.push_back(quintic(x));
  const Spline s5 = interpolate({t, q, 1}, 5, Boundary::not_a_knot());
  for (double x = t.front(); x <= t.back(); x += 0.21) EXPECT_NEAR(s5.evaluate(x)[0], quintic(x), 1e-10 * 1e3);
  const std::vector<double> four(t.begin(), t.begin() + 4), four_p(p.begin(), p.begin() + 4);
  const Spline s4 = interpolate({four, four_p, 1}, 3, Boundary::not_a_knot());
  for (double x = four.front() - 1; x <= four.back() + 1; x += 0.05) EXPECT_NEAR(s4.evaluate(x)[0], cubic(x), 1e-11);
}

TEST(NotAKnot, TheCubicThroughThreePointsIsTheirParabolaAndFewerPointsAreRefused) {
  const std::vector<double> t{0.0, 1.0, 3.0}, p{1.0, 2.0, 0.0};
  const Spline s = interpolate({t, p, 1}, 3, Boundary::not_a_knot());
  // The parabola through (0, 1), (1, 2), (3, 0): 1 + 5x/3 - 2x^2/3.
  for (double x = -1; x <= 4; x += 0.25) EXPECT_NEAR(s.evaluate(x)[0], 1 + 5 * x / 3 - 2 * x * x / 3, 1e-13) << x;
  try {
    interpolate({std::vector<double>{0, 1, 2, 3, 4}, std::vector<double>{0, 1, 0, 1, 0}, 1}, 5, Boundary::not_a_knot());
    FAIL() << "5 points, degree 5";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::data);
    EXPECT_NE(std::string(e.what()).find("need at least 6 points, got 5"), std::string::npos) << e.what();
  }
  try {
    interpolate({std::vector<double>{0, 1}, std::vector<double>{0, 1}, 1}, 3, Boundary::not_a_knot());
    FAIL() << "2 points, degree 3";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("need at least 3 points, got 2"), std::string::npos) << e.what();
  }
}

TEST(NotAKnot, EvenDegreesAreRefusedNamingWhatTheyCanUse) {
  const std::vector<double> t = oracle::irregular_t(10, 1), p = oracle::random_values(10, 2);
  for (const Boundary& b : {Boundary::not_a_knot(), Boundary::clamped()}) {
    try {
      interpolate({t, p, 1}, 4, b);
      FAIL() << to_string(b);
    } catch (const Error& e) {
      EXPECT_EQ(e.kind(), ErrorKind::parameter);
      const std::string what = e.what();
      EXPECT_NE(what.find(to_string(b) + " end conditions need an odd degree"), std::string::npos) << what;
      EXPECT_NE(what.find("or periodic"), std::string::npos) << what;
    }
    EXPECT_NO_THROW(interpolate({t, p, 1}, 5, b));  // the odd neighbour is accepted
  }
  EXPECT_THROW(interpolate({t, p, 1}, 3, Boundary::open()), Error);
}

TEST(Clamped, IsTheFirstDerivativesVanishingAndWrittenAsGiven) {
  const std::vector<double> t = oracle::irregular_t(15, 11), p = oracle::random_values(30, 12);
  const Spline clamped = interpolate({t, p, 2}, 3, Boundary::clamped());
  const Spline explicit_ = interpolate({t, p, 2}, 3, parse_boundary("L1=0 R1=0"));
  EXPECT_EQ(std::vector<double>(clamped.coefficients().begin(), clamped.coefficients().end()),
            std::vector<double>(explicit_.coefficients().begin(), explicit_.coefficients().end()));
  EXPECT_EQ(to_string(clamped.boundary()), "clamped");
  EXPECT_EQ(parse_boundary("clamped"), Boundary::clamped());
  EXPECT_EQ(parse_boundary("not-a-knot"), Boundary::not_a_knot());
  const Spline quintic = interpolate({t, p, 2}, 5, Boundary::clamped());  // orders 1 and 2 vanish
  for (int order : {1, 2}) {
    for (double x : {t.front(), t.back()}) {
      for (double v : quintic.evaluate(x, order)) EXPECT_NEAR(v, 0.0, 1e-9);
    }
  }
}

TEST(Periodic, EndsThatMeetUpToRoundingAreAcceptedAndTakeTheFirstValue) {
  // sin over linspace(0, 2 pi, 50): p_49 = sin(2 pi) = -2.4e-16, not 0.
  std::vector<double> t(50), p(50);
  for (std::size_t i = 0; i < 50; ++i) {
    t[i] = 2 * std::numbers::pi * static_cast<double>(i) / 49.0;
    p[i] = std::sin(t[i]);
  }
  ASSERT_NE(p.back(), p.front());
  const Spline s = interpolate({t, p, 1}, 5, Boundary::periodic());
  EXPECT_EQ(s.evaluate(t.back())[0], s.evaluate(t.front())[0]);
  EXPECT_NEAR(s.evaluate(t.front())[0], 0.0, 1e-15);
  p.back() = 1e-12;  // beyond rounding: the error it was, with both values
  try {
    interpolate({t, p, 1}, 5, Boundary::periodic());
    FAIL() << "p_m far from p_0";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::data);
    EXPECT_NE(std::string(e.what()).find("p[49] = 1e-12"), std::string::npos) << e.what();
  }
}
