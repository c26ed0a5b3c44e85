// Spline::derivative, antiderivative and integral: against evaluate's own derivatives, against
// Gauss-Legendre quadrature (8 points, exact to degree 15) of the spline by its definition, and
// on the Vulkan device through the same shader as any spline.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "bspline/error.hpp"
#include "bspline/interpolate.hpp"
#include "helpers.hpp"
#include "oracles.hpp"
#include "vulkan_fixture.hpp"

using namespace bspline;

namespace {

// f(t) by the definition, sum_j c_j N_j(t) with the naive recursion (inside the domain).
double naive_value(const Spline& s, double t, std::size_t k) {
  const double x = t >= s.domain_end() ? std::nextafter(s.domain_end(), -INFINITY) : t;
  const std::vector<double> knots(s.knots().begin(), s.knots().end());
  double sum = 0.0;
  for (std::size_t j = 0; j < s.coefficient_count(); ++j) {
    sum += s.coefficients()[j * s.dimension() + k] * oracle::cox_de_boor(knots, j, s.degree(), x);
  }
  return sum;
}

// 8-point Gauss-Legendre of g over [a, b].
template <typename G>
double gauss8(G&& g, double a, double b) {
  static constexpr double x[4] = {0.1834346424956498, 0.5255324099163290, 0.7966664774136267, 0.9602898564975363};
  static constexpr double w[4] = {0.3626837833783620, 0.3137066458778873, 0.2223810344533745, 0.1012285362903763};
  const double h = 0.5 * (b - a), c = 0.5 * (a + b);
  double sum = 0;
  for (int i = 0; i < 4; ++i) sum += w[i] * (g(c - h * x[i]) + g(c + h * x[i]));
  return h * sum;
}

// The oracle integral of component k over [a, b] inside the domain, interval by interval, and
// of |f| (the scale of the bound).
std::pair<double, double> oracle_integral(const Spline& s, double a, double b, std::size_t k) {
  const auto n = static_cast<std::size_t>(s.degree());
  double sum = 0, absolute = 0;
  for (std::size_t i = n; i < n + s.intervals(); ++i) {
    const double lo = std::max(a, s.knots()[i]), hi = std::min(b, s.knots()[i + 1]);
    if (!(lo < hi)) continue;
    sum += gauss8([&](double t) { return naive_value(s, t, k); }, lo, hi);
    absolute += gauss8([&](double t) { return std::abs(naive_value(s, t, k)); }, lo, hi);
  }
  return {sum, absolute};
}

Spline random_spline(int degree, const Boundary& b, std::size_t d = 2, std::size_t count = 18) {
  const std::vector<double> t = oracle::irregular_t(count, 30u + static_cast<unsigned>(degree), -3.0, 0.7);
  std::vector<double> p = oracle::random_values(count * d, 40u + static_cast<unsigned>(degree), 5.0);
  if (b.kind == Boundary::Kind::periodic) p = helpers::closed(p, d);
  return interpolate({t, p, d}, degree, b);
}

}  // namespace

TEST(Calculus, DerivativeSplinesEqualTheEvaluatedDerivatives) {
  for (int n : {1, 3, 5, 7, 15}) {
    for (const Boundary& b : {Boundary::natural(), Boundary::periodic()}) {
      const Spline s = random_spline(n, b);
      for (int k = 0; k <= n; ++k) {
        const Spline derivative = s.derivative(k);
        EXPECT_EQ(derivative.degree(), n - k);
        EXPECT_EQ(derivative.periodic(), s.periodic());
        EXPECT_EQ(derivative.boundary(), s.periodic() ? Boundary::periodic() : Boundary::open());
        double scale = 0, worst = 0;
        for (double x = s.domain_begin() - 1.3; x <= s.domain_end() + 1.3; x += 0.0917) {
          const std::vector<double> want = s.evaluate(x, k), got = derivative.evaluate(x);
          for (std::size_t c = 0; c < 2; ++c) {
            scale = std::max(scale, std::abs(want[c]));
            worst = std::max(worst, std::abs(got[c] - want[c]));
          }
        }
        // High orders of high degrees amplify rounding alike in both: a looser bound there.
        EXPECT_LE(worst, (n <= 7 ? 1e-9 : 1e-7) * scale) << "degree " << n << " order " << k;
      }
      EXPECT_THROW(s.derivative(n + 1), Error);
      EXPECT_THROW(s.derivative(-1), Error);
    }
  }
}

