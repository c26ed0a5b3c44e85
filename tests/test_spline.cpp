#include <gtest/gtest.h>

#include <cmath>
#include <numeric>
#include <random>

#include "bspline/error.hpp"
#include "bspline/interpolate.hpp"
#include "bspline/knots.hpp"
#include "oracles.hpp"

using namespace bspline;

namespace {

Spline seed_spline() { return interpolate({oracle::seed_t, oracle::seed_p, 1}, 3, Boundary::natural()); }

// f(t) by the definition: sum_j c_j N_j^n(t) over all j, with the naive recursion (inside the
// domain; at t_m the last real interval).
double naive_value(const Spline& s, double t) {
  const double x = t == s.domain_end() ? std::nextafter(t, -INFINITY) : t;
  const std::vector<double> knots(s.knots().begin(), s.knots().end());
  double sum = 0.0;
  for (std::size_t j = 0; j < s.coefficient_count(); ++j)
    sum += s.coefficients()[j] * oracle::cox_de_boor(knots, j, s.degree(), x);
  return sum;
}

}  // namespace

TEST(Spline, EvaluationEqualsTheDefinitionsSum) {
  const std::vector<double> t = oracle::irregular_t(30, 4);
  const std::vector<double> p = oracle::random_values(30, 5);
  for (int degree : {1, 3, 5}) {
    const Spline s = interpolate({t, p, 1}, degree, Boundary::natural());
    for (double x = t.front(); x < t.back(); x += 0.37) EXPECT_NEAR(s.evaluate(x)[0], naive_value(s, x), 1e-12);
  }
}

// Sorted samples are evaluated a knot interval's run at a time, several side by side; shuffled
// ones one by one: every value must be the same, bit for bit.
TEST(Spline, SortedUnsortedAndSingleAgree) {
  const std::vector<double> t = oracle::irregular_t(500, 14);
  const std::vector<double> p = oracle::random_values(500 * 3, 15);
  std::vector<double> x(4000);
  for (std::size_t i = 0; i < x.size(); ++i)
    x[i] = t.front() - 2 + (t.back() - t.front() + 4) * static_cast<double>(i) / 3999.0;
  std::vector<double> shuffled = x;
  std::shuffle(shuffled.begin(), shuffled.end(), std::mt19937_64(3));
  for (int degree : {1, 3, 5, 7}) {
    const Spline s = interpolate({t, p, 3}, degree, Boundary::natural());
    for (int order = 0; order <= degree + 1; ++order) {
      std::vector<double> sorted_out(x.size() * 3), shuffled_out(x.size() * 3);
      s.evaluate(x, sorted_out, order);
      s.evaluate(shuffled, shuffled_out, order);
      for (std::size_t i = 0; i < shuffled.size(); i += 7) {
        const std::vector<double> single = s.evaluate(shuffled[i], order);
        const auto where = static_cast<std::size_t>(std::find(x.begin(), x.end(), shuffled[i]) - x.begin());
        for (std::size_t k = 0; k < 3; ++k) {
          ASSERT_EQ(shuffled_out[i * 3 + k], single[k]) << "degree " << degree << " order " << order;
          ASSERT_EQ(sorted_out[where * 3 + k], single[k]) << "degree " << degree << " order " << order;
        }
      }
    }
  }
}

// Dense sorted samples go through in SIMD blocks whose lanes may straddle two knot spans (d = 1
// compiled apart); sparse ones through a run per interval: at any density, every value is the
// one a single sample gets, bit for bit (degree 0 is what derivative(n) makes).
TEST(Spline, SortedBlocksAtAnyDensityEqualSingleSamples) {
  const std::vector<double> t = oracle::irregular_t(60, 21);
  for (const std::size_t d : {1u, 2u}) {
    const std::vector<double> p = oracle::random_values(60 * d, 22);
    for (int degree : {1, 3, 5, 9}) {
      const Spline fitted = interpolate({t, p, d}, degree, Boundary::natural());
      for (const Spline& s : {fitted, fitted.derivative(degree)}) {
        for (const std::size_t per_interval : {1u, 2u, 3u, 5u, 8u, 13u}) {
          std::vector<double> x(59 * per_interval + 1);
          for (std::size_t i = 0; i < x.size(); ++i) {
            x[i] = t.front() + (t.back() - t.front()) * static_cast<double>(i) / static_cast<double>(x.size() - 1);
          }
          for (int order = 0; order <= s.degree(); ++order) {
            std::vector<double> out(x.size() * d);
            s.evaluate(x, out, order, {}, 1);
            for (std::size_t i = 0; i < x.size(); ++i) {
              const std::vector<double> single = s.evaluate(x[i], order);
              for (std::size_t k = 0; k < d; ++k) {
                ASSERT_EQ(out[i * d + k], single[k])
                    << "degree " << s.degree() << " d " << d << " density " << per_interval << " order " << order;
              }
            }
          }
        }
      }
    }
  }
}

TEST(Spline, AtTheEndsItInterpolatesExactlyEnough) {
  const Spline s = seed_spline();
  EXPECT_NEAR(s.evaluate(0.0)[0], 1.0, 1e-15);
  EXPECT_NEAR(s.evaluate(12.0)[0], 0.0, 1e-15);
}

TEST(Spline, DerivativesAboveTheDegreeAreZero) {
  const Spline s = seed_spline();
  EXPECT_EQ(s.evaluate(5.0, 4)[0], 0.0);
  EXPECT_EQ(s.evaluate(50.0, 9)[0], 0.0);
  EXPECT_NE(s.evaluate(5.0, 3)[0], 0.0);
}

