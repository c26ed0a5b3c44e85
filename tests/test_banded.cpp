#include <gtest/gtest.h>

#include <random>

#include "bspline/banded.hpp"
#include "bspline/error.hpp"
#include "oracles.hpp"

using namespace bspline;

namespace {

BandedMatrix random_band(std::size_t n, int lower, int upper, bool cyclic, unsigned seed) {
  std::mt19937_64 random(seed);
  std::uniform_real_distribution<double> value(-1.0, 1.0);
  BandedMatrix a(n, lower, upper, cyclic);
  for (std::size_t i = 0; i < n; ++i) {
    for (int o = -lower; o <= upper; ++o) {
      const auto c = static_cast<std::ptrdiff_t>(i) + o;
      if (!cyclic && (c < 0 || c >= static_cast<std::ptrdiff_t>(n))) continue;
      a.at(i, o) = value(random);
    }
  }
  return a;
}

void expect_solves_like_dense(BandedMatrix a, std::size_t columns, double tolerance) {
  const std::size_t n = a.size();
  const std::vector<double> dense = a.to_dense();
  const std::vector<double> b = oracle::random_values(n * columns, 5);
  const std::vector<double> reference = oracle::dense_solve(dense, b, n, columns);
  std::vector<double> x = b;
  solve_banded(std::move(a), x, columns);
  for (std::size_t i = 0; i < x.size(); ++i)
    EXPECT_NEAR(x[i], reference[i], tolerance * (1 + std::abs(reference[i]))) << i;
}

}  // namespace

TEST(Banded, RandomBandsMatchDenseElimination) {
  for (int lower : {0, 1, 2, 4}) {
    for (int upper : {0, 1, 3}) {
      for (std::size_t n : {1u, 2u, 5u, 40u}) {
        // Random triangular-ish bands are exponentially ill-conditioned; a diagonal weight of 1
        // keeps them well-posed while pivoting still swaps rows.
        BandedMatrix a = random_band(n, lower, upper, false, static_cast<unsigned>(n * 31 + lower * 7 + upper));
        for (std::size_t i = 0; i < n; ++i) a.at(i, 0) += 1.0;
        expect_solves_like_dense(std::move(a), 3, 1e-11);
      }
    }
  }
}

TEST(Banded, PivotsWhereTheDiagonalVanishes) {
  // A zero diagonal needs a row swap: [0 1; 1 1] x = [1; 2] -> x = [1, 1].
  BandedMatrix a(2, 1, 1);
  a.at(0, 0) = 0.0;
  a.at(0, 1) = 1.0;
  a.at(1, -1) = 1.0;
  a.at(1, 0) = 1.0;
  std::vector<double> b = {1.0, 2.0};
  solve_banded(std::move(a), b, 1);
  EXPECT_DOUBLE_EQ(b[0], 1.0);
  EXPECT_DOUBLE_EQ(b[1], 1.0);
}

TEST(Banded, SingularIsAnError) {
  // [1 1 0; 1 1 0; 0 1 1]: rows 0 and 1 are equal.
  BandedMatrix a(3, 1, 1);
  a.at(0, 0) = 1.0;
  a.at(0, 1) = 1.0;
  a.at(1, -1) = 1.0;
  a.at(1, 0) = 1.0;
  a.at(2, -1) = 1.0;
  a.at(2, 0) = 1.0;
  std::vector<double> b(3, 1.0);
  try {
    solve_banded(std::move(a), b, 1);
    FAIL() << "expected a singular error";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::numerical);
    EXPECT_NE(std::string(e.what()).find("singular"), std::string::npos) << e.what();
  }
}

TEST(Banded, RowScaleDoesNotMatter) {
  // Rows of very different magnitude (derivative rows of close knots) solve as well.
  BandedMatrix a(3, 1, 1);
  a.at(0, 0) = 1e20;
  a.at(0, 1) = -2e20;
  a.at(1, -1) = 1e-20;
  a.at(1, 0) = 4e-20;
  a.at(1, 1) = 1e-20;
  a.at(2, -1) = 1.0;
  a.at(2, 0) = 3.0;
  std::vector<double> b = {-1e20, 7e-20, 7.0};  // x = [1, 1, 2]
  solve_banded(std::move(a), b, 1);
  EXPECT_NEAR(b[0], 1.0, 1e-15);
  EXPECT_NEAR(b[1], 1.0, 1e-15);
  EXPECT_NEAR(b[2], 2.0, 1e-15);
}

TEST(Banded, CyclicBandsMatchDenseElimination) {
  for (int lower : {0, 1, 2, 3}) {
    for (int upper : {0, 1, 2, 4}) {
      for (std::size_t n : {1u, 3u, 7u, 20u, 200u}) {
        BandedMatrix a = random_band(n, lower, upper, true, static_cast<unsigned>(n * 13 + lower * 5 + upper));
        // Diagonal weight keeps the random cyclic matrices comfortably nonsingular.
        for (std::size_t i = 0; i < n; ++i) a.at(i, 0) += 4.0;
        expect_solves_like_dense(std::move(a), 2, 1e-10);
      }
    }
  }
}

