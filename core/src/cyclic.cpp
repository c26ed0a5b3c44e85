// solve_banded(): the plain band goes straight to BandedLU; a cyclic band is split as
//   [A11 A12] [x1]   [b1]      A11: the leading (size - w) rows and columns, a plain band,
//   [A21 A22] [x2] = [b2],     w = max(lower, upper) border rows/columns holding the corners,
// and solved through the w x w Schur complement S = A22 - A21 A11^-1 A12: O(size * w * band).
// For periodic interpolation A11 is a collocation matrix of consecutive B-splines at sites
// inside their supports, hence nonsingular (Schoenberg-Whitney); S is singular exactly when A is.
#include <algorithm>
#include <cassert>
#include <cmath>
#include <utility>

#include "bspline/banded.hpp"
#include "singular.hpp"

namespace bspline {
namespace {

// Dense LU with partial pivoting, in place: a is n x n row-major, b is n x columns.
void dense_solve(std::vector<double> a, std::size_t n, double scale, std::span<double> b,
                 std::size_t columns, std::size_t system_size) {
  const double negligible = singular_threshold(scale, n);
  for (std::size_t k = 0; k < n; ++k) {
    std::size_t p = k;
    for (std::size_t r = k + 1; r < n; ++r) {
      if (std::abs(a[r * n + k]) > std::abs(a[p * n + k])) p = r;
    }
    if (!(std::abs(a[p * n + k]) > negligible)) throw singular_error(system_size - n + k, system_size);
    if (p != k) {
      std::swap_ranges(a.begin() + static_cast<std::ptrdiff_t>(k * n),
                       a.begin() + static_cast<std::ptrdiff_t>((k + 1) * n),
                       a.begin() + static_cast<std::ptrdiff_t>(p * n));
      std::swap_ranges(b.begin() + static_cast<std::ptrdiff_t>(k * columns),
                       b.begin() + static_cast<std::ptrdiff_t>((k + 1) * columns),
                       b.begin() + static_cast<std::ptrdiff_t>(p * columns));
    }
    for (std::size_t r = k + 1; r < n; ++r) {
      const double l = a[r * n + k] / a[k * n + k];
      if (l == 0.0) continue;
      for (std::size_t c = k + 1; c < n; ++c) a[r * n + c] -= l * a[k * n + c];
      for (std::size_t j = 0; j < columns; ++j) b[r * columns + j] -= l * b[k * columns + j];
    }
  }
  for (std::size_t k = n; k-- > 0;) {
    for (std::size_t c = k + 1; c < n; ++c) {
      for (std::size_t j = 0; j < columns; ++j) b[k * columns + j] -= a[k * n + c] * b[c * columns + j];
    }
    for (std::size_t j = 0; j < columns; ++j) b[k * columns + j] /= a[k * n + k];
  }
}

double max_abs_entry(const BandedMatrix& a) {
  double scale = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    for (int o = -a.lower(); o <= a.upper(); ++o) scale = std::max(scale, std::abs(a.at(i, o)));
  }
  return scale;
}

void solve_cyclic(const BandedMatrix& a, std::span<double> rhs, std::size_t columns) {
  const std::size_t n = a.size();
  const int kl = a.lower();
  const int ku = a.upper();
  const auto w = static_cast<std::size_t>(std::max(kl, ku));
  const double scale = max_abs_entry(a);
  // Small systems (where the corners would overlap the band) are solved dense.
  if (n <= 2 * static_cast<std::size_t>(kl + ku + 1) + w) {
    dense_solve(a.to_dense(), n, scale, rhs, columns, n);
    return;
  }
  const std::size_t n1 = n - w;
  // Visits every stored entry of rows [row_begin, row_end) as (row, column, value).
  auto for_each_entry = [&](std::size_t row_begin, std::size_t row_end, auto&& visit) {
    for (std::size_t i = row_begin; i < row_end; ++i) {
      for (int o = -kl; o <= ku; ++o) {
        const double v = a.at(i, o);
        if (v == 0.0) continue;
        const auto c = static_cast<std::size_t>(
            (static_cast<std::ptrdiff_t>(i + n) + o) % static_cast<std::ptrdiff_t>(n));
        visit(i, c, v);
      }
    }
  };

  BandedMatrix a11(n1, kl, ku);
  std::vector<double> x12(n1 * w, 0.0);  // A12, then A11^-1 A12
  for_each_entry(0, n1, [&](std::size_t i, std::size_t c, double v) {
    if (c < n1) {
      a11.at(i, static_cast<int>(static_cast<std::ptrdiff_t>(c) - static_cast<std::ptrdiff_t>(i))) = v;
    } else {
      x12[i * w + (c - n1)] += v;
    }
  });
  const BandedLU lu11(std::move(a11));
  lu11.solve(x12, w);

  // S = A22 - A21 X12 and z = b2 - A21 y1, from the sparse border rows.
  std::span<double> y1 = rhs.first(n1 * columns);
  std::span<double> b2 = rhs.subspan(n1 * columns);
  lu11.solve(y1, columns);
  std::vector<double> s(w * w, 0.0);
  for_each_entry(n1, n, [&](std::size_t i, std::size_t c, double v) {
    const std::size_t r = i - n1;
    if (c >= n1) {
      s[r * w + (c - n1)] += v;
    } else {
      for (std::size_t k = 0; k < w; ++k) s[r * w + k] -= v * x12[c * w + k];
      for (std::size_t j = 0; j < columns; ++j) b2[r * columns + j] -= v * y1[c * columns + j];
    }
  });
  dense_solve(std::move(s), w, scale, b2, columns, n);  // b2 now holds x2
  for (std::size_t i = 0; i < n1; ++i) {
    for (std::size_t k = 0; k < w; ++k) {
      const double x = x12[i * w + k];
      for (std::size_t j = 0; j < columns; ++j) y1[i * columns + j] -= x * b2[k * columns + j];
    }
  }
}

}  // namespace

void solve_banded(BandedMatrix&& matrix, std::span<double> rhs, std::size_t columns) {
  assert(rhs.size() == matrix.size() * columns);
  if (matrix.cyclic()) {
    solve_cyclic(matrix, rhs, columns);
  } else {
    BandedLU(std::move(matrix)).solve(rhs, columns);
  }
}

}  // namespace bspline
