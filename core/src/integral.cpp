// Spline::integral: Gauss-Legendre quadrature on every knot span, exact for the span's
// polynomial of degree n with n / 2 + 1 nodes, the terms added with Neumaier's compensated sum,
// and the extrapolation rule outside the domain.
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>

#include "bspline/error.hpp"
#include "bspline/spline.hpp"

namespace bspline {
namespace {

// The q-point Gauss-Legendre rule on [-1, 1]: the roots of P_q by Newton's method from
// Chebyshev-like guesses, and their weights 2 / ((1 - x^2) P_q'(x)^2).
struct GaussRule {
  std::vector<double> nodes, weights;
};

GaussRule gauss_legendre(int q) {
  GaussRule rule;
  for (int i = 0; i < q; ++i) {
    double x = std::cos(std::numbers::pi * (i + 0.75) / (q + 0.5));
    double derivative = 1.0;
    for (int iteration = 0; iteration < 100; ++iteration) {
      double p0 = 1.0, p1 = x;  // P_0, P_1, then up to P_q by Bonnet's recursion
      for (int k = 2; k <= q; ++k) {
        const double p2 = ((2 * k - 1) * x * p1 - (k - 1) * p0) / k;
        p0 = p1;
        p1 = p2;
      }
      if (q == 1) p0 = 1.0;
      derivative = q * (x * p1 - p0) / (x * x - 1.0);
      const double step = p1 / derivative;
      x -= step;
      if (std::abs(step) <= 1e-17) break;
    }
    rule.nodes.push_back(x);
    rule.weights.push_back(2.0 / ((1.0 - x * x) * derivative * derivative));
  }
  return rule;
}

// Neumaier's compensated sum of one component.
struct CompensatedSum {
  double sum = 0.0, compensation = 0.0;
  void add(double term) {
    const double next = sum + term;
    compensation += std::abs(sum) >= std::abs(term) ? (sum - next) + term : (term - next) + sum;
    sum = next;
  }
  double value() const { return sum + compensation; }
};

// The integral over [a, b] (a <= b) of the pieces as they extend: each knot span's piece on its
// part of [a, b], the end spans' pieces beyond the domain.
std::vector<double> integrate_pieces(const Spline& spline, double a, double b) {
  const std::size_t d = spline.dimension();
  std::vector<double> result(d, 0.0);
  if (!(a < b)) return result;
  const std::span<const double> knots = spline.knots();
  const auto n = static_cast<std::size_t>(spline.degree());
  const std::size_t first = n, last = n + spline.intervals() - 1;  // the real spans
  // Segments: [a, b] cut at the interior knots t_1 .. t_{m-1} (the ends extend the end spans),
  // taken a block at a time so that the work arrays stay small and in cache.
  const auto interior_end = knots.begin() + static_cast<std::ptrdiff_t>(last + 1);
  auto next_knot = std::upper_bound(knots.begin() + static_cast<std::ptrdiff_t>(first + 1), interior_end, a);
  const GaussRule rule = gauss_legendre(static_cast<int>(n / 2 + 1));
  const std::size_t q = rule.nodes.size();
  constexpr std::size_t block = 4096;  // segments a block
  std::vector<double> nodes, weights, values;
  nodes.reserve(block * q);
  weights.reserve(block * q);
  std::vector<CompensatedSum> sums(d);
  for (double lo = a; lo < b;) {
    nodes.clear();
    weights.clear();
    for (std::size_t s = 0; s < block && lo < b; ++s) {
      const double hi = next_knot != interior_end && *next_knot < b ? *next_knot++ : b;
      const double half = 0.5 * (hi - lo), middle = 0.5 * (hi + lo);
      for (std::size_t i = q; i-- > 0;) {  // increasing nodes: sorted samples cost O(1) each
        nodes.push_back(middle + half * rule.nodes[i]);
        weights.push_back(half * rule.weights[i]);
      }
      lo = hi;
    }
    values.resize(nodes.size() * d);
    spline.evaluate(nodes, values, 0, Extrapolation::extend);
    for (std::size_t k = 0; k < d; ++k) {
      for (std::size_t i = 0; i < nodes.size(); ++i) sums[k].add(weights[i] * values[i * d + k]);
    }
  }
  for (std::size_t k = 0; k < d; ++k) result[k] = sums[k].value();
  return result;
}

// The integral from t_0 to x of a periodic spline: whole periods and the rest.
std::vector<double> periodic_from_start(const Spline& spline, double x, const std::vector<double>& period) {
  const double a = spline.domain_begin();
  const double length = spline.domain_end() - a;
  const double whole = std::floor((x - a) / length);
  const double rest = std::clamp((x - a) - whole * length, 0.0, length);
  std::vector<double> result = integrate_pieces(spline, a, a + rest);
  for (std::size_t k = 0; k < result.size(); ++k) result[k] += whole * period[k];
  return result;
}

}  // namespace

std::vector<double> Spline::integral(double a, double b, std::optional<Extrapolation> mode) const {
  if (!std::isfinite(a) || !std::isfinite(b)) {
    throw Error(ErrorKind::parameter,
                "the integral's limits must be finite, got [" + format_number(a) + ", " + format_number(b) + "]");
  }
  const double limits[2] = {a, b};
  const Extrapolation how = check_sampling(sampling_domain(), 0, mode, limits);
  const double sign = b < a ? -1.0 : 1.0;
  const double lo = std::min(a, b), hi = std::max(a, b);
  const double t0 = domain_begin(), tm = domain_end();
  std::vector<double> result;
  switch (how) {
    case Extrapolation::extend:
    case Extrapolation::error:  // inside, checked
      result = integrate_pieces(*this, lo, hi);
      break;
    case Extrapolation::nan:
      if (lo < t0 || hi > tm) {
        result.assign(dimension_, std::numeric_limits<double>::quiet_NaN());
      } else {
        result = integrate_pieces(*this, lo, hi);
      }
      break;
    case Extrapolation::clamp: {
      result = integrate_pieces(*this, std::clamp(lo, t0, tm), std::clamp(hi, t0, tm));
      const double before = std::max(0.0, std::min(hi, t0) - lo);
      const double after = std::max(0.0, hi - std::max(lo, tm));
      const std::vector<double> left = evaluate(t0), right = evaluate(tm);
      for (std::size_t k = 0; k < dimension_; ++k) result[k] += before * left[k] + after * right[k];
      break;
    }
    case Extrapolation::periodic: {
      const std::vector<double> period = integrate_pieces(*this, t0, tm);
      result = periodic_from_start(*this, hi, period);
      const std::vector<double> below = periodic_from_start(*this, lo, period);
      for (std::size_t k = 0; k < dimension_; ++k) result[k] -= below[k];
      break;
    }
  }
  for (double& v : result) v *= sign;
  return result;
}

}  // namespace bspline
