// float32 on the device against the exact spline (the spline's own double coefficients,
// evaluated in long double) at the same double t (a grid's: numpy.linspace's), relative to max
// |f^(k)| over the samples (per curve, all components). Degrees 1..7 within 2e-6 on ordinary,
// long, offset and tiny domains, uniform grids (past both ends, dense enough for the vec4
// blocks, and near the far end of a long domain) and explicit positions, in every extrapolation
// mode; degrees 8..15 within 2e-5 on the ordinary and the farthest domain, orders 0, 1 and n.
// The measured maxima are printed. The sanitizer build leaves the long domains and some degrees
// to the normal build (helpers::sanitizer_build, sweep_degrees).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "bspline/error.hpp"
#include "bspline/grid.hpp"
#include "bspline/interpolate.hpp"
#include "bspline/vulkan/evaluator.hpp"
#include "helpers.hpp"
#include "oracles.hpp"
#include "vulkan_fixture.hpp"

using namespace bspline;
using namespace bspline::vulkan;
using helpers::Vulkan;

namespace {

struct Domain {
  std::string name;
  std::vector<double> t;
};

// The domains of the accuracy targets: ordinary, long (m = 1e6, unit or random intervals),
// offset ([1e6, 1e6 + 100] and [-1e9, -1e9 + 1]) and tiny ([0, 1e-3]); m odd, so that even
// degrees have periodic splines too.
std::vector<Domain> domains(bool with_long) {
  std::vector<Domain> all = {{"ordinary", oracle::irregular_t(42, 5)},
                             {"offset 1e6", oracle::irregular_t(100, 6, 1e6)},
                             {"offset -1e9", oracle::irregular_t(50, 7, -1e9, 0.02)},
                             {"tiny", oracle::irregular_t(42, 8, 0.0, 2.5e-5)}};
  if (with_long) {
    std::vector<double> unit(1'000'000);
    for (std::size_t i = 0; i < unit.size(); ++i) unit[i] = static_cast<double>(i);
    all.push_back({"long unit", unit});
    std::mt19937_64 random(9);
    std::uniform_real_distribution<double> width(0.25, 1.75);
    std::vector<double> irregular(1'000'000, 0.0);
    for (std::size_t i = 1; i < irregular.size(); ++i) irregular[i] = irregular[i - 1] + width(random);
    all.push_back({"long random", irregular});
  }
  return all;
}

// Smooth data: component k a sum of two sines, a period per 20 intervals (an ordinary domain
// holds 2, a long one 50000), periodic when `closed`. (Over fewer periods the high derivatives
// of a long domain would lie below double's own rounding of the data: no exact spline to
// compare with.)
std::vector<double> smooth_values(const std::vector<double>& t, std::size_t d, bool closed) {
  const double a = t.front();
  const double span = t.back() - a;
  std::vector<double> p(t.size() * d);
  for (std::size_t i = 0; i < t.size(); ++i) {
    const double u = 2 * std::numbers::pi * (t[i] - a) / span;
    const double cycles = std::round(static_cast<double>(t.size() - 1) / 20.0);
    for (std::size_t k = 0; k < d; ++k) {
      p[i * d + k] =
          std::sin(cycles * u + static_cast<double>(k)) + 0.3 * std::cos(3 * u + 0.5 * static_cast<double>(k));
    }
  }
  return closed ? helpers::closed(p, d) : p;
}

struct Samples {
  std::string name;
  std::size_t count = 0;  // a uniform grid over [a, b], or:
  double a = 0, b = 0;
  std::vector<double> at;  // explicit positions
};

// The grids and positions a spline is sampled at: past both ends by two intervals, dense
// inside (the vec4 blocks' case where d = 1), dense near the far end (long domains: large t),
// and explicit positions: random ones past both ends, every knot of a stretch, both ends.
std::vector<Samples> samples_for(const Spline& spline) {
  const std::span<const double> k = spline.knots();
  const std::size_t n = static_cast<std::size_t>(spline.degree());
  const double a = spline.domain_begin(), b = spline.domain_end();
  const double below = a - (k[n + 2] - k[n]), above = b + (k[k.size() - n - 1] - k[k.size() - n - 3]);
  const std::size_t m = spline.intervals();
  std::vector<Samples> all = {{"grid", 1501, below, above, {}}};
  if (m < 1000 && spline.dimension() == 1) all.push_back({"dense", 64 * m + 1, a, b, {}});
  if (m >= 1000) all.push_back({"tail", 2001, k[k.size() - n - 9], above, {}});
  Samples at{"at", 0, 0, 0, {}};
  std::mt19937_64 random(m + n);
  std::uniform_real_distribution<double> where(below, above);
  for (int i = 0; i < 1000; ++i) at.at.push_back(where(random));
  for (std::size_t i = k.size() - n - 9; i < k.size() - n; ++i) at.at.push_back(k[i]);
  at.at.push_back(a);
  at.at.push_back(b);
  all.push_back(at);
  return all;
}

// The samples' double t: a grid's as the CPU places it (numpy.linspace's rule).
std::vector<double> positions_of(const Samples& s) {
  if (s.count == 0) return s.at;
  std::vector<double> t(s.count);
  grid_positions(0, s.count, s.a, s.b, t);
  return t;
}

// The exact spline: f^(k) of the spline's own knots and coefficients (taken as exact), by its
// derivative's coefficients and de Boor's algorithm in long double, with t placed as
// Spline::evaluate places it (clamp: onto the nearer end; periodic: reduced into [t_0, t_m);
// nan: NaN outside; extend: the end span's polynomial). The CPU's float64 evaluation is not
// exact enough to judge float32 by at high orders: the 14th derivative of the periodic
// degree-14 spline on [-1e9, -1e9 + 1] cancels to 5.6e-5 of its maximum in double; long
// double's 11 more bits keep such errors far below the bound.
class ExactSpline {
 public:
  explicit ExactSpline(const Spline& spline) : spline_(spline) {}

