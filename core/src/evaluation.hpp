// Internal: the CPU evaluation loop behind Spline::evaluate and Spline::evaluate_grid. Sorted
// samples go through in blocks of SIMD lanes; whatever a block cannot take (extrapolation,
// sparse samples, unsorted ones) through a span search and a run per knot interval. Every path
// gives each sample the bits basis_functions() of one double gives it.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <span>

#include "bspline/basis.hpp"
#include "bspline/span.hpp"
#include "bspline/spline.hpp"
#include "reciprocal_table.hpp"
#include "vector_clones.hpp"

namespace bspline::evaluation {

struct Job {
  std::span<const double> knots;
  const double* coefficients;
  std::size_t dimension;
  int degree, order;
  Extrapolation how;
  double a, b;  // the domain
  bool periodic;
  std::size_t intervals;
};

// Samples are evaluated side by side in Blocks (vector_clones.hpp). A run's blocks share one
// knot span; evaluate_blocks' may straddle two.

// Component k of a block's values: sum_r c[r * d + k] N[r], lane by lane, for c the span's
// coefficients.
[[gnu::always_inline]] inline Block weighted_sum(const Block* N, int n, std::size_t d, std::size_t k, const double* c) {
  Block sum{};
  for (int r = 0; r <= n; ++r) sum += c[static_cast<std::size_t>(r) * d + k] * N[static_cast<std::size_t>(r)];
  return sum;
}

// The last step of every block: value[l * d + k] = component(k) lane l's, for lanes l < lanes
// (one vector store where FixedDimension is 1 and the block is whole).
template <std::size_t FixedDimension, typename Component>
[[gnu::always_inline]] inline void store_block(std::size_t d, const Component& component, std::size_t lanes,
                                               double* value) {
  for (std::size_t k = 0; k < d; ++k) {
    const Block sum = component(k);
    if (FixedDimension == 1 && lanes == block_lanes) {
      std::memcpy(value, &sum, sizeof sum);
    } else {
      for (std::size_t l = 0; l < lanes; ++l) value[l * d + k] = sum[l];
    }
  }
}

// Writes f at samples x[0..count) of span j into value[0..count * d), block_lanes at a time:
// the run of sorted samples that one knot interval holds shares its knots, reciprocals and
// coefficients, so a block costs what one sample costs. Each lane gets exactly the value that
// basis_functions() of one double gives it. Preconditions: count >= 1, and those of
// basis_functions.
template <int FixedDegree>
BSPLINE_VECTOR_CLONES void evaluate_run(const Job& job, std::size_t j, const SpanReciprocals& inverse, const double* x,
                                        std::size_t count, double* value) {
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
    store_block<0>(
        d, [&](std::size_t k) __attribute__((always_inline)) { return weighted_sum(N.data(), n, d, k, cj); }, lanes,
        value + first * d);
  }
}

using Mask = std::int64_t __attribute__((vector_size(block_lanes * sizeof(double))));

// Whether any / every lane of m is set, without a branch per lane.
inline bool any_lane(const Mask& m) {
  std::int64_t any = 0;
  for (std::size_t l = 0; l < block_lanes; ++l) any |= m[l];
  return any != 0;
}
inline bool every_lane(const Mask& m) {
  std::int64_t all = -1;
  for (std::size_t l = 0; l < block_lanes; ++l) all &= m[l];
  return all != 0;
}

// How far ahead of a block its samples are asked for (doubles): sorted samples are a stream,
// but the processor's own prefetcher does not always run ahead of it (on some virtual machines
// each page's first loads wait on memory).
constexpr std::size_t stream_ahead = 256;

