// Internal: the banded LU itself (BandedLU::from_rows) and the substitution steps that
// solve() shares with it. A template so that the rows of a fit are built inside the
// elimination loop (see BandedRows in bspline/banded.hpp).
//
// Storage: row r's slot s holds column r - lead(r) + s, s < width. Partial pivoting at step k
// picks among the active rows k .. K(k) (those whose first column is <= k; a contiguous range
// since first columns do not decrease), and the pivot row's fill reaches at most the last
// column of any active row, so width = max over k of (that envelope - first(k) + 1) holds
// every entry the elimination produces, and a row swap never leaves either row's slots.
//
// A run of tridiagonal steps (BandedFactors::tridiagonal: the natural cubic's interior) has
// loops of its own, eliminate_tridiagonal and back_tridiagonal, which keep the values that pass
// from step to step in registers; the arithmetic, and so every bit, is the general steps'.
#pragma once

#include <algorithm>
#include <array>
#include <bit>
#include <cassert>
#include <cmath>
#include <cstdint>
#include <limits>
#include <span>

#include "bspline/banded.hpp"
#include "bspline/detail/singular.hpp"

namespace bspline::detail {

// 2^e, exactly, for the exponents of row equilibration.
inline double power_of_two(int e) {
  if (e > -1022 && e < 1023) return std::bit_cast<double>(static_cast<std::uint64_t>(e + 1023) << 52);
  return std::ldexp(1.0, e);
}

// e with x = f 2^e, f in [0.5, 1) (std::frexp's exponent); 0 for 0.
inline int binary_exponent(double x) {
  const auto bits = std::bit_cast<std::uint64_t>(x);
  const int biased = static_cast<int>((bits >> 52) & 0x7ff);
  if (biased != 0 && biased != 0x7ff) return biased - 1022;
  int e = 0;
  std::frexp(x, &e);
  return e;
}

// The factors' layout, as the substitution steps read it.
struct BandedFactors {
  const double* data;
  std::size_t n, w;
  const BandedRowInfo* info;

  // L(k + i, k), i >= 1, as stored in row k + i.
  double lower(std::size_t k, std::size_t i) const { return data[(k + i) * w + info[k + i].lead - i]; }
  // u[o] = U(k, k + o) for o = 1 .. right(k); u[0] = 1 / U(k, k).
  const double* upper(std::size_t k) const { return data + k * w + info[k].lead; }
  std::size_t right(std::size_t k) const { return std::min(n - 1 - k, w - 1 - info[k].lead); }
  // Whether row r takes part in step k (its first column is at most k).
  bool active(std::size_t r, std::size_t k) const { return r - info[r].lead <= k; }
  // Whether step k is tridiagonal: row k + 1, whose first column is k, is the one row under
  // row k that the step touches (so it is final after it), and row k of U reaches two columns
  // right of the diagonal. The natural cubic's interior is a run of such steps.
  bool tridiagonal(std::size_t k) const {
    return k + 2 < n && info[k + 1].lead == 1 && info[k + 2].lead <= 1 && right(k) == 2;
  }
};

// max over rows [first, last) of z_r 2^(e_r), z = |M^-1| 1 (A = M^-1 U, M = L_{n-1} P_{n-1}
// ... L_0 P_0, e_r row r's equilibration exponent), from the steps taken from the last to the
// first: |L_k^-1| then P_k. z is held only for the rows the steps still touch: row r enters
// at step r (z_r = 1: later steps touch rows > k) and is final once step f(r), its first
// column, is done; those rows span less than a row's slots, a small ring.
class InverseBound {
 public:
  InverseBound(const BandedFactors& f, BandedLU::RowRange rows)
      : f_(f), rows_(rows), ring_(std::bit_ceil(f.w + 1)), last_(f.n - 1), pending_(f.n) {}

