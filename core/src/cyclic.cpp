// BandedSolver: the plain band goes straight to BandedLU; a cyclic band is split as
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
#include "bspline/detail/singular.hpp"

namespace bspline {
namespace {

// Dense LU with partial pivoting of a small n x n matrix (row-major).
class DenseLU {
 public:
  // `scale` is the largest entry of the system this matrix belongs to, `offset` where its
  // rows start there (for the message).
  DenseLU(std::vector<double> a, std::size_t n, double scale, std::size_t offset, std::size_t system_size)
      : n_(n), a_(std::move(a)), pivot_(n) {
    const double negligible = singular_threshold(scale, n);
    for (std::size_t k = 0; k < n; ++k) {
      std::size_t p = k;
      for (std::size_t r = k + 1; r < n; ++r) {
        if (std::abs(a_[r * n + k]) > std::abs(a_[p * n + k])) p = r;
      }
      if (!(std::abs(a_[p * n + k]) > negligible)) throw singular_error(offset + k, system_size);
      pivot_[k] = p;
      // Swap only the active columns: the multipliers of earlier steps stay with their step,
      // so that solve() can apply each swap just before that step's elimination.
      if (p != k) {
        for (std::size_t c = k; c < n; ++c) std::swap(a_[k * n + c], a_[p * n + c]);
      }
      for (std::size_t r = k + 1; r < n; ++r) {
        const double l = a_[r * n + k] / a_[k * n + k];
        a_[r * n + k] = l;
        for (std::size_t c = k + 1; c < n; ++c) a_[r * n + c] -= l * a_[k * n + c];
      }
    }
  }

  void solve(std::span<double> b, std::size_t columns) const {
    const std::size_t n = n_;
    for (std::size_t k = 0; k < n; ++k) {
      if (pivot_[k] != k) {
        for (std::size_t j = 0; j < columns; ++j) std::swap(b[k * columns + j], b[pivot_[k] * columns + j]);
      }
      for (std::size_t r = k + 1; r < n; ++r) {
        const double l = a_[r * n + k];
        for (std::size_t j = 0; j < columns; ++j) b[r * columns + j] -= l * b[k * columns + j];
      }
    }
    for (std::size_t k = n; k-- > 0;) {
      for (std::size_t c = k + 1; c < n; ++c) {
        for (std::size_t j = 0; j < columns; ++j) b[k * columns + j] -= a_[k * n + c] * b[c * columns + j];
      }
      for (std::size_t j = 0; j < columns; ++j) b[k * columns + j] /= a_[k * n + k];
    }
  }

 private:
  std::size_t n_;
  std::vector<double> a_;
  std::vector<std::size_t> pivot_;
};

// The larger of `largest` and |v| (NaN is passed over, as by std::max).
double larger_magnitude(double largest, double v) {
  v = std::abs(v);
  return v > largest ? v : largest;
}

double max_abs_entry(const BandedMatrix& a) {
  double scale = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    for (int o = -a.lower(); o <= a.upper(); ++o) scale = larger_magnitude(scale, a.at(i, o));
  }
  return scale;
}

struct Entry {
  std::size_t row, column;
  double value;
};

// Rows and columns 0 .. n1 - 1 of a cyclic matrix, its leading block A11 (a plain band), as
// BandedRows, read in place: row r holds columns r - lower .. r + upper there, none wrapped.
// `largest` gathers the largest |entry| of the rows read.
struct LeadingBlockRows {
  const BandedMatrix& a;
  std::size_t n1;
  double largest = 0.0;

  std::size_t size() const { return n1; }
  ColumnRange columns(std::size_t row) const {
    const auto lower = static_cast<std::size_t>(a.lower());
    return {row > lower ? row - lower : 0, std::min(n1 - 1, row + static_cast<std::size_t>(a.upper()))};
  }
  // rhs: row `row` of A12, already in place (factor_cyclic solves for it along the factorization).
  void fill(std::size_t row, std::span<double> entries, [[maybe_unused]] std::span<double> rhs) {
    const ColumnRange range = columns(row);
    double row_largest = largest;  // a local: the band's stores could alias the member
    for (std::size_t c = range.first; c <= range.last; ++c) {
      const double v = a.at(row, static_cast<int>(static_cast<std::ptrdiff_t>(c) - static_cast<std::ptrdiff_t>(row)));
      entries[c - range.first] = v == 0.0 ? 0.0 : v;  // a zero of either sign is the block's structural +0
      row_largest = larger_magnitude(row_largest, v);
    }
    largest = row_largest;
  }
};

}  // namespace

struct BandedSolver::Cyclic {
  std::size_t n1 = 0, w = 0;
  std::vector<double> x12;     // A11^-1 A12, n1 x w
  std::vector<Entry> border;   // the entries of A21 (rows relative to n1)
  std::unique_ptr<DenseLU> s;  // Schur complement, or the whole matrix when small
};

