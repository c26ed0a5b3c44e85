// Spline::roots: span by span, the spans whose coefficients (the convex hull of the piece) all
// lie on one side of the value are skipped; the others are turned into Bezier form (the
// blossom at the span's ends); one sign change among the Bezier coefficients brackets one
// root by the span's ends, otherwise the roots are isolated between the critical points (the
// derivative's roots, found the same way one degree down); each is refined by regula falsi
// (Illinois). A critical point where the polynomial vanishes to rounding is a root of even
// multiplicity; a span whose coefficients all equal the value to rounding is an interval.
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
template <int N>
double evaluate_bezier(const Bezier& b, int degree, double s) {
  const int n = N > 0 ? N : degree;
  Bezier w;
  std::copy_n(b.begin(), n + 1, w.begin());
  for (int level = 1; level <= n; ++level) {
    for (int i = 0; i + level <= n; ++i) w[i] = (1.0 - s) * w[i] + s * w[i + 1];
  }
  return w[0];
}

// What counts as zero for p: a few roundings of its coefficients' size.
template <int N>
double zero_level(const Bezier& b, int degree) {
  const int n = N > 0 ? N : degree;
  double size = 0.0;
  for (int i = 0; i <= n; ++i) size = std::max(size, std::abs(b[i]));
  return 16.0 * (n + 1) * epsilon * size;
}