  // Step k, for k = n - 1 down to 0.
  void step(std::size_t k) {
    z(k) = 1.0;
    while (last_ > k && !f_.active(last_, k)) --last_;
    for (std::size_t i = 1; k + i <= last_; ++i) z(k + i) += std::abs(f_.lower(k, i));
    const std::size_t p = k + f_.info[k].pivot;
    if (p != k) std::swap(z(k), z(p));
    finalize(k);
  }
  // Steps k = high down to low, each tridiagonal (see BandedFactors) and each followed by
  // also(k): what step() does there, z_{k+1} carried in a register rather than the ring.
  template <typename Also>
  [[gnu::always_inline]] void tridiagonal_steps(std::size_t high, std::size_t low, Also&& also) {
    double next = z(high + 1);
    for (std::size_t k = high + 1; k-- > low;) {
      double here = 1.0;
      next += std::abs(f_.lower(k, 1));
      if (f_.info[k].pivot != 0) std::swap(here, next);
      if (k + 1 >= rows_.first && k + 1 < rows_.last) {  // row k + 1 is final
        worst_ = std::max(worst_, next * power_of_two(f_.info[k + 1].exponent));
      }
      next = here;
      also(k);
    }
    z(low) = next;
    last_ = low + 1;
    pending_ = low + 1;
    finalize(low);  // row `low` itself, where its first column is low (inside the run none is)
  }
  // After step 0.
  double worst() const { return worst_; }

 private:
  double& z(std::size_t r) { return ring_[r & (ring_.size() - 1)]; }
  // The rows that step k makes final (those whose first column is k or more), into worst_.
  void finalize(std::size_t k) {
    for (; pending_ > k && pending_ - 1 - f_.info[pending_ - 1].lead >= k; --pending_) {
      const std::size_t r = pending_ - 1;
      if (r >= rows_.first && r < rows_.last) worst_ = std::max(worst_, z(r) * power_of_two(f_.info[r].exponent));
    }
  }

  BandedFactors f_;
  BandedLU::RowRange rows_;
  std::vector<double> ring_;
  std::size_t last_;     // the last row active at the current step
  std::size_t pending_;  // rows [0, pending_) are not final yet
  double worst_ = 0.0;
};

// Forward and back substitution with the factors, shared by solve() and by the
// factorization, which eliminates its first right-hand side as it goes. FixedColumns > 0 (the
// common 1, 2 and 3) lets the compiler unroll the loops over columns and carry the tridiagonal
// back substitution's values in registers. Forward steps are taken in order 0, 1, ...
template <std::size_t FixedColumns>
struct Substitution {
  BandedFactors f;
  double* b;
  std::size_t runtime_columns;
  InverseBound* bound = nullptr;  // when set, back() also takes its steps (see residual_scale)
  std::size_t active_end = 0;     // rows below it have had their right-hand side equilibrated

  std::size_t columns() const { return FixedColumns > 0 ? FixedColumns : runtime_columns; }

  // Row r's right-hand side is equilibrated like row r of A, before the first step using it.
  void equilibrate(std::size_t r) const {
    if (f.info[r].exponent == 0) return;
    const double factor = power_of_two(-f.info[r].exponent);
    for (std::size_t j = 0; j < columns(); ++j) b[r * columns() + j] *= factor;
  }

  // Step k of forward substitution: needs pivot[k] and the multipliers of column k. Inlined
  // like BandedLU::eliminate, whose steps it follows.
  [[gnu::always_inline]] void forward_step(std::size_t k) {
    while (active_end < f.n && f.active(active_end, k)) equilibrate(active_end++);
    forward_step(k, active_end);
  }
  // The same where rows [k, end) are the ones active at step k, their right-hand sides
  // equilibrated already (the factorization does that as it builds each row).
  [[gnu::always_inline]] void forward_step(std::size_t k, std::size_t end) const {
    const std::size_t c = columns();
    const std::size_t p = k + f.info[k].pivot;
    if (p != k) std::swap_ranges(b + k * c, b + (k + 1) * c, b + p * c);
    const double* bk = b + k * c;
    for (std::size_t i = 1; k + i < end; ++i) {
      const double l = f.lower(k, i);
      double* br = b + (k + i) * c;
      for (std::size_t j = 0; j < c; ++j) br[j] -= l * bk[j];
    }
  }