  // Component-wise f^(order)(t) in `mode`.
  std::vector<double> value(double t, int order, Extrapolation mode) {
    const std::size_t n = static_cast<std::size_t>(spline_.degree()), d = spline_.dimension();
    const long double a = spline_.domain_begin(), b = spline_.domain_end();
    long double x = t;
    if (mode == Extrapolation::nan && !(x >= a && x <= b)) return std::vector<double>(d, NAN);
    if (mode == Extrapolation::clamp) x = std::clamp(x, a, b);
    if (mode == Extrapolation::periodic) {
      x = std::fmod(x - a, b - a);
      x = (x < 0 ? x + (b - a) : x) + a;
    }
    if (static_cast<std::size_t>(order) > n) return std::vector<double>(d, 0.0);
    const std::span<const double> l = spline_.knots();
    const auto above = std::upper_bound(l.begin(), l.end(), static_cast<double>(x));
    std::size_t mu = static_cast<std::size_t>(above - l.begin());
    mu = std::clamp<std::size_t>(mu == 0 ? 0 : mu - 1, n, l.size() - n - 2);
    // An x that rounds onto the knot above (from below) stays in its span: the span of t itself.
    if (x < l[mu] && mu > n) --mu;
    const std::size_t k = static_cast<std::size_t>(order);
    const std::vector<long double> v = oracle::de_boor(l.subspan(k), n - k, d, coefficients(order), mu - k, x);
    return {v.begin(), v.end()};
  }

 private:
  // c^(order), rows of d, each order from the one before (oracle::derivative_coefficients).
  const std::vector<long double>& coefficients(int order) {
    if (by_order_.empty()) by_order_.emplace_back(spline_.coefficients().begin(), spline_.coefficients().end());
    const std::size_t n = static_cast<std::size_t>(spline_.degree()), d = spline_.dimension();
    while (by_order_.size() <= static_cast<std::size_t>(order)) {
      // One step from c^(q-1): its knots begin at l_{q-1}, which the definition's l_{i+q} skips.
      const std::size_t q = by_order_.size();
      by_order_.push_back(
          oracle::derivative_coefficients(spline_.knots().subspan(q - 1), n - q + 1, d, by_order_.back(), 1));
    }
    return by_order_[static_cast<std::size_t>(order)];
  }

