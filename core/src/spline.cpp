#include "bspline/spline.hpp"

#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>
#include <limits>
#include <string>
#include <utility>

#include "array_scan.hpp"
#include "bspline/basis.hpp"
#include "bspline/error.hpp"
#include "bspline/grid.hpp"
#include "bspline/knots.hpp"
#include "bspline/parallel.hpp"
#include "bspline/span.hpp"
#include "evaluation.hpp"

namespace bspline {

void require_inside(std::span<const double> t, double a, double b) {
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (!(t[i] >= a && t[i] <= b)) {
      throw Error(ErrorKind::domain,
                  "t = " + format_number(t[i]) + " (sample " + std::to_string(i) + ") is outside the domain [" +
                      format_number(a) + ", " + format_number(b) + "]",
                  i);
    }
  }
}

Extrapolation check_sampling(const SamplingDomain& domain, int order, std::optional<Extrapolation> mode,
                             std::span<const double> t) {
  if (order < 0) throw Error(ErrorKind::parameter, "derivative order " + std::to_string(order) + " is negative");
  const Extrapolation how = mode.value_or(domain.periodic ? Extrapolation::periodic : Extrapolation::extend);
  if (how == Extrapolation::periodic && !domain.periodic) {
    throw Error(ErrorKind::parameter, "periodic extrapolation needs a periodic spline");
  }
  if (how == Extrapolation::error) require_inside(t, domain.begin, domain.end);
  return how;
}

Extrapolation parse_extrapolation(std::string_view name) {
  for (Extrapolation mode : {Extrapolation::extend, Extrapolation::clamp, Extrapolation::nan, Extrapolation::error,
                             Extrapolation::periodic}) {
    if (name == to_string(mode)) return mode;
  }
  throw Error(ErrorKind::parameter, "unknown extrapolation mode '" + std::string(name) +
                                        "' (expected extend, clamp, nan, error or periodic)");
}

std::string_view to_string(Extrapolation mode) {
  switch (mode) {
    case Extrapolation::extend:
      return "extend";
    case Extrapolation::clamp:
      return "clamp";
    case Extrapolation::nan:
      return "nan";
    case Extrapolation::error:
      return "error";
    case Extrapolation::periodic:
      return "periodic";
  }
  return "?";
}

Spline::Spline(int degree, std::size_t dimension, std::span<const double> knots, std::span<const double> coefficients,
               Boundary boundary)
    : Spline(degree, dimension, detail::Vector<double>(knots.begin(), knots.end()),
             detail::Vector<double>(coefficients.begin(), coefficients.end()), std::move(boundary)) {}

Spline::Spline(int degree, std::size_t dimension, detail::Vector<double>&& knots, detail::Vector<double>&& coefficients,
               Boundary boundary)
    : degree_(degree),
      dimension_(dimension),
      knots_(std::move(knots)),
      coefficients_(std::move(coefficients)),
      boundary_(std::move(boundary)) {
  validate();
}

Spline::Spline(detail::Checked, int degree, std::size_t dimension, detail::Vector<double>&& knots,
               detail::Vector<double>&& coefficients, Boundary boundary)
    : degree_(degree),
      dimension_(dimension),
      knots_(std::move(knots)),
      coefficients_(std::move(coefficients)),
      boundary_(std::move(boundary)) {
  assert((validate(), true));
}

