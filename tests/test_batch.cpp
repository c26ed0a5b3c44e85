// Batches of curves on lavapipe: one dispatch for many splines of different degree and
// dimension, equal to evaluating each curve alone (and to the CPU); the multi-threaded CPU fit
// equals the one-curve fit.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <vector>

#include "bspline/batch.hpp"
#include "bspline/error.hpp"
#include "bspline/interpolate.hpp"
#include "bspline/vulkan/batch.hpp"
#include "bspline/vulkan/buffer.hpp"
#include "bspline/vulkan/evaluator.hpp"
#include "helpers.hpp"
#include "oracles.hpp"
#include "vulkan_fixture.hpp"

using namespace bspline;
using namespace bspline::vulkan;

namespace {

class VulkanBatch : public helpers::Vulkan {};

struct Curves {
  std::vector<std::vector<double>> t, p;
  std::vector<CurveProblem> problems;
};

// Curves of degrees 1..7 (odd: natural; even: clamped) and dimensions 1..4, 2..40 points.
Curves mixed_curves(std::size_t count) {
  Curves curves;
  curves.t.resize(count);
  curves.p.resize(count);
  for (std::size_t i = 0; i < count; ++i) {
    const int degree = 1 + static_cast<int>(i % 7);
    const std::size_t d = 1 + i % 4;
    const std::size_t points = std::max<std::size_t>(2 + (i * 7) % 39, static_cast<std::size_t>(degree) + 1);
    curves.t[i] = oracle::irregular_t(points, static_cast<unsigned>(100 + i));
    curves.p[i] = oracle::random_values(points * d, static_cast<unsigned>(200 + i));
    const Boundary boundary = degree % 2 == 1 ? Boundary::natural() : helpers::clamped_for(degree, d);
    curves.problems.push_back({{curves.t[i], curves.p[i], d}, degree, boundary});
  }
  return curves;
}

}  // namespace

TEST(BatchFit, ThreadsGiveTheSameSplinesAsOneByOne) {
  const Curves curves = mixed_curves(40);
  const std::vector<Spline> batch = interpolate_all(curves.problems, 2);
  ASSERT_EQ(batch.size(), curves.problems.size());
  for (std::size_t i = 0; i < batch.size(); ++i) {
    const CurveProblem& problem = curves.problems[i];
    const Spline alone = interpolate(problem.points, problem.degree, problem.boundary);
    ASSERT_EQ(std::vector<double>(batch[i].coefficients().begin(), batch[i].coefficients().end()),
              std::vector<double>(alone.coefficients().begin(), alone.coefficients().end()))
        << "curve " << i;
  }
}

TEST(BatchFit, TheFirstFailingCurveIsNamed) {
  Curves curves = mixed_curves(6);
  curves.problems[3].degree = 4;  // natural with an even degree
  curves.problems[3].boundary = Boundary::natural();
  try {
    interpolate_all(curves.problems, 2);
    FAIL() << "expected an error";
  } catch (const Error& error) {
    EXPECT_EQ(std::string(error.what()).rfind("curve 3: ", 0), 0u) << error.what();
  }
}