TEST(Spline, ExtrapolationModes) {
  const Spline s = seed_spline();
  // extend (default): the end cubic continues, so its derivatives are continuous at t_m.
  const double h = 1e-6;
  EXPECT_NEAR((s.evaluate(12 + h)[0] - s.evaluate(12 - h)[0]) / (2 * h), s.evaluate(12.0, 1)[0], 1e-6);
  EXPECT_NE(s.evaluate(13.0)[0], s.evaluate(12.0)[0]);
  EXPECT_EQ(s.evaluate(13.0, 0, Extrapolation::clamp)[0], s.evaluate(12.0)[0]);
  EXPECT_EQ(s.evaluate(-3.0, 1, Extrapolation::clamp)[0], s.evaluate(0.0, 1)[0]);
  EXPECT_TRUE(std::isnan(s.evaluate(13.0, 0, Extrapolation::nan)[0]));
  EXPECT_FALSE(std::isnan(s.evaluate(12.0, 0, Extrapolation::nan)[0]));
  const std::vector<double> x = {1.0, 12.5, 2.0};
  std::vector<double> out(3, -1.0);
  try {
    s.evaluate(x, out, 0, Extrapolation::error);
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::domain);
    EXPECT_EQ(e.index(), 1u);
    EXPECT_NE(std::string(e.what()).find("t = 12.5 (sample 1) is outside the domain [0, 12]"), std::string::npos)
        << e.what();
  }
  EXPECT_EQ(out, (std::vector<double>{-1.0, -1.0, -1.0}));  // nothing written
  EXPECT_THROW(s.evaluate(13.0, 0, Extrapolation::periodic), Error);
  EXPECT_EQ(parse_extrapolation("clamp"), Extrapolation::clamp);
  EXPECT_THROW(parse_extrapolation("wrap"), Error);
}

// Far outside, the span guess must not overflow its conversion: each rule still holds.
TEST(Spline, HugeAndInfiniteSamplesFollowTheirRule) {
  const Spline s = seed_spline();
  const double b = s.domain_end();
  const std::vector<double> far = {b, 1e300, INFINITY, -1e300, -INFINITY, b};
  std::vector<double> out(far.size());
  s.evaluate(far, out, 0, Extrapolation::clamp);
  for (std::size_t i = 1; i < 3; ++i) EXPECT_EQ(out[i], s.evaluate(b)[0]);
  for (std::size_t i = 3; i < 5; ++i) EXPECT_EQ(out[i], s.evaluate(s.domain_begin())[0]);
  s.evaluate(far, out, 0, Extrapolation::nan);
  for (std::size_t i = 1; i < 5; ++i) EXPECT_TRUE(std::isnan(out[i]));
  s.evaluate(far, out, 0, Extrapolation::extend);  // the end pieces, overflowing to +-inf or NaN
  EXPECT_EQ(out[0], s.evaluate(b)[0]);
  EXPECT_EQ(out[5], s.evaluate(b)[0]);
}

TEST(Spline, PeriodicWrapsByDefault) {
  const std::vector<double> t = {0, 1, 2.5, 4};
  const std::vector<double> p = {0, 1, -1, 0};
  const Spline s = interpolate({t, p, 1}, 3, Boundary::periodic());
  EXPECT_EQ(s.default_extrapolation(), Extrapolation::periodic);
  for (double x : {0.3, 1.7, 3.9}) {
    EXPECT_NEAR(s.evaluate(x + 4)[0], s.evaluate(x)[0], 1e-14);
    EXPECT_NEAR(s.evaluate(x - 8)[0], s.evaluate(x)[0], 1e-14);
    EXPECT_NEAR(s.evaluate(x + 4, 2)[0], s.evaluate(x, 2)[0], 1e-12);
  }
}

TEST(Spline, ConstructorRejectsInconsistentParts) {
  const Spline s = seed_spline();
  std::vector<double> knots(s.knots().begin(), s.knots().end());
  std::vector<double> c(s.coefficients().begin(), s.coefficients().end());
  EXPECT_NO_THROW(Spline(3, 1, knots, c, Boundary::natural()));
  EXPECT_THROW(Spline(0, 1, knots, c, Boundary::natural()), Error);
  EXPECT_THROW(Spline(3, 1, knots, std::vector<double>(c.begin(), c.end() - 1), Boundary::natural()), Error);
  std::vector<double> bad_knots = knots;
  bad_knots[5] = bad_knots[4];
  EXPECT_THROW(Spline(3, 1, bad_knots, c, Boundary::natural()), Error);
  std::vector<double> bad_c = c;
  bad_c[2] = NAN;
  EXPECT_THROW(Spline(3, 1, knots, bad_c, Boundary::natural()), Error);
  // A periodic spline must repeat its first n coefficients.
  const Spline periodic = interpolate({std::vector<double>{0, 1, 2, 3, 4}, std::vector<double>{0, 1, 0, -1, 0}, 1}, 3,
                                      Boundary::periodic());
  std::vector<double> pc(periodic.coefficients().begin(), periodic.coefficients().end());
  pc.back() += 1.0;
  EXPECT_THROW(
      Spline(3, 1, std::vector<double>(periodic.knots().begin(), periodic.knots().end()), pc, Boundary::periodic()),
      Error);
}
