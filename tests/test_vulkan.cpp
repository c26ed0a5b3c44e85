// The Vulkan evaluator on lavapipe (VK_DRIVER_FILES, set by ctest), cross-checked against the
// CPU path, with the validation layer (synchronization validation on) failing the test on any
// warning or error it reports from vkCreateInstance on.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <optional>
#include <random>
#include <string>

#include "bspline/error.hpp"
#include "bspline/interpolate.hpp"
#include "bspline/vulkan/buffer.hpp"
#include "bspline/vulkan/context.hpp"
#include "bspline/vulkan/evaluator.hpp"
#include "bspline/vulkan/testing.hpp"
#include "helpers.hpp"
#include "oracles.hpp"
#include "vulkan_fixture.hpp"

using namespace bspline;
using helpers::clamped_for;
using helpers::closed;
using namespace bspline::vulkan;
using helpers::relative_difference;
using helpers::Vulkan;

namespace {

// Positions that cover what matters: a uniform sweep past both ends, every knot, both ends
// exactly, and random points inside and outside.
std::vector<double> positions_for(const std::vector<double>& t, unsigned seed) {
  std::vector<double> x;
  const double a = t.front();
  const double b = t.back();
  for (int i = 0; i <= 200; ++i) x.push_back(a - 1.5 + (b - a + 3.0) * i / 200.0);
  x.insert(x.end(), t.begin(), t.end());
  std::mt19937_64 random(seed);
  std::uniform_real_distribution<double> where(a - 2, b + 2);
  for (int i = 0; i < 200; ++i) x.push_back(where(random));
  return x;
}

// The worst differences to the CPU that cross_check found: float64's relative to max |p|,
// float32's relative to max |f^(k)| (the float32 issue's bound).
struct Worst {
  double float64 = 0;
  double float32 = 0;
};

// The spline on the device against the CPU at explicit positions past both ends (float64 every
// mode and order, float32 orders 0..2) and on the uniform grid the shader computes itself (every
// mode at order 0, the spline's default mode at orders 1 and n: each a pipeline of its own; the
// grid's placement does not depend on the order). `full` false: order 0 only, at the positions
// and in the default mode's grid.
void cross_check(const Context& context, const Spline& spline, const std::vector<double>& t,
                 const std::vector<double>& values, bool full, Worst& worst) {
  const std::size_t d = spline.dimension();
  const std::vector<double> x = positions_for(t, static_cast<unsigned>(spline.degree() * 100 + static_cast<int>(d)));
  std::vector<Extrapolation> modes = {Extrapolation::extend, Extrapolation::clamp, Extrapolation::nan};
  if (spline.periodic()) modes = {Extrapolation::periodic, Extrapolation::nan};
  std::optional<Evaluator> evaluator64;
  if (context.info().float64) evaluator64.emplace(context, spline, Precision::f64);
  Evaluator evaluator32(context, spline, Precision::f32);
  const int last_order = full ? spline.degree() + 1 : 0;
  for (Extrapolation mode : modes) {
    for (int order = 0; order <= last_order; ++order) {
      SCOPED_TRACE("degree " + std::to_string(spline.degree()) + ", d = " + std::to_string(d) + ", " +
                   std::string(to_string(mode)) + ", order " + std::to_string(order));
      std::vector<double> cpu(x.size() * d);
      spline.evaluate(x, cpu, order, mode);
      if (evaluator64) {
        worst.float64 =
            std::max(worst.float64, relative_difference(evaluator64->evaluate_at(x, order, mode), cpu, values));
      }
      const bool grid_order = order == 0 || order == 1 || order == spline.degree();
      if (evaluator64 && ((mode == modes.front() && grid_order) || (order == 0 && full))) {
        const std::size_t samples = 301;
        const double a = t.front() - 1.5;
        const double b = t.back() + 1.5;
        const std::vector<double> grid = helpers::uniform_grid(samples, a, b);
        std::vector<double> cpu_grid(samples * d);
        spline.evaluate(grid, cpu_grid, order, mode);
        std::vector<double> gpu_grid;
        evaluator64->evaluate_uniform(samples, a, b, order, mode, [&](std::size_t, std::span<const double> v) {
          gpu_grid.insert(gpu_grid.end(), v.begin(), v.end());
        });
        worst.float64 = std::max(worst.float64, relative_difference(gpu_grid, cpu_grid, values));
      }
      // float32 against the exact spline at the same t, for the orders renderers use:
      // positions, tangents, curvature (tests/test_float32.cpp takes every order and domain).
      if (order <= 2) {
        worst.float32 = std::max(worst.float32, relative_difference(evaluator32.evaluate_at(x, order, mode), cpu, {}));
      }
    }
  }
}

}  // namespace