BandedSolver::BandedSolver(BandedMatrix&& a, std::span<double> rhs, std::size_t columns) : size_(a.size()) {
  if (!a.cyclic()) {
    band_ = std::make_unique<BandedLU>(std::move(a), rhs, columns);
    return;
  }
  factor_cyclic(std::move(a));
  if (!rhs.empty()) solve(rhs, columns);
}

BandedSolver::BandedSolver(BandedLU&& factors)
    : size_(factors.size()), band_(std::make_unique<BandedLU>(std::move(factors))) {}

void BandedSolver::factor_cyclic(BandedMatrix&& a) {
  const std::size_t n = a.size();
  const int kl = a.lower();
  const int ku = a.upper();
  cyclic_ = std::make_unique<Cyclic>();
  Cyclic& c = *cyclic_;
  c.w = static_cast<std::size_t>(std::max(kl, ku));
  // Small systems (where the corners would overlap the band) are factored dense.
  if (n <= 2 * static_cast<std::size_t>(kl + ku + 1) + c.w) {
    c.s = std::make_unique<DenseLU>(a.to_dense(), n, max_abs_entry(a), 0, n);
    return;
  }
  c.n1 = n - c.w;
  const std::size_t n1 = c.n1;
  const std::size_t w = c.w;
  c.x12.assign(n1 * w, 0.0);
  std::vector<double> s(w * w, 0.0);
  // The entries outside A11, row by row: A12 (rows < n1, columns >= n1: the first kl rows'
  // wrapped corner and the last ku rows of the block), A21 (the border, rows >= n1, columns
  // < n1) and A22.
  double scale = 0.0;  // the largest |entry|: of these rows here, of A11's as it is read
  const auto place = [&](std::size_t i) {
    for (int o = -kl; o <= ku; ++o) {
      const double v = a.at(i, o);
      scale = larger_magnitude(scale, v);
      if (v == 0.0) continue;
      const auto col =
          static_cast<std::size_t>((static_cast<std::ptrdiff_t>(i + n) + o) % static_cast<std::ptrdiff_t>(n));
      if (i < n1 && col >= n1) {
        c.x12[i * w + (col - n1)] += v;
      } else if (i >= n1 && col >= n1) {
        s[(i - n1) * w + (col - n1)] += v;
      } else if (i >= n1) {
        c.border.push_back({i - n1, col, v});
      }
    }
  };
  // Rows kl .. n1 - ku - 1 lie inside A11 (the block's rows from n1 - ku on reach column n1).
  const auto kl_rows = static_cast<std::size_t>(kl);
  for (std::size_t i = 0; i < kl_rows; ++i) place(i);
  for (std::size_t i = std::max(kl_rows, n1 - static_cast<std::size_t>(ku)); i < n; ++i) place(i);
  LeadingBlockRows rows{a, n1};
  band_ = std::make_unique<BandedLU>(BandedLU::from_rows(rows, c.x12, w));  // x12 = A11^-1 A12 on the way
  scale = std::max(scale, rows.largest);
  for (const Entry& e : c.border) {
    for (std::size_t k = 0; k < w; ++k) s[e.row * w + k] -= e.value * c.x12[e.column * w + k];
  }
  c.s = std::make_unique<DenseLU>(std::move(s), w, scale, n1, n);
}

BandedSolver::BandedSolver(BandedSolver&&) noexcept = default;
BandedSolver& BandedSolver::operator=(BandedSolver&&) noexcept = default;
BandedSolver::~BandedSolver() = default;

void BandedSolver::solve(std::span<double> rhs, std::size_t columns) const {
  assert(rhs.size() == size_ * columns);
  if (!cyclic_) {
    band_->solve(rhs, columns);
    return;
  }
  const Cyclic& c = *cyclic_;
  if (c.n1 == 0) {
    c.s->solve(rhs, columns);
    return;
  }
  std::span<double> y1 = rhs.first(c.n1 * columns);
  std::span<double> b2 = rhs.subspan(c.n1 * columns);
  band_->solve(y1, columns);
  for (const Entry& e : c.border) {
    for (std::size_t j = 0; j < columns; ++j) b2[e.row * columns + j] -= e.value * y1[e.column * columns + j];
  }
  c.s->solve(b2, columns);  // b2 now holds x2
  for (std::size_t i = 0; i < c.n1; ++i) {
    for (std::size_t k = 0; k < c.w; ++k) {
      const double x = c.x12[i * c.w + k];
      for (std::size_t j = 0; j < columns; ++j) y1[i * columns + j] -= x * b2[k * columns + j];
    }
  }
}

std::optional<double> BandedSolver::residual_scale(std::size_t first_row, std::size_t last_row) const {
  if (cyclic_) return std::nullopt;
  return band_->residual_scale(first_row, last_row);
}

void solve_banded(BandedMatrix&& matrix, std::span<double> rhs, std::size_t columns) {
  BandedSolver(std::move(matrix)).solve(rhs, columns);
}

}  // namespace bspline
