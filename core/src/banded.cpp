#include "bspline/banded.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <string>
#include <utility>

#include "bspline/error.hpp"
#include "singular.hpp"

namespace bspline {

BandedMatrix::BandedMatrix(std::size_t size, int lower, int upper, bool cyclic)
    : size_(size),
      lower_(lower),
      upper_(upper),
      cyclic_(cyclic),
      width_(static_cast<std::size_t>(2 * lower + upper + 1)),
      data_(size * width_, 0.0) {
  assert(lower >= 0 && upper >= 0 && lower <= 255);
}

double& BandedMatrix::at(std::size_t row, int offset) {
  assert(row < size_ && offset >= -lower_ && offset <= upper_);
  assert(cyclic_ || (static_cast<std::ptrdiff_t>(row) + offset >= 0 &&
                     static_cast<std::size_t>(static_cast<std::ptrdiff_t>(row) + offset) < size_));
  return data_[row * width_ + static_cast<std::size_t>(offset + lower_)];
}

double BandedMatrix::at(std::size_t row, int offset) const {
  return const_cast<BandedMatrix*>(this)->at(row, offset);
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

BandedLU::BandedLU(BandedMatrix&& matrix)
    : a_(std::move(matrix)), pivot_(a_.size_), row_exponent_(a_.size_) {
  assert(!a_.cyclic_);
  const std::size_t n = a_.size_;
  const auto kl = static_cast<std::size_t>(a_.lower_);
  const auto ku = static_cast<std::size_t>(a_.upper_);
  const std::size_t w = a_.width_;
  double* data = a_.data_.data();
  // (row, column) -> storage; valid for row - kl <= column <= row + kl + ku.
  auto ref = [&](std::size_t row, std::size_t column) -> double& {
    return data[row * w + column + kl - row];
  };
  // Row equilibration by powers of two (exact, so it changes no digit of the result, only
  // which rows pivoting prefers and what counts as negligible): each row's largest entry
  // lands in [0.5, 1). Derivative rows of close knots are large without it.
  for (std::size_t i = 0; i < n; ++i) {
    double* row = data + i * w;
    double largest = 0.0;
    for (std::size_t k = 0; k < w; ++k) largest = std::max(largest, std::abs(row[k]));
    int exponent = 0;
    std::frexp(largest, &exponent);
    row_exponent_[i] = static_cast<std::int16_t>(exponent);
    if (exponent == 0) continue;
    const double factor = std::ldexp(1.0, -exponent);
    for (std::size_t k = 0; k < w; ++k) row[k] *= factor;
  }
  const double negligible = singular_threshold(1.0, kl + ku + 1);

  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t last_row = std::min(n - 1, k + kl);
    const std::size_t last_column = std::min(n - 1, k + kl + ku);
    std::size_t p = k;
    double best = std::abs(ref(k, k));
    for (std::size_t r = k + 1; r <= last_row; ++r) {
      if (std::abs(ref(r, k)) > best) {
        best = std::abs(ref(r, k));
        p = r;
      }
    }
    if (!(best > negligible)) throw singular_error(k, n);
    pivot_[k] = static_cast<std::uint8_t>(p - k);
    if (p != k) {
      for (std::size_t c = k; c <= last_column; ++c) std::swap(ref(k, c), ref(p, c));
    }
    const double inverse = 1.0 / ref(k, k);
    for (std::size_t r = k + 1; r <= last_row; ++r) {
      const double l = ref(r, k) * inverse;
      ref(r, k) = l;
      if (l == 0.0) continue;
      for (std::size_t c = k + 1; c <= last_column; ++c) ref(r, c) -= l * ref(k, c);
    }
  }
}

void BandedLU::solve(std::span<double> rhs, std::size_t columns) const {
  const std::size_t n = a_.size_;
  assert(rhs.size() == n * columns);
  const auto kl = static_cast<std::size_t>(a_.lower_);
  const auto ku = static_cast<std::size_t>(a_.upper_);
  const std::size_t w = a_.width_;
  const double* data = a_.data_.data();
  auto entry = [&](std::size_t row, std::size_t column) {
    return data[row * w + column + kl - row];
  };
  double* b = rhs.data();
  for (std::size_t i = 0; i < n; ++i) {
    if (row_exponent_[i] == 0) continue;
    const double factor = std::ldexp(1.0, -row_exponent_[i]);
    for (std::size_t j = 0; j < columns; ++j) b[i * columns + j] *= factor;
  }
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t p = k + pivot_[k];
    if (p != k) std::swap_ranges(b + k * columns, b + (k + 1) * columns, b + p * columns);
    const std::size_t last_row = std::min(n - 1, k + kl);
    for (std::size_t r = k + 1; r <= last_row; ++r) {
      const double l = entry(r, k);
      for (std::size_t j = 0; j < columns; ++j) b[r * columns + j] -= l * b[k * columns + j];
    }
  }
  for (std::size_t k = n; k-- > 0;) {
    const std::size_t last_column = std::min(n - 1, k + kl + ku);
    for (std::size_t c = k + 1; c <= last_column; ++c) {
      const double u = entry(k, c);
      for (std::size_t j = 0; j < columns; ++j) b[k * columns + j] -= u * b[c * columns + j];
    }
    const double inverse = 1.0 / entry(k, k);
    for (std::size_t j = 0; j < columns; ++j) b[k * columns + j] *= inverse;
  }
}

}  // namespace bspline