TEST(Calculus, AntiderivativesVanishAtTheStartAndDifferentiateBack) {
  for (int n : {1, 3, 6, 13}) {
    for (const Boundary& b : {Boundary::natural(), Boundary::periodic(), helpers::clamped_for(n, 2)}) {
      if (b.kind == Boundary::Kind::natural && n % 2 == 0) continue;
      const Spline s = random_spline(n, b);
      for (int k = 1; k <= 2; ++k) {
        const Spline F = s.antiderivative(k);
        EXPECT_EQ(F.degree(), n + k);
        EXPECT_FALSE(F.periodic());  // open, even for a periodic spline
        EXPECT_EQ(F.boundary(), Boundary::open());
        double size = 0;  // F's coefficients' size: what rounding is relative to
        for (double c : F.coefficients()) size = std::max(size, std::abs(c));
        for (int q = 0; q < k; ++q) {
          for (double v : F.evaluate(s.domain_begin(), q)) EXPECT_LE(std::abs(v), 1e-12 * size) << "order " << q;
        }
        double scale = 0, worst = 0;
        // Inside and, for open splines, on the extension (the end pieces integrated).
        const double reach = s.periodic() ? 0.0 : 1.5;
        for (double x = s.domain_begin() - reach; x <= s.domain_end() + reach; x += 0.0731) {
          const std::vector<double> want = s.evaluate(x, 0, Extrapolation::extend), got = F.evaluate(x, k);
          for (std::size_t c = 0; c < 2; ++c) {
            scale = std::max(scale, std::abs(want[c]));
            worst = std::max(worst, std::abs(got[c] - want[c]));
          }
        }
        EXPECT_LE(worst, 1e-9 * scale) << "degree " << n << " order " << k;
      }
    }
  }
  const Spline s = random_spline(13, helpers::clamped_for(13, 2));
  EXPECT_NO_THROW(s.antiderivative(2));
  try {
    s.antiderivative(3);
    FAIL() << "degree 16";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::parameter);
    EXPECT_NE(std::string(e.what()).find("degree 16"), std::string::npos) << e.what();
  }
}

TEST(Calculus, IntegralsMatchGaussLegendreOfTheDefinition) {
  double worst = 0;
  for (int n : {1, 2, 3, 5, 8, 15}) {
    const Boundary b = n % 2 == 1 ? Boundary::natural() : helpers::clamped_for(n, 2);
    const Spline s = random_spline(n, b);
    const double t0 = s.domain_begin(), tm = s.domain_end();
    for (auto [a, c] : {std::pair{t0, tm}, std::pair{t0 + 0.31, tm - 2.2}, std::pair{t0 + 1.0, t0 + 1.05}}) {
      const std::vector<double> got = s.integral(a, c);
      const std::vector<double> reverse = s.integral(c, a);
      for (std::size_t k = 0; k < 2; ++k) {
        const auto [want, absolute] = oracle_integral(s, a, c, k);
        worst = std::max(worst, std::abs(got[k] - want) / absolute);
        EXPECT_LE(std::abs(got[k] - want), 1e-13 * absolute) << "degree " << n << " [" << a << ", " << c << "]";
        EXPECT_EQ(reverse[k], -got[k]);
      }
      if (n == 15) continue;  // (its antiderivative would have degree 16)
      const Spline F = s.antiderivative();  // a second, independent route
      for (std::size_t k = 0; k < 2; ++k) EXPECT_NEAR(F.evaluate(c)[k] - F.evaluate(a)[k], got[k], 1e-10 * (1 + std::abs(got[k])));
    }
  }
  std::printf("[ measured ] integrals against Gauss-Legendre of the definition: worst %.3g of the integral of |f|\n",
              worst);
}