TEST(Banded, CyclicSingularIsAnError) {
  // The periodic quadratic at uniform knots with an even number of intervals: rows [1/2 1/2].
  BandedMatrix a(8, 0, 1, true);
  for (std::size_t i = 0; i < 8; ++i) {
    a.at(i, 0) = 0.5;
    a.at(i, 1) = 0.5;
  }
  std::vector<double> b(8, 1.0);
  EXPECT_THROW(solve_banded(std::move(a), b, 1), Error);
}

TEST(Banded, DenseViewAddsAliasedCyclicOffsets) {
  BandedMatrix a(2, 1, 1, true);  // offsets -1 and +1 both reach the other column
  a.at(0, -1) = 1.0;
  a.at(0, 0) = 2.0;
  a.at(0, 1) = 3.0;
  EXPECT_EQ(a.entry(0, 0), 2.0);
  EXPECT_EQ(a.entry(0, 1), 4.0);
}

namespace {

// Rows of varying extents, built on demand: the two top rows and the two bottom ones reach
// five columns, the interior three, the way a collocation system's end conditions do.
struct ProfileRows {
  std::size_t n;
  std::vector<double> dense;  // the same matrix, row-major, as the oracle sees it
  std::vector<double> rhs;    // `rhs_columns` values a row
  std::size_t rhs_columns;
  std::size_t ends = 4;  // the first two and last two rows span ends + 1 columns (2: tridiagonal)

  std::size_t size() const { return n; }
  ColumnRange columns_of(std::size_t r) const {
    if (r < 2) return {0, ends};
    if (r + 2 >= n) return {n - 1 - ends, n - 1};
    return {std::min(r - 1, n - 1 - ends), r + 1};  // first columns never decrease
  }
  ColumnRange columns(std::size_t r) const { return columns_of(r); }
  void fill(std::size_t r, std::span<double> entries, std::span<double> b) const {
    const ColumnRange range = columns_of(r);
    for (std::size_t c = range.first; c <= range.last; ++c) entries[c - range.first] = dense[r * n + c];
    std::copy_n(rhs.begin() + static_cast<std::ptrdiff_t>(r * rhs_columns), b.size(), b.begin());
  }
};

ProfileRows profile_rows(std::size_t n, std::size_t columns, unsigned seed, std::size_t ends = 4) {
  ProfileRows rows{n, std::vector<double>(n * n, 0.0), oracle::random_values(n * columns, seed + 1), columns, ends};
  const std::vector<double> values = oracle::random_values(n * n, seed);
  for (std::size_t r = 0; r < n; ++r) {
    const ColumnRange range = rows.columns_of(r);
    for (std::size_t c = range.first; c <= range.last; ++c) rows.dense[r * n + c] = values[r * n + c];
    rows.dense[r * n + r] += 1.0;  // well-posed; pivoting still swaps rows
  }
  return rows;
}

}  // namespace

TEST(Banded, RowsBuiltOnDemandMatchDenseElimination) {
  for (std::size_t n : {6u, 7u, 40u, 300u}) {
    for (std::size_t columns : {1u, 2u}) {
      ProfileRows rows = profile_rows(n, columns, static_cast<unsigned>(n + columns));
      const std::vector<double> reference = oracle::dense_solve(rows.dense, rows.rhs, n, columns);
      std::vector<double> x(n * columns);
      // fill() writes the right-hand side; the bound of rows 1 .. n-2 rides along the solve.
      const BandedLU lu = BandedLU::from_rows(rows, x, columns, {1, n - 1});
      for (std::size_t i = 0; i < x.size(); ++i) EXPECT_NEAR(x[i], reference[i], 1e-12 * (1 + std::abs(reference[i])));
      // solve() again from the factors, and the residual bound holds for what it computes.
      std::vector<double> again = rows.rhs;
      lu.solve(again, columns);
      double largest = 0.0;
      for (double v : again) largest = std::max(largest, std::abs(v));
      const double bound = lu.residual_scale(0, n) * largest;
      // What rode along equals its own pass over the factors.
      ProfileRows copy = rows;
      EXPECT_EQ(lu.residual_scale(1, n - 1), BandedLU::from_rows(copy).residual_scale(1, n - 1));
      for (std::size_t r = 0; r < n; ++r) {
        for (std::size_t j = 0; j < columns; ++j) {
          double miss = rows.rhs[r * columns + j];
          for (std::size_t c = 0; c < n; ++c) miss -= rows.dense[r * n + c] * again[c * columns + j];
          EXPECT_LE(std::abs(miss), bound) << "row " << r;
          EXPECT_EQ(again[r * columns + j], x[r * columns + j]);
        }
      }
    }
  }
}

