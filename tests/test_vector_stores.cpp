// How the evaluator stores its samples on lavapipe (VK_DRIVER_FILES, set by ctest), with the
// validation layer on: vec4 blocks (dense d = 1 curves) and each sample's d = 2..4 values as one
// vector (VECTOR_STORE in shaders/evaluate.comp), each with the bits of storing value by value
// and the CPU's values.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "bspline/interpolate.hpp"
#include "bspline/vulkan/buffer.hpp"
#include "bspline/vulkan/context.hpp"
#include "bspline/vulkan/evaluator.hpp"
#include "bspline/vulkan/testing.hpp"
#include "helpers.hpp"
#include "oracles.hpp"
#include "vulkan_fixture.hpp"

using namespace bspline;
using namespace bspline::vulkan;
using helpers::clamped_for;
using helpers::relative_difference;
using helpers::Vulkan;

namespace {

// The values a buffer holds from byte `offset` on: `count` floats or doubles.
std::vector<double> values_at(const Buffer& buffer, VkDeviceSize offset, std::size_t count, Precision precision) {
  const auto* bytes = static_cast<const unsigned char*>(buffer.mapped()) + offset;
  std::vector<double> out(count);
  for (std::size_t i = 0; i < count; ++i) {
    out[i] = precision == Precision::f64 ? reinterpret_cast<const double*>(bytes)[i]
                                         : reinterpret_cast<const float*>(bytes)[i];
  }
  return out;
}

// Whether the buffer's bytes outside the samples still hold the sentinel 0xA5: those before
// `begin` and from `end` on (of `size`), and between begin and end each sample's padding (the
// values past d of its stride).
bool untouched_outside(const Buffer& buffer, VkDeviceSize begin, VkDeviceSize end, VkDeviceSize size,
                       std::size_t stride, std::size_t d, VkDeviceSize real) {
  const auto* bytes = static_cast<const unsigned char*>(buffer.mapped());
  for (VkDeviceSize i = 0; i < size; ++i) {
    const bool padding = i >= begin && i < end && (i - begin) / real % stride >= d;
    if ((i < begin || i >= end || padding) && bytes[i] != 0xA5) return false;
  }
  return true;
}

}  // namespace

// One curve of dimension 1 on a dense uniform grid inside the domain takes vec4 blocks on CPU
// devices (VEC4_BLOCKS in shaders/evaluate.comp): windows of 4 x lanes samples in one pass where
// they lie in one span or two, one sample at a time where a short interval puts more knots in
// them (the intervals here differ ninefold), and at the dispatch's end (the count leaves a part
// of a window). Degrees 1, 2, 3 and 5, derivative orders 0, 1 and n: in float64 the same bits as
// one sample per invocation (which never takes blocks) and the CPU's values; in float32 both
// within its bound of the exact spline.
TEST_F(Vulkan, Vec4BlocksGiveTheSameBitsAsOneSampleAtATime) {
  const std::vector<double> t = oracle::irregular_t(60, 21);
  const std::vector<double> p = oracle::random_values(60, 22);
  const std::size_t count = 59 * 80 + 37;
  const double a = t.front();
  const double b = t.back();
  const std::vector<double> x = helpers::uniform_grid(count, a, b);
  for (int degree : {1, 2, 3, 5}) {
    const Spline spline = interpolate({t, p, 1}, degree, clamped_for(degree, 1));
    for (Precision precision : precisions()) {
      for (int order : {0, 1, degree}) {
        auto run = [&](std::uint32_t samples_per_invocation) {
          EvaluatorOptions options;
          options.samples_per_invocation = samples_per_invocation;
          Evaluator evaluator(*context_, spline, precision, options);
          std::vector<double> out;
          evaluator.evaluate_uniform(count, a, b, order, {}, [&](std::size_t, std::span<const double> v) {
            out.insert(out.end(), v.begin(), v.end());
          });
          // lavapipe, a CPU device: blocks at the default run, never at one sample a run.
          EXPECT_EQ(bspline::vulkan::testing::last_job_took_vec4_blocks(evaluator), samples_per_invocation == 0);
          return out;
        };
        const std::vector<double> blocks = run(0);
        const std::vector<double> one_at_a_time = run(1);
        std::vector<double> cpu(count);
        spline.evaluate(x, cpu, order);
        if (precision == Precision::f64) {
          EXPECT_EQ(blocks, one_at_a_time) << "degree " << degree << ", order " << order;
          EXPECT_LE(relative_difference(blocks, cpu, p), 1e-12) << "degree " << degree << ", order " << order;
        } else {  // each places its samples from its own first one: float32's bound, not the same bits
          EXPECT_LE(relative_difference(blocks, cpu, {}), 2e-6) << "degree " << degree << ", order " << order;
          EXPECT_LE(relative_difference(one_at_a_time, cpu, {}), 2e-6) << "degree " << degree << ", order " << order;
        }
      }
    }
  }
  skip_unless_float64();
}