  // Back substitution sums the far terms first and x_{k+1} last: only that last step lies on
  // the row-to-row dependency chain, which is what bounds the speed here.
  void back() const {
    const std::size_t c = columns();
    for (std::size_t k = f.n; k-- > 0;) {
      if (FixedColumns > 0 && f.tridiagonal(k)) {
        k = back_tridiagonal(k);
        continue;
      }
      const double* u = f.upper(k);
      const std::size_t right = f.right(k);
      if (bound != nullptr) bound->step(k);
      double* bk = b + k * c;
      for (std::size_t j = 0; j < c; ++j) {
        double sum = bk[j];
        for (std::size_t o = right; o >= 2; --o) sum -= u[o] * b[(k + o) * c + j];
        if (right >= 1) sum -= u[1] * b[(k + 1) * c + j];
        bk[j] = sum * u[0];
      }
    }
  }

  // Back substitution's steps k, k - 1, ... while they are tridiagonal, for FixedColumns (> 0)
  // columns: x_{k+1} and x_{k+2} carried in registers. Returns the last step taken.
  std::size_t back_tridiagonal(std::size_t k) const {
    constexpr std::size_t c = FixedColumns;
    std::size_t low = k;
    while (low > 0 && f.tridiagonal(low - 1)) --low;
    std::array<double, c> x1, x2;
    for (std::size_t i = 0; i < c; ++i) {
      x1[i] = b[(k + 1) * c + i];
      x2[i] = b[(k + 2) * c + i];
    }
    auto step = [&](std::size_t j) __attribute__((always_inline)) {
      const double* u = f.upper(j);
      // Memory read backwards, asked for some steps ahead (within the arrays).
      __builtin_prefetch(f.upper(j > 32 ? j - 32 : 0));
      __builtin_prefetch(b + (j > 64 ? j - 64 : 0) * c);
      for (std::size_t i = 0; i < c; ++i) {
        const double x = (b[j * c + i] - u[2] * x2[i] - u[1] * x1[i]) * u[0];
        b[j * c + i] = x;
        x2[i] = x1[i];
        x1[i] = x;
      }
    };
    if (bound != nullptr) {
      bound->tridiagonal_steps(k, low, step);  // one pass over the factors for both
    } else {
      for (std::size_t j = k + 1; j-- > low;) step(j);
    }
    return low;
  }
};

// Runs f with the Substitution for these columns (unrolled for one, two and three: values,
// curves in the plane and in space).
template <typename F>
void with_substitution(const BandedFactors& factors, double* b, std::size_t columns, F&& f) {
  if (columns == 1) {
    f(Substitution<1>{factors, b, 1});
  } else if (columns == 2) {
    f(Substitution<2>{factors, b, 2});
  } else if (columns == 3) {
    f(Substitution<3>{factors, b, 3});
  } else {
    f(Substitution<0>{factors, b, columns});
  }
}

}  // namespace bspline::detail

