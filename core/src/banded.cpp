#include "bspline/banded.hpp"

#include <algorithm>
#include <bit>
#include <cassert>
#include <cmath>
#include <limits>
#include <optional>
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

// 2^e, exactly, for the exponents of row equilibration.
double power_of_two(int e) {
  if (e > -1022 && e < 1023) return std::bit_cast<double>(static_cast<std::uint64_t>(e + 1023) << 52);
  return std::ldexp(1.0, e);
}

// e with x = f 2^e, f in [0.5, 1) (std::frexp's exponent); 0 for 0.
int binary_exponent(double x) {
  const auto bits = std::bit_cast<std::uint64_t>(x);
  const int biased = static_cast<int>((bits >> 52) & 0x7ff);
  if (biased != 0 && biased != 0x7ff) return biased - 1022;
  int e = 0;
  std::frexp(x, &e);
  return e;
}

// The steps of forward and back substitution with the factors, shared by solve() and by the
// factorization, which eliminates its first right-hand side as it goes. FixedColumns > 0 lets
// the compiler unroll the common one-column case.
template <std::size_t FixedColumns>
struct Substitution {
  const double* data;
  std::size_t n, kl, ku, w;
  const std::uint8_t* pivot;
  const std::int16_t* row_exponent;
  double* b;
  std::size_t runtime_columns;
  double* z = nullptr;  // when set, back() also accumulates |M^-1| 1 (see residual_scale) here

  std::size_t columns() const { return FixedColumns > 0 ? FixedColumns : runtime_columns; }

  // Row r's right-hand side is equilibrated like row r of A, just before step r - kl uses it.
  void equilibrate(std::size_t r) const {
    if (row_exponent[r] == 0) return;
    const double factor = power_of_two(-row_exponent[r]);
    for (std::size_t j = 0; j < columns(); ++j) b[r * columns() + j] *= factor;
  }

  // Step k of forward substitution: needs pivot[k] and the multipliers of column k.
  void forward_step(std::size_t k) const {
    const std::size_t c = columns();
    if (k == 0) {
      for (std::size_t r = 0; r < std::min(n, kl); ++r) equilibrate(r);
    }
    if (k + kl < n) equilibrate(k + kl);
    const std::size_t p = k + pivot[k];
    if (p != k) std::swap_ranges(b + k * c, b + (k + 1) * c, b + p * c);
    const std::size_t below = std::min(kl, n - 1 - k);
    const double* bk = b + k * c;
    for (std::size_t i = 1; i <= below; ++i) {
      const double l = data[(k + i) * w + kl - i];  // L(k + i, k)
      double* br = b + (k + i) * c;
      for (std::size_t j = 0; j < c; ++j) br[j] -= l * bk[j];
    }
  }

  // Step k of z = |M^-1| 1 (A = M^-1 U, M = L_{n-1} P_{n-1} ... L_0 P_0), taken from the last
  // step to the first: |L_k^-1| then P_k. z[k] is still 1 here (later steps touch rows > k).
  void accumulate_inverse_bound(std::size_t k) const {
    const std::size_t below = std::min(kl, n - 1 - k);
    for (std::size_t i = 1; i <= below; ++i) z[k + i] += std::abs(data[(k + i) * w + kl - i]);
    const std::size_t p = k + pivot[k];
    if (p != k) std::swap(z[k], z[p]);
  }

  // Back substitution sums the far terms first and x_{k+1} last: only that last step lies on
  // the row-to-row dependency chain, which is what bounds the speed here.
  void back() const {
    const std::size_t c = columns();
    for (std::size_t k = n; k-- > 0;) {
      const double* u = data + k * w + kl;  // u[o] = U(k, k + o), u[0] = 1 / U(k, k)
      const std::size_t right = std::min(kl + ku, n - 1 - k);
      if (z != nullptr) accumulate_inverse_bound(k);
      double* bk = b + k * c;
      for (std::size_t j = 0; j < c; ++j) {
        double sum = bk[j];
        for (std::size_t o = right; o >= 2; --o) sum -= u[o] * b[(k + o) * c + j];
        if (right >= 1) sum -= u[1] * b[(k + 1) * c + j];
        bk[j] = sum * u[0];
      }
    }
  }
};