TEST_F(Vulkan, DeviceIsDescribed) {
  EXPECT_FALSE(context_->info().name.empty());
  EXPECT_GT(context_->info().max_storage_buffer_range, 0u);
  EXPECT_GT(context_->info().max_workgroup_count_x, 0u);
  const std::vector<DeviceInfo> devices = Context::list_devices();
  ASSERT_FALSE(devices.empty());
  EXPECT_EQ(devices[context_->info().index].name, context_->info().name);
}

// Every degree 1..7, end condition, dimension 1..4, extrapolation mode and order on the device
// against the CPU. Each degree's end condition b takes every order and mode in one dimension,
// 1 + (degree + b) % 4, so that every condition meets every dimension over the degrees (an odd
// degree's three conditions three dimensions, an even degree's two conditions two); the degree's
// other dimensions are checked at order 0 (a few hundred pipelines in all rather than a thousand).
TEST_F(Vulkan, MatchesTheCpuForEveryDegreeConditionDimensionAndOrder) {
  Worst worst;
  for (int degree : helpers::sweep_degrees(1, 7)) {
    for (std::size_t d = 1; d <= 4; ++d) {
      const std::size_t count = 14;  // m = 13, odd: even-degree periodic is solvable too
      const std::vector<double> t =
          oracle::irregular_t(count, 10u * static_cast<unsigned>(degree) + static_cast<unsigned>(d), -2.0);
      const std::vector<double> p =
          oracle::random_values(count * d, 7u * static_cast<unsigned>(degree) + static_cast<unsigned>(d));
      std::vector<std::pair<Boundary, std::vector<double>>> problems = {{clamped_for(degree, d), p},
                                                                        {Boundary::periodic(), closed(p, d)}};
      if (degree % 2 == 1) problems.push_back({Boundary::natural(), p});
      for (std::size_t b = 0; b < problems.size(); ++b) {
        const bool full = d == 1 + (static_cast<std::size_t>(degree) + b) % 4;
        if (!full && helpers::sanitizer_build) continue;
        SCOPED_TRACE(to_string(problems[b].first));
        const Spline spline = interpolate({t, problems[b].second, d}, degree, problems[b].first);
        cross_check(*context_, spline, t, problems[b].second, full, worst);
      }
    }
  }
  EXPECT_LE(worst.float64, 1e-12);
  EXPECT_LE(worst.float32, 2e-6);
  const std::string left_out = helpers::sanitizer_build
                                   ? "; sanitizer build: the dimensions checked at order 0 "
                                     "and degrees " +
                                         helpers::degrees_left_out(1, 7) + " are the normal build's"
                                   : "";
  std::printf(
      "[ measured ] max relative difference to the CPU: float64 %.3g; float32 %.3g of max |f^(k)| against the exact "
      "spline (orders 0..2, inside and up to two intervals past the ends)%s\n",
      worst.float64, worst.float32, left_out.c_str());
}

TEST_F(Vulkan, UniformSamplesMatchTheCpuGrid) {
  const std::vector<double> t = oracle::irregular_t(40, 3);
  const std::vector<double> p = oracle::random_values(40 * 2, 4);
  const Spline spline = interpolate({t, p, 2}, 3, Boundary::natural());
  const std::size_t count = 10001;
  const double a = t.front() - 1;
  const double b = t.back() + 1;
  const std::vector<double> x = helpers::uniform_grid(count, a, b);
  std::vector<double> cpu(count * 2);
  spline.evaluate(x, cpu, 1);
  for (Precision precision : precisions()) {
    Evaluator evaluator(*context_, spline, precision);
    std::vector<double> gpu(count * 2);
    std::size_t next = 0;
    evaluator.evaluate_uniform(count, a, b, 1, {}, [&](std::size_t first, std::span<const double> values) {
      EXPECT_EQ(first, next);  // chunks arrive in order
      std::copy(values.begin(), values.end(), gpu.begin() + static_cast<std::ptrdiff_t>(first * 2));
      next = first + values.size() / 2;
    });
    EXPECT_EQ(next, count);
    EXPECT_LE(relative_difference(gpu, cpu, p), precision == Precision::f64 ? 1e-12 : 1e-5);
  }
  skip_unless_float64();
}