TEST_F(VulkanBatch, OneDispatchEqualsEachCurveAlone) {
  // The sanitizer build takes 28 curves, each pair of degree and dimension once.
  const Curves curves = mixed_curves(helpers::sanitizer_build ? 28 : 50);
  const std::vector<Spline> splines = interpolate_all(curves.problems);
  for (Precision precision : precisions()) {
    Batch batch(*context_, splines, precision);
    std::vector<CurveRequest> requests;
    for (std::size_t i = 0; i < splines.size(); ++i) {
      const double a = splines[i].domain_begin(), b = splines[i].domain_end();
      // Some curves sampled past their ends, one with none, others over their domain.
      if (i % 5 == 1) {
        requests.push_back({37 + i, a - 0.5, b + 0.25});
      } else {
        requests.push_back({i == 7 ? 0 : 11 + 3 * i, {}, {}});
      }
    }
    for (int order : {0, 1, 2}) {
      BatchPlacement placement;
      const std::vector<double> values = batch.evaluate(requests, order, {}, &placement);
      double worst = 0;
      for (std::size_t i = 0; i < splines.size(); ++i) {
        const std::size_t d = splines[i].dimension();
        Evaluator alone(*context_, splines[i], precision);
        std::vector<double> expected;
        alone.evaluate_uniform(requests[i].count, requests[i].a.value_or(splines[i].domain_begin()),
                               requests[i].b.value_or(splines[i].domain_end()), order, {},
                               [&](std::size_t, std::span<const double> chunk) {
                                 expected.insert(expected.end(), chunk.begin(), chunk.end());
                               });
        ASSERT_EQ(placement.stride[i], d);
        // float32: both within twice its bound (2e-6 of max |f^(k)|, tests/test_float32.cpp) of
        // each other; a batch's runs are shorter, so its samples are placed from other anchors.
        double scale = 0;
        for (double v : expected) scale = std::max(scale, std::abs(v));
        for (std::size_t k = 0; k < expected.size(); ++k) {
          const double got = values[placement.positions[i] + k];
          if (precision == Precision::f64) {
            ASSERT_EQ(got, expected[k]) << "curve " << i << " value " << k << " order " << order;
          } else {
            worst = std::max(worst, std::abs(got - expected[k]) / std::max(scale, 1e-300));
          }
        }
      }
      EXPECT_LE(worst, 4e-6) << "float32 batch vs float32 alone, order " << order;
    }
  }
  skip_unless_float64();
}

// A curve of at least 8 runs starts a run of the shader's, so the dispatch holds gaps between
// curves (between teams where lanes interleave). Into a buffer filled with a sentinel, only the
// curves' own samples change: the gaps write nothing, with one run per lane (a workgroup of 12
// is no multiple of the subgroup; runs of 4) and with interleaved lanes (the defaults, dense
// samples), and every sample equals the curve's alone.
TEST_F(VulkanBatch, GapsBetweenCurvesWriteNothing) {
  const Curves curves = mixed_curves(12);
  const std::vector<Spline> splines = interpolate_all(curves.problems);
  const Precision precision = context_->info().float64 ? Precision::f64 : Precision::f32;
  const std::size_t real = precision == Precision::f64 ? 8 : 4;
  EvaluatorOptions short_runs;
  short_runs.workgroup_size = 12;
  short_runs.samples_per_invocation = 4;
  for (const auto& [options, scale] :
       {std::pair{short_runs, std::size_t{1}}, std::pair{EvaluatorOptions{}, std::size_t{40}}}) {
    Batch batch(*context_, splines, precision, options);
    std::vector<CurveRequest> requests;
    for (std::size_t i = 0; i < splines.size(); ++i) requests.push_back({i == 3 ? 0 : scale * (5 + 7 * i), {}, {}});
    BatchPlan plan = batch.plan(requests, Layout::packed);
    Buffer out(*context_, plan.placement().end + 64, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, true);
    auto* bytes = static_cast<unsigned char*>(out.mapped());
    std::fill(bytes, bytes + plan.placement().end + 64, 0xA5);
    batch.evaluate_into(plan, out.handle());
    std::vector<bool> owned(plan.placement().end + 64, false);
    for (std::size_t i = 0; i < splines.size(); ++i) {
      const std::size_t d = splines[i].dimension();
      Evaluator alone(*context_, splines[i], precision);
      std::vector<double> expected;
      alone.evaluate_uniform(
          requests[i].count, splines[i].domain_begin(), splines[i].domain_end(), 0, {},
          [&](std::size_t, std::span<const double> v) { expected.insert(expected.end(), v.begin(), v.end()); });
      for (std::size_t k = 0; k < requests[i].count * d; ++k) {
        const std::size_t at = plan.placement().positions[i] + k * real;
        double got;
        if (precision == Precision::f64) {
          std::memcpy(&got, bytes + at, 8);
        } else {
          float f;
          std::memcpy(&f, bytes + at, 4);
          got = f;
        }
        ASSERT_EQ(got, expected[k]) << "scale " << scale << " curve " << i << " value " << k;
        std::fill(owned.begin() + static_cast<std::ptrdiff_t>(at),
                  owned.begin() + static_cast<std::ptrdiff_t>(at + real), true);
      }
    }
    for (std::size_t at = 0; at < owned.size(); ++at) {
      if (!owned[at]) {
        ASSERT_EQ(bytes[at], 0xA5) << "scale " << scale << " byte " << at << " was written";
      }
    }
    batch.forget(out.handle());
  }
}

