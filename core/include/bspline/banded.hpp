// Seed step 4: A c = d with A banded (never stored dense). LU with partial pivoting, factored
// once and solved for every column of d; the periodic (cyclic) variant by a bordered
// elimination. O(size * band^2) time, O(size * band) memory.
#pragma once

#include <cassert>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <vector>

#include "bspline/detail/memory.hpp"

namespace bspline {

// A square matrix whose row i holds entries only in columns i - lower .. i + upper. A cyclic
// band matrix wraps those columns modulo size (periodic systems: corners top-right and
// bottom-left). Each row keeps `lower` spare slots to the right for the fill-in of pivoting.
class BandedMatrix {
 public:
  BandedMatrix(std::size_t size, int lower, int upper, bool cyclic = false);

  std::size_t size() const noexcept { return size_; }
  int lower() const noexcept { return lower_; }
  int upper() const noexcept { return upper_; }
  bool cyclic() const noexcept { return cyclic_; }

  // Entry (row, row + offset), the column taken modulo size() when cyclic.
  // Preconditions (asserted): -lower <= offset <= upper; the column exists when not cyclic.
  double& at(std::size_t row, int offset) {
    assert(row < size_ && offset >= -lower_ && offset <= upper_);
    assert(cyclic_ || (static_cast<std::ptrdiff_t>(row) + offset >= 0 &&
                       static_cast<std::size_t>(static_cast<std::ptrdiff_t>(row) + offset) < size_));
    return data_[row * width_ + static_cast<std::size_t>(offset + lower_)];
  }
  double at(std::size_t row, int offset) const { return const_cast<BandedMatrix*>(this)->at(row, offset); }

  // Entry (row, column) of the full matrix, 0 outside the band; aliased cyclic offsets (tiny
  // sizes) add up. For printing and tests.
  double entry(std::size_t row, std::size_t column) const;
  // The full matrix, row-major (small sizes only: printing, tests).
  std::vector<double> to_dense() const;

 private:
  friend class BandedLU;
  std::size_t size_;
  int lower_, upper_;
  bool cyclic_;
  std::size_t width_;  // stored slots per row: lower + upper + 1 + lower (fill)
  detail::ZeroedArray data_;
};

// LU factors of a (non-cyclic) banded matrix, partial pivoting within the band.
class BandedLU {
 public:
  // Factors in place, taking over the matrix storage. With a right-hand side (size() rows of
  // `columns` values), also solves A x = rhs on the way: its forward substitution rides along
  // the elimination, off the elimination's dependency chain.
  // Throws Error(numerical) when a pivot is zero or negligible against the matrix's scale.
  explicit BandedLU(BandedMatrix&& matrix, std::span<double> rhs = {}, std::size_t columns = 1);

  std::size_t size() const noexcept { return a_.size_; }
  // Overwrites rhs (size() rows of `columns` values, row-major) with the solution.
  void solve(std::span<double> rhs, std::size_t columns) const;

  // For rows [first_row, last_row): a factor s with |b - A x|_i <= s max|x| for every x that
  // solve() computes: Wilkinson's backward error gamma_k |M^-1||U||x| of the elimination,
  // through the growth of U and the rows' equilibration. O(size * lower), no basis
  // evaluation, so a fit can skip computing its residual when s max|x| is tiny.
  double residual_scale(std::size_t first_row, std::size_t last_row) const;

 private:
  template <int FixedLower, int FixedUpper, typename Substitution>
  void factor(const Substitution* substitution);

  BandedMatrix a_;
  // a_ holds L below the diagonal, U above it and 1 / U(k, k) on it.
  detail::Vector<std::uint8_t> pivot_;         // row swapped with row k is k + pivot_[k] (<= lower)
  detail::Vector<std::int16_t> row_exponent_;  // row i of A was multiplied by 2^-row_exponent_[i]
  double growth_ = 0.0;                        // max |U(i, j)| of the equilibrated matrix
  detail::Vector<double> inverse_bound_;       // |M^-1| 1, from the first solve (see residual_scale)
};

// Factors a banded or cyclic matrix once and solves A x = b for any number of right-hand
// sides. Throws Error(numerical) when A is singular to working precision.
class BandedSolver {
 public:
  // Factors; with a right-hand side, also solves A x = rhs (in place) on the way.
  explicit BandedSolver(BandedMatrix&& matrix, std::span<double> rhs = {}, std::size_t columns = 1);
  BandedSolver(BandedSolver&&) noexcept;
  BandedSolver& operator=(BandedSolver&&) noexcept;
  ~BandedSolver();

  std::size_t size() const noexcept { return size_; }
  // Overwrites rhs (size() rows of `columns` values, row-major) with the solution.
  void solve(std::span<double> rhs, std::size_t columns) const;

  // BandedLU::residual_scale for a plain band; nullopt for a cyclic one.
  std::optional<double> residual_scale(std::size_t first_row, std::size_t last_row) const;

 private:
  struct Cyclic;  // the bordered factors of a cyclic matrix
  void factor_cyclic(BandedMatrix&& matrix);
  std::size_t size_;
  std::unique_ptr<BandedLU> band_;  // a plain matrix, or A11 of a cyclic one
  std::unique_ptr<Cyclic> cyclic_;
};

// Factors and solves once: A x = rhs, overwriting rhs.
void solve_banded(BandedMatrix&& matrix, std::span<double> rhs, std::size_t columns);

}  // namespace bspline