// The root of p in (lo, hi), where p(lo) and p(hi) differ in sign: regula falsi with the
// Illinois rule (superlinear, and the bracket always holds the root), until p is zero to rounding (`zero`: nearer
// steps would follow rounding noise) or the bracket is two adjacent doubles.
template <int N>
double refine(const Bezier& b, int n, double lo, double hi, double p_lo, double p_hi, double zero) {
  double f_lo = p_lo, f_hi = p_hi;
  int side = 0;
  for (int iteration = 0; iteration < 200; ++iteration) {
    double s = (lo * f_hi - hi * f_lo) / (f_hi - f_lo);
    if (!(s > lo && s < hi)) s = 0.5 * (lo + hi);
    if (!(s > lo && s < hi)) break;                                      // adjacent doubles
    const double f = evaluate_bezier<N>(b, n, s);
    if (std::abs(f) <= zero) return s;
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

// At most n roots in [0, 1], sorted, each once.
struct BezierRoots {
  std::array<double, max_degree + 1> at{};
  int count = 0;
};

// The roots of p (degree n, not zero) in [0, 1]. N: n fixed at compile time (0: not), so that
// the cubic's loops unroll.
template <int N>
BezierRoots bezier_roots(const Bezier& b, int degree) {
  const int n = N > 0 ? N : degree;
  BezierRoots roots;
  if (n == 0) return roots;
  const double zero = zero_level<N>(b, n);
  // One sign change among the coefficients and none at the ends: exactly one simple root in
  // (0, 1) (Descartes' rule for the Bernstein basis), bracketed by the ends themselves.
  int changes = 0;
  double smallest = std::abs(b[0]);
  for (int i = 1; i <= n; ++i) {
    changes += (b[i] < 0) != (b[i - 1] < 0) && b[i] != 0.0 ? 1 : 0;
    smallest = std::min(smallest, std::abs(b[i]));
  }
  if (changes == 0 && smallest > zero) return roots;  // p lies in its coefficients' hull, off zero
  if (changes == 1 && std::abs(b[0]) > zero && std::abs(b[n]) > zero && std::count(b.begin(), b.begin() + n + 1, 0.0) == 0) {
    roots.at[roots.count++] = refine<N>(b, n, 0.0, 1.0, b[0], b[n], zero / 64);
    return roots;
  }
  // Critical points: the derivative's roots, n (b_{i+1} - b_i) one degree down; between two
  // of them p is monotone.
  std::array<double, max_degree + 2> points{};
  int count = 0;
  points[count++] = 0.0;
  if (n >= 2) {
    Bezier slope{};
    for (int i = 0; i < n; ++i) slope[i] = n * (b[i + 1] - b[i]);
    const BezierRoots critical = bezier_roots<(N > 1 ? N - 1 : 0)>(slope, n - 1);
    for (int i = 0; i < critical.count; ++i) {
      if (critical.at[i] > points[count - 1] && critical.at[i] < 1.0) points[count++] = critical.at[i];
    }
  }
  points[count++] = 1.0;
  std::array<double, max_degree + 2> values{};
  for (int i = 0; i < count; ++i) {
    values[i] = evaluate_bezier<N>(b, n, points[i]);
    if (std::abs(values[i]) <= zero) values[i] = 0.0;  // touches zero: a root (of any multiplicity)
  }
  for (int i = 0; i < count; ++i) {
    if (values[i] == 0.0) {
      roots.at[roots.count++] = points[i];
    } else if (i + 1 < count && values[i + 1] != 0.0 && (values[i] < 0) != (values[i + 1] < 0)) {
      roots.at[roots.count++] = refine<N>(b, n, points[i], points[i + 1], values[i], values[i + 1], zero / 64);
    }
  }
  return roots;
}

// The Bezier coefficients of span j's piece of component k, less `value`: b_i is the blossom of
// the piece at (l_j (n - i times), l_{j+1} (i times)), de Boor's triangle with one argument a
// level. The triangles share their first levels: the states after levels with l_j are kept,
// and each b_i continues from its own with l_{j+1}.
template <int N>
Bezier span_bezier(const Spline& spline, std::size_t j, std::size_t k, double value) {
  const int n = N > 0 ? N : spline.degree();
  const std::span<const double> l = spline.knots();
  const std::span<const double> c = spline.coefficients();
  const std::size_t d = spline.dimension();
  constexpr int size = max_degree + 1;
  // alpha(u) = (u - l_{j-n+r}) / (l_{j+r-level+1} - l_{j-n+r}) of level `level`, u = l_j, l_{j+1}.
  std::array<double, size * size> at_left, at_right;  // (only the entries set below are read)
  for (int level = 1; level <= n; ++level) {
    for (int r = level; r <= n; ++r) {
      const double base = l[j - n + r];
      const double inverse = 1.0 / (l[j + r - level + 1] - base);
      at_left[level * size + r] = (l[j] - base) * inverse;
      at_right[level * size + r] = (l[j + 1] - base) * inverse;
    }
  }
  Bezier w{};
  for (int r = 0; r <= n; ++r) w[r] = c[(j - n + r) * d + k] - value;
  Bezier b{};
  for (int left = 0;; ++left) {  // w: after `left` levels with l_j
    // b_{n - left}: the remaining levels with l_{j+1}.
    Bezier v = w;
    for (int level = left + 1; level <= n; ++level) {
      for (int r = n; r >= level; --r) {
        const double alpha = at_right[level * size + r];
        v[r] = (1.0 - alpha) * v[r - 1] + alpha * v[r];
      }
    }
    b[n - left] = v[n];
    if (left == n) break;
    for (int r = n; r >= left + 1; --r) {
      const double alpha = at_left[(left + 1) * size + r];
      w[r] = (1.0 - alpha) * w[r - 1] + alpha * w[r];
    }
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

// The roots in [from, to], span by span (N: the degree fixed at compile time, or 0).
template <int N>
void span_roots(const Spline& spline, double value, std::size_t component, double from, double to,
                std::vector<Spline::Root>& roots) {
  const auto n = static_cast<std::size_t>(N > 0 ? N : spline.degree());
  const std::span<const double> l = spline.knots();
  const std::size_t d = spline.dimension();
  const double t0 = spline.domain_begin(), tm = spline.domain_end();
  // The real spans that meet [from, to].
  std::size_t j = n + static_cast<std::size_t>(std::upper_bound(l.begin() + static_cast<std::ptrdiff_t>(n + 1),
                                                                l.end() - static_cast<std::ptrdiff_t>(n + 1), from) -
                                               (l.begin() + static_cast<std::ptrdiff_t>(n + 1)));
  const double tolerance = 4.0 * epsilon * (std::max(std::abs(t0), std::abs(tm)) + (tm - t0));
  for (; j < n + spline.intervals() && l[j] <= to; ++j) {
    const double* c = spline.coefficients().data() + (j - n) * d + component;
    double lowest = INFINITY, highest = -INFINITY, size = std::abs(value);
    for (std::size_t r = 0; r <= n; ++r) {
      lowest = std::min(lowest, c[r * d] - value);
      highest = std::max(highest, c[r * d] - value);
      size = std::max(size, std::abs(c[r * d]));
    }
    if (lowest > 0.0 || highest < 0.0) continue;  // the piece lies in its coefficients' hull
    const double width = l[j + 1] - l[j];
    const double lo = std::max(from, l[j]), hi = std::min(to, l[j + 1]);
    if (std::max(-lowest, highest) <= 16.0 * static_cast<double>(n + 1) * epsilon * size) {  // the value, to rounding
      add_root(roots, lo, hi, tolerance);
      continue;
    }
    const BezierRoots found = bezier_roots<N>(span_bezier<N>(spline, j, component, value), static_cast<int>(n));
    for (int i = 0; i < found.count; ++i) {
      const double s = found.at[i];
      const double t = s >= 1.0 ? l[j + 1] : std::min(l[j] + s * width, l[j + 1]);
      if (t >= lo && t <= hi) add_root(roots, t, t, tolerance);
    }
  }
}

}  // namespace

std::vector<Spline::Root> Spline::roots(double value, std::size_t component,
                                        std::optional<std::pair<double, double>> range) const {
  if (component >= dimension_) {
    throw Error(ErrorKind::parameter, "component index " + std::to_string(component) + " is out of range 0.." +
                                          std::to_string(dimension_ - 1));
  }
  if (!std::isfinite(value)) throw Error(ErrorKind::parameter, "the value " + format_number(value) + " is not finite");
  const double t0 = domain_begin(), tm = domain_end();
  const auto [from, to] = range.value_or(std::pair{t0, tm});
  if (!(from >= t0 && to <= tm && from <= to)) {
    throw Error(ErrorKind::domain, "the range [" + format_number(from) + ", " + format_number(to) +
                                       "] is not an interval inside the domain [" + format_number(t0) + ", " +
                                       format_number(tm) + "]");
  }
  std::vector<Root> roots;
  with_fixed_degree(degree_, [&]<int N>() { span_roots<N>(*this, value, component, from, to, roots); });
  return roots;
}

}  // namespace bspline
