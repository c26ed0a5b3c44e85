// float32 grids: at the double t, and each sample placed in its own span's frame. Where
// doubles are sparse at t (|t| = 1e9, where they lie 1.2e-7 apart, beside intervals of 2e-2 and
// 2e-5), the CPU's grid point t = i * step + a (numpy.linspace's rule) is rounded to double's
// spacing, up to 6e-8 from the exact a + i * step; float32 computes the same t. With a dyadic
// step finer than that spacing, every other sample lies halfway between two doubles. Judged
// against the CPU's float64 at the same t, relative to max |f^(k)| over the samples, through
// each path such a grid takes: streamed (d = 1 and dense, d = 2 and sparse past both ends; the
// double grid's module has no vec4 blocks), into a device buffer, and in a batch beside an
// ordinary curve. And vec4 blocks, whose windows may hold samples of two spans, keep a narrow
// span's digits after a span hundreds of times wider.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "bspline/grid.hpp"
#include "bspline/interpolate.hpp"
#include "bspline/vulkan/batch.hpp"
#include "bspline/vulkan/buffer.hpp"
#include "bspline/vulkan/evaluator.hpp"
#include "bspline/vulkan/testing.hpp"
#include "helpers.hpp"
#include "oracles.hpp"
#include "vulkan_fixture.hpp"

using namespace bspline;
using namespace bspline::vulkan;
using helpers::Vulkan;

namespace {

// m intervals of width / m from a, values of a few periods of cosines, d components.
Spline offset_spline(double a, double width, std::size_t m, int degree, std::size_t d) {
  std::vector<double> t(m + 1), p((m + 1) * d);
  for (std::size_t i = 0; i <= m; ++i) {
    t[i] = a + width * static_cast<double>(i) / static_cast<double>(m);
    const double u = static_cast<double>(i) / static_cast<double>(m);
    for (std::size_t k = 0; k < d; ++k) p[i * d + k] = std::cos(21 * u + static_cast<double>(k));
  }
  return interpolate({t, p, d}, degree, Boundary::natural());
}

// max |got - cpu| / max |cpu| with the CPU's f^(order) on `count` grid samples over [a, b].
double grid_error(const Spline& s, std::size_t count, double a, double b, int order, const std::vector<double>& got) {
  std::vector<double> t(count), cpu(count * s.dimension());
  grid_positions(0, count, a, b, t);
  s.evaluate(t, cpu, order, Extrapolation::extend, 1);
  double scale = 0, worst = 0;
  for (double v : cpu) scale = std::max(scale, std::abs(v));
  EXPECT_EQ(got.size(), cpu.size());
  for (std::size_t i = 0; i < std::min(got.size(), cpu.size()); ++i) {
    worst = std::max(worst, std::abs(got[i] - cpu[i]) / scale);
  }
  return worst;
}

std::vector<double> streamed(Evaluator& evaluator, std::size_t count, double a, double b, int order) {
  std::vector<double> out;
  evaluator.evaluate_uniform(count, a, b, order, Extrapolation::extend, [&](std::size_t, std::span<const double> v) {
    out.insert(out.end(), v.begin(), v.end());
  });
  return out;
}

struct Case {
  const char* name;
  double a, width;
  std::size_t m;
  std::size_t count;  // samples over the domain, or past both ends by `beyond` intervals
  double beyond;
  std::size_t d;
};

}  // namespace

