#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "bspline/error.hpp"
#include "bspline/interpolate.hpp"
#include "helpers.hpp"
#include "oracles.hpp"

using namespace bspline;
using helpers::clamped_for;
using helpers::closed;

namespace {

Points points_of(const std::vector<double>& t, const std::vector<double>& p, std::size_t d = 1) { return {t, p, d}; }

double max_abs(const std::vector<double>& v) {
  double m = 0.0;
  for (double x : v) m = std::max(m, std::abs(x));
  return m;
}

// max_i |f(t_i) - p_i| / max|p|
double residual(const Spline& s, const std::vector<double>& t, const std::vector<double>& p) {
  std::vector<double> f(p.size());
  s.evaluate(t, f);
  double worst = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) worst = std::max(worst, std::abs(f[i] - p[i]));
  return worst / max_abs(p);
}

std::string error_of(auto&& call, ErrorKind kind) {
  try {
    call();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), kind) << e.what();
    return e.what();
  }
  ADD_FAILURE() << "no error";
  return "";
}

}  // namespace

TEST(Interpolate, SeedSystem) {
  const CollocationSystem system = assemble(points_of(oracle::seed_t, oracle::seed_p), 3, Boundary::natural());
  EXPECT_EQ(std::vector<double>(system.knots.begin(), system.knots.end()),
            (std::vector<double>{-6, -4, -2, 0, 2, 4, 6, 8, 10, 12, 14, 16, 18}));
  ASSERT_EQ(system.matrix.size(), 9u);
  std::vector<double> expected(81, 0.0);
  expected[0] = 0.25, expected[1] = -0.5, expected[2] = 0.25;
  for (std::size_t i = 1; i <= 7; ++i) {
    expected[i * 9 + i - 1] = 1.0 / 6;
    expected[i * 9 + i] = 2.0 / 3;
    expected[i * 9 + i + 1] = 1.0 / 6;
  }
  expected[8 * 9 + 6] = 0.25, expected[8 * 9 + 7] = -0.5, expected[8 * 9 + 8] = 0.25;
  const std::vector<double> a = system.matrix.to_dense();
  for (std::size_t k = 0; k < 81; ++k) EXPECT_NEAR(a[k], expected[k], 1e-16) << "A(" << k / 9 << "," << k % 9 << ")";
  EXPECT_EQ(std::vector<double>(system.rhs.begin(), system.rhs.end()),
            (std::vector<double>{0, 1, 2, 2.5, 1.5, 0.5, 0.25, 0, 0}));
}

TEST(Interpolate, SeedCoefficientsAndValue) {
  const Spline s = interpolate(points_of(oracle::seed_t, oracle::seed_p), 3, Boundary::natural());
  const std::vector<double> c4 = {-0.0301, 1.0, 2.0301, 2.8795, 1.4519, 0.3128, 0.2968, 0.0, -0.2968};
  ASSERT_EQ(s.coefficients().size(), 9u);
  for (std::size_t j = 0; j < 9; ++j) EXPECT_NEAR(s.coefficients()[j], c4[j], 5e-5) << j;
  // Exact values: c_0 = -47/1560, c_8 = -463/1560 (the natural cubic's rational solution).
  EXPECT_NEAR(s.coefficients()[0], -47.0 / 1560, 1e-15);
  EXPECT_NEAR(s.coefficients()[8], -463.0 / 1560, 1e-15);
  EXPECT_NEAR(s.evaluate(7.0)[0], 0.911778846153846, 1e-15);
  EXPECT_NEAR(s.evaluate(12.0)[0], 0.0, 1e-15);
}

TEST(Interpolate, BandedSolutionEqualsDenseSolveOfTheSameSystem) {
  for (int degree = 1; degree <= 9; ++degree) {
    for (int kind = 0; kind < 3; ++kind) {
      if (kind == 0 && degree % 2 == 0) continue;
      const std::size_t d = 2;
      const std::vector<double> t = oracle::irregular_t(13, 50u + static_cast<unsigned>(degree));
      std::vector<double> p = oracle::random_values(13 * d, 60u + static_cast<unsigned>(degree));
      const Boundary b = kind == 0 ? Boundary::natural() : kind == 1 ? clamped_for(degree, d) : Boundary::periodic();
      if (kind == 2) p = closed(p, d);
      if (kind == 2 && degree % 2 == 0) continue;  // even periodic: see PeriodicEvenDegree
      CollocationSystem system = assemble(points_of(t, p, d), degree, b);
      const std::size_t size = system.matrix.size();
      const std::vector<double> reference = oracle::dense_solve(
          system.matrix.to_dense(), std::vector<double>(system.rhs.begin(), system.rhs.end()), size, d);
      const Spline s = interpolate(points_of(t, p, d), degree, b);
      for (std::size_t q = 0; q < size; ++q) {
        const std::size_t j = (q + system.shift) % size;  // unknown q is coefficient j
        for (std::size_t c = 0; c < d; ++c) {
          EXPECT_NEAR(s.coefficients()[j * d + c], reference[q * d + c], 1e-9 * (1 + std::abs(reference[q * d + c])))
              << "degree " << degree << " kind " << kind;
        }
      }
    }
  }
}

