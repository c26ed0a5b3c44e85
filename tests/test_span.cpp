#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "bspline/knots.hpp"
#include "bspline/span.hpp"
#include "oracles.hpp"

using namespace bspline;

namespace {
// The span by a linear scan of the definition, clamped to the real intervals.
std::size_t linear_span(const std::vector<double>& knots, int n, double t) {
  const std::size_t first = static_cast<std::size_t>(n);
  const std::size_t last = knots.size() - first - 2;
  std::size_t j = first;
  while (j < last && knots[j + 1] <= t) ++j;
  return j;
}
}  // namespace

TEST(Span, SeedExample) {
  const std::vector<double> knots = make_knots(oracle::seed_t, 3, false);
  EXPECT_EQ(find_span(knots, 3, 7.0, 3), 6u);
  EXPECT_EQ(find_span(knots, 3, 6.0, 11), 6u);  // a knot starts its span
  EXPECT_EQ(find_span(knots, 3, 0.0, 8), 3u);
  EXPECT_EQ(find_span(knots, 3, 12.0, 3), 8u);  // t_m: the last real interval, j = m + n - 1
  EXPECT_EQ(find_span(knots, 3, 50.0, 3), 8u);
  EXPECT_EQ(find_span(knots, 3, -50.0, 8), 3u);
}

TEST(Span, AnyHintGivesTheDefinitionsSpan) {
  for (int n : {1, 2, 3, 5, 8}) {
    const std::vector<double> t = oracle::irregular_t(200, 7u + static_cast<unsigned>(n), -3.0);
    const std::vector<double> knots = make_knots(t, n, false);
    std::mt19937_64 random(11);
    std::uniform_real_distribution<double> where(t.front() - 5, t.back() + 5);
    std::uniform_int_distribution<std::size_t> hint(0, knots.size() + 3);
    for (int k = 0; k < 3000; ++k) {
      const double x = k % 10 == 0 ? t[static_cast<std::size_t>(k / 10) % t.size()] : where(random);
      const std::size_t h = hint(random);
      ASSERT_EQ(find_span(knots, n, x, h), linear_span(knots, n, x)) << "n=" << n << " t=" << x << " hint=" << h;
    }
  }
}

TEST(Span, NaNGivesAValidSpan) {
  const std::vector<double> knots = make_knots(oracle::seed_t, 3, false);
  const std::size_t j = find_span(knots, 3, std::numeric_limits<double>::quiet_NaN(), 5);
  EXPECT_GE(j, 3u);
  EXPECT_LE(j, 8u);
}

TEST(Span, TwoPointsHaveOneSpan) {
  const std::vector<double> knots = make_knots(std::vector<double>{0, 1}, 4, false);
  for (double x : {-1.0, 0.0, 0.5, 1.0, 2.0}) EXPECT_EQ(find_span(knots, 4, x, 0), 4u);
}
