// Spline::roots: span by span, the spans whose coefficients (the convex hull of the piece) all
// lie on one side of the value are skipped; the others are turned into Bezier form (the
// blossom at the span's ends) and their roots isolated between the critical points (the
// derivative's roots, found the same way one degree down) and refined by bisection with
// regula falsi steps. A critical point where the polynomial vanishes to rounding is a root of
// even multiplicity; a span where every Bezier coefficient does is an interval of roots.
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string>

#include "bspline/basis.hpp"
#include "bspline/error.hpp"
#include "bspline/spline.hpp"

namespace bspline {
namespace {

using Bezier = std::array<double, max_degree + 1>;  // b_0 .. b_n on s in [0, 1]
constexpr double epsilon = std::numeric_limits<double>::epsilon();

// p(s) by de Casteljau's algorithm.
double evaluate_bezier(const Bezier& b, int n, double s) {
  Bezier w = b;
  for (int level = 1; level <= n; ++level) {
    for (int i = 0; i + level <= n; ++i) w[i] = (1.0 - s) * w[i] + s * w[i + 1];
  }
  return w[0];
}

// What counts as zero for p: a few roundings of its coefficients' size.
double zero_level(const Bezier& b, int n) {
  double size = 0.0;
  for (int i = 0; i <= n; ++i) size = std::max(size, std::abs(b[i]));
  return 16.0 * (n + 1) * epsilon * size;
}

// The root of p in (lo, hi), where p(lo) and p(hi) differ in sign: bisection, with regula falsi
// (Illinois) steps while they shrink the bracket fast, to the last bit.
double refine(const Bezier& b, int n, double lo, double hi, double p_lo) {
  double f_lo = p_lo, f_hi = evaluate_bezier(b, n, hi);
  int side = 0;
  for (int iteration = 0; iteration < 200; ++iteration) {
    double s = (lo * f_hi - hi * f_lo) / (f_hi - f_lo);
    if (!(s > lo && s < hi) || iteration % 3 == 2) s = 0.5 * (lo + hi);  // a bisection every third step
    if (!(s > lo && s < hi)) break;                                      // adjacent doubles
    const double f = evaluate_bezier(b, n, s);
    if (f == 0.0) return s;
    if ((f < 0) == (f_lo < 0)) {
      lo = s;
      f_lo = f;
      if (side == -1) f_hi *= 0.5;
      side = -1;
    } else {
      hi = s;
      f_hi = f;
      if (side == 1) f_lo *= 0.5;
      side = 1;
    }
  }
  return std::abs(f_lo) <= std::abs(f_hi) ? lo : hi;
}

// The roots of p (degree n, not zero) in [0, 1], sorted, each once.
std::vector<double> bezier_roots(const Bezier& b, int n) {
  std::vector<double> roots;
  if (n == 0) return roots;
  const double zero = zero_level(b, n);
  // Critical points: the derivative's roots, n (b_{i+1} - b_i) one degree down.
  std::vector<double> points{0.0};
  if (n >= 2) {
    Bezier slope{};
    for (int i = 0; i < n; ++i) slope[i] = n * (b[i + 1] - b[i]);
    for (double s : bezier_roots(slope, n - 1)) {
      if (s > points.back() && s < 1.0) points.push_back(s);
    }
  }
  points.push_back(1.0);
  std::vector<double> values(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    values[i] = evaluate_bezier(b, n, points[i]);
    if (std::abs(values[i]) <= zero) values[i] = 0.0;  // touches zero: a root (of any multiplicity)
  }
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (values[i] == 0.0) {
      roots.push_back(points[i]);
    } else if (i + 1 < points.size() && values[i + 1] != 0.0 && (values[i] < 0) != (values[i + 1] < 0)) {
      roots.push_back(refine(b, n, points[i], points[i + 1], values[i]));
    }
  }
  return roots;
}

// The Bezier coefficients of span j's piece of component k, less `value`: the blossom of the
// piece at (l_j, .., l_j, l_{j+1}, .., l_{j+1}), de Boor's triangle with one argument a level.
Bezier span_bezier(const Spline& spline, std::size_t j, std::size_t k, double value) {
  const int n = spline.degree();
  const std::span<const double> l = spline.knots();
  const std::span<const double> c = spline.coefficients();
  const std::size_t d = spline.dimension();
  Bezier b{};
  for (int i = 0; i <= n; ++i) {
    Bezier w{};
    for (int r = 0; r <= n; ++r) w[r] = c[(j - n + r) * d + k] - value;
    for (int level = 1; level <= n; ++level) {
      const double u = level <= n - i ? l[j] : l[j + 1];
      for (int r = n; r >= level; --r) {
        const double left = l[j - n + r], right = l[j + r - level + 1];
        const double alpha = (u - left) / (right - left);
        w[r] = (1.0 - alpha) * w[r - 1] + alpha * w[r];
      }
    }
    b[i] = w[n];
  }
  return b;
}

// Adds [begin, end] to sorted roots, merging it with an interval or point it touches (to
// `tolerance`: a root on a knot, found from both of its spans).
void add_root(std::vector<Spline::Root>& roots, double begin, double end, double tolerance) {
  if (!roots.empty() && begin <= roots.back().end + tolerance) {
    roots.back().end = std::max(roots.back().end, end);
    return;
  }
  roots.push_back({begin, end});
}

}  // namespace

