// The splines as the shader reads them: their knots and coefficients one after the other in two
// shared buffers, and each curve's place and shape there (DeviceCurve). float64 holds the
// spline's own numbers. float32 holds what keeps its digits (shaders/interface.h): an open
// spline in its clamped form (bspline/knot_insertion.hpp), each knot as the float pair of
// lambda_i - t_0 with the width to the next, and the coefficients of every derivative f^(k),
// differenced in long double, with its end pieces. Those lie order by order: window k holds
// every curve's f^(k) (a zero spline where k is above a curve's degree), and a dispatch binds
// only its order's window (with tangents: windows 0 and 1), so that the buffer may exceed what
// one descriptor can bind.
#pragma once

#include <array>
#include <cstddef>
#include <span>
#include <vector>

#include "bspline/basis.hpp"
#include "bspline/spline.hpp"
#include "bspline/vulkan/buffer.hpp"
#include "bspline/vulkan/context.hpp"
#include "bspline/vulkan/evaluator.hpp"

namespace bspline::vulkan::detail {

// A range of the coefficient buffer, in elements.
struct Window {
  std::size_t begin = 0, end = 0;
};

// A spline as the device holds it: its shape and where its knots and coefficients start.
struct DeviceCurve {
  int degree = 0;
  std::size_t dimension = 0, intervals = 0, knot_base = 0;
  SamplingDomain domain;
  // Where the coefficients of f^(k) start in the buffer, for k = 0 ..; float64 has only f's
  // (k = 0), float32 k = 0..n and in the windows above the zero spline of degree 0 that the
  // orders above n evaluate; and (float32) where the Taylor coefficients of its end pieces start.
  std::array<std::size_t, max_degree + 2> order_base{};
  std::array<std::size_t, max_degree + 2> end_base{};
  // The window of each order (the same for every curve): float64 one, float32 up to the largest
  // degree + 1, the last serving every order above.
  std::array<Window, max_degree + 2> windows{};
  std::size_t window_count = 1;
  // float32's limits (make_curve_job refuses what would overflow): max |c^(k)| per order, the
  // narrower of the two end spans (how fast an extended piece grows), the narrowest interval of
  // the knot vector and the largest |lambda_i - t_0|.
  std::array<double, max_degree + 2> coefficient_bound{};
  double end_width = 0, narrowest = 0, farthest_knot = 0;
};

struct DeviceSplines {
  std::vector<DeviceCurve> curves;
  Buffer knots, coefficients;
};

// Uploads `splines` (at least one) in `precision`'s form. Throws Error(parameter) for more
// than 2^32 values in either buffer, VulkanError for a failed Vulkan call.
DeviceSplines upload_splines(const Context& context, std::span<const Spline> splines, Precision precision);

}  // namespace bspline::vulkan::detail