// Sorted samples in whole blocks of block_lanes consecutive samples, starting at x[0] in span
// j = `span`, for as long as each block lies inside spans j and j + 1 (both inside the domain,
// so no extrapolation rule applies): each lane gets the value of its own span's knots,
// reciprocals and coefficients, the arithmetic of one double (so the bits of evaluate_run),
// while dense samples keep every lane busy across span boundaries. Moves `span` along (the
// table's reciprocals, divided a block of spans at a time, follow it); returns the samples
// written, a multiple of block_lanes (0 where the first block does not qualify: the caller's
// path takes that sample).
// Precondition: order <= degree.
// FixedDimension 1: d = 1 known at compile time (0: any).
template <int FixedDegree, std::size_t FixedDimension>
BSPLINE_VECTOR_CLONES std::size_t evaluate_blocks(const Job& job, ReciprocalTable<FixedDegree>& table,
                                                  std::size_t& span, const double* x, std::size_t count,
                                                  double* value) {
  // A local copy: j is on the blocks' dependency chain, and through the reference (which the
  // table's calls might reach) it would be stored and loaded again for every block.
  std::size_t j = span;
  const int n = FixedDegree > 0 ? FixedDegree : job.degree;
  const std::size_t d = FixedDimension > 0 ? FixedDimension : job.dimension;
  const double* knots = job.knots.data();
  const std::size_t last_span = job.knots.size() - static_cast<std::size_t>(n) - 2;
  std::array<Block, max_degree + 1> N, M;  // the basis of span j and of span j + 1
  std::size_t done = 0;
  while (done + block_lanes <= count) {
    Block t;
    std::memcpy(&t, x + done, sizeof t);
    __builtin_prefetch(x + done + stream_ahead);
    const double end = j + 1 <= last_span ? knots[j + 2] : knots[j + 1];
    if (!every_lane((t >= knots[j]) & (t < end))) break;  // NaN fails too
    const Mask next = t >= knots[j + 1];
    // Degree 1's short triangle steps to the next span by a branch, which keeps j off the
    // blocks' dependency chain; longer triangles hide that chain, and the branch's
    // misprediction (about one a span) costs them more, so they step after the block below.
    if (n == 1 && every_lane(next)) {
      ++j;
      continue;
    }
    const double* cj = job.coefficients + (j - static_cast<std::size_t>(n)) * d;
    // The triangle of one span for every lane, with that span's knots and reciprocals
    // broadcast; order 0 is compiled apart, its triangle free of the derivative levels' branches.
    // Inlined: a lambda is not cloned with its function, so as a call it would run the baseline.
    const auto triangle = [&](const double* lambda, const auto& level_of, Block* out) __attribute__((always_inline)) {
      if (job.order == 0) {
        basis_triangle<FixedDegree, TrianglePoint::in_span>(n, lambda, level_of, t, 0, out);
      } else {
        basis_triangle<FixedDegree, TrianglePoint::in_span>(n, lambda, level_of, t, job.order, out);
      }
    };
    if (any_lane(next)) {
      // A block that straddles two spans runs both spans' triangles and sums for every lane and
      // keeps each lane's own: cheaper than gathering each lane's knots and reciprocals.
      table.hold_pair(job.knots, n, j, last_span);
      triangle(knots + j, table.held_levels(n, j), N.data());
      triangle(knots + j + 1, table.held_levels(n, j + 1), M.data());
      store_block<FixedDimension>(
          d,
          [&](std::size_t k) __attribute__((always_inline)) {
            const Block in_ahead = weighted_sum(M.data(), n, d, k, cj + d);  // span j + 1's coefficients
            const Block in_here = weighted_sum(N.data(), n, d, k, cj);
            return next ? in_ahead : in_here;
          },
          block_lanes, value + done * d);
    } else {
      triangle(knots + j, table.levels(job.knots, n, j, last_span), N.data());
      store_block<FixedDimension>(
          d, [&](std::size_t k) __attribute__((always_inline)) { return weighted_sum(N.data(), n, d, k, cj); },
          block_lanes, value + done * d);
    }
    done += block_lanes;
    // The span of the block's last lane (next's last lane, compared again as a scalar: the
    // vector lane's way out to j is longer, and j is on the blocks' dependency chain).
    if (n != 1) j += x[done - 1] >= knots[j + 1] ? 1 : 0;
  }
  span = j;
  return done;
}

constexpr std::size_t prefetch_distance = 8;  // samples; about the cache misses one sample's work covers

// The evaluation loop: whole blocks of sorted samples inside the domain (evaluate_blocks)
// wherever they qualify; else the extrapolation rule and the span search for one sample, then
// evaluate_run() for it and the samples after it that lie in the same knot interval.
// FixedDegree > 0 is the degree known at compile time (0: any), as in the shader.
template <int FixedDegree>
void evaluate_samples(const Job& job, std::span<const double> t, std::span<double> out) {
  const int n = FixedDegree > 0 ? FixedDegree : job.degree;
  const std::size_t d = job.dimension;
  const double a = job.a;
  const double b = job.b;
  const double period = b - a;
  const std::span<const double> knots = job.knots;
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
  SpanReciprocals inverse{};               // for the runs
  ReciprocalTable<FixedDegree> table;      // for the blocks
  const bool blocks = job.order <= n;      // above the degree: zeros, below
  for (std::size_t i = 0; i < t.size();) {
    if (blocks && i + block_lanes <= t.size()) {
      const std::size_t done =
          d == 1 ? evaluate_blocks<FixedDegree, 1>(job, table, hint, t.data() + i, t.size() - i, out.data() + i)
                 : evaluate_blocks<FixedDegree, 0>(job, table, hint, t.data() + i, t.size() - i, out.data() + i * d);
      i += done;
      if (done > 0) continue;
    }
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

}  // namespace bspline::evaluation