namespace bspline {

inline detail::BandedFactors BandedLU::factors() const { return {data_.data(), size_, width_, info_.data()}; }

template <BandedRows Rows>
BandedLU BandedLU::from_rows(Rows& rows, std::span<double> rhs, std::size_t columns, RowRange bound_rows) {
  BandedLU lu;
  const std::size_t n = rows.size();
  assert(rhs.empty() || rhs.size() == n * columns);
  lu.size_ = n;
  lu.info_.resize(n);
  // The layout from the rows' extents alone (see the top of this file), in one pass: row r's
  // last column counts for every step from its first column f(r) on, and weighs most at step
  // f(r), whose own first column f(f(r)) is the smallest of those steps'.
  std::size_t width = 1;
  std::size_t previous_first = 0;
  for (std::size_t r = 0; r < n; ++r) {
    const ColumnRange range = rows.columns(r);
    if (range.first > r) throw singular_error(r, n);  // no row left to pivot on column r
    assert(range.first >= previous_first && range.last < n && r - range.first <= 255);
    previous_first = range.first;
    lu.info_[r].lead = static_cast<std::uint8_t>(r - range.first);
    const std::size_t first_of_first = range.first - lu.info_[range.first].lead;
    width = std::max({width, r - range.first + 1, range.last - first_of_first + 1});
  }
  (void)previous_first;  // read by the assertion only
  lu.width_ = width;
  lu.data_ = detail::ZeroedArray(n * width);
  detail::with_substitution(lu.factors(), rhs.data(), columns, [&](auto substitution) {
    detail::InverseBound bound(lu.factors(), bound_rows);
    if (!rhs.empty() && bound_rows.first < bound_rows.last) substitution.bound = &bound;  // rides along
    // The natural cubic's width, compiled apart: its row loops unroll.
    if (lu.width_ == 4) {
      lu.factor<4>(rows, rhs.empty() ? nullptr : &substitution);
    } else {
      lu.factor<0>(rows, rhs.empty() ? nullptr : &substitution);
    }
    if (substitution.bound != nullptr) lu.bound_ = Bound{bound_rows, bound.worst()};
  });
  return lu;
}

template <std::size_t FixedWidth, typename Rows, typename Substitution>
void BandedLU::factor(Rows& rows, Substitution* substitution) {
  const std::size_t n = size_;
  assert(FixedWidth == 0 || FixedWidth == width_);
  const std::size_t w = FixedWidth > 0 ? FixedWidth : width_;
  double* data = data_.data();
  detail::BandedRowInfo* info = info_.data();
  const detail::BandedFactors f = factors();
  double growth = 0.0;  // a local: the stores into data could otherwise alias a member
  // Row r is built, then equilibrated by a power of two (exact, so it changes no digit of the
  // result, only which rows pivoting prefers and what counts as negligible: each row's largest
  // entry lands in [0.5, 1); derivative rows of close knots are large without it), just
  // before the first step that uses it, while it is in cache.
  const std::size_t columns = substitution != nullptr ? substitution->columns() : 0;
  // By value, and handed on by value: its captures then stay in registers in the loops.
  auto build = [ data, w, n, info, columns, substitution, &rows ](std::size_t r) __attribute__((always_inline)) {
    double* row = data + r * w;
    double* rhs = substitution != nullptr ? substitution->b + r * columns : nullptr;
    // The slots a fill leaves zero are read by the scan below: ask for the band's memory (fresh,
    // so not cached) a few rows ahead rather than wait for it there.
    __builtin_prefetch(data + std::min(r + 32, n - 1) * w, 1);
    rows.fill(r, std::span<double>(row, w), std::span<double>(rhs, columns));
    double largest = 0.0;
    for (std::size_t s = 0; s < w; ++s) largest = std::max(largest, std::abs(row[s]));
    const int exponent = detail::binary_exponent(largest);
    info[r].exponent = static_cast<std::int16_t>(exponent);
    if (exponent == 0) return;
    const double factor = detail::power_of_two(-exponent);
    for (std::size_t s = 0; s < w; ++s) row[s] *= factor;
    if (substitution != nullptr) substitution->equilibrate(r);
  };
  const double negligible = singular_threshold(1.0, w);
  // Rows are built a few steps ahead of the elimination, after each step in program order:
  // building is independent work that the processor overlaps with the elimination's
  // dependency chain (a division per step), and placed after the step it does not delay the
  // chain's division behind its own (the divider is shared). A row is still in cache when
  // the elimination reaches it.
  constexpr std::size_t lookahead = 8;
  std::size_t built = 0;
  std::size_t active_end = 0;
  for (std::size_t k = 0; k < n; ++k) {
    while (active_end < n && f.active(active_end, k)) ++active_end;
    while (built < active_end) build(built++);
    const std::size_t below = active_end - 1 - k;
    const std::size_t right = f.right(k);
    // The interior of interpolation systems repeats one shape: the natural cubic's is a run of
    // tridiagonal steps, taken together; others (one row below and two columns right elsewhere;
    // the quintic's two and four) are unrolled.
    if (f.tridiagonal(k)) {
      k = eliminate_tridiagonal(k, built, build, substitution, negligible, growth) - 1;
      continue;
    }
    if (below == 1 && right == 2) {
      eliminate<1, 2>(k, 1, 2, negligible, growth);
    } else if (below == 2 && right == 4) {
      eliminate<2, 4>(k, 2, 4, negligible, growth);
    } else {
      eliminate<0, 0>(k, below, right, negligible, growth);
    }
    if (substitution != nullptr) substitution->forward_step(k, active_end);
    for (const std::size_t end = std::min(n, active_end + lookahead); built < end;) build(built++);
  }
  growth_ = growth;
  if (substitution != nullptr) substitution->back();
}

template <typename Build, typename Substitution>
std::size_t BandedLU::eliminate_tridiagonal(std::size_t k, std::size_t& built, Build build, Substitution* substitution,
                                            double negligible, double& growth) {
  const std::size_t n = size_;
  const detail::BandedFactors f = factors();
  std::size_t end = k + 1;  // steps k .. end - 1 are tridiagonal
  while (f.tridiagonal(end)) ++end;
  double* u = data_.data() + k * width_ + info_[k].lead;  // u[o] = A(k, k + o)
  double u0 = u[0], u1 = u[1], u2 = u[2];
  for (;; ++k) {
    double* below = data_.data() + (k + 1) * width_;  // [o] = A(k + 1, k + o): row k + 1's lead is 1
    double b0 = below[0], b1 = below[1], b2 = below[2];
    const bool swap = std::abs(b0) > std::abs(u0);
    if (swap) [[unlikely]] {
      std::swap(u0, b0);
      std::swap(u1, b1);
      std::swap(u2, b2);
    }
    if (!(std::abs(u0) > negligible)) throw singular_error(k, n);
    info_[k].pivot = swap ? 1 : 0;
    const double inverse = 1.0 / u0;
    growth = std::max({growth, std::abs(u0), std::abs(u1), std::abs(u2)});
    const double l = b0 * inverse;
    if (l != 0.0) {
      b1 -= l * u1;
      b2 -= l * u2;
    }
    u[0] = inverse;
    u[1] = u1;
    u[2] = u2;
    below[0] = l;
    below[1] = b1;
    below[2] = b2;
    if (substitution != nullptr) substitution->forward_step(k, k + 2);
    if (built < n) build(built++);
    if (k + 1 == end) return end;
    u = below + 1;
    u0 = b1;
    u1 = b2;
    u2 = u[2];
  }
}

template <std::size_t FixedBelow, std::size_t FixedRight>
void BandedLU::eliminate(std::size_t k, std::size_t runtime_below, std::size_t runtime_right, double negligible,
                         double& growth) {
  const std::size_t below = FixedBelow > 0 ? FixedBelow : runtime_below;
  const std::size_t right = FixedRight > 0 ? FixedRight : runtime_right;
  const std::size_t w = width_;
  double* data = data_.data();
  detail::BandedRowInfo* info = info_.data();
  double* u = data + k * w + info[k].lead;                                                    // u[o] = A(k, k + o)
  auto row_below = [&](std::size_t i) { return data + (k + i) * w + info[k + i].lead - i; };  // [o] = A(k + i, k + o)
  std::size_t p = 0;
  double best = std::abs(u[0]);
  for (std::size_t i = 1; i <= below; ++i) {
    const double candidate = std::abs(row_below(i)[0]);
    if (candidate > best) {
      best = candidate;
      p = i;
    }
  }
  if (!(best > negligible)) throw singular_error(k, size_);
  info[k].pivot = static_cast<std::uint16_t>(p) & 0xff;
  if (p != 0) {
    double* other = row_below(p);
    for (std::size_t o = 0; o <= right; ++o) std::swap(u[o], other[o]);
  }
  const double inverse = 1.0 / u[0];
  for (std::size_t o = 0; o <= right; ++o) growth = std::max(growth, std::abs(u[o]));  // row k of U is final
  for (std::size_t i = 1; i <= below; ++i) {
    double* row = row_below(i);
    const double l = row[0] * inverse;
    row[0] = l;
    if (l == 0.0) continue;
    for (std::size_t o = 1; o <= right; ++o) row[o] -= l * u[o];
  }
  u[0] = inverse;  // solve() multiplies by it; U(k, k) itself is not needed again
}

}  // namespace bspline
