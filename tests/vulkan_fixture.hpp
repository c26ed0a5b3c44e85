// The fixture of the Vulkan tests: one validated context on lavapipe (VK_DRIVER_FILES, set by
// ctest) for the whole suite; any validation warning or error fails the test that caused it.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <string_view>
#include <vector>

#include "bspline/vulkan/context.hpp"
#include "bspline/vulkan/evaluator.hpp"

namespace helpers {

using bspline::vulkan::Context;
using bspline::vulkan::ContextOptions;
using bspline::vulkan::Severity;

class Vulkan : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    messages_ = new std::vector<std::string>;
    ContextOptions options;
    options.validation = true;
    options.on_message = [](Severity severity, std::string_view message) {
      if (severity != Severity::info) messages_->push_back(std::string(message));
    };
    context_ = new Context(options);
  }
  static void TearDownTestSuite() {
    delete context_;
    context_ = nullptr;
    EXPECT_TRUE(messages_->empty()) << "validation messages while destroying the context: " << messages_->front();
    delete messages_;
  }
  void TearDown() override {
    for (const std::string& m : *messages_) ADD_FAILURE() << "validation: " << m;
    messages_->clear();
  }
  // The precisions the device evaluates: float64 only with shaderFloat64. A test that loops
  // over them ends with skip_unless_float64(), so that a device without it reports the skip.
  static std::vector<bspline::vulkan::Precision> precisions() {
    if (!context_->info().float64) return {bspline::vulkan::Precision::f32};
    return {bspline::vulkan::Precision::f64, bspline::vulkan::Precision::f32};
  }
  static void skip_unless_float64() {
    if (!context_->info().float64) GTEST_SKIP() << "float64 not run: the device has no shaderFloat64";
  }
  static inline Context* context_ = nullptr;
  static inline std::vector<std::string>* messages_ = nullptr;
};

// max |gpu - cpu| / max(max|p|, max|cpu|) over every sample and component; a NaN on one side
// must be one on the other.
inline double relative_difference(const std::vector<double>& gpu, const std::vector<double>& cpu,
                                  const std::vector<double>& p) {
  double scale = 0;
  for (double v : p) scale = std::max(scale, std::abs(v));
  for (double v : cpu) {
    if (std::isfinite(v)) scale = std::max(scale, std::abs(v));
  }
  double worst = 0;
  for (std::size_t i = 0; i < cpu.size(); ++i) {
    if (std::isnan(cpu[i]) || std::isnan(gpu[i])) {
      EXPECT_EQ(std::isnan(cpu[i]), std::isnan(gpu[i])) << i;
      continue;
    }
    worst = std::max(worst, std::abs(gpu[i] - cpu[i]) / scale);
  }
  return worst;
}

}  // namespace helpers