// Runs f with the Substitution for these columns (unrolled for one).
template <typename F>
void with_substitution(const double* data, std::size_t n, std::size_t kl, std::size_t ku, std::size_t w,
                       const std::uint8_t* pivot, const std::int16_t* row_exponent, double* b, std::size_t columns,
                       F&& f) {
  if (columns == 1) {
    f(Substitution<1>{data, n, kl, ku, w, pivot, row_exponent, b, 1});
  } else {
    f(Substitution<0>{data, n, kl, ku, w, pivot, row_exponent, b, columns});
  }
}

}  // namespace

BandedLU::BandedLU(BandedMatrix&& matrix, std::span<double> rhs, std::size_t columns)
    : a_(std::move(matrix)), pivot_(a_.size_), row_exponent_(a_.size_) {
  assert(rhs.empty() || rhs.size() == a_.size_ * columns);
  with_substitution(a_.data_.data(), a_.size_, static_cast<std::size_t>(a_.lower_), static_cast<std::size_t>(a_.upper_),
                    a_.width_, pivot_.data(), row_exponent_.data(), rhs.data(), columns, [&](auto substitution) {
                      if (!rhs.empty()) {  // the residual bound's pass rides along the first solve
                        inverse_bound_.assign(a_.size_, 1.0);
                        substitution.z = inverse_bound_.data();
                      }
                      const auto* s = rhs.empty() ? nullptr : &substitution;
                      // The common bands of interpolation (lower = upper = n - 1, n = 3 and 5) unrolled.
                      if (a_.lower_ == 2 && a_.upper_ == 2) {
                        factor<2, 2>(s);
                      } else if (a_.lower_ == 4 && a_.upper_ == 4) {
                        factor<4, 4>(s);
                      } else {
                        factor<0, 0>(s);
                      }
                    });
}

template <int FixedLower, int FixedUpper, typename Substitution>
void BandedLU::factor(const Substitution* substitution) {
  assert(!a_.cyclic_);
  const std::size_t n = a_.size_;
  // FixedLower/FixedUpper > 0: the band widths as compile-time constants (unrolled loops).
  const auto kl = static_cast<std::size_t>(FixedLower > 0 ? FixedLower : a_.lower_);
  const auto ku = static_cast<std::size_t>(FixedUpper > 0 ? FixedUpper : a_.upper_);
  const std::size_t w = 2 * kl + ku + 1;
  assert(kl == static_cast<std::size_t>(a_.lower_) && ku == static_cast<std::size_t>(a_.upper_));
  double* data = a_.data_.data();
  // Row equilibration by powers of two (exact, so it changes no digit of the result, only
  // which rows pivoting prefers and what counts as negligible): each row's largest entry
  // lands in [0.5, 1). Derivative rows of close knots are large without it. Each row is
  // scaled just before elimination first touches it, in the same pass over memory.
  auto equilibrate = [&](std::size_t i) {
    double* row = data + i * w;
    double largest = 0.0;
    for (std::size_t k = 0; k < w; ++k) largest = std::max(largest, std::abs(row[k]));
    const int exponent = binary_exponent(largest);
    row_exponent_[i] = static_cast<std::int16_t>(exponent);
    if (exponent == 0) return;
    const double factor = power_of_two(-exponent);
    for (std::size_t k = 0; k < w; ++k) row[k] *= factor;
  };
  for (std::size_t i = 0; i < std::min(n, kl); ++i) equilibrate(i);
  const double negligible = singular_threshold(1.0, kl + ku + 1);

  // Row r's slot for column c is data[r * w + kl + (c - r)]: u(k)[o] = A(k, k + o) and
  // A(k + i, k) = data[(k + i) * w + kl - i].
  for (std::size_t k = 0; k < n; ++k) {
    if (k + kl < n) equilibrate(k + kl);
    const std::size_t below = std::min(kl, n - 1 - k);
    const std::size_t right = std::min(kl + ku, n - 1 - k);
    std::size_t p = 0;
    double best = std::abs(data[k * w + kl]);
    for (std::size_t i = 1; i <= below; ++i) {
      const double candidate = std::abs(data[(k + i) * w + kl - i]);
      if (candidate > best) {
        best = candidate;
        p = i;
      }
    }
    if (!(best > negligible)) throw singular_error(k, n);
    pivot_[k] = static_cast<std::uint8_t>(p);
    double* u = data + k * w + kl;
    if (p != 0) {
      double* other = data + (k + p) * w + kl - p;  // other[o] = A(k + p, k + o)
      for (std::size_t o = 0; o <= right; ++o) std::swap(u[o], other[o]);
    }
    const double inverse = 1.0 / u[0];
    for (std::size_t o = 0; o <= right; ++o) growth_ = std::max(growth_, std::abs(u[o]));  // row k of U is final
    for (std::size_t i = 1; i <= below; ++i) {
      double* row = data + (k + i) * w + kl - i;  // row[o] = A(k + i, k + o)
      const double l = row[0] * inverse;
      row[0] = l;
      if (l == 0.0) continue;
      for (std::size_t o = 1; o <= right; ++o) row[o] -= l * u[o];
    }
    u[0] = inverse;  // solve() multiplies by it; U(k, k) itself is not needed again
    if (substitution != nullptr) substitution->forward_step(k);
  }
  if (substitution != nullptr) substitution->back();
}