TEST(Interpolate, ResidualsUpToHundredThousandPoints) {
  for (std::size_t count : {2u, 3u, 10u, 1000u, 100001u}) {
    for (int degree : {1, 2, 3, 4, 5, 7}) {
      const std::vector<double> t = oracle::irregular_t(count, static_cast<unsigned>(count) + 3u, -7.0, 0.01);
      const std::vector<double> p = oracle::random_values(count, static_cast<unsigned>(count) + 4u, 100.0);
      const Boundary b = degree % 2 == 1 ? Boundary::natural() : clamped_for(degree, 1);
      if (degree % 2 == 1 && count < static_cast<std::size_t>(degree + 1) / 2)
        continue;  // see NaturalNeedsEnoughPoints
      const Spline s = interpolate(points_of(t, p), degree, b);
      EXPECT_LE(residual(s, t, p), 1e-12) << "m+1=" << count << " degree " << degree;
      if (count >= 3 && degree % 2 == 1) {
        const Spline periodic = interpolate(points_of(t, closed(p, 1)), degree, Boundary::periodic());
        EXPECT_LE(residual(periodic, t, closed(p, 1)), 1e-12) << "periodic m+1=" << count << " degree " << degree;
      }
    }
  }
}

TEST(Interpolate, NaturalCubicIsTheClassicalNaturalSpline) {
  const std::vector<double> t = oracle::irregular_t(300, 77, 2.0, 0.3);
  const std::vector<double> p = oracle::random_values(300, 78);
  const Spline s = interpolate(points_of(t, p), 3, Boundary::natural());
  const oracle::NaturalCubic classical(t, p);
  for (double x = t.front(); x <= t.back(); x += 0.0517) {
    EXPECT_NEAR(s.evaluate(x)[0], classical(x), 1e-12) << x;
  }
  EXPECT_NEAR(s.evaluate(oracle::seed_t.back())[0], classical(oracle::seed_t.back()), 1e-12);
  const oracle::NaturalCubic seed(oracle::seed_t, oracle::seed_p);
  const Spline seed_spline = interpolate(points_of(oracle::seed_t, oracle::seed_p), 3, Boundary::natural());
  EXPECT_NEAR(seed(7.0), 0.911778846153846, 1e-15);
  for (double x = 0; x <= 12; x += 0.25) EXPECT_NEAR(seed_spline.evaluate(x)[0], seed(x), 1e-14) << x;
}

TEST(Interpolate, EndConditionsHold) {
  for (int degree = 2; degree <= 9; ++degree) {
    const std::size_t d = 3;
    const std::vector<double> t = oracle::irregular_t(9, 90u + static_cast<unsigned>(degree));
    const std::vector<double> p = oracle::random_values(9 * d, 91u + static_cast<unsigned>(degree));
    const Boundary b = clamped_for(degree, d);
    const Spline s = interpolate(points_of(t, p, d), degree, b);
    for (const EndCondition& c : b.conditions) {
      const std::vector<double> f = s.evaluate(c.end == End::left ? t.front() : t.back(), c.order);
      for (std::size_t k = 0; k < d; ++k) EXPECT_NEAR(f[k], c.value[k], 1e-8) << degree << " order " << c.order;
    }
    if (degree % 2 == 1) {
      const Spline natural = interpolate(points_of(t, p, d), degree, Boundary::natural());
      for (const EndCondition& c : resolve_conditions(Boundary::natural(), degree, d, 10)) {
        const std::vector<double> f = natural.evaluate(c.end == End::left ? t.front() : t.back(), c.order);
        for (double v : f) EXPECT_NEAR(v, 0.0, 1e-8) << degree << " order " << c.order;
      }
    }
  }
}

TEST(Interpolate, OneEndConditionsOnly) {
  const std::vector<double> t = oracle::irregular_t(8, 5);
  const std::vector<double> p = oracle::random_values(8, 6);
  const Spline s = interpolate(points_of(t, p), 3, parse_boundary("L1=0.2 L2=0.1"));
  EXPECT_NEAR(s.evaluate(t.front(), 1)[0], 0.2, 1e-12);
  EXPECT_NEAR(s.evaluate(t.front(), 2)[0], 0.1, 1e-12);
  EXPECT_LE(residual(s, t, p), 1e-12);
}

