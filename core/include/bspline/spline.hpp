// The interpolating spline f(t) = sum_j c_j N_j^n(t) and its evaluation (seed, "Computing the
// interpolating Bspline function"): find the span, run the basis triangle, sum n + 1 terms.
#pragma once

#include <cstddef>
#include <optional>
#include <span>
#include <string_view>
#include <utility>
#include <vector>

#include "bspline/boundary.hpp"
#include "bspline/detail/memory.hpp"

namespace bspline {

// What evaluation does with t outside the domain [t_0, t_m].
enum class Extrapolation {
  extend,    // continue the end polynomial piece (default for open splines)
  clamp,     // evaluate at the nearest end of the domain
  nan,       // NaN in every component
  error,     // refuse the whole call (Error(domain) naming the first such t)
  periodic,  // wrap into the domain by the period (default for periodic splines)
};

// Throws Error(domain) naming the first t outside [a, b] (or NaN) and its index; the check of
// Extrapolation::error, shared by every evaluator.
void require_inside(std::span<const double> t, double a, double b);

// What a request to sample a spline is checked against: its domain [t_0, t_m] and whether it
// is periodic.
struct SamplingDomain {
  double begin = 0, end = 1;
  bool periodic = false;
};

// The one check of a sampling request, shared by the CPU and the Vulkan evaluators: derivative
// order >= 0, periodic extrapolation only of a periodic spline, and under Extrapolation::error
// every t inside the domain (t: the samples, or the two ends of a grid). Returns the mode,
// `mode` or the domain's default. Throws Error(parameter), or Error(domain) naming the first t
// outside (or NaN) and its index.
Extrapolation check_sampling(const SamplingDomain& domain, int order, std::optional<Extrapolation> mode,
                             std::span<const double> t);

// Parses "extend" | "clamp" | "nan" | "error" | "periodic"; throws Error(parameter) otherwise.
Extrapolation parse_extrapolation(std::string_view name);
std::string_view to_string(Extrapolation mode);

namespace detail {
// The tag of Spline's constructor for parts the core has just computed and checked itself.
struct Checked {
  explicit Checked() = default;
};
}  // namespace detail

class Spline {
 public:
  // Takes a spline's parts (degree 0..max_degree: degree 0, piecewise constant, is what
  // derivative(n) makes; fits start at 1): knots lambda_0..lambda_{m+2n}, strictly increasing and finite;
  // coefficients row-major, (m + n) rows of `dimension` finite values; for a periodic spline
  // the last n rows repeat the first n. `boundary` records how it was made.
  // Throws Error(parameter) for a degree out of 0..max_degree or a zero dimension, and
  // Error(data) for any inconsistent or non-finite part, naming it.
  Spline(int degree, std::size_t dimension, std::span<const double> knots, std::span<const double> coefficients,
         Boundary boundary);
  // The same, taking over arrays in the core's own storage (no copy).
  Spline(int degree, std::size_t dimension, detail::Vector<double>&& knots, detail::Vector<double>&& coefficients,
         Boundary boundary);
  // The same for parts that interpolate() has computed and checked: validation happens once, at
  // the public entry point, so they are not scanned again (asserted in debug builds).
  Spline(detail::Checked, int degree, std::size_t dimension, detail::Vector<double>&& knots,
         detail::Vector<double>&& coefficients, Boundary boundary);

  int degree() const noexcept { return degree_; }
  std::size_t dimension() const noexcept { return dimension_; }
  bool periodic() const noexcept { return boundary_.kind == Boundary::Kind::periodic; }
  const Boundary& boundary() const noexcept { return boundary_; }
  std::span<const double> knots() const noexcept { return knots_; }
  std::span<const double> coefficients() const noexcept { return coefficients_; }
  std::size_t intervals() const noexcept { return knots_.size() - 2 * static_cast<std::size_t>(degree_) - 1; }
  std::size_t coefficient_count() const noexcept { return intervals() + static_cast<std::size_t>(degree_); }
  double domain_begin() const noexcept { return knots_[static_cast<std::size_t>(degree_)]; }
  double domain_end() const noexcept { return knots_[knots_.size() - 1 - static_cast<std::size_t>(degree_)]; }
  Extrapolation default_extrapolation() const noexcept {
    return periodic() ? Extrapolation::periodic : Extrapolation::extend;
  }
  SamplingDomain sampling_domain() const noexcept { return {domain_begin(), domain_end(), periodic()}; }

