#include "bspline/banded.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <utility>

#include "bspline/detail/singular.hpp"
#include "bspline/error.hpp"

namespace bspline {

BandedMatrix::BandedMatrix(std::size_t size, int lower, int upper, bool cyclic)
    : size_(size),
      lower_(lower),
      upper_(upper),
      cyclic_(cyclic),
      width_(static_cast<std::size_t>(2 * lower + upper + 1)),
      data_(size * width_) {
  assert(lower >= 0 && upper >= 0 && lower <= 255);
}

double BandedMatrix::entry(std::size_t row, std::size_t column) const {
  assert(row < size_ && column < size_);
  double sum = 0.0;
  const auto n = static_cast<std::ptrdiff_t>(size_);
  for (int offset = -lower_; offset <= upper_; ++offset) {
    std::ptrdiff_t c = static_cast<std::ptrdiff_t>(row) + offset;
    if (cyclic_) {
      c = ((c % n) + n) % n;
    } else if (c < 0 || c >= n) {
      continue;
    }
    if (static_cast<std::size_t>(c) == column) sum += at(row, offset);
  }
  return sum;
}

std::vector<double> BandedMatrix::to_dense() const {
  std::vector<double> dense(size_ * size_, 0.0);
  for (std::size_t i = 0; i < size_; ++i) {
    for (std::size_t j = 0; j < size_; ++j) dense[i * size_ + j] = entry(i, j);
  }
  return dense;
}

namespace {

// A BandedMatrix as BandedRows: row r holds columns r - lower .. r + upper.
struct MatrixRows {
  const BandedMatrix& a;

  std::size_t size() const { return a.size(); }
  ColumnRange columns(std::size_t row) const {
    const auto lower = static_cast<std::size_t>(a.lower());
    return {row > lower ? row - lower : 0, std::min(a.size() - 1, row + static_cast<std::size_t>(a.upper()))};
  }
  // The matrix has no right-hand side: BandedLU's constructor solves for one after factoring.
  void fill(std::size_t row, std::span<double> entries, [[maybe_unused]] std::span<double> rhs) const {
    assert(rhs.empty());
    const ColumnRange range = columns(row);
    for (std::size_t c = range.first; c <= range.last; ++c) {
      entries[c - range.first] =
          a.at(row, static_cast<int>(static_cast<std::ptrdiff_t>(c) - static_cast<std::ptrdiff_t>(row)));
    }
  }
};

}  // namespace

BandedLU::BandedLU(BandedMatrix&& matrix, std::span<double> rhs, std::size_t columns) {
  assert(!matrix.cyclic());
  BandedMatrix a = std::move(matrix);  // taken over: its storage goes when the factors are made
  MatrixRows rows{a};
  // The right-hand side is already in place: solve it after factoring rather than have fill() copy it.
  *this = from_rows(rows);
  if (!rhs.empty()) solve(rhs, columns);
}

void BandedLU::solve(std::span<double> rhs, std::size_t columns) const {
  assert(rhs.size() == size_ * columns);
  const detail::BandedFactors f = factors();
  detail::with_substitution(f, rhs.data(), columns, [&](auto substitution) {
    for (std::size_t k = 0; k < size_; ++k) substitution.forward_step(k);
    substitution.back();
  });
}

double BandedLU::residual_scale(std::size_t first_row, std::size_t last_row) const {
  if (first_row >= last_row) return 0.0;
  double worst = 0.0;
  if (bound_ && bound_->rows == RowRange{first_row, last_row}) {
    worst = bound_->worst;  // computed along the first solve
  } else {
    detail::InverseBound bound(factors(), {first_row, last_row});
    for (std::size_t k = size_; k-- > 0;) bound.step(k);
    worst = bound.worst();
  }
  // gamma_k = k u / (1 - k u), k = 3 x the longest inner product (a row's slots); |U| row
  // sums are at most that many times its largest entry.
  const double u = std::numeric_limits<double>::epsilon() / 2;
  const double terms = 3.0 * static_cast<double>(width_);
  const double gamma = terms * u / (1.0 - terms * u);
  return gamma * static_cast<double>(width_) * growth_ * worst;
}

}  // namespace bspline