TEST_F(Vulkan, Float32GridsLieAtTheDoubleT) {
  const Case cases[] = {
      {"dense, at the doubles' ties", -1e9, 0x1p-10, 50, (std::size_t{1} << 14) + 1, 0, 1},
      {"dense, t_0 between doubles' ties", -1e9 - 0.3, 0x1p-10, 37, (std::size_t{1} << 14) + 1, 0, 1},
      {"dense", 3e9, 1.0, 41, 400'001, 0, 1},
      {"sparse, past both ends", -1e9, 1.0, 50, 1501, 2, 2},
  };
  double worst = 0;
  for (const Case& c : cases) {
    for (int degree : {1, 3, 5}) {
      const Spline s = offset_spline(c.a, c.width, c.m, degree, c.d);
      const double h = c.width / static_cast<double>(c.m);
      const double a = s.domain_begin() - c.beyond * h, b = s.domain_end() + c.beyond * h;
      Evaluator evaluator(*context_, s, Precision::f32);
      for (int order = 0; order < degree; ++order) {
        const double error = grid_error(s, c.count, a, b, order, streamed(evaluator, c.count, a, b, order));
        EXPECT_LE(error, 2e-6) << c.name << " degree " << degree << " order " << order;
        worst = std::max(worst, error);
        if (c.d == 1 && c.beyond == 0) {
          EXPECT_FALSE(bspline::vulkan::testing::last_job_took_vec4_blocks(evaluator)) << c.name;
        }
      }
      // Into a device buffer: the streamed job's bits.
      Buffer buffer(*context_, c.count * c.d * sizeof(float), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, true);
      evaluator.evaluate_uniform_into(buffer.handle(), 0, c.count, a, b, 0);
      const float* into = static_cast<const float*>(buffer.mapped());
      const std::vector<double> alone = streamed(evaluator, c.count, a, b, 0);
      for (std::size_t i = 0; i < alone.size(); ++i) ASSERT_EQ(static_cast<double>(into[i]), alone[i]) << c.name << i;
    }
  }
  std::printf("[ measured ] float32 grids at |t| = 1e9 against the CPU's float64 at the double t: worst %.3g\n", worst);
}

// Where doubles lie 1e-3 apart (|t| = 5.6e12) beside random intervals of about 0.12 and random
// values (steep: a step of q moves a value by 1e-3 of its range), a grid over the domain's
// doubles puts many samples exactly halfway between two doubles (an even number of steps):
// only double's rounding of i * step decides those, and float32 follows it.
TEST_F(Vulkan, Float32GridsTakeDoublesRoundingAtTies) {
  std::vector<double> t = {-5639263742037.4648};
  std::mt19937_64 random(5);
  std::uniform_real_distribution<double> width(0.02, 0.22);
  for (int i = 0; i < 138; ++i) t.push_back(t.back() + width(random));
  const std::vector<double> p = oracle::random_values(t.size(), 37);
  double worst = 0;
  for (int degree : {1, 3}) {
    const Spline s = interpolate({t, p, 1}, degree, Boundary::natural());
    Evaluator evaluator(*context_, s, Precision::f32);
    for (std::size_t count : {std::size_t{26945}, std::size_t{1001}}) {
      const double a = s.domain_begin(), b = s.domain_end();
      for (int order = 0; order < degree; ++order) {
        const double error = grid_error(s, count, a, b, order, streamed(evaluator, count, a, b, order));
        EXPECT_LE(error, 2e-6) << "degree " << degree << " count " << count << " order " << order;
        worst = std::max(worst, error);
      }
    }
  }
  std::printf("[ measured ] float32 grids at |t| = 5.6e12 (doubles 1e-3 apart): worst %.3g\n", worst);
}

// A batch computes the double t for the curve whose t needs it and leaves its neighbour (an
// ordinary domain) as it is: both within the bound of the CPU at the double t, values and (a
// plan with tangents, recorded into a buffer) f'.
TEST_F(Vulkan, Float32BatchGridsLieAtTheDoubleT) {
  const std::vector<Spline> splines = {offset_spline(-1e9, 0x1p-10, 50, 3, 1), offset_spline(0.0, 10.0, 30, 3, 2)};
  Batch batch(*context_, splines, Precision::f32);
  const std::vector<CurveRequest> requests = {{(std::size_t{1} << 14) + 1, {}, {}}, {2001, {}, {}}};
  double worst = 0;
  auto check = [&](std::size_t i, int order, const std::vector<double>& got) {
    const Spline& s = splines[i];
    const double error = grid_error(s, requests[i].count, s.domain_begin(), s.domain_end(), order, got);
    EXPECT_LE(error, 2e-6) << "curve " << i << " order " << order;
    worst = std::max(worst, error);
  };
  for (int order : {0, 1, 2}) {
    BatchPlacement placement;
    const std::vector<double> values = batch.evaluate(requests, order, {}, &placement);
    for (std::size_t i = 0; i < splines.size(); ++i) {
      const auto first = values.begin() + static_cast<std::ptrdiff_t>(placement.positions[i]);
      check(
          i, order,
          std::vector<double>(first, first + static_cast<std::ptrdiff_t>(requests[i].count * splines[i].dimension())));
    }
  }
  BatchPlan plan = batch.plan(requests, Layout::packed, true);
  const BatchPlacement& placement = plan.placement();
  Buffer out(*context_, placement.end, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, true);
  batch.evaluate_into(plan, out.handle());
  const auto* bytes = static_cast<const unsigned char*>(out.mapped());
  for (std::size_t i = 0; i < splines.size(); ++i) {
    for (int order : {0, 1}) {
      const VkDeviceSize start = order == 0 ? placement.positions[i] : placement.tangents[i];
      std::vector<double> got;
      for (std::size_t sample = 0; sample < requests[i].count; ++sample) {
        const auto* value = reinterpret_cast<const float*>(bytes + start + sample * placement.stride[i]);
        got.insert(got.end(), value, value + splines[i].dimension());
      }
      check(i, order, got);
    }
  }
  batch.forget(out.handle());
  std::printf(
      "[ measured ] float32 batch grids (values, f' and tangents) against the CPU's float64 at the double t: "
      "worst %.3g\n",
      worst);
}

// Spans of 1e-3 with one of 4e-6 among them every 20 (random values: steep in the narrow ones),
// a grid dense enough for windows that end in a narrow span (vec4 blocks): a sample of a narrow span that shares a
// window with the wide span before it is placed from l_{j+1}, not at the wide span's scale (which leaves about 2^-24 of
// 1e-3, 1e-5 of the narrow span). Then widths spread at random over three decades, where the Taylor pieces of degrees
// up to 3 (shaders/vec4_blocks.glsl) convert spans between much narrower and much wider neighbours.
TEST_F(Vulkan, Float32BlocksKeepANarrowSpansDigits) {
  std::vector<double> narrow = {28.8};
  for (int i = 1; i <= 200; ++i) narrow.push_back(narrow.back() + (i % 20 == 7 ? 4e-6 : 1e-3));
  std::vector<double> spread = {-3.0};
  std::mt19937_64 random(33);
  std::uniform_real_distribution<double> decades(-3.0, 0.0);
  for (int i = 1; i <= 200; ++i) spread.push_back(spread.back() + std::pow(10.0, decades(random)));
  double worst = 0;
  for (const std::vector<double>& t : {narrow, spread}) {
    const std::vector<double> p = oracle::random_values(t.size(), 31);
    for (int degree : {1, 3, 5}) {  // degree 5's orders 0 and 1 take de Boor's algorithm
      const Spline s = interpolate({t, p, 1}, degree, Boundary::natural());
      Evaluator evaluator(*context_, s, Precision::f32);
      const std::size_t count = 2'000'001;  // 40 samples in a narrow span, a window in 3
      for (int order = 0; order < degree; ++order) {
        const double a = s.domain_begin(), b = s.domain_end();
        const double error = grid_error(s, count, a, b, order, streamed(evaluator, count, a, b, order));
        EXPECT_TRUE(bspline::vulkan::testing::last_job_took_vec4_blocks(evaluator));
        EXPECT_LE(error, 2e-6) << "degree " << degree << " order " << order;
        worst = std::max(worst, error);
      }
    }
  }
  std::printf(
      "[ measured ] float32 vec4 blocks over spans 250 times narrower than their neighbours and widths over three "
      "decades: worst %.3g\n",
      worst);
}