// A job of more than 2^32 samples takes the shader's 64-bit sample indices (WIDE_INDEX; smaller
// jobs, one uint): the samples on both sides of index 2^32, and the last one (b exactly),
// against the CPU's grid. The others stream past unchecked (about 4.3e9 of them).
TEST_F(Vulkan, SampleIndicesPastTwoToThe32MatchTheCpuGrid) {
  const std::vector<double> t = oracle::irregular_t(30, 16);
  const std::vector<double> p = oracle::random_values(30, 17);
  const Spline spline = interpolate({t, p, 1}, 3, Boundary::natural());
  const std::size_t count = (std::size_t{1} << 32) + 4097;
  const double a = t.front();
  const double b = t.back();
  const double step = (b - a) / static_cast<double>(count - 1);
  const std::size_t around = std::size_t{1} << 32;
  auto checked = [&](std::size_t i) { return (i + 3000 >= around && i < around + 3000) || i + 1 == count; };
  const Precision precision = context_->info().float64 ? Precision::f64 : Precision::f32;
  Evaluator evaluator(*context_, spline, precision);
  std::vector<double> x, gpu;
  evaluator.evaluate_uniform(count, a, b, 0, {}, [&](std::size_t first, std::span<const double> values) {
    const std::size_t end = first + values.size();
    if (end + 3000 < around || (first >= around + 3000 && end < count)) return;  // nothing checked in it
    for (std::size_t k = 0; k < values.size(); ++k) {
      if (!checked(first + k)) continue;
      x.push_back(first + k + 1 == count ? b : static_cast<double>(first + k) * step + a);
      gpu.push_back(values[k]);
    }
  });
  ASSERT_EQ(x.size(), 6001u);
  std::vector<double> cpu(x.size());
  spline.evaluate(x, cpu);
  EXPECT_LE(relative_difference(gpu, cpu, p), precision == Precision::f64 ? 1e-12 : 1e-5);
}

TEST_F(Vulkan, SmallChunksGiveIdenticalResults) {
  const std::vector<double> t = oracle::irregular_t(60, 8);
  const std::vector<double> p = oracle::random_values(60 * 3, 9);
  const Spline spline = interpolate({t, p, 3}, 5, Boundary::natural());
  const Precision precision = context_->info().float64 ? Precision::f64 : Precision::f32;
  auto run = [&](std::size_t chunk) {
    EvaluatorOptions options;
    options.chunk_samples = chunk;
    Evaluator evaluator(*context_, spline, precision, options);
    std::vector<double> out;
    std::size_t chunks = 0;
    evaluator.evaluate_uniform(5003, t.front(), t.back(), 2, {}, [&](std::size_t, std::span<const double> values) {
      out.insert(out.end(), values.begin(), values.end());
      ++chunks;
    });
    const std::vector<double> at = evaluator.evaluate_at(positions_for(t, 5), 0);
    out.insert(out.end(), at.begin(), at.end());
    return std::make_pair(out, chunks);
  };
  const auto [whole, one] = run(0);
  const auto [pieces, many] = run(7);
  EXPECT_EQ(one, 1u);
  EXPECT_EQ(many, (5003 + 6) / 7);
  EXPECT_EQ(whole, pieces);  // bit for bit
}

// Where the workgroup is a multiple of the subgroup, the lanes of a subgroup interleave their
// runs (see shaders/evaluate.comp); a workgroup of 12 is not, and each invocation takes its own
// consecutive samples. Degrees 1 and 3, every span change and both ends: the same bits.
TEST_F(Vulkan, InterleavedLanesGiveTheSameSamplesAsOneRunEach) {
  const std::vector<double> t = oracle::irregular_t(40, 12);
  const std::vector<double> p = oracle::random_values(40 * 2, 13);
  const Precision precision = context_->info().float64 ? Precision::f64 : Precision::f32;
  for (int degree : {1, 3}) {
    const Spline spline = interpolate({t, p, 2}, degree, Boundary::natural());
    auto run = [&](std::uint32_t workgroup) {
      EvaluatorOptions options;
      options.workgroup_size = workgroup;
      Evaluator evaluator(*context_, spline, precision, options);
      std::vector<double> out;
      evaluator.evaluate_uniform(
          3001, t.front() - 0.5, t.back() + 0.5, 1, {},
          [&](std::size_t, std::span<const double> v) { out.insert(out.end(), v.begin(), v.end()); });
      const std::vector<double> at = evaluator.evaluate_at(positions_for(t, 7), 0);
      out.insert(out.end(), at.begin(), at.end());
      return out;
    };
    EXPECT_EQ(run(64), run(12)) << "degree " << degree;
  }
}

