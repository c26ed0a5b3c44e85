// Spline::roots: splines that reproduce polynomials with known roots (at, between and on knots,
// double roots, pieces that vanish), and every sign change of a random spline bracketed by one.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <string>

#include "bspline/error.hpp"
#include "bspline/interpolate.hpp"
#include "oracles.hpp"

using namespace bspline;

namespace {

// The not-a-knot spline of degree n through g at t = 0, 1, .., 8 (it is g where g is a
// polynomial of degree <= n).
Spline through(const std::function<double(double)>& g, int n, std::vector<double> t = {0, 1, 2, 3, 4, 5, 6, 7, 8}) {
  std::vector<double> p;
  for (double x : t) p.push_back(g(x));
  return interpolate({t, p, 1}, n, Boundary::not_a_knot());
}

void expect_roots(const std::vector<Spline::Root>& got, const std::vector<double>& want, double tolerance,
                  const std::string& what) {
  ASSERT_EQ(got.size(), want.size()) << what;
  for (std::size_t i = 0; i < want.size(); ++i) {
    EXPECT_EQ(got[i].begin, got[i].end) << what << ": root " << i << " is an interval";
    EXPECT_NEAR(got[i].begin, want[i], tolerance) << what << ": root " << i;
  }
}

}  // namespace

TEST(Roots, SimpleRootsOnAndBetweenKnotsAreFoundOnce) {
  const Spline cubic = through([](double x) { return (x - 1) * (x - 2.5) * (x - 6); }, 3);
  expect_roots(cubic.roots(), {1, 2.5, 6}, 1e-12 * 8, "cubic");
  const Spline quintic = through([](double x) { return (x - 1) * (x - 2) * (x - 3.3) * (x - 5) * (x - 6.5) / 10; }, 5);
  expect_roots(quintic.roots(), {1, 2, 3.3, 5, 6.5}, 1e-12 * 8, "quintic");
  const Spline septic = through(
      [](double x) { return (x - 0.5) * (x - 1) * (x - 2.25) * (x - 3) * (x - 4.75) * (x - 6) * (x - 7.5) / 100; }, 7,
      {0, 0.7, 1.3, 2, 2.6, 3.4, 4.1, 5, 5.5, 6.6, 7.2, 8});
  expect_roots(septic.roots(), {0.5, 1, 2.25, 3, 4.75, 6, 7.5}, 1e-12 * 8, "septic");
  // A value other than 0 (the cubic less 5 has the one real root 6.5 + ...: checked by value),
  // a range, and roots at the domain's ends themselves.
  const std::vector<Spline::Root> five = cubic.roots(5.0);
  ASSERT_EQ(five.size(), 1u);
  EXPECT_NEAR(cubic.evaluate(five[0].begin)[0], 5.0, 1e-12);
  expect_roots(cubic.roots(0.0, 0, std::pair{2.0, 6.0}), {2.5, 6}, 1e-12 * 8, "range [2, 6]");
  const Spline ends = through([](double x) { return x * (x - 8) * (x - 3); }, 3);
  expect_roots(ends.roots(), {0, 3, 8}, 1e-12 * 8, "roots at t_0 and t_m");
}

TEST(Roots, DoubleRootsAndPiecesThatVanish) {
  const Spline doubled = through([](double x) { return (x - 3.5) * (x - 3.5) * (x - 7) / 10; }, 3);
  expect_roots(doubled.roots(), {3.5, 7}, 1e-6, "double root between knots");
  const Spline on_knot = through([](double x) { return (x - 4) * (x - 4) + 0.0 * x; }, 3);
  expect_roots(on_knot.roots(), {4}, 1e-6, "double root on a knot");
  const Spline triple = through([](double x) { return (x - 5) * (x - 5) * (x - 5); }, 3);
  expect_roots(triple.roots(), {5}, 1e-4, "triple root on a knot");
  // Linear through 1, -1, 0, 0, 0, 1, 2: a root at 0.5 and the interval [2, 4].
  const std::vector<double> t{0, 1, 2, 3, 4, 5, 6}, p{1, -1, 0, 0, 0, 1, 2};
  const std::vector<Spline::Root> roots = interpolate({t, p, 1}, 1).roots();
  ASSERT_EQ(roots.size(), 2u);
  EXPECT_EQ(roots[0], (Spline::Root{0.5, 0.5}));
  EXPECT_EQ(roots[1], (Spline::Root{2, 4}));
  const std::vector<Spline::Root> cut = interpolate({t, p, 1}, 1).roots(0.0, 0, std::pair{2.5, 6.0});
  ASSERT_EQ(cut.size(), 1u);
  EXPECT_EQ(cut[0], (Spline::Root{2.5, 4}));
}

TEST(Roots, EverySignChangeOfARandomSplineHoldsARoot) {
  for (int n : {1, 2, 3, 4, 5, 7, 11, 15}) {
    const std::vector<double> t = oracle::irregular_t(60, 70u + static_cast<unsigned>(n));
    const std::vector<double> p = oracle::random_values(60, 80u + static_cast<unsigned>(n));
    Boundary b = Boundary::periodic();
    std::vector<double> closed = p;
    closed.back() = closed.front();
    const Spline s = n % 2 == 1 ? interpolate({t, p, 1}, n, Boundary::natural()) : interpolate({t, closed, 1}, n, b);
    const double value = 0.1;
    const std::vector<Spline::Root> roots = s.roots(value);
    ASSERT_FALSE(roots.empty());
    for (std::size_t i = 1; i < roots.size(); ++i) EXPECT_LT(roots[i - 1].end, roots[i].begin) << "sorted, once";
    for (const Spline::Root& r : roots) EXPECT_NEAR(s.evaluate(r.begin)[0], value, 1e-12) << "degree " << n;
    const double length = s.domain_end() - s.domain_begin();
    double previous_t = s.domain_begin(), previous = s.evaluate(previous_t)[0] - value;
    std::size_t next = 0;
    for (double x = s.domain_begin(); x <= s.domain_end(); x += length / 20000) {
      const double f = s.evaluate(x)[0] - value;
      if ((f < 0) != (previous < 0)) {  // a root in [previous_t, x]
        while (next < roots.size() && roots[next].end < previous_t) ++next;
        ASSERT_LT(next, roots.size()) << "degree " << n << ": no root in [" << previous_t << ", " << x << "]";
        EXPECT_LE(roots[next].begin, x) << "degree " << n << ": no root in [" << previous_t << ", " << x << "]";
      }
      previous = f;
      previous_t = x;
    }
  }
}

TEST(Roots, BadRequestsAreRefusedAndGoodOnesAccepted) {
  const std::vector<double> t{0, 1, 2, 3, 4}, p{0, 1, 0, 1, 0, 2, 3, 4, 5, 6};
  const Spline s = interpolate({t, p, 2}, 3);
  EXPECT_NO_THROW(s.roots(0.5, 1));
  EXPECT_NO_THROW(s.roots(0.5, 0, std::pair{1.0, 3.0}));
  EXPECT_THROW(s.roots(0.5, 2), Error);
  EXPECT_THROW(s.roots(NAN), Error);
  try {
    s.roots(0.0, 0, std::pair{-1.0, 3.0});
    FAIL() << "a range outside the domain";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::domain);
    EXPECT_NE(std::string(e.what()).find("[-1, 3]"), std::string::npos) << e.what();
  }
  EXPECT_THROW(s.roots(0.0, 0, std::pair{3.0, 1.0}), Error);
}
