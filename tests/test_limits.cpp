// Numerical limits: clustered parameters, huge and tiny magnitudes, subnormal spacing, ten
// million points, degree 15. Each gives an exact-enough spline (every point met to 1e-10 of
// max |p|, nothing non-finite) or an Error that names the cause; never NaN or garbage.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "bspline/error.hpp"
#include "bspline/interpolate.hpp"
#include "helpers.hpp"
#include "oracles.hpp"

using namespace bspline;

namespace {

// Either the spline meets every point to `tolerance` of max |p| with finite coefficients, or
// the fit threw an Error whose message contains `cause`. Returns true if it fitted.
bool exact_enough_or_named(const std::vector<double>& t, const std::vector<double>& p, std::size_t d, int degree,
                           const Boundary& boundary, const std::string& cause, double tolerance = 1e-10) {
  try {
    const Spline spline = interpolate({t, p, d}, degree, boundary);
    for (double c : spline.coefficients()) EXPECT_TRUE(std::isfinite(c));
    std::vector<double> at(p.size());
    spline.evaluate(t, at);
    double scale = std::numeric_limits<double>::min();
    for (double v : p) scale = std::max(scale, std::abs(v));
    double worst = 0;
    for (std::size_t i = 0; i < p.size(); ++i) worst = std::max(worst, std::abs(at[i] - p[i]) / scale);
    EXPECT_LE(worst, tolerance);
    return true;
  } catch (const Error& error) {
    const std::string what = error.what();
    // An ill-conditioned system is named either way: singular at a pivot, or missing by a
    // relative amount even after refinement.
    const bool named = what.find(cause) != std::string::npos ||
                       (cause == "ill-conditioned" && what.find("singular to working precision") != std::string::npos);
    EXPECT_TRUE(named) << what;
    return false;
  }
}

}  // namespace

TEST(Limits, ClusteredParametersFitOrSayTheSystemIsIllConditioned) {
  // Gaps alternating 1 and 1e-12: spacing ratios of 1e12. (SciPy 1.10's make_interp_spline
  // returns a spline that misses these points by 8e-5 without a word; here: refused, named.)
  std::vector<double> t = {0};
  for (int i = 1; i < 60; ++i) t.push_back(t.back() + (i % 2 == 0 ? 1.0 : 1e-12));
  const std::vector<double> p = oracle::random_values(t.size(), 3);
  std::vector<double> even(t.size());
  for (std::size_t i = 0; i < even.size(); ++i) even[i] = static_cast<double>(i);
  for (int degree : {1, 3, 5}) {
    exact_enough_or_named(t, p, 1, degree, Boundary::natural(), "ill-conditioned");
    // The same points evenly spaced are well conditioned: solved, to 1e-10.
    EXPECT_TRUE(exact_enough_or_named(even, p, 1, degree, Boundary::natural(), "none expected")) << degree;
  }
  // One tight cluster in an otherwise even spacing.
  std::vector<double> cluster = oracle::irregular_t(40, 4);
  for (std::size_t i = 20; i < 25; ++i) cluster[i] = cluster[19] + 1e-12 * static_cast<double>(i - 19);
  exact_enough_or_named(cluster, oracle::random_values(40, 5), 1, 3, Boundary::natural(), "ill-conditioned");
}

TEST(Limits, HugeAndTinyMagnitudesAreExactEnough) {
  const std::vector<double> t = oracle::irregular_t(50, 6);
  for (double scale : {1e300, 1e-300, 1e150, 1e-150}) {
    const std::vector<double> p = oracle::random_values(50 * 2, 7, scale);
    EXPECT_TRUE(exact_enough_or_named(t, p, 2, 3, Boundary::natural(), "none expected")) << scale;
    Boundary clamped = helpers::clamped_for(5, 2);  // derivative values on the points' scale
    for (EndCondition& condition : clamped.conditions) {
      for (double& v : condition.value) v *= scale;
    }
    EXPECT_TRUE(exact_enough_or_named(t, p, 2, 5, clamped, "none expected")) << scale;
  }
  // t itself at 1e-300 and at 1e290 in magnitude (its derivative rows would overflow or
  // underflow: solved over the normalized parameter), with natural and clamped ends.
  for (double scale : {1e-300, 1e290}) {
    std::vector<double> scaled_t = t;
    for (double& v : scaled_t) v *= scale;
    const std::vector<double> p = oracle::random_values(50, 8);
    EXPECT_TRUE(exact_enough_or_named(scaled_t, p, 1, 3, Boundary::natural(), "none expected")) << scale;
    Boundary clamped = helpers::clamped_for(3, 1);  // slopes on the scale of 1 / t
    for (EndCondition& condition : clamped.conditions) condition.value[0] /= scale;
    EXPECT_TRUE(exact_enough_or_named(scaled_t, p, 1, 3, clamped, "none expected")) << scale;
  }
}

