#include "bspline/derivative.hpp"

#include <algorithm>
#include <cassert>
#include <cstddef>
#include <string>

#include "bspline/basis.hpp"
#include "bspline/error.hpp"

namespace bspline {

std::vector<double> derivative_coefficients(const Spline& spline, int order) {
  return derivative_coefficients<double>(spline.knots(), spline.degree(), spline.dimension(), spline.coefficients(),
                                         order);
}

template <typename Real>
void differentiate_coefficients(std::span<const double> knots, int degree, std::size_t dimension, std::vector<Real>& c,
                                int order) {
  assert(order >= 1 && order <= degree);
  const std::size_t n = static_cast<std::size_t>(degree), q = static_cast<std::size_t>(order);
  const std::size_t d = dimension;
  const std::size_t rows = knots.size() - n - q;  // of c^(q - 1)
  assert(c.size() == rows * d);
  const Real p = static_cast<Real>(n - q + 1);  // the degree being differentiated
  for (std::size_t i = 0; i + 1 < rows; ++i) {
    const Real scale = p / (static_cast<Real>(knots[i + n + 1]) - static_cast<Real>(knots[i + q]));
    for (std::size_t k = 0; k < d; ++k) c[i * d + k] = (c[(i + 1) * d + k] - c[i * d + k]) * scale;
  }
  c.resize((rows - 1) * d);
}

template <typename Real>
std::vector<Real> derivative_coefficients(std::span<const double> knots, int degree, std::size_t dimension,
                                          std::span<const Real> coefficients, int order) {
  assert(order >= 0 && order <= degree);
  assert(coefficients.size() == (knots.size() - static_cast<std::size_t>(degree) - 1) * dimension);
  std::vector<Real> c(coefficients.begin(), coefficients.end());
  for (int q = 1; q <= order; ++q) differentiate_coefficients(knots, degree, dimension, c, q);
  return c;
}

template void differentiate_coefficients(std::span<const double>, int, std::size_t, std::vector<double>&, int);
template void differentiate_coefficients(std::span<const double>, int, std::size_t, std::vector<long double>&, int);
template std::vector<double> derivative_coefficients(std::span<const double>, int, std::size_t, std::span<const double>,
                                                     int);
template std::vector<long double> derivative_coefficients(std::span<const double>, int, std::size_t,
                                                          std::span<const long double>, int);

Spline Spline::derivative(int k) const {
  if (k < 0 || k > degree_) {
    throw Error(ErrorKind::parameter, "derivative order " + std::to_string(k) + " of a degree-" +
                                          std::to_string(degree_) + " spline: expected 0.." + std::to_string(degree_));
  }
  const auto order = static_cast<std::size_t>(k);
  std::vector<double> c = derivative_coefficients(*this, k);
  const std::size_t d = dimension_;
  const std::size_t rows = c.size() / d;
  if (periodic()) {  // the wrapped rows repeat the first ones bit for bit, as a periodic spline's must
    const std::size_t m = intervals();
    for (std::size_t i = m * d; i < rows * d; ++i) c[i] = c[i - m * d];
  }
  const std::span<const double> knots = knots_;
  return Spline(degree_ - k, d, knots.subspan(order, knots.size() - 2 * order), c,
                periodic() ? Boundary::periodic() : Boundary::open());
}

namespace {

// One antiderivative: degree n + 1 over the knots with one more at each end (the end gaps
// repeated, the seed's extension rule), C_0 = 0, C_{i+1} = C_i + c_i (l_{i+n+1} - l_i) / (n + 1)
// (de Boor X (32); SciPy's splantider), less its value at t_0.
Spline antiderivative_once(const Spline& f) {
  const std::span<const double> l = f.knots();
  const auto n = static_cast<std::size_t>(f.degree());
  const std::size_t d = f.dimension();
  std::vector<double> knots(l.size() + 2);
  std::copy(l.begin(), l.end(), knots.begin() + 1);
  knots.front() = l[0] - (l[1] - l[0]);
  knots.back() = l[l.size() - 1] + (l[l.size() - 1] - l[l.size() - 2]);
  const std::span<const double> c = f.coefficients();
  const std::size_t rows = c.size() / d;
  std::vector<double> C((rows + 1) * d, 0.0);
  for (std::size_t i = 0; i < rows; ++i) {
    const double scale = (l[i + n + 1] - l[i]) / static_cast<double>(n + 1);
    for (std::size_t k = 0; k < d; ++k) C[(i + 1) * d + k] = C[i * d + k] + c[i * d + k] * scale;
  }
  const Spline uncentred(static_cast<int>(n + 1), d, knots, C, Boundary::open());
  const std::vector<double> at_start = uncentred.evaluate(f.domain_begin());
  for (std::size_t i = 0; i <= rows; ++i) {
    for (std::size_t k = 0; k < d; ++k) C[i * d + k] -= at_start[k];
  }
  return Spline(static_cast<int>(n + 1), d, knots, C, Boundary::open());
}

}  // namespace

Spline Spline::antiderivative(int k) const {
  if (k < 0) throw Error(ErrorKind::parameter, "antiderivative order " + std::to_string(k) + " is negative");
  if (degree_ + k > max_degree) {
    throw Error(ErrorKind::parameter, "the antiderivative of order " + std::to_string(k) + " of a degree-" +
                                          std::to_string(degree_) + " spline has degree " +
                                          std::to_string(degree_ + k) + ", above the largest, " +
                                          std::to_string(max_degree));
  }
  Spline result = *this;
  for (int q = 0; q < k; ++q) result = antiderivative_once(result);
  return result;
}

}  // namespace bspline