TEST(Calculus, IntegralsOutsideTheDomainFollowTheExtrapolationRule) {
  const Spline s = random_spline(3, Boundary::natural());
  const double t0 = s.domain_begin(), tm = s.domain_end(), a = t0 - 1.5, c = tm + 0.75;
  const std::vector<double> inside = s.integral(t0, tm);
  // extend: the end pieces integrated (by the spline's own extension, evaluated).
  auto extended = [&](double lo, double hi, std::size_t k) {
    return gauss8([&](double t) { return s.evaluate(t, 0, Extrapolation::extend)[k]; }, lo, hi);
  };
  const std::vector<double> extend = s.integral(a, c, Extrapolation::extend);
  const std::vector<double> clamp = s.integral(a, c, Extrapolation::clamp);
  const std::vector<double> nan = s.integral(a, c, Extrapolation::nan);
  for (std::size_t k = 0; k < 2; ++k) {
    EXPECT_NEAR(extend[k], extended(a, t0, k) + inside[k] + extended(tm, c, k), 1e-11);
    EXPECT_NEAR(clamp[k], 1.5 * s.evaluate(t0)[k] + inside[k] + 0.75 * s.evaluate(tm)[k], 1e-11);
    EXPECT_TRUE(std::isnan(nan[k]));
  }
  EXPECT_FALSE(std::isnan(s.integral(t0, tm, Extrapolation::nan)[0]));  // inside: a number
  EXPECT_THROW(s.integral(a, c, Extrapolation::error), Error);
  EXPECT_NO_THROW(s.integral(t0, tm, Extrapolation::error));
  EXPECT_THROW(s.integral(t0, INFINITY), Error);
  EXPECT_THROW(s.integral(t0, tm, Extrapolation::periodic), Error);  // an open spline

  // periodic: whole periods and the rest.
  const Spline p = random_spline(5, Boundary::periodic());
  const double P = p.domain_end() - p.domain_begin();
  const std::vector<double> period = p.integral(p.domain_begin(), p.domain_end());
  const double start = p.domain_begin() + 0.4;
  const std::vector<double> rest = p.integral(start, p.domain_end());
  const std::vector<double> head = p.integral(p.domain_begin(), start);
  const std::vector<double> wrapped = p.integral(start - 2 * P, p.domain_end() + P);
  for (std::size_t k = 0; k < 2; ++k) {
    EXPECT_NEAR(rest[k] + head[k], period[k], 1e-12 * (1 + std::abs(period[k])));
    EXPECT_NEAR(wrapped[k], rest[k] + 3 * period[k], 1e-11 * (1 + std::abs(period[k])));
  }
}

using helpers::Vulkan;

TEST_F(Vulkan, DerivativeAndAntiderivativeSplinesEvaluateOnTheDevice) {
  const Spline s = random_spline(5, Boundary::natural(), 2, 40);
  std::vector<double> x;
  for (double t = s.domain_begin() - 1; t <= s.domain_end() + 1; t += 0.013) x.push_back(t);
  for (const Spline& made : {s.derivative(2), s.derivative(5), s.antiderivative(1), s.antiderivative(3)}) {
    std::vector<double> cpu(x.size() * 2);
    made.evaluate(x, cpu);
    double scale = 0;
    for (double v : cpu) scale = std::max(scale, std::abs(v));
    for (bspline::vulkan::Precision precision : precisions()) {
      bspline::vulkan::Evaluator evaluator(*context_, made, precision);
      const std::vector<double> gpu = evaluator.evaluate_at(x);
      double worst = 0;
      for (std::size_t i = 0; i < cpu.size(); ++i) worst = std::max(worst, std::abs(gpu[i] - cpu[i]));
      if (precision == bspline::vulkan::Precision::f64) {
        EXPECT_EQ(gpu, cpu) << "degree " << made.degree();
      } else {
        EXPECT_LE(worst, 2e-6 * scale) << "degree " << made.degree();
      }
    }
  }
  skip_unless_float64();
}
