// Independent references for the tests: written from the definitions, sharing no code with
// the library's kernels.
#pragma once

#include <cmath>
#include <cstddef>
#include <random>
#include <span>
#include <stdexcept>
#include <vector>

namespace oracle {

// The seed's worked example.
inline const std::vector<double> seed_t = {0, 2, 4, 6, 8, 10, 12};
inline const std::vector<double> seed_p = {1, 2, 2.5, 1.5, 0.5, 0.25, 0};

// N_i^p(t) by the plain recursive definition (half-open support [l_i, l_{i+p+1})).
inline double cox_de_boor(const std::vector<double>& l, std::size_t i, int p, double t) {
  if (p == 0) return (l[i] <= t && t < l[i + 1]) ? 1.0 : 0.0;
  const double left = (t - l[i]) / (l[i + p] - l[i]) * cox_de_boor(l, i, p - 1, t);
  const double right = (l[i + p + 1] - t) / (l[i + p + 1] - l[i + 1]) * cox_de_boor(l, i + 1, p - 1, t);
  return left + right;
}

// Derivative of order k of N_i^p by the differentiated recursion, applied naively.
inline double cox_de_boor_derivative(const std::vector<double>& l, std::size_t i, int p, int k, double t) {
  if (k == 0) return cox_de_boor(l, i, p, t);
  if (p == 0) return 0.0;
  return p * (cox_de_boor_derivative(l, i, p - 1, k - 1, t) / (l[i + p] - l[i]) -
              cox_de_boor_derivative(l, i + 1, p - 1, k - 1, t) / (l[i + p + 1] - l[i + 1]));
}

// f(x) of a degree-p spline over knots l (repeated knots allowed) with coefficient rows c (d
// values each), by de Boor's algorithm in long double on span mu (l_mu <= x < l_{mu+1}; an end
// span for x past the ends, its polynomial continued). Precondition: p <= mu < l.size() - p - 1.
inline std::vector<long double> de_boor(std::span<const double> l, std::size_t p, std::size_t d,
                                        std::span<const long double> c, std::size_t mu, long double x) {
  std::vector<long double> out(d);
  std::vector<long double> w(p + 1);
  for (std::size_t k = 0; k < d; ++k) {
    for (std::size_t j = 0; j <= p; ++j) w[j] = c[(mu - p + j) * d + k];
    for (std::size_t r = 1; r <= p; ++r) {
      for (std::size_t j = p; j >= r; --j) {
        const std::size_t i = mu - p + j;
        const long double alpha = (x - l[i]) / (static_cast<long double>(l[i + p + 1 - r]) - l[i]);
        w[j] = (1 - alpha) * w[j - 1] + alpha * w[j];
      }
    }
    out[k] = w[p];
  }
  return out;
}

// The coefficients of the order-th derivative of a degree-n spline over knots l (rows of d), by
// the definition c^(q)_i = (n - q + 1) (c^(q-1)_{i+1} - c^(q-1)_i) / (l_{i+n+1} - l_{i+q}), in
// long double: row i multiplies the degree n - order function over l_{i+order} .. l_{i+n+1}.
inline std::vector<long double> derivative_coefficients(std::span<const double> l, std::size_t n, std::size_t d,
                                                        std::vector<long double> c, std::size_t order) {
  for (std::size_t q = 1; q <= order; ++q) {
    const std::size_t rows = c.size() / d - 1;
    for (std::size_t i = 0; i < rows; ++i) {
      const long double scale =
          static_cast<long double>(n - q + 1) / (static_cast<long double>(l[i + n + 1]) - l[i + q]);
      for (std::size_t k = 0; k < d; ++k) c[i * d + k] = (c[(i + 1) * d + k] - c[i * d + k]) * scale;
    }
    c.resize(rows * d);
  }
  return c;
}

// Gaussian elimination with partial pivoting of a dense n x n system (row-major), one
// right-hand side per column of b (n x columns). Throws on a zero pivot.
inline std::vector<double> dense_solve(std::vector<double> a, std::vector<double> b, std::size_t n,
                                       std::size_t columns) {
  for (std::size_t k = 0; k < n; ++k) {
    std::size_t p = k;
    for (std::size_t r = k + 1; r < n; ++r) {
      if (std::abs(a[r * n + k]) > std::abs(a[p * n + k])) p = r;
    }
    if (a[p * n + k] == 0.0) throw std::runtime_error("dense_solve: singular");
    for (std::size_t c = 0; c < n; ++c) std::swap(a[k * n + c], a[p * n + c]);
    for (std::size_t c = 0; c < columns; ++c) std::swap(b[k * columns + c], b[p * columns + c]);
    for (std::size_t r = k + 1; r < n; ++r) {
      const double f = a[r * n + k] / a[k * n + k];
      for (std::size_t c = k; c < n; ++c) a[r * n + c] -= f * a[k * n + c];
      for (std::size_t c = 0; c < columns; ++c) b[r * columns + c] -= f * b[k * columns + c];
    }
  }
  for (std::size_t k = n; k-- > 0;) {
    for (std::size_t c = 0; c < columns; ++c) {
      double s = b[k * columns + c];
      for (std::size_t j = k + 1; j < n; ++j) s -= a[k * n + j] * b[j * columns + c];
      b[k * columns + c] = s / a[k * n + k];
    }
  }
  return b;
}

// The classical natural cubic spline: second derivatives M_i from the tridiagonal system
// h_{i-1} M_{i-1} + 2 (h_{i-1} + h_i) M_i + h_i M_{i+1} = 6 (slope_i - slope_{i-1}), M_0 = M_m = 0.
struct NaturalCubic {
  std::vector<double> t, p, M;
  NaturalCubic(std::vector<double> t_, std::vector<double> p_) : t(std::move(t_)), p(std::move(p_)), M(t.size(), 0.0) {
    const std::size_t m = t.size() - 1;
    if (m < 2) return;
    std::vector<double> diag(m + 1), upper(m + 1), rhs(m + 1);
    for (std::size_t i = 1; i < m; ++i) {
      const double h0 = t[i] - t[i - 1];
      const double h1 = t[i + 1] - t[i];
      diag[i] = 2 * (h0 + h1);
      upper[i] = h1;
      rhs[i] = 6 * ((p[i + 1] - p[i]) / h1 - (p[i] - p[i - 1]) / h0);
    }
    // Thomas algorithm on rows 1..m-1.
    for (std::size_t i = 2; i < m; ++i) {
      const double f = (t[i] - t[i - 1]) / diag[i - 1];
      diag[i] -= f * upper[i - 1];
      rhs[i] -= f * rhs[i - 1];
    }
    for (std::size_t i = m - 1; i >= 1; --i) {
      M[i] = (rhs[i] - (i + 1 < m ? upper[i] * M[i + 1] : 0.0)) / diag[i];
      if (i == 1) break;
    }
  }
  double operator()(double x) const {
    std::size_t i = 0;
    while (i + 2 < t.size() && x >= t[i + 1]) ++i;
    const double h = t[i + 1] - t[i];
    const double a = (t[i + 1] - x) / h;
    const double b = (x - t[i]) / h;
    return a * p[i] + b * p[i + 1] + ((a * a * a - a) * M[i] + (b * b * b - b) * M[i + 1]) * h * h / 6;
  }
};

// Strictly increasing, irregularly spaced parameters t_0 = start, spacings in [0.2, 1.8] * h.
inline std::vector<double> irregular_t(std::size_t count, unsigned seed, double start = 0.0, double h = 1.0) {
  std::mt19937_64 random(seed);
  std::uniform_real_distribution<double> spacing(0.2 * h, 1.8 * h);
  std::vector<double> t(count);
  t[0] = start;
  for (std::size_t i = 1; i < count; ++i) t[i] = t[i - 1] + spacing(random);
  return t;
}

inline std::vector<double> random_values(std::size_t count, unsigned seed, double scale = 1.0) {
  std::mt19937_64 random(seed);
  std::uniform_real_distribution<double> value(-scale, scale);
  std::vector<double> v(count);
  for (double& x : v) x = value(random);
  return v;
}

}  // namespace oracle