std::vector<Spline::Root> Spline::roots(double value, std::size_t component,
                                        std::optional<std::pair<double, double>> range) const {
  if (component >= dimension_) {
    throw Error(ErrorKind::parameter, "component " + std::to_string(component + 1) + " is out of range 1.." +
                                          std::to_string(dimension_));
  }
  if (!std::isfinite(value)) throw Error(ErrorKind::parameter, "the value " + format_number(value) + " is not finite");
  const double t0 = domain_begin(), tm = domain_end();
  const auto [from, to] = range.value_or(std::pair{t0, tm});
  if (!(from >= t0 && to <= tm && from <= to)) {
    throw Error(ErrorKind::domain, "the range [" + format_number(from) + ", " + format_number(to) +
                                       "] is not an interval inside the domain [" + format_number(t0) + ", " +
                                       format_number(tm) + "]");
  }
  const auto n = static_cast<std::size_t>(degree_);
  const std::span<const double> l = knots_;
  const std::size_t d = dimension_;
  // The real spans that meet [from, to].
  std::size_t j = n + static_cast<std::size_t>(std::upper_bound(l.begin() + static_cast<std::ptrdiff_t>(n + 1),
                                                                l.end() - static_cast<std::ptrdiff_t>(n + 1), from) -
                                               (l.begin() + static_cast<std::ptrdiff_t>(n + 1)));
  const double tolerance = 4.0 * epsilon * (std::max(std::abs(t0), std::abs(tm)) + (tm - t0));
  std::vector<Root> roots;
  for (; j < n + intervals() && l[j] <= to; ++j) {
    const double* c = coefficients_.data() + (j - n) * d + component;
    double lowest = INFINITY, highest = -INFINITY, size = std::abs(value);
    for (std::size_t r = 0; r <= n; ++r) {
      lowest = std::min(lowest, c[r * d] - value);
      highest = std::max(highest, c[r * d] - value);
      size = std::max(size, std::abs(c[r * d]));
    }
    if (lowest > 0.0 || highest < 0.0) continue;  // the piece lies in its coefficients' hull
    const double width = l[j + 1] - l[j];
    const double lo = std::max(from, l[j]), hi = std::min(to, l[j + 1]);
    if (std::max(-lowest, highest) <= 16.0 * (n + 1) * epsilon * size) {  // the value itself, to rounding
      add_root(roots, lo, hi, tolerance);
      continue;
    }
    const Bezier b = span_bezier(*this, j, component, value);
    for (double s : bezier_roots(b, degree_)) {
      const double t = s >= 1.0 ? l[j + 1] : std::min(l[j] + s * width, l[j + 1]);
      if (t >= lo && t <= hi) add_root(roots, t, t, tolerance);
    }
  }
  return roots;
}

}  // namespace bspline