  const Spline& spline_;
  std::vector<std::vector<long double>> by_order_;
};

// max |gpu - exact| / max |exact| over the samples, the exact spline at each sample's double t.
// At a knot the n-th derivative jumps: a sample within float's resolution of one (1e-6 of the
// neighbouring intervals) may take either side's value.
double worst_error(ExactSpline& exact_spline, const Spline& spline, const std::vector<double>& t,
                   const std::vector<double>& gpu, int order, Extrapolation mode) {
  const std::size_t d = spline.dimension();
  std::vector<double> exact(t.size() * d);
  for (std::size_t i = 0; i < t.size(); ++i) {
    const std::vector<double> v = exact_spline.value(t[i], order, mode);
    std::copy(v.begin(), v.end(), exact.begin() + static_cast<std::ptrdiff_t>(i * d));
  }
  double scale = 0;
  for (double v : exact) {
    if (std::isfinite(v)) scale = std::max(scale, std::abs(v));
  }
  const std::span<const double> knots = spline.knots();
  double worst = 0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    std::vector<std::vector<double>> references = {{exact.begin() + i * d, exact.begin() + (i + 1) * d}};
    if (order == spline.degree()) {
      const auto next = std::lower_bound(knots.begin(), knots.end(), t[i]);
      if (next != knots.begin() && next != knots.end()) {
        const double near = std::abs(*next - t[i]) < std::abs(t[i] - next[-1]) ? *next : next[-1];
        const double width = next[0] - next[-1];
        if (std::abs(t[i] - near) <= 1e-6 * width) {
          references.push_back(exact_spline.value(near - 1e-3 * width, order, mode));
          references.push_back(exact_spline.value(near + 1e-3 * width, order, mode));
        }
      }
    }
    double best = INFINITY;
    for (const std::vector<double>& r : references) {
      double error = 0;
      for (std::size_t k = 0; k < d; ++k) {
        const double g = gpu[i * d + k], e = r[k];
        if (std::isnan(e) || std::isnan(g)) {
          error = std::max(error, std::isnan(e) == std::isnan(g) ? 0.0 : INFINITY);
        } else {
          error = std::max(error, scale > 0 ? std::abs(g - e) / scale : std::abs(g - e));
        }
      }
      best = std::min(best, error);
    }
    worst = std::max(worst, best);
  }
  return worst;
}

std::vector<double> run(Evaluator& evaluator, const Samples& s, int order, Extrapolation mode) {
  std::vector<double> out;
  auto sink = [&](std::size_t, std::span<const double> v) { out.insert(out.end(), v.begin(), v.end()); };
  if (s.count > 0) {
    evaluator.evaluate_uniform(s.count, s.a, s.b, order, mode, sink);
  } else {
    evaluator.evaluate_at(s.at, order, mode, sink);
  }
  return out;
}

std::vector<Boundary> boundaries(int degree, std::size_t d) {
  std::vector<Boundary> all = {helpers::clamped_for(degree, d), Boundary::periodic()};
  if (degree % 2 == 1) all.push_back(Boundary::natural());
  return all;
}

// The worst error per domain over every degree of [first_degree, last_degree], order, end
// condition, grid and mode; each end condition of a degree takes the next dimension of `dims`
// in turn (so that every pairing of the two occurs over the degrees, in a few hundred
// pipelines rather than thousands).
struct Measured {
  std::map<std::string, double> by_domain;
  double worst = 0;
  int refused = 0;  // jobs float32 refused (values near its range)
};