void BandedLU::solve(std::span<double> rhs, std::size_t columns) const {
  const std::size_t n = a_.size_;
  assert(rhs.size() == n * columns);
  with_substitution(a_.data_.data(), n, static_cast<std::size_t>(a_.lower_), static_cast<std::size_t>(a_.upper_),
                    a_.width_, pivot_.data(), row_exponent_.data(), rhs.data(), columns, [&](const auto& substitution) {
                      for (std::size_t k = 0; k < n; ++k) substitution.forward_step(k);
                      substitution.back();
                    });
}

double BandedLU::residual_scale(std::size_t first_row, std::size_t last_row) const {
  if (first_row >= last_row) return 0.0;
  const std::size_t n = a_.size_;
  const auto kl = static_cast<std::size_t>(a_.lower_);
  const std::size_t w = a_.width_;
  const double* data = a_.data_.data();
  // z = |M^-1| 1 for the elimination form A = M^-1 U, M = L_{n-1} P_{n-1} ... L_0 P_0:
  // apply |L_k^-1| then P_k from the last step to the first (z ends in the original row order).
  detail::Vector<double> computed;
  if (inverse_bound_.empty()) {  // not done along a first solve: its own pass
    computed.assign(n, 1.0);
    const Substitution<1> steps{
        data,           n, kl, static_cast<std::size_t>(a_.upper_), w, pivot_.data(), row_exponent_.data(), nullptr, 1,
        computed.data()};
    for (std::size_t k = n; k-- > 0;) steps.accumulate_inverse_bound(k);
  }
  const detail::Vector<double>& z = inverse_bound_.empty() ? computed : inverse_bound_;
  double worst = 0.0;
  for (std::size_t i = first_row; i < last_row; ++i) worst = std::max(worst, z[i] * power_of_two(row_exponent_[i]));
  // gamma_k = k u / (1 - k u), k = 3 x the longest inner product (band + fill); |U| row sums
  // are at most (lower + upper + 1) times its largest entry.
  const double u = std::numeric_limits<double>::epsilon() / 2;
  const double terms = 3.0 * static_cast<double>(w);
  const double gamma = terms * u / (1.0 - terms * u);
  return gamma * static_cast<double>(a_.lower_ + a_.upper_ + 1) * growth_ * worst;
}

}  // namespace bspline
