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
#include "vector_clones.hpp"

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

namespace {

struct EvaluationJob {
  std::span<const double> knots;
  const double* coefficients;
  std::size_t dimension;
  int degree, order;
  Extrapolation how;
  double a, b;  // the domain
  bool periodic;
  std::size_t intervals;
};

// Samples evaluated side by side: one SIMD vector of doubles (AVX2's width; two SSE2 registers on
// the baseline build). The lanes of a block share one knot span.
constexpr std::size_t block_lanes = 4;
using Block = double __attribute__((vector_size(block_lanes * sizeof(double))));

// Writes f at samples x[0..count) of span j into value[0..count * d), block_lanes at a time:
// the run of sorted samples that one knot interval holds shares its knots, reciprocals and
// coefficients, so a block costs what one sample costs. Each lane gets exactly the value that
// basis_functions() of one double gives it. Preconditions: count >= 1, and those of
// basis_functions.
template <int FixedDegree>
BSPLINE_VECTOR_CLONES void evaluate_run(const EvaluationJob& job, std::size_t j, const SpanReciprocals& inverse,
                                        const double* x, std::size_t count, double* value) {
  const int n = FixedDegree > 0 ? FixedDegree : job.degree;
  const std::size_t d = job.dimension;
  const auto level_of = [&](int p) { return inverse.data() + static_cast<std::size_t>(p * (p - 1) / 2); };
  const double* cj = job.coefficients + (j - static_cast<std::size_t>(n)) * d;
  std::array<Block, max_degree + 1> N;
  for (std::size_t first = 0; first < count; first += block_lanes) {
    const std::size_t lanes = std::min(block_lanes, count - first);
    Block t;
    for (std::size_t l = 0; l < block_lanes; ++l) t[l] = x[first + (l < lanes ? l : 0)];  // spare lanes: a copy
    basis_functions_with<FixedDegree>(job.knots, n, j, level_of, t, job.order, std::span<Block>(N));
    for (std::size_t k = 0; k < d; ++k) {
      Block sum{};
      for (int r = 0; r <= n; ++r) sum += cj[static_cast<std::size_t>(r) * d + k] * N[static_cast<std::size_t>(r)];
      for (std::size_t l = 0; l < lanes; ++l) value[(first + l) * d + k] = sum[l];
    }
  }
}

constexpr std::size_t prefetch_distance = 8;  // samples; about the cache misses one sample's work covers

// The evaluation loop: the extrapolation rule and the span search for one sample, then
// evaluate_run() for it and the samples after it that lie in the same knot interval.
// FixedDegree > 0 is the degree known at compile time (0: any), as in the shader.
template <int FixedDegree>
void evaluate_samples(const EvaluationJob& job, std::span<const double> t, std::span<double> out) {
  const int n = FixedDegree > 0 ? FixedDegree : job.degree;
  const std::size_t d = job.dimension;
  const double a = job.a;
  const double b = job.b;
  const double period = b - a;
  const std::span<const double> knots = job.knots;
  SpanReciprocals inverse{};
  const auto first_span = static_cast<std::size_t>(n);
  const std::size_t last_span = knots.size() - first_span - 2;
  // Where the previous sample's span does not hold t, start from where t would lie if the knots
  // were uniform: exact for even spacing, a few gallops away for moderately uneven spacing.
  const double spans_per_unit = static_cast<double>(job.intervals) / period;
  const double top = static_cast<double>(last_span - first_span);
  const auto uniform_guess = [&](double x) {  // clamped before the conversion: t may be huge or inf
    const double guess = (x - a) * spans_per_unit;
    return guess > 0 ? first_span + static_cast<std::size_t>(std::min(guess, top)) : first_span;
  };
  std::size_t hint = first_span;
  std::size_t cached_span = knots.size();  // the span whose reciprocals `inverse` holds
  for (std::size_t i = 0; i < t.size();) {
    if (i + prefetch_distance < t.size()) {
      // Unsorted samples jump: ask for the memory of a later one's likely span now, so that its
      // cache misses overlap this sample's work instead of following it.
      const std::size_t ahead = uniform_guess(t[i + prefetch_distance]);
      __builtin_prefetch(knots.data() + ahead);
      __builtin_prefetch(job.coefficients + (ahead - first_span) * d);
    }
    double x = t[i];
    double* value = out.data() + i * d;
    if (!(x >= a && x <= b)) {  // outside, or NaN
      if (job.how == Extrapolation::nan) {
        std::fill(value, value + d, std::numeric_limits<double>::quiet_NaN());
        ++i;
        continue;
      }
      if (job.how == Extrapolation::clamp) {
        x = x < a ? a : (x > b ? b : x);
      } else if (job.how == Extrapolation::periodic) {
        x = a + std::fmod(x - a, period);
        if (x < a) x += period;
      }
    }
    if (job.order > n) {  // above the degree: zero (outside, after the extrapolation rule)
      std::fill(value, value + d, 0.0);
      ++i;
      continue;
    }
    if (x == b && job.periodic) x = a;  // exact periodicity: the seam's knots carry rounding of + P
    // (hint + 2 is a knot for degrees >= 1; degree 0 has no knot past t_m)
    if (!(x >= knots[hint] && x < knots[std::min(hint + 2, knots.size() - 1)])) hint = uniform_guess(x);
    const std::size_t j = find_span(knots, n, x, hint);
    hint = j;
    update_span_reciprocals<FixedDegree>(knots, n, j, cached_span, inverse);
    // Knot interval j lies inside [a, b], so the raw samples after t[i] that it holds need no
    // extrapolation rule and share its span (one, where the rule moved t[i]).
    const bool moved = !(x == t[i]);
    std::size_t end = i + 1;
    while (!moved && end < t.size() && t[end] >= knots[j] && t[end] < knots[j + 1]) ++end;
    evaluate_run<FixedDegree>(job, j, inverse, moved ? &x : t.data() + i, end - i, value);
    i = end;
  }
}

}  // namespace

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

}  // namespace