// `few`: degrees 8..15, whose pipelines take long to build: the ordinary and the farthest
// domain, orders 0, 1 and n, no dense grid.
Measured measure(const Context& context, int first_degree, int last_degree, const std::vector<std::size_t>& dims,
                 bool few, double bound) {
  Measured measured;
  for (const Domain& domain : domains(!few && !helpers::sanitizer_build)) {
    if (few && domain.name != "ordinary" && domain.name != "offset -1e9") continue;
    for (int degree : helpers::sweep_degrees(first_degree, last_degree)) {
      for (std::size_t b = 0; b < 3; ++b) {
        const std::size_t d = dims[(static_cast<std::size_t>(degree) + b) % dims.size()];
        const std::vector<Boundary> conditions = boundaries(degree, d);
        if (b >= conditions.size()) continue;
        {
          const Boundary& boundary = conditions[b];
          const bool periodic = boundary.kind == Boundary::Kind::periodic;
          const Spline spline = interpolate({domain.t, smooth_values(domain.t, d, periodic), d}, degree, boundary);
          Evaluator evaluator(context, spline, Precision::f32);
          ExactSpline exact_spline(spline);
          const auto carried = [&](const std::vector<double>& t, int order, Extrapolation mode) {
            try {
              evaluator.check_at(t, order, mode);
              return true;
            } catch (const Error& e) {  // refused: only where f^(k) nears float's range
              std::vector<double> exact(t.size() * d);
              spline.evaluate(t, exact, order, mode);
              double largest = 0;
              for (double v : exact) largest = std::isfinite(v) ? std::max(largest, std::abs(v)) : largest;
              EXPECT_GT(largest, 1e30) << e.what();
              ++measured.refused;
              return false;
            }
          };
          std::vector<Extrapolation> modes = {Extrapolation::extend, Extrapolation::clamp, Extrapolation::nan};
          if (periodic) modes = {Extrapolation::periodic, Extrapolation::nan};
          for (const Samples& s : samples_for(spline)) {
            const std::vector<double> t = positions_of(s);
            for (Extrapolation mode : modes) {
              for (int order = 0; order <= degree; ++order) {
                if (mode != modes.front() && (s.name != "grid" || order > 1)) continue;
                if (few && ((order > 1 && order < degree) || s.name == "dense")) continue;
                if (!carried(t, order, mode)) continue;
                const double error = worst_error(exact_spline, spline, t, run(evaluator, s, order, mode), order, mode);
                double& worst = measured.by_domain[domain.name];
                worst = std::max(worst, error);
                measured.worst = std::max(measured.worst, error);
                if (error > bound) {  // the cases over the bound, named
                  std::printf("  %s degree %d d %zu %s %s %s order %d: %.3g\n", domain.name.c_str(), degree, d,
                              to_string(boundary).c_str(), s.name.c_str(), std::string(to_string(mode)).c_str(), order,
                              error);
                }
              }
            }
          }
        }
      }
    }
  }
  return measured;
}

void print(int first_degree, int last_degree, const Measured& measured) {
  const std::string left_out = helpers::sanitizer_build ? "; sanitizer build: the long domains and degrees " +
                                                              helpers::degrees_left_out(first_degree, last_degree) +
                                                              " are the normal build's"
                                                        : "";
  std::printf(
      "[ measured ] float32 against the exact spline, degrees %d..%d: worst %.3g of max |f^(k)| (%d jobs refused, "
      "values past 1e30%s);",
      first_degree, last_degree, measured.worst, measured.refused, left_out.c_str());
  for (const auto& [name, worst] : measured.by_domain) std::printf(" %s %.3g,", name.c_str(), worst);
  std::printf("\n");
}

}  // namespace

TEST_F(Vulkan, Float32KeepsItsDigitsUpToDegree7) {
  const Measured measured = measure(*context_, 1, 7, {1, 2, 3, 4}, false, 2e-6);
  print(1, 7, measured);
  EXPECT_LE(measured.worst, 2e-6);
}

TEST_F(Vulkan, Float32KeepsItsDigitsForDegrees8To15) {
  const Measured measured = measure(*context_, 8, 15, {1, 3}, true, 2e-5);
  print(8, 15, measured);
  EXPECT_LE(measured.worst, 2e-5);
}
