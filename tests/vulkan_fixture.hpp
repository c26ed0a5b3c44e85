// The fixture of the Vulkan tests: one validated context on lavapipe (VK_DRIVER_FILES, set by
// ctest) for the whole suite; any validation warning or error fails the test that caused it.
#pragma once

#include <gtest/gtest.h>

#include <string>
#include <string_view>
#include <vector>

#include "bspline/vulkan/context.hpp"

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
  static inline Context* context_ = nullptr;
  static inline std::vector<std::string>* messages_ = nullptr;
};

}  // namespace helpers
