// Fits a spline through a few points and samples it on the GPU, or on the CPU (with a note)
// when there is no Vulkan device. Prints the samples, one "t value" per line.
#include <cstdio>
#include <vector>

#include "bspline/interpolate.hpp"
#include "bspline/vulkan/context.hpp"
#include "bspline/vulkan/evaluator.hpp"

int main() {
  const std::vector<double> t = {0, 1, 2, 3, 4, 5};
  const std::vector<double> p = {0, 0.8, 0.9, 0.1, -0.8, -1.0};
  const bspline::Spline spline = bspline::interpolate({t, p, 1}, 3, bspline::Boundary::natural());
  const std::size_t count = 11;
  std::vector<double> values(count);
  try {
    bspline::vulkan::Context context;
    const auto precision = context.info().float64 ? bspline::vulkan::Precision::f64 : bspline::vulkan::Precision::f32;
    bspline::vulkan::Evaluator evaluator(context, spline, precision);
    evaluator.evaluate_uniform(count, 0, 5, 0, {}, [&](std::size_t first, std::span<const double> chunk) {
      for (std::size_t i = 0; i < chunk.size(); ++i) values[first + i] = chunk[i];
    });
    std::fprintf(stderr, "sampled on %s\n", context.info().name.c_str());
  } catch (const bspline::vulkan::VulkanError& error) {
    std::fprintf(stderr, "note: %s; sampling on the CPU\n", error.what());
    std::vector<double> at(count);
    for (std::size_t i = 0; i < count; ++i) at[i] = 0.5 * static_cast<double>(i);
    spline.evaluate(at, values);
  }
  for (std::size_t i = 0; i < count; ++i) std::printf("%g %.17g\n", 0.5 * static_cast<double>(i), values[i]);
  return 0;
}
