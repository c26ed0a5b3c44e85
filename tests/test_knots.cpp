#include <gtest/gtest.h>

#include "bspline/knots.hpp"
#include "oracles.hpp"

using namespace bspline;

TEST(Knots, SeedCubic) {
  const std::vector<double> expected = {-6, -4, -2, 0, 2, 4, 6, 8, 10, 12, 14, 16, 18};
  EXPECT_EQ(make_knots(oracle::seed_t, 3, false), expected);
}

TEST(Knots, SeedLinear) {
  const std::vector<double> expected = {-2, 0, 2, 4, 6, 8, 10, 12, 14};
  EXPECT_EQ(make_knots(oracle::seed_t, 1, false), expected);
}

TEST(Knots, OpenEndsFollowTheEndIntervals) {
  const std::vector<double> t = {1, 1.5, 4, 10};
  const std::vector<double> knots = make_knots(t, 2, false);
  ASSERT_EQ(knots.size(), knot_count(3, 2));
  EXPECT_EQ(knots, (std::vector<double>{0, 0.5, 1, 1.5, 4, 10, 16, 22}));
}

TEST(Knots, PeriodicExtendsByThePeriod) {
  const std::vector<double> t = {0, 1, 3, 6};  // period 6
  const std::vector<double> knots = make_knots(t, 2, true);
  // t_{-2} = t_1 - 6, t_{-1} = t_2 - 6, then t, then t_4 = t_1 + 6, t_5 = t_2 + 6.
  EXPECT_EQ(knots, (std::vector<double>{-5, -3, 0, 1, 3, 6, 7, 9}));
}

TEST(Knots, PeriodicWrapsSeveralTimesWhenDegreeExceedsIntervals) {
  const std::vector<double> t = {0, 1, 3};  // m = 2, period 3
  const std::vector<double> knots = make_knots(t, 5, true);
  // lambda_{k} = t_{k mod 2} + floor(k / 2) * 3 for k = -5..7.
  std::vector<double> expected;
  for (int k = -5; k <= 7; ++k) {
    const int wraps = k >= 0 ? k / 2 : -((-k + 1) / 2);
    expected.push_back(t[static_cast<std::size_t>(k - 2 * wraps)] + 3.0 * wraps);
  }
  EXPECT_EQ(knots, expected);
  for (std::size_t i = 1; i < knots.size(); ++i) EXPECT_LT(knots[i - 1], knots[i]);
}