// A run of one sample per invocation searches for every span; longer runs step from span to
// span (next_span in shaders/evaluate.comp) and search only where a sample skips one. Dense and
// sparse grids past both ends, and unsorted positions, for degrees 1..7: the same bits.
TEST_F(Vulkan, RunLengthsGiveIdenticalResults) {
  const std::vector<double> t = oracle::irregular_t(40, 14);
  const std::vector<double> p = oracle::random_values(40 * 2, 15);
  const Precision precision = context_->info().float64 ? Precision::f64 : Precision::f32;
  for (int degree = 1; degree <= 7; ++degree) {
    const Spline spline = interpolate({t, p, 2}, degree, clamped_for(degree, 2));
    auto run = [&](std::uint32_t samples_per_invocation) {
      EvaluatorOptions options;
      options.samples_per_invocation = samples_per_invocation;
      Evaluator evaluator(*context_, spline, precision, options);
      std::vector<double> out;
      const auto collect = [&](std::size_t, std::span<const double> v) { out.insert(out.end(), v.begin(), v.end()); };
      evaluator.evaluate_uniform(3001, t.front() - 0.5, t.back() + 0.5, 0, {}, collect);  // ~75 per interval
      evaluator.evaluate_uniform(53, t.front() - 0.5, t.back() + 0.5, 1, {}, collect);    // some skip a span
      const std::vector<double> at = evaluator.evaluate_at(positions_for(t, 9), 0);
      out.insert(out.end(), at.begin(), at.end());
      return out;
    };
    const std::vector<double> searched = run(1);
    EXPECT_EQ(run(32), searched) << "degree " << degree;
    EXPECT_EQ(run(512), searched) << "degree " << degree;
  }
}

// The float sink gets the device's floats (f32) or the doubles rounded to float (f64): the
// double sink's values, as floats.
TEST_F(Vulkan, FloatSinkGetsTheValuesAsFloats) {
  const std::vector<double> t = oracle::irregular_t(30, 16);
  const Spline spline = interpolate({t, oracle::random_values(30 * 3, 17), 3}, 3, Boundary::natural());
  std::vector<Precision> precisions = {Precision::f32};
  if (context_->info().float64) precisions.push_back(Precision::f64);
  for (Precision precision : precisions) {
    EvaluatorOptions options;
    options.chunk_samples = 500;  // several chunks
    Evaluator evaluator(*context_, spline, precision, options);
    std::vector<double> doubles;
    std::vector<float> floats;
    std::vector<std::size_t> firsts;
    evaluator.evaluate_uniform(1234, t.front(), t.back(), 1, {}, [&](std::size_t, std::span<const double> v) {
      doubles.insert(doubles.end(), v.begin(), v.end());
    });
    evaluator.evaluate_uniform(1234, t.front(), t.back(), 1, {}, [&](std::size_t first, std::span<const float> v) {
      firsts.push_back(first);
      floats.insert(floats.end(), v.begin(), v.end());
    });
    const std::vector<double> x = positions_for(t, 11);
    const std::vector<double> at = evaluator.evaluate_at(x, 0);
    doubles.insert(doubles.end(), at.begin(), at.end());
    evaluator.evaluate_at(
        x, 0, {}, [&](std::size_t, std::span<const float> v) { floats.insert(floats.end(), v.begin(), v.end()); });
    ASSERT_EQ(floats.size(), doubles.size());
    for (std::size_t i = 0; i < floats.size(); ++i) ASSERT_EQ(floats[i], static_cast<float>(doubles[i])) << i;
    EXPECT_EQ(firsts, (std::vector<std::size_t>{0, 500, 1000}));
  }
}