TEST(Interpolate, PeriodicDerivativesMatchAcrossTheSeam) {
  for (int degree = 1; degree <= 9; degree += 2) {
    for (std::size_t count : {2u, 3u, 5u, 40u}) {
      const std::size_t d = 2;
      const std::vector<double> t = oracle::irregular_t(count, 200u + static_cast<unsigned>(count));
      const std::vector<double> p = closed(oracle::random_values(count * d, 300u + static_cast<unsigned>(degree)), d);
      const Spline s = interpolate(points_of(t, p, d), degree, Boundary::periodic());
      EXPECT_LE(residual(s, t, p), 1e-12);
      for (int k = 0; k < degree; ++k) {
        const std::vector<double> left = s.evaluate(t.front(), k);
        const std::vector<double> right = s.evaluate(t.back(), k);
        const double scale = std::pow(10.0, k);
        for (std::size_t c = 0; c < d; ++c) {
          EXPECT_NEAR(left[c], right[c], 1e-9 * scale) << "degree " << degree << " m+1 " << count << " order " << k;
        }
      }
    }
  }
}

TEST(Interpolate, PeriodicEvenDegree) {
  // An odd number of intervals: solvable; an even number: singular.
  const std::vector<double> t = oracle::irregular_t(12, 8);
  const std::vector<double> p = closed(oracle::random_values(12, 9), 1);
  const Spline s = interpolate(points_of(t, p), 2, Boundary::periodic());
  EXPECT_LE(residual(s, t, p), 1e-10);
  std::vector<double> uniform(9);
  for (std::size_t i = 0; i < 9; ++i) uniform[i] = static_cast<double>(i);
  const std::vector<double> q = closed(oracle::random_values(9, 10), 1);
  const std::string message =
      error_of([&] { interpolate(points_of(uniform, q), 2, Boundary::periodic()); }, ErrorKind::data);
  EXPECT_NE(message.find("singular"), std::string::npos) << message;
}

TEST(Interpolate, NaturalNeedsEnoughPoints) {
  // Natural degree 2k - 1 through fewer than k points leaves a polynomial of degree < k - 1
  // free: refused with the reason, not reported as a mere singular matrix.
  const std::vector<double> t = {0, 1};
  const std::vector<double> p = {0, 1};
  const std::string m = error_of([&] { interpolate(points_of(t, p), 5, Boundary::natural()); }, ErrorKind::data);
  EXPECT_NE(m.find("natural end conditions of degree 5 need at least 3 points, got 2"), std::string::npos) << m;
  const std::vector<double> t3 = {0, 1, 2};
  const std::vector<double> p3 = {0, 1, 0};
  EXPECT_NO_THROW(interpolate(points_of(t3, p3), 5, Boundary::natural()));
}

TEST(Interpolate, PeriodicEvenDegreeNeedsAnOddNumberOfIntervals) {
  for (int degree : {2, 4, 6}) {
    for (std::size_t count : {12u, 1002u, 100002u}) {  // m odd: solvable
      const std::vector<double> t = oracle::irregular_t(count, static_cast<unsigned>(count) + 9u);
      const std::vector<double> p = closed(oracle::random_values(count, static_cast<unsigned>(count) + 10u), 1);
      const Spline s = interpolate(points_of(t, p), degree, Boundary::periodic());
      // Over many irregular intervals the coefficients of even degrees grow far beyond max|p|
      // (the inverse decays slowly), and summing them costs digits: 1e-10, not 1e-12.
      EXPECT_LE(residual(s, t, p), count < 100000 ? 1e-11 : 1e-10) << count << " degree " << degree;
    }
    const std::vector<double> t = oracle::irregular_t(11, 3);  // m = 10
    const std::vector<double> p = closed(oracle::random_values(11, 4), 1);
    const std::string m =
        error_of([&] { interpolate(points_of(t, p), degree, Boundary::periodic()); }, ErrorKind::data);
    EXPECT_NE(m.find("singular when the number of intervals is even (here 10)"), std::string::npos) << m;
  }
}

