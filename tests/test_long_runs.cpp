// Jobs whose invocations take many loop iterations: lavapipe (gallivm) stops an invocation's
// loops after 65535 iterations in all and writes the rest wrong, so the host shortens the runs
// of sparse, high-degree or wide jobs (curve_job.cpp's bounded_run). Each case's samples are
// checked against the CPU: float64 bit for bit, float32 within the bounds of test_float32.cpp.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "bspline/interpolate.hpp"
#include "bspline/vulkan/batch.hpp"
#include "bspline/vulkan/evaluator.hpp"
#include "helpers.hpp"
#include "vulkan_fixture.hpp"

using namespace bspline;
using namespace bspline::vulkan;
using helpers::Vulkan;

namespace {

// m intervals of random widths and d smooth components.
Spline smooth_spline(std::size_t m, std::size_t d, int degree, unsigned seed) {
  std::mt19937_64 random(seed);
  std::uniform_real_distribution<double> width(0.5, 1.5);
  std::vector<double> t{0.0};
  for (std::size_t i = 0; i < m; ++i) t.push_back(t.back() + width(random));
  std::vector<double> p(t.size() * d);
  for (std::size_t i = 0; i < t.size(); ++i) {
    for (std::size_t k = 0; k < d; ++k) p[i * d + k] = std::sin(t[i] * static_cast<double>(k + 1) / 50.0);
  }
  return interpolate({t, p, d}, degree, Boundary::natural());
}

// max |device - cpu| over max |cpu|.
double relative_error(const std::vector<double>& device, const std::vector<double>& cpu) {
  double worst = 0, scale = 0;
  for (std::size_t i = 0; i < cpu.size(); ++i) {
    worst = std::max(worst, std::abs(device[i] - cpu[i]));
    scale = std::max(scale, std::abs(cpu[i]));
  }
  return worst / scale;
}

struct Case {
  std::size_t m, d;
  int degree;
  std::size_t samples;
  bool random_positions;  // else a uniform grid past both ends
};

}  // namespace

TEST_F(Vulkan, SparseHighDegreeAndWideJobsMatchTheCpu) {
  const Case cases[] = {{100000, 8, 7, 1000, false},
                        {100000, 3, 13, 3000, false},
                        {42, 3, 13, 100000, true},
                        {2000, 20, 15, 1000, false}};
  for (const Case& c : cases) {
    const Spline spline = smooth_spline(c.m, c.d, c.degree, 7);
    std::vector<double> t = helpers::uniform_grid(c.samples, spline.domain_begin() - 2, spline.domain_end() + 2);
    if (c.random_positions) {
      std::mt19937_64 random(11);
      std::uniform_real_distribution<double> where(spline.domain_begin() - 2, spline.domain_end() + 2);
      for (double& x : t) x = where(random);
    }
    std::vector<double> cpu(t.size() * c.d);
    spline.evaluate(t, cpu, 0, Extrapolation::extend);
    for (Precision precision : {Precision::f64, Precision::f32}) {
      Evaluator evaluator(*context_, spline, precision);
      std::vector<double> device;
      const auto keep =
          SampleSink([&](std::size_t, std::span<const double> v) { device.insert(device.end(), v.begin(), v.end()); });
      if (c.random_positions) {
        evaluator.evaluate_at(t, 0, Extrapolation::extend, keep);
      } else {
        evaluator.evaluate_uniform(t.size(), t.front(), t.back(), 0, Extrapolation::extend, keep);
      }
      const double error = relative_error(device, cpu);
      std::printf("[ measured ] m %zu d %zu degree %d, %zu %s samples, %s: %.3g\n", c.m, c.d, c.degree, c.samples,
                  c.random_positions ? "random" : "grid", precision == Precision::f64 ? "f64" : "f32", error);
      if (precision == Precision::f64) {
        EXPECT_EQ(device, cpu) << "degree " << c.degree << " d " << c.d;
      } else {
        EXPECT_LE(error, c.degree <= 7 ? 2e-6 : 5e-4) << "degree " << c.degree << " d " << c.d;
      }
    }
  }
}

TEST_F(Vulkan, WideHighDegreeBatchesMatchTheCpu) {
  const std::vector<Spline> splines = {smooth_spline(2000, 64, 15, 3), smooth_spline(1500, 64, 15, 4)};
  Batch batch(*context_, splines, Precision::f64);
  const std::vector<CurveRequest> requests = {{500, {}, {}}, {700, {}, {}}};
  BatchPlacement placement;
  const std::vector<double> values = batch.evaluate(requests, 0, {}, &placement);
  for (std::size_t i = 0; i < splines.size(); ++i) {
    const std::vector<double> t =
        helpers::uniform_grid(requests[i].count, splines[i].domain_begin(), splines[i].domain_end());
    std::vector<double> cpu(t.size() * 64);
    splines[i].evaluate(t, cpu);
    const auto first = values.begin() + static_cast<std::ptrdiff_t>(placement.positions[i]);
    EXPECT_EQ(std::vector<double>(first, first + static_cast<std::ptrdiff_t>(cpu.size())), cpu) << "curve " << i;
  }
}
