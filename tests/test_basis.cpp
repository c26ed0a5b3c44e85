#include <gtest/gtest.h>

#include <array>
#include <cmath>

#include "bspline/basis.hpp"
#include "bspline/knots.hpp"
#include "bspline/span.hpp"
#include "oracles.hpp"

using namespace bspline;

namespace {
std::vector<double> basis(const std::vector<double>& knots, int n, std::size_t span, double t, int order = 0) {
  std::vector<double> out(static_cast<std::size_t>(n) + 1);
  basis_functions(knots, n, span, t, order, out);
  return out;
}
}  // namespace

TEST(Basis, SeedValuesAtSeven) {
  // The seed's triangle at t = 7 (span j = 6 of the cubic knot vector), degrees 0..3.
  const std::vector<double> knots = make_knots(oracle::seed_t, 3, false);
  EXPECT_EQ(basis(knots, 0, 6, 7.0), (std::vector<double>{1.0}));
  EXPECT_EQ(basis(knots, 1, 6, 7.0), (std::vector<double>{0.5, 0.5}));
  EXPECT_EQ(basis(knots, 2, 6, 7.0), (std::vector<double>{1.0 / 8, 3.0 / 4, 1.0 / 8}));
  const std::vector<double> cubic = basis(knots, 3, 6, 7.0);
  const std::vector<double> expected = {1.0 / 48, 23.0 / 48, 23.0 / 48, 1.0 / 48};
  for (std::size_t r = 0; r < 4; ++r) EXPECT_DOUBLE_EQ(cubic[r], expected[r]) << r;
}

TEST(Basis, SeedSecondDerivativeRows) {
  // Seed step 3: second derivatives of N_0^3..N_3^3 at t_0 = 0 are 0.25, -0.5, 0.25, 0; of
  // N_{m-1}..N_{m+2} at t_m they are 0, 0.25, -0.5, 0.25.
  const std::vector<double> knots = make_knots(oracle::seed_t, 3, false);
  EXPECT_EQ(basis(knots, 3, 3, 0.0, 2), (std::vector<double>{0.25, -0.5, 0.25, 0.0}));
  const std::vector<double> right = basis(knots, 3, 8, 12.0, 2);
  EXPECT_EQ(right[0], 0.0);
  EXPECT_EQ(right[1], 0.25);
  EXPECT_EQ(right[2], -0.5);
  EXPECT_EQ(right[3], 0.25);
}

TEST(Basis, MatchesNaiveRecursionAndSumsToOne) {
  for (int n = 0; n <= max_degree; ++n) {
    const std::vector<double> t = oracle::irregular_t(24, 100u + static_cast<unsigned>(n));
    const std::vector<double> knots = make_knots(t, n, false);
    for (double x = t.front(); x < t.back(); x += 0.173) {
      const std::size_t j = find_span(knots, n, x, 0);
      const std::vector<double> values = basis(knots, n, j, x);
      double sum = 0.0;
      for (int r = 0; r <= n; ++r) {
        const double reference =
            oracle::cox_de_boor(knots, j - static_cast<std::size_t>(n) + static_cast<std::size_t>(r), n, x);
        EXPECT_NEAR(values[static_cast<std::size_t>(r)], reference, 1e-13) << "n=" << n << " t=" << x;
        EXPECT_GE(values[static_cast<std::size_t>(r)], 0.0);
        sum += values[static_cast<std::size_t>(r)];
      }
      EXPECT_NEAR(sum, 1.0, 1e-14) << "n=" << n << " t=" << x;
    }
  }
}

TEST(Basis, DerivativesMatchRecursionAndFiniteDifferences) {
  for (int n = 1; n <= 9; ++n) {
    const std::vector<double> t = oracle::irregular_t(20, 300u + static_cast<unsigned>(n));
    const std::vector<double> knots = make_knots(t, n, false);
    std::vector<double> all((static_cast<std::size_t>(n) + 2) * (static_cast<std::size_t>(n) + 1));
    for (double x = t.front() + 0.05; x < t.back(); x += 0.41) {
      const std::size_t j = find_span(knots, n, x, 0);
      basis_derivatives(knots, n, j, x, n + 1, all);
      const std::size_t w = static_cast<std::size_t>(n) + 1;
      for (int k = 1; k <= n + 1; ++k) {
        for (std::size_t r = 0; r < w; ++r) {
          const double d = all[static_cast<std::size_t>(k) * w + r];
          const double reference = oracle::cox_de_boor_derivative(knots, j - static_cast<std::size_t>(n) + r, n, k, x);
          EXPECT_NEAR(d, reference, 1e-9 * (1 + std::abs(reference))) << "n=" << n << " k=" << k;
          if (k > n) {
            EXPECT_EQ(d, 0.0);
          }
        }
        // Central difference of the order k - 1 within the span (the piece is a polynomial).
        const double h = 1e-5;
        const std::vector<double> up = basis(knots, n, j, x + h, k - 1);
        const std::vector<double> down = basis(knots, n, j, x - h, k - 1);
        for (std::size_t r = 0; r < w; ++r) {
          const double fd = (up[r] - down[r]) / (2 * h);
          EXPECT_NEAR(all[static_cast<std::size_t>(k) * w + r], fd, 1e-5 * (1 + std::abs(fd)))
              << "n=" << n << " k=" << k;
        }
      }
    }
  }
}

TEST(Basis, OutsideTheSpanContinuesThePiece) {
  // Evaluating span j at t beyond it extends the same polynomial: compare with a Taylor step.
  const std::vector<double> knots = make_knots(oracle::seed_t, 3, false);
  std::vector<double> all(16);
  basis_derivatives(knots, 3, 8, 12.0, 3, all);
  const std::vector<double> beyond = basis(knots, 3, 8, 13.0);
  for (std::size_t r = 0; r < 4; ++r) {
    const double taylor = all[r] + all[4 + r] + all[8 + r] / 2 + all[12 + r] / 6;
    EXPECT_NEAR(beyond[r], taylor, 1e-14);
  }
}