// record() into a renderer's buffer takes vec4 blocks too where the offset is a multiple of 4
// values: the streamed job's bits, and nothing written before the offset or past the end.
TEST_F(Vulkan, Vec4BlocksIntoADeviceBufferAtAnOffset) {
  const std::vector<double> t = oracle::irregular_t(20, 23);
  const std::vector<double> p = oracle::random_values(20, 24);
  const Spline spline = interpolate({t, p, 1}, 3, Boundary::natural());
  const std::size_t count = 19 * 100 + 13;
  const VkDeviceSize offset = 256;  // a multiple of every device's minStorageBufferOffsetAlignment
  for (Precision precision : precisions()) {
    const std::size_t real = precision == Precision::f64 ? 8 : 4;
    Evaluator evaluator(*context_, spline, precision);
    Buffer buffer(*context_, offset + count * real + 64, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, true);
    auto* bytes = static_cast<unsigned char*>(buffer.mapped());
    std::memset(bytes, 0xff, offset + count * real + 64);
    evaluator.evaluate_uniform_into(buffer.handle(), offset, count, t.front(), t.back(), 0);
    EXPECT_TRUE(bspline::vulkan::testing::last_job_took_vec4_blocks(evaluator));
    std::vector<double> streamed;
    evaluator.evaluate_uniform(count, t.front(), t.back(), 0, {}, [&](std::size_t, std::span<const double> values) {
      streamed.insert(streamed.end(), values.begin(), values.end());
    });
    for (std::size_t i = 0; i < count; ++i) {
      const double value = precision == Precision::f64 ? reinterpret_cast<const double*>(bytes + offset)[i]
                                                       : reinterpret_cast<const float*>(bytes + offset)[i];
      ASSERT_EQ(value, streamed[i]) << i;
    }
    EXPECT_EQ(bytes[offset - 1], 0xff);             // nothing before the offset
    EXPECT_EQ(bytes[offset + count * real], 0xff);  // nor past the end
  }
  skip_unless_float64();
}

// Curves of d = 1..4 evaluated into a buffer (packed, and std430: d = 3 padded to 4 values), at
// an offset that keeps each sample's values aligned (256 bytes) and at one a value past it: the
// first stores each sample's values as one vector (d = 2 and 4; d = 3 padded, or packed where the
// device has scalarBlockLayout enabled, as this suite's own context does where the device
// offers it), the second value by value (as d = 1 always does); both give the same bits, the
// CPU's values (float64: its bits) and write nothing outside the samples (std430's padding
// included). Samples past both ends take NaN (Extrapolation::nan) in vectors too. Degrees 2 and
// 5, orders 0 and 1, float32's end pieces included. (Tangents: tests/test_batch.cpp.)
TEST_F(Vulkan, VectorStoresGiveTheBitsOfStoringValueByValue) {
  const std::vector<double> t = oracle::irregular_t(40, 31);
  const std::size_t count = 39 * 24 + 5;
  const double a = t.front() - 1.0, b = t.back() + 1.0;
  const std::vector<double> x = helpers::uniform_grid(count, a, b);
  for (std::size_t d = 1; d <= 4; ++d) {
    const std::vector<double> p = oracle::random_values(40 * d, static_cast<unsigned>(32 + d));
    for (int degree : {2, 5}) {
      const Spline spline = interpolate({t, p, d}, degree, clamped_for(degree, d));
      for (Precision precision : precisions()) {
        Evaluator evaluator(*context_, spline, precision);
        for (Layout layout : {Layout::packed, Layout::std430}) {
          const std::size_t stride = stride_elements(layout, d);
          const VkDeviceSize real = precision == Precision::f64 ? 8 : 4;
          const VkDeviceSize bytes = 256 + real + count * stride * real + 64;
          Buffer buffer(*context_, bytes, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, true);
          for (int order : {0, 1}) {
            if (layout == Layout::std430 && order == 1) continue;  // (the same stores as order 0)
            const std::string what = "d " + std::to_string(d) + ", degree " + std::to_string(degree) + ", order " +
                                     std::to_string(order) + ", stride " + std::to_string(stride);
            auto written = [&](VkDeviceSize offset) {
              std::memset(buffer.mapped(), 0xA5, bytes);
              evaluator.evaluate_uniform_into(buffer.handle(), offset, count, a, b, order, Extrapolation::nan, layout);
              const std::vector<double> all = values_at(buffer, offset, count * stride, precision);
              std::vector<double> values;
              for (std::size_t i = 0; i < count; ++i) {
                values.insert(values.end(), all.begin() + static_cast<std::ptrdiff_t>(i * stride),
                              all.begin() + static_cast<std::ptrdiff_t>(i * stride + d));
              }
              EXPECT_TRUE(untouched_outside(buffer, offset, offset + count * stride * real, bytes, stride, d, real))
                  << what;
              return values;
            };
            const std::vector<double> vectors = written(256);
            // d = 3: std430's padded vec3, else packed vec3 where the device has the scalar layout.
            const int packed3 = context_->info().scalar_block_layout ? 3 : 0;
            const int width = d == 1 ? 0 : d != 3 ? static_cast<int>(d) : (stride == 4 ? 4 : packed3);
            EXPECT_EQ(bspline::vulkan::testing::last_job_vector_store(evaluator), width) << what;
            const std::vector<double> one_by_one = written(256 + real);
            EXPECT_EQ(bspline::vulkan::testing::last_job_vector_store(evaluator), 0) << what;
            ASSERT_EQ(vectors.size(), one_by_one.size());
            for (std::size_t i = 0; i < vectors.size(); ++i) {
              ASSERT_TRUE(vectors[i] == one_by_one[i] || (std::isnan(vectors[i]) && std::isnan(one_by_one[i])))
                  << what << ", value " << i;
            }
            std::vector<double> cpu(count * d);
            spline.evaluate(x, cpu, order, Extrapolation::nan);
            // float64: the CPU's bits (relative_difference also asks NaN where the CPU has NaN).
            EXPECT_LE(relative_difference(vectors, cpu, {}), precision == Precision::f64 ? 0.0 : 2e-6) << what;
          }
        }
      }
    }
  }
  skip_unless_float64();
}