  // Writes d^order f / dt^order at every t into out (t.size() rows of dimension() values,
  // row-major). Orders above the degree give 0. A periodic spline at t_m takes its value at
  // t_0. Any order of t; sorted t costs O(1) per sample. Runs on up to `threads` threads (0:
  // one per hardware thread; 1: the caller's alone), splitting t into pieces of tens of
  // thousands of samples (fewer samples run on the caller's thread): every sample's value is
  // the same bits whatever the thread count. Throws Error(parameter) for order < 0, a wrong out
  // size, or periodic extrapolation of an open spline; Error(domain) under
  // Extrapolation::error if some t is outside the domain or NaN (nothing is written then).
  void evaluate(std::span<const double> t, std::span<double> out, int order = 0,
                std::optional<Extrapolation> mode = {}, unsigned threads = 0) const;

  // Samples first .. first + rows - 1 of the uniform grid of `total` samples over [a, b]
  // (bspline/grid.hpp's rule, numpy.linspace's), rows = out.size() / dimension(), into out:
  // the values evaluate() gives at those positions, bit for bit, without an array of them.
  // Threads as for evaluate(). Throws what evaluate() throws (under Extrapolation::error, for
  // a or b outside the domain), and Error(parameter) for a non-finite a or b, first + rows >
  // total, or an out size that is not a multiple of dimension().
  void evaluate_grid(std::size_t total, double a, double b, std::size_t first, std::span<double> out, int order = 0,
                     std::optional<Extrapolation> mode = {}, unsigned threads = 0) const;

  // One t; returns dimension() values.
  std::vector<double> evaluate(double t, int order = 0, std::optional<Extrapolation> mode = {}) const;

  // Calculus (SciPy's BSpline.derivative / antiderivative / integrate / PPoly.roots), in
  // core/src/derivative.cpp, integral.cpp and roots.cpp.

  // d^k f / dt^k as a spline: degree n - k over lambda_k .. lambda_{m+2n-k}, the coefficients of
  // the derivative recurrence (bspline/derivative.hpp). A periodic spline's is periodic; an open
  // one's boundary is Boundary::open(). Evaluating it equals evaluate(t, k) up to rounding.
  // Throws Error(parameter) for k < 0 or k > degree().
  Spline derivative(int k = 1) const;

  // The k-th antiderivative: degree n + k, zero at t_0 (and its derivatives of order 1..k-1
  // there too), whose k-th derivative is this spline on the domain and on its extension
  // (Extrapolation::extend: the end pieces integrated). One knot is added at each end per order
  // (the seed's extension rule). The result is open (Boundary::open()), also for a periodic
  // spline: its antiderivative grows by the integral over a period each period, so it is
  // periodic only where that is zero; evaluated outside the domain it extends its end pieces.
  // Throws Error(parameter) for k < 0 or a degree n + k above max_degree.
  Spline antiderivative(int k = 1) const;

  // The integral of each component over [a, b] (b < a: the negative of [b, a]), exact up to
  // rounding: Gauss-Legendre on every knot span, compensated sums. Outside the domain the
  // extrapolation rule (default: default_extrapolation()): extend integrates the end pieces,
  // clamp the end values, periodic whole periods and the rest, nan gives NaN for any part
  // outside, error refuses. Throws Error(parameter) for a non-finite a or b or periodic of an
  // open spline, Error(domain) under Extrapolation::error for [a, b] not inside the domain.
  std::vector<double> integral(double a, double b, std::optional<Extrapolation> mode = {}) const;

  // Where component `component` equals `value` on [begin, end] (default: the domain), sorted:
  // isolated roots (begin == end), each once whatever its multiplicity (a root on a knot, or of
  // even multiplicity, included), and intervals where the spline equals the value identically
  // (whole knot spans, merged). Simple roots to about 1e-15 of the domain's length.
  // Throws Error(parameter) for a component out of range or a non-finite value, Error(domain)
  // for a range not inside the domain or with end < begin.
  struct Root {
    double begin = 0, end = 0;
    bool operator==(const Root&) const = default;
  };
  std::vector<Root> roots(double value = 0.0, std::size_t component = 0,
                          std::optional<std::pair<double, double>> range = {}) const;

 private:
  int degree_;
  std::size_t dimension_;
  void validate() const;

  detail::Vector<double> knots_;
  detail::Vector<double> coefficients_;
  Boundary boundary_;
};

}  // namespace bspline