TEST(Interpolate, IllConditionedIsAnErrorNotGarbage) {
  // One condition at one end and a degree-7 spline over widely varying intervals: the
  // recurrence amplifies errors. Either the points are met or the fit is refused.
  std::vector<double> t = {0};
  for (int i = 1; i < 400; ++i) t.push_back(t.back() + (i % 7 == 0 ? 1e-4 : 1.0));
  const std::vector<double> p = oracle::random_values(t.size(), 12);
  // Well-conditioned controls: the same degrees with their conditions shared by both ends, over
  // 40 evenly spaced points, are solved (a solver that refused everything would fail here).
  std::vector<double> t40(40);
  for (std::size_t i = 0; i < t40.size(); ++i) t40[i] = static_cast<double>(i);
  const std::vector<double> p40(p.begin(), p.begin() + 40);
  for (int degree : {6, 8}) {
    EXPECT_LE(residual(interpolate(points_of(t40, p40), degree, helpers::clamped_for(degree, 1)), t40, p40), 1e-10)
        << "degree " << degree;
  }
  for (int degree : {6, 8, 10, 12, 14}) {
    std::vector<EndCondition> conditions;
    for (int k = 1; k < degree; ++k) conditions.push_back({End::left, k, {0.0}});
    try {
      const Spline s = interpolate(points_of(t, p), degree, Boundary::explicit_conditions(conditions));
      EXPECT_LE(residual(s, t, p), 1e-10) << "degree " << degree;
    } catch (const Error& e) {
      EXPECT_EQ(e.kind(), ErrorKind::numerical);
      const std::string message = e.what();
      EXPECT_TRUE(message.find("ill-conditioned") != std::string::npos || message.find("singular") != std::string::npos)
          << message;
    }
  }
}

TEST(Interpolate, HighestDegree) {
  const std::vector<double> t = oracle::irregular_t(60, 15);
  const std::vector<double> p = oracle::random_values(60, 16);
  const Spline s = interpolate(points_of(t, p), 15, Boundary::natural());
  EXPECT_LE(residual(s, t, p), 1e-10);
}

TEST(Interpolate, BadInputIsRejectedWithItsIndexAndValue) {
  const std::vector<double> t = {0, 1, 2, 3};
  const std::vector<double> p = {1, 2, 3, 4};
  auto data_error = [](auto&& call) { return error_of(call, ErrorKind::data); };
  auto parameter_error = [](auto&& call) { return error_of(call, ErrorKind::parameter); };
  EXPECT_NE(data_error([] {
              interpolate({std::vector<double>{0.0}, std::vector<double>{1.0}, 1});
            }).find("at least 2 points"),
            std::string::npos);
  const std::vector<double> repeated = {0, 1, 1, 3};
  std::string m = data_error([&] { interpolate(points_of(repeated, p)); });
  EXPECT_NE(m.find("t[2] = 1 is not greater than t[1] = 1"), std::string::npos) << m;
  const std::vector<double> decreasing = {0, 2, 1, 3};
  EXPECT_NE(data_error([&] { interpolate(points_of(decreasing, p)); }).find("t[2] = 1"), std::string::npos);
  const std::vector<double> infinite = {0, 1, INFINITY, 3};
  EXPECT_NE(data_error([&] { interpolate(points_of(infinite, p)); }).find("t[2] = inf is not finite"),
            std::string::npos);
  const std::vector<double> nan_p = {1, NAN, 3, 4};
  EXPECT_NE(data_error([&] { interpolate(points_of(t, nan_p)); }).find("p[1] = nan is not finite"), std::string::npos);
  const std::vector<double> nan_2d = {1, 1, 2, 2, 3, NAN, 4, 4};
  EXPECT_NE(data_error([&] { interpolate(points_of(t, nan_2d, 2)); }).find("p[2][1] = nan"), std::string::npos);
  const std::vector<double> short_p = {1, 2, 3};
  EXPECT_NE(data_error([&] { interpolate(points_of(t, short_p)); }).find("need 4 values, got 3"), std::string::npos);
  EXPECT_NE(parameter_error([&] { interpolate(points_of(t, p), 0); }).find("degree 0 is out of range 1..15"),
            std::string::npos);
  EXPECT_NE(parameter_error([&] { interpolate(points_of(t, p), 16); }).find("degree 16"), std::string::npos);
  EXPECT_NE(parameter_error([&] { interpolate(points_of(t, p), 2); }).find("odd degree"), std::string::npos);
  EXPECT_NE(parameter_error([&] { interpolate(points_of(t, p), 3, parse_boundary("L1=0")); }).find("exactly 2"),
            std::string::npos);
  m = data_error([&] { interpolate(points_of(t, p), 3, Boundary::periodic()); });
  EXPECT_NE(m.find("p[3] = p[0]"), std::string::npos) << m;
  const std::vector<double> huge = {-1e308, 0, 1e308, 1.5e308};
  EXPECT_NE(data_error([&] { interpolate(points_of(huge, p)); }).find("overflows"), std::string::npos);
  // A finite range whose extension knots (t_m + k (t_m - t_{m-1})) overflow.
  const std::vector<double> near_max = {1.6e308, 1.65e308, 1.7e308, 1.75e308};
  for (const Boundary& boundary : {Boundary::natural(), Boundary::periodic()}) {
    std::vector<double> values = p;
    values.back() = values.front();
    m = data_error([&] { interpolate(points_of(near_max, values), 3, boundary); });
    EXPECT_NE(m.find("the knots beyond the ends of t overflow"), std::string::npos) << m;
  }
}