// Batches whose curves all have d = 2 or d = 3 components, with tangents (packed, and std430:
// d = 3 padded to 4 values), into a buffer at an offset that keeps every sample's values aligned
// (0) and at one a value past it: each sample's values and tangents stored as one vector and
// value by value give the same bytes, and nothing is written past the plan's end.
TEST_F(VulkanBatch, VectorStoresGiveTheBitsOfStoringValueByValue) {
  for (std::size_t d : {2, 3}) {
    Curves curves;
    curves.t.resize(6);
    curves.p.resize(6);
    for (std::size_t i = 0; i < 6; ++i) {
      const std::size_t points = 5 + 9 * i;
      curves.t[i] = oracle::irregular_t(points, static_cast<unsigned>(300 + i));
      curves.p[i] = oracle::random_values(points * d, static_cast<unsigned>(400 + i));
      curves.problems.push_back({{curves.t[i], curves.p[i], d}, 3, Boundary::natural()});
    }
    const std::vector<Spline> splines = interpolate_all(curves.problems);
    for (Precision precision : precisions()) {
      const VkDeviceSize real = precision == Precision::f64 ? 8 : 4;
      Batch batch(*context_, splines, precision);
      std::vector<CurveRequest> requests;
      for (std::size_t i = 0; i < splines.size(); ++i) requests.push_back({40 + 13 * i, {}, {}});
      for (Layout layout : {Layout::packed, Layout::std430}) {
        BatchPlan plan = batch.plan(requests, layout, true);
        const VkDeviceSize end = plan.placement().end, bytes = end + real + 64;
        Buffer out(*context_, bytes, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, true);
        auto* data = static_cast<unsigned char*>(out.mapped());
        auto written = [&](VkDeviceSize offset) {
          std::fill(data, data + bytes, 0xA5);
          batch.evaluate_into(plan, out.handle(), offset);
          for (VkDeviceSize at = offset + end; at < bytes; ++at)
            EXPECT_EQ(data[at], 0xA5) << "d " << d << " byte " << at;
          return std::vector<unsigned char>(data + offset, data + offset + end);
        };
        const std::vector<unsigned char> aligned = written(0);
        EXPECT_TRUE(aligned == written(real)) << "d " << d << ", stride " << stride_elements(layout, d);
        batch.forget(out.handle());
      }
    }
  }
  skip_unless_float64();
}

TEST_F(VulkanBatch, RequestsAreChecked) {
  const Curves curves = mixed_curves(3);
  const std::vector<Spline> splines = interpolate_all(curves.problems);
  Batch batch(*context_, splines, Precision::f32);
  const std::vector<CurveRequest> two(2, CurveRequest{10, {}, {}});
  EXPECT_THROW(batch.evaluate(two), Error);
  const std::vector<CurveRequest> outside = {{10, {}, {}}, {10, -100.0, {}}, {10, {}, {}}};
  try {
    batch.evaluate(outside, 0, Extrapolation::error);
    FAIL() << "expected a domain error";
  } catch (const Error& error) {
    EXPECT_EQ(error.kind(), ErrorKind::domain);
    EXPECT_EQ(std::string(error.what()).rfind("curve 1: ", 0), 0u) << error.what();
  }
  const std::vector<CurveRequest> three(3, CurveRequest{10, {}, {}});
  EXPECT_THROW(batch.plan(three, Layout::std430, true, 1), Error);  // tangents need order 0
  EXPECT_THROW(batch.evaluate(three, 0, Extrapolation::periodic), Error);
}
