// Seed step 4: A c = d with A banded (never stored dense). LU with partial pivoting, factored
// once and solved for every column of d; the periodic (cyclic) variant by a bordered
// elimination. O(size * band^2) time, O(size * band) memory.
#pragma once

#include <cassert>
#include <concepts>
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
  std::size_t size_;
  int lower_, upper_;
  bool cyclic_;
  std::size_t width_;  // stored slots per row: lower + upper + 1 + lower (fill)
  detail::ZeroedArray data_;
};

// The columns [first, last] of a row that may hold nonzeros.
struct ColumnRange {
  std::size_t first = 0, last = 0;
};

// A square system handed to BandedLU one row at a time, in order, as the elimination reaches
// it (so each row is built while it is in cache, and no full matrix is stored first):
//   size()            the number of rows (= columns);
//   columns(row)      where row's nonzeros may lie: first <= row, first nondecreasing in row;
//   fill(row, entries, rhs)   writes A(row, c) into entries[c - columns(row).first] (the rest
//                     of entries is zero and stays so) and the row's right-hand side into rhs
//                     (`columns` values; empty when there is none).
template <typename Rows>
concept BandedRows = requires(Rows& rows, const Rows& view, std::size_t row, std::span<double> values) {
  { view.size() } -> std::convertible_to<std::size_t>;
  { view.columns(row) } -> std::same_as<ColumnRange>;
  rows.fill(row, values, values);
};

namespace detail {
// What BandedLU keeps of row r besides its slots (one small record: one pass over memory).
// Bit-fields rather than bytes: stores of a character type could alias the matrix's doubles,
// and the elimination would reload them after each.
struct BandedRowInfo {
  std::int16_t exponent = 0;    // row r of A was multiplied by 2^-exponent (equilibration)
  std::uint16_t lead : 8 = 0;   // row r's first stored column is r - lead
  std::uint16_t pivot : 8 = 0;  // step r swapped row r with row r + pivot
};
struct BandedFactors;
}  // namespace detail

// LU factors of a (non-cyclic) banded matrix, partial pivoting within the band. The storage
// follows the rows' own extents rather than one band width for all: row r keeps the columns
// from its first nonzero on, as far as pivoting can carry fill. A collocation matrix whose end
// rows are wider than its interior (natural cubic: 5 columns at the ends, 3 inside) so costs
// what its interior needs.
class BandedLU {
 public:
  // Factors a BandedMatrix (its rows taken as columns row - lower .. row + upper). With a
  // right-hand side (size() rows of `columns` values), then also solves A x = rhs in place.
  // Throws Error(numerical) when a pivot is zero or negligible against the matrix's scale.
  explicit BandedLU(BandedMatrix&& matrix, std::span<double> rhs = {}, std::size_t columns = 1);

  // Rows [first, last).
  struct RowRange {
    std::size_t first = 0, last = 0;
    bool operator==(const RowRange&) const = default;
  };

  // The same for rows produced on demand (see BandedRows), solving for rhs when it is not
  // empty (its forward substitution rides along the elimination, off the elimination's
  // dependency chain); each row's right-hand side is written into rhs by rows.fill(). The solve also
  // computes residual_scale() for `bound_rows` on the way. Defined in
  // bspline/detail/banded_factor.hpp. Precondition (asserted): each row's nonzeros within 255
  // columns left of the diagonal.
  template <BandedRows Rows>
  static BandedLU from_rows(Rows& rows, std::span<double> rhs = {}, std::size_t columns = 1, RowRange bound_rows = {});

  std::size_t size() const noexcept { return size_; }
  // Overwrites rhs (size() rows of `columns` values, row-major) with the solution.
  void solve(std::span<double> rhs, std::size_t columns) const;

  // For rows [first_row, last_row): a factor s with |b - A x|_i <= s max|x| for every x that
  // solve() computes: Wilkinson's backward error gamma_k |M^-1||U||x| of the elimination,
  // through the growth of U and the rows' equilibration. O(size * lower), no basis
  // evaluation, so a fit can skip computing its residual when s max|x| is tiny.
  double residual_scale(std::size_t first_row, std::size_t last_row) const;

 private:
  // max z_r 2^(e_r) over `rows` (see detail::InverseBound), computed along the first solve.
  struct Bound {
    RowRange rows;
    double worst = 0.0;
  };

  BandedLU() = default;
  detail::BandedFactors factors() const;
  // The elimination of from_rows(); FixedWidth > 0 is width_, known at compile time.
  template <std::size_t FixedWidth, typename Rows, typename Substitution>
  void factor(Rows& rows, Substitution* substitution);
  // Steps k, k + 1, ... while they are tridiagonal (see detail::BandedFactors::tridiagonal;
  // step k must be): the natural cubic's interior, where the pivot row's entries are carried
  // from step to step in registers, off memory. The same arithmetic as eliminate(). Builds
  // one row ahead per step; returns the first step not taken.
  template <typename Build, typename Substitution>
  std::size_t eliminate_tridiagonal(std::size_t k, std::size_t& built, Build build, Substitution* substitution,
                                    double negligible, double& growth);
  // Step k of the elimination: pivot, swap, and eliminate column k from the `below` rows under
  // row k, over the `right` columns right of the diagonal (fixed > 0: unrolled). Always inlined
  // into factor(): as a call it made the fit ~5% slower (operands through memory, less overlap).
  template <std::size_t FixedBelow, std::size_t FixedRight>
  [[gnu::always_inline]] inline void eliminate(std::size_t k, std::size_t below, std::size_t right, double negligible,
                                               double& growth);

  std::size_t size_ = 0;
  std::size_t width_ = 0;  // slots per row: row r holds columns r - lead .. r - lead + width_ - 1
  // After factoring: L(r, c) for c < r, U(r, c) for c > r and 1 / U(r, r) in row r's slots.
  detail::ZeroedArray data_;
  detail::Vector<detail::BandedRowInfo> info_;  // per row: its lead, pivot and exponent
  double growth_ = 0.0;                         // max |U(i, j)| of the equilibrated matrix
  std::optional<Bound> bound_;
};

// Factors a banded or cyclic matrix once and solves A x = b for any number of right-hand
// sides. Throws Error(numerical) when A is singular to working precision.
class BandedSolver {
 public:
  // Factors; with a right-hand side, also solves A x = rhs (in place) on the way.
  explicit BandedSolver(BandedMatrix&& matrix, std::span<double> rhs = {}, std::size_t columns = 1);
  // A plain band already factored.
  explicit BandedSolver(BandedLU&& factors);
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

#include "bspline/detail/banded_factor.hpp"  // BandedLU::from_rows