TEST(Limits, ValuesNearTheTopOfTheRangeFitOrSayTheyOverflow) {
  const std::vector<double> t = oracle::irregular_t(30, 9);
  std::vector<double> p = oracle::random_values(30, 10);
  std::vector<double> large = p;
  for (double& v : large) v *= 1e307;  // room to overshoot: solved, to 1e-10
  EXPECT_TRUE(exact_enough_or_named(t, large, 1, 3, Boundary::natural(), "none expected"));
  for (double& v : p) v *= 1.7e308;  // the spline overshoots them between the points
  exact_enough_or_named(t, p, 1, 3, Boundary::natural(), "overflow");
}

TEST(Limits, SubnormalSpacingIsADataErrorNamingTheRow) {
  const double tiny = std::numeric_limits<double>::denorm_min() * 16;
  const std::vector<double> bad = {0, 1, 1 + tiny * 0 + 1e-15, 2, 3, 4};
  const std::vector<double> subnormal = {-1, -0.5, 0, tiny, 1, 2};
  try {
    interpolate({subnormal, oracle::random_values(6, 11), 1}, 3, Boundary::natural());
    FAIL() << "expected an error";
  } catch (const Error& error) {
    EXPECT_EQ(error.kind(), ErrorKind::data);
    EXPECT_EQ(error.index(), std::optional<std::size_t>(3));
    EXPECT_NE(std::string(error.what()).find("t[3] - t[2] = "), std::string::npos) << error.what();
    EXPECT_NE(std::string(error.what()).find("smallest normal double"), std::string::npos) << error.what();
  }
  // A gap of 1e-15 at magnitude 1 is resolvable: it fits (or is named ill-conditioned).
  exact_enough_or_named(bad, oracle::random_values(6, 12), 1, 3, Boundary::natural(), "ill-conditioned");
}

TEST(Limits, PeriodicExtensionThatMergesKnotsIsNamed) {
  // The period (1e20) swallows the first gap (1): t_1 + period rounds onto t_m + ... .
  const std::vector<double> t = {0, 1, 2, 1e20};
  const std::vector<double> p = {0, 1, 0.5, 0};
  try {
    interpolate({t, p, 1}, 3, Boundary::periodic());
    FAIL() << "expected an error";
  } catch (const Error& error) {
    EXPECT_EQ(error.kind(), ErrorKind::data);
    EXPECT_NE(std::string(error.what()).find("periodic extension"), std::string::npos) << error.what();
  }
}

TEST(Limits, DegreeFifteenIsExactEnoughOrIllConditioned) {
  const std::vector<double> t = oracle::irregular_t(200, 12);
  const std::vector<double> p = oracle::random_values(200, 13);
  EXPECT_TRUE(exact_enough_or_named(t, p, 1, 15, Boundary::natural(), "ill-conditioned"));
  exact_enough_or_named(t, p, 1, 15, helpers::clamped_for(15, 1), "ill-conditioned");
  const std::vector<double> closed = helpers::closed(p, 1);
  exact_enough_or_named(t, closed, 1, 15, Boundary::periodic(), "ill-conditioned");
  // Evenly spaced, every end condition of degree 15 is well conditioned: solved, to 1e-10.
  std::vector<double> even(t.size());
  for (std::size_t i = 0; i < even.size(); ++i) even[i] = static_cast<double>(i);
  EXPECT_TRUE(exact_enough_or_named(even, p, 1, 15, helpers::clamped_for(15, 1), "none expected"));
  EXPECT_TRUE(exact_enough_or_named(even, closed, 1, 15, Boundary::periodic(), "none expected"));
}

TEST(Limits, TenMillionPoints) {
#if defined(__SANITIZE_ADDRESS__)
  const std::size_t m = 1'000'000;  // the sanitizer build is ~3x slower and bigger
#else
  const std::size_t m = 10'000'000;
#endif
  std::vector<double> t(m + 1), p(m + 1);
  std::mt19937_64 random(14);
  std::uniform_real_distribution<double> gap(0.5, 1.5), value(-1, 1);
  double position = 0;
  for (std::size_t i = 0; i <= m; ++i) {
    t[i] = position += gap(random);
    p[i] = value(random);
  }
  const Spline spline = interpolate({t, p, 1}, 3, Boundary::natural());
  std::uniform_int_distribution<std::size_t> row(0, m);
  double worst = 0;
  for (int k = 0; k < 2000; ++k) {
    const std::size_t i = row(random);
    worst = std::max(worst, std::abs(spline.evaluate(t[i])[0] - p[i]));
  }
  EXPECT_LE(worst, 1e-12);
}