void Spline::validate() const {
  if (degree_ < 0 || degree_ > max_degree) {
    throw Error(ErrorKind::parameter,
                "degree " + std::to_string(degree_) + " is out of range 0.." + std::to_string(max_degree));
  }
  if (dimension_ == 0) throw Error(ErrorKind::parameter, "the dimension must be at least 1");
  const auto n = static_cast<std::size_t>(degree_);
  if (knots_.size() < 2 * n + 2) {
    throw Error(ErrorKind::data, "a degree-" + std::to_string(degree_) + " spline needs at least " +
                                     std::to_string(2 * n + 2) + " knots, got " + std::to_string(knots_.size()));
  }
  // Increasing with finite ends is increasing and finite (a NaN fails a comparison).
  const bool knots_fine = std::isfinite(knots_.front()) && std::isfinite(knots_.back()) &&
                          gaps_at_least(knots_, std::numeric_limits<double>::denorm_min());
  for (std::size_t i = 0; i < (knots_fine ? 0 : knots_.size()); ++i) {  // only to name what is wrong
    if (!std::isfinite(knots_[i])) {
      throw Error(ErrorKind::data, "knot " + std::to_string(i) + " = " + format_number(knots_[i]) + " is not finite",
                  i);
    }
    if (i > 0 && !(knots_[i] > knots_[i - 1])) {
      throw Error(ErrorKind::data,
                  "knot " + std::to_string(i) + " = " + format_number(knots_[i]) + " is not greater than knot " +
                      std::to_string(i - 1) + " = " + format_number(knots_[i - 1]) + " (knots must increase)",
                  i);
    }
  }
  const std::size_t rows = knots_.size() - n - 1;
  if (coefficients_.size() != rows * dimension_) {
    throw Error(ErrorKind::data, std::to_string(knots_.size()) + " knots of degree " + std::to_string(degree_) +
                                     " need " + std::to_string(rows) + " coefficients of dimension " +
                                     std::to_string(dimension_) + ", got " + std::to_string(coefficients_.size()) +
                                     " values");
  }
  const bool coefficients_fine = scan_magnitudes(coefficients_).all_finite;
  for (std::size_t i = 0; i < (coefficients_fine ? 0 : coefficients_.size()); ++i) {
    if (!std::isfinite(coefficients_[i])) {
      throw Error(ErrorKind::data,
                  "coefficient " + std::to_string(i / dimension_) + " component " + std::to_string(i % dimension_) +
                      " = " + format_number(coefficients_[i]) + " is not finite",
                  i / dimension_);
    }
  }
  if (periodic()) {
    const std::size_t m = intervals();
    for (std::size_t i = 0; i < n * dimension_; ++i) {
      const std::size_t wrapped = (i / dimension_) % m * dimension_ + i % dimension_;
      if (coefficients_[m * dimension_ + i] != coefficients_[wrapped]) {
        throw Error(ErrorKind::data,
                    "periodic spline: coefficient " + std::to_string(m + i / dimension_) + " must repeat coefficient " +
                        std::to_string(wrapped / dimension_),
                    m + i / dimension_);
      }
    }
    const std::vector<double> expected = make_knots(std::span<const double>(knots_).subspan(n, m + 1), degree_, true);
    if (!std::equal(expected.begin(), expected.end(), knots_.begin(), knots_.end())) {
      throw Error(ErrorKind::data, "periodic spline: the knots outside the domain are not its periodic extension");
    }
  }
}

namespace {

constexpr std::size_t thread_grain = std::size_t{1} << 15;  // samples: a piece's start-up is negligible

// What the evaluation loop reads of a spline, for one checked request.
evaluation::Job job_of(const Spline& s, int order, Extrapolation how) {
  return {s.knots(), s.coefficients().data(), s.dimension(),  s.degree(),   order,
          how,       s.domain_begin(),        s.domain_end(), s.periodic(), s.intervals()};
}

}  // namespace

void Spline::evaluate(std::span<const double> t, std::span<double> out, int order, std::optional<Extrapolation> mode,
                      unsigned threads) const {
  if (out.size() != t.size() * dimension_) {
    throw Error(ErrorKind::parameter, "output holds " + std::to_string(out.size()) + " values, " +
                                          std::to_string(t.size() * dimension_) + " needed");
  }
  const Extrapolation how = check_sampling(sampling_domain(), order, mode, t);
  const std::size_t d = dimension_;
  const evaluation::Job job = job_of(*this, order, how);
  with_fixed_degree(degree_, [&]<int Degree>() {
    parallel_for(t.size(), thread_grain, threads, [&](std::size_t begin, std::size_t end) {
      evaluation::evaluate_samples<Degree>(job, t.subspan(begin, end - begin),
                                           out.subspan(begin * d, (end - begin) * d));
    });
  });
}

void Spline::evaluate_grid(std::size_t total, double a, double b, std::size_t first, std::span<double> out, int order,
                           std::optional<Extrapolation> mode, unsigned threads) const {
  const std::size_t d = dimension_;
  const std::size_t rows = out.size() / d;
  if (rows * d != out.size() || first > total || rows > total - first) {
    throw Error(ErrorKind::parameter, "output holds " + std::to_string(out.size()) + " values: not whole rows of " +
                                          std::to_string(d) + " for samples " + std::to_string(first) +
                                          ".. of a grid of " + std::to_string(total));
  }
  if (!std::isfinite(a) || !std::isfinite(b)) {
    throw Error(ErrorKind::parameter, "grid [" + format_number(a) + ", " + format_number(b) + "] is not finite");
  }
  const double ends[2] = {a, b};
  const Extrapolation how = check_sampling(sampling_domain(), order, mode, ends);
  const evaluation::Job job = job_of(*this, order, how);
  with_fixed_degree(degree_, [&]<int Degree>() {
    parallel_for(rows, thread_grain, threads, [&](std::size_t begin, std::size_t end) {
      constexpr std::size_t block = 2048;  // positions made at a time: they stay in the L1 cache
      std::array<double, block> t;
      for (std::size_t i = begin; i < end; i += block) {
        const std::span<double> at(t.data(), std::min(block, end - i));
        grid_positions(first + i, total, a, b, at);
        evaluation::evaluate_samples<Degree>(job, at, out.subspan(i * d, at.size() * d));
      }
    });
  });
}

std::vector<double> Spline::evaluate(double t, int order, std::optional<Extrapolation> mode) const {
  std::vector<double> value(dimension_);
  evaluate(std::span<const double>(&t, 1), value, order, mode);
  return value;
}

}  // namespace bspline