TEST(Banded, TridiagonalInteriorPivotsAndRefusesDependentRows) {
  // Tridiagonal ends make the profile's interior a run of tridiagonal steps (the natural
  // cubic's shape: one row below, two columns right in four slots a row), taken
  // together: where a zero on the diagonal forces a row swap inside the run, the
  // solution, its bound and a second solve still agree with the dense oracle and the general
  // steps; two dependent rows inside it make it singular.
  const std::size_t n = 60;
  for (std::size_t columns : {1u, 2u}) {
    ProfileRows rows = profile_rows(n, columns, 5u + static_cast<unsigned>(columns), 2);
    for (std::size_t r : {9u, 30u, 41u}) {  // a zero pivot unless step r swaps rows r and r + 1
      rows.dense[r * n + r - 1] = 0.0;
      rows.dense[r * n + r] = 0.0;
    }
    const std::vector<double> reference = oracle::dense_solve(rows.dense, rows.rhs, n, columns);
    std::vector<double> x(n * columns);
    const BandedLU lu = BandedLU::from_rows(rows, x, columns, {1, n - 1});
    for (std::size_t i = 0; i < x.size(); ++i)
      EXPECT_NEAR(x[i], reference[i], 1e-11 * (1 + std::abs(reference[i]))) << i;
    ProfileRows copy = rows;
    EXPECT_EQ(lu.residual_scale(1, n - 1), BandedLU::from_rows(copy).residual_scale(1, n - 1));
    std::vector<double> again = rows.rhs;
    lu.solve(again, columns);
    EXPECT_EQ(again, x);
  }
  // Rows 20 and 21 the same up to a power of two (columns 20 and 21 only): a zero pivot.
  ProfileRows rows = profile_rows(n, 1, 11u, 2);
  rows.dense[20 * n + 19] = 0.0;
  rows.dense[21 * n + 22] = 0.0;
  for (std::size_t c : {20u, 21u}) rows.dense[21 * n + c] = 2.0 * rows.dense[20 * n + c];
  std::vector<double> x(n);
  try {
    BandedLU::from_rows(rows, x, 1, {1, n - 1});
    FAIL() << "expected a singular error";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::numerical);
    EXPECT_NE(std::string(e.what()).find("singular"), std::string::npos) << e.what();
  }
}

namespace {
// Rows with the given column ranges, entries from a dense matrix (the oracle's).
struct ListedRows {
  std::vector<ColumnRange> ranges;
  std::vector<double> dense, rhs;

  std::size_t size() const { return ranges.size(); }
  ColumnRange columns(std::size_t r) const { return ranges[r]; }
  void fill(std::size_t r, std::span<double> entries, std::span<double> b) const {
    for (std::size_t c = ranges[r].first; c <= ranges[r].last; ++c)
      entries[c - ranges[r].first] = dense[r * size() + c];
    if (!b.empty()) b[0] = rhs[r];
  }
};
}  // namespace

TEST(Banded, BoundOfRunsThatReachARowStartingOnItsOwnColumn) {
  // Two 2-row blocks and a last row: columns {0..2, 0..2, 2..4, 2..4, 4}, three slots a row.
  // Steps 0 and 2 are tridiagonal, and rows 0 and 2 (first columns 0 and 2) become final at
  // their own steps, at the ends of the runs; row 0's entries are large, so that its weight
  // 2^e_0 makes it the bound's largest term. The bound that rides along the solve equals the
  // general steps' over the same factors.
  const std::size_t n = 5;
  ListedRows rows{
      {{0, 2}, {0, 2}, {2, 4}, {2, 4}, {4, 4}}, std::vector<double>(n * n, 0.0), oracle::random_values(n, 3)};
  const std::vector<double> values = oracle::random_values(n * n, 4);
  for (std::size_t r = 0; r < n; ++r) {
    for (std::size_t c = rows.ranges[r].first; c <= rows.ranges[r].last; ++c) rows.dense[r * n + c] = values[r * n + c];
    rows.dense[r * n + r] += 1.0;
  }
  for (std::size_t c = 0; c <= 2; ++c) rows.dense[c] *= 1e6;
  rows.rhs[0] *= 1e6;
  const std::vector<double> reference = oracle::dense_solve(rows.dense, rows.rhs, n, 1);
  std::vector<double> x(n);
  const BandedLU lu = BandedLU::from_rows(rows, x, 1, {0, n});
  for (std::size_t i = 0; i < n; ++i) EXPECT_NEAR(x[i], reference[i], 1e-12 * (1 + std::abs(reference[i]))) << i;
  ListedRows copy = rows;
  EXPECT_EQ(lu.residual_scale(0, n), BandedLU::from_rows(copy).residual_scale(0, n));
}