TEST_F(Vulkan, StagedOutputEqualsDirectOutput) {
  const std::vector<double> t = oracle::irregular_t(50, 31);
  const std::vector<double> p = oracle::random_values(50 * 2, 32);
  const Spline spline = interpolate({t, p, 2}, 4, clamped_for(4, 2));
  auto run = [&](bool staged) {
    EvaluatorOptions options;
    options.chunk_samples = 1000;
    Evaluator evaluator =
        bspline::vulkan::testing::make_evaluator(*context_, spline, Precision::f32, options, {.staged = staged});
    std::vector<double> out;
    evaluator.evaluate_uniform(4321, t.front() - 1, t.back() + 1, 1, {}, [&](std::size_t, std::span<const double> v) {
      out.insert(out.end(), v.begin(), v.end());
    });
    return out;
  };
  EXPECT_EQ(run(true), run(false));
}

TEST_F(Vulkan, ExtrapolationErrorIsRefusedBeforeAnyWork) {
  const Spline spline = interpolate({oracle::seed_t, oracle::seed_p, 1});
  Evaluator evaluator(*context_, spline, Precision::f32);
  bool called = false;
  const auto sink = [&](std::size_t, std::span<const double>) { called = true; };
  EXPECT_THROW(evaluator.evaluate_uniform(10, 0, 13, 0, Extrapolation::error, sink), Error);
  const std::vector<double> x = {1, 2, 12.5};
  EXPECT_THROW(evaluator.evaluate_at(x, 0, Extrapolation::error, sink), Error);
  EXPECT_THROW(evaluator.evaluate_uniform(10, 0, 12, -1, {}, sink), Error);
  EXPECT_FALSE(called);
  EXPECT_NO_THROW(evaluator.evaluate_uniform(10, 0, 12, 0, Extrapolation::error, sink));
  EXPECT_TRUE(called);
}

TEST_F(Vulkan, IntoADeviceBufferAtAnOffset) {
  const std::vector<double> t = oracle::irregular_t(30, 21);
  const std::vector<double> p = oracle::random_values(30 * 3, 22);
  const Spline spline = interpolate({t, p, 3}, 3, Boundary::natural());
  const Precision precision = context_->info().float64 ? Precision::f64 : Precision::f32;
  Evaluator evaluator(*context_, spline, precision);
  const std::size_t count = 777;
  const VkDeviceSize offset = 256;  // a multiple of every device's minStorageBufferOffsetAlignment
  const std::size_t real = precision == Precision::f64 ? 8 : 4;
  Buffer buffer(*context_, offset + count * 3 * real, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, true);
  std::memset(buffer.mapped(), 0xff, offset);
  evaluator.evaluate_uniform_into(buffer.handle(), offset, count, t.front(), t.back(), 1);
  std::vector<double> streamed;
  evaluator.evaluate_uniform(count, t.front(), t.back(), 1, {}, [&](std::size_t, std::span<const double> values) {
    streamed.insert(streamed.end(), values.begin(), values.end());
  });
  const auto* bytes = static_cast<const unsigned char*>(buffer.mapped());
  for (std::size_t i = 0; i < count * 3; ++i) {
    const double value = precision == Precision::f64 ? reinterpret_cast<const double*>(bytes + offset)[i]
                                                     : reinterpret_cast<const float*>(bytes + offset)[i];
    ASSERT_EQ(value, streamed[i]) << i;
  }
  EXPECT_EQ(bytes[0], 0xff);  // nothing before the offset
  EXPECT_EQ(bytes[offset - 1], 0xff);
}

TEST(VulkanAbsent, NoLoaderIsAnErrorValue) {
  ContextOptions options;
  options.loader = "/nonexistent/libvulkan.so.1";
  try {
    Context context(options);
    FAIL() << "expected no loader";
  } catch (const VulkanError& e) {
    EXPECT_EQ(e.failure(), Failure::no_loader);
    EXPECT_NE(std::string(e.what()).find("/nonexistent/libvulkan.so.1"), std::string::npos) << e.what();
  }
}

TEST(VulkanAbsent, UnknownDeviceIsAnErrorValue) {
  ContextOptions options;
  options.device = "no such device name";
  try {
    Context context(options);
    FAIL() << "expected no device";
  } catch (const VulkanError& e) {
    EXPECT_EQ(e.failure(), Failure::no_device);
    EXPECT_NE(std::string(e.what()).find("no such device name"), std::string::npos) << e.what();
  }
  options.device = "99";
  EXPECT_THROW(Context{options}, VulkanError);
}