void Spline::evaluate(std::span<const double> t, std::span<double> out, int order, std::optional<Extrapolation> mode,
                      unsigned threads) const {
  if (out.size() != t.size() * dimension_) {
    throw Error(ErrorKind::parameter, "output holds " + std::to_string(out.size()) + " values, " +
                                          std::to_string(t.size() * dimension_) + " needed");
  }
  const Extrapolation how = check_sampling(sampling_domain(), order, mode, t);
  const std::size_t d = dimension_;
  const EvaluationJob job{knots_,       coefficients_.data(), d, degree_, order, how, domain_begin(), domain_end(),
                          periodic(), intervals()};
  with_fixed_degree(degree_, [&]<int Degree>() {
    parallel_for(t.size(), thread_grain, threads, [&](std::size_t begin, std::size_t end) {
      evaluate_samples<Degree>(job, t.subspan(begin, end - begin), out.subspan(begin * d, (end - begin) * d));
    });
  });
}

void Spline::evaluate_grid(std::size_t total, double a, double b, std::size_t first, std::span<double> out, int order,
                           std::optional<Extrapolation> mode, unsigned threads) const {
  const std::size_t d = dimension_;
  const std::size_t rows = out.size() / d;
  if (rows * d != out.size() || first > total || rows > total - first) {
    throw Error(ErrorKind::parameter, "output holds " + std::to_string(out.size()) + " values: not whole rows of " +
                                          std::to_string(d) + " for samples " + std::to_string(first) + ".. of a grid of " +
                                          std::to_string(total));
  }
  if (!std::isfinite(a) || !std::isfinite(b)) {
    throw Error(ErrorKind::parameter, "grid [" + format_number(a) + ", " + format_number(b) + "] is not finite");
  }
  const double ends[2] = {a, b};
  const Extrapolation how = check_sampling(sampling_domain(), order, mode, ends);
  const EvaluationJob job{knots_,       coefficients_.data(), d, degree_, order, how, domain_begin(), domain_end(),
                          periodic(), intervals()};
  with_fixed_degree(degree_, [&]<int Degree>() {
    parallel_for(rows, thread_grain, threads, [&](std::size_t begin, std::size_t end) {
      constexpr std::size_t block = 2048;  // positions made at a time: they stay in the L1 cache
      std::array<double, block> t;
      for (std::size_t i = begin; i < end; i += block) {
        const std::span<double> at(t.data(), std::min(block, end - i));
        grid_positions(first + i, total, a, b, at);
        evaluate_samples<Degree>(job, at, out.subspan(i * d, at.size() * d));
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
