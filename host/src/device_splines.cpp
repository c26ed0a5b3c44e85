#include "device_splines.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>

#include "bspline/derivative.hpp"
#include "bspline/error.hpp"
#include "curve_record.hpp"
#include "kernel.hpp"

namespace bspline::vulkan::detail {
namespace {

double largest_magnitude(std::span<const double> values) {
  double largest = 0;
  for (double v : values) largest = std::max(largest, std::abs(v));
  return largest;
}

// float32's knots of one spline: (hi, lo) of lambda_i - t_0 and the pair of the width
// lambda_{i+1} - lambda_i per knot, appended to `out`.
void append_float_knots(const Spline& spline, std::vector<float>& out, DeviceCurve& curve) {
  const std::span<const double> knots = spline.knots();
  const double origin = curve.domain.begin;
  const std::size_t n = static_cast<std::size_t>(spline.degree());
  curve.narrowest = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < knots.size(); ++i) {
    const FloatPair at = pair_of(knots[i] - origin);
    const double width = i + 1 < knots.size() ? knots[i + 1] - knots[i] : 0.0;
    if (i + 1 < knots.size()) curve.narrowest = std::min(curve.narrowest, width);
    curve.farthest_knot = std::max(curve.farthest_knot, std::abs(knots[i] - origin));
    const FloatPair span = pair_of(width);
    out.insert(out.end(), {at.hi, at.lo, span.hi, span.lo});
  }
  curve.end_width = std::min(knots[n + 1] - knots[n], knots[knots.size() - n - 1] - knots[knots.size() - n - 2]);
}

// f^(q) at an end for q = 0..n, row q of d values: the first real span's at t_0, the last's at
// t_m (its left limit, whatever a periodic spline's seam takes).
std::vector<double> end_derivatives(const Spline& spline, bool right) {
  const std::size_t n = static_cast<std::size_t>(spline.degree()), d = spline.dimension();
  const std::size_t span = right ? n + spline.intervals() - 1 : n;
  const double t = right ? spline.domain_end() : spline.domain_begin();
  std::vector<double> basis((n + 1) * (n + 1));
  basis_derivatives(spline.knots(), spline.degree(), span, t, spline.degree(), basis);
  std::vector<double> out((n + 1) * d, 0.0);
  const std::span<const double> c = spline.coefficients();
  for (std::size_t q = 0; q <= n; ++q) {
    for (std::size_t r = 0; r <= n; ++r) {
      for (std::size_t k = 0; k < d; ++k) out[q * d + k] += c[(span - n + r) * d + k] * basis[q * (n + 1) + r];
    }
  }
  return out;
}

// f^(k)'s end pieces in Taylor form about t_0, then about t_m, in units of the end span's width
// h (so that high orders stay within float's range): b_i = f^(k+i)(end) h^i / i!, i = 0..n-k.
void append_end_pieces(const Spline& spline, const std::array<std::vector<double>, 2>& ends, std::size_t k,
                       std::vector<double>& out) {
  const std::size_t n = static_cast<std::size_t>(spline.degree()), d = spline.dimension();
  const std::span<const double> knots = spline.knots();
  const double widths[2] = {knots[n + 1] - knots[n], knots[knots.size() - n - 1] - knots[knots.size() - n - 2]};
  for (std::size_t e = 0; e < 2; ++e) {
    double scale = 1;  // h^i / i!
    for (std::size_t i = 0; i + k <= n; ++i) {
      if (i > 0) scale *= widths[e] / static_cast<double>(i);
      for (std::size_t c = 0; c < d; ++c) out.push_back(ends[e][(k + i) * d + c] * scale);
    }
  }
}

// float32's coefficients of one spline in window k: f^(k) and its end pieces, or where k is
// above its degree the zero spline's m rows and end pieces.
void append_float_order(const Spline& spline, const std::array<std::vector<double>, 2>& ends, std::size_t k,
                        std::vector<double>& out, DeviceCurve& curve) {
  const std::size_t n = static_cast<std::size_t>(spline.degree()), d = spline.dimension();
  curve.order_base[k] = out.size();
  if (k > n) {
    curve.end_base[k] = out.size();  // the zero spline's end pieces: its own zeros
    out.resize(out.size() + std::max<std::size_t>(spline.intervals(), 2) * d, 0.0);
    return;
  }
  const std::vector<double> c = derivative_coefficients(spline, static_cast<int>(k));
  curve.coefficient_bound[k] = largest_magnitude(c);
  out.insert(out.end(), c.begin(), c.end());
  curve.end_base[k] = out.size();
  append_end_pieces(spline, ends, k, out);
}

// float32's coefficients of all splines, window by window (each aligned for a descriptor).
void append_float_coefficients(std::span<const Spline> splines, std::size_t align, std::vector<double>& out,
                               std::vector<DeviceCurve>& curves) {
  int largest = 0;
  for (const Spline& spline : splines) largest = std::max(largest, spline.degree());
  std::vector<std::array<std::vector<double>, 2>> ends;
  for (const Spline& spline : splines) ends.push_back({end_derivatives(spline, false), end_derivatives(spline, true)});
  const std::size_t windows = static_cast<std::size_t>(largest) + 2;
  std::array<Window, max_degree + 2> bounds{};
  for (std::size_t k = 0; k < windows; ++k) {
    out.resize((out.size() + align - 1) / align * align, 0.0);
    bounds[k].begin = out.size();
    for (std::size_t i = 0; i < splines.size(); ++i) append_float_order(splines[i], ends[i], k, out, curves[i]);
    bounds[k].end = out.size();
  }
  for (DeviceCurve& curve : curves) {
    curve.windows = bounds;
    curve.window_count = windows;
  }
}

void check_size(std::size_t values) {
  if (values > std::numeric_limits<std::uint32_t>::max()) {
    throw Error(ErrorKind::parameter, "the splines' knots and coefficients exceed 2^32 values");
  }
}

// Each dispatch binds one window (tangents two): each must fit in one descriptor.
void check_windows(const DeviceCurve& curve, std::size_t real, VkDeviceSize limit) {
  for (std::size_t k = 0; k < curve.window_count; ++k) {
    const std::size_t end = k == 0 && curve.window_count > 1 ? curve.windows[1].end : curve.windows[k].end;
    const VkDeviceSize bytes = (end - curve.windows[k].begin) * real;
    if (bytes > limit) {
      throw Error(ErrorKind::parameter, "the splines' coefficients of derivative order " + std::to_string(k) +
                                            " take " + std::to_string(bytes) +
                                            " bytes, more than the device's maxStorageBufferRange of " +
                                            std::to_string(limit));
    }
  }
}

}  // namespace

DeviceSplines upload_splines(const Context& context, std::span<const Spline> splines, Precision precision) {
  DeviceSplines device;
  std::vector<double> knots, coefficients;
  std::vector<float> float_knots;
  for (const Spline& spline : splines) {
    DeviceCurve curve{.degree = spline.degree(),
                      .dimension = spline.dimension(),
                      .intervals = spline.intervals(),
                      .knot_base = precision == Precision::f64 ? knots.size() : float_knots.size() / 4,
                      .domain = spline.sampling_domain()};
    if (precision == Precision::f64) {
      curve.order_base[0] = coefficients.size();
      knots.insert(knots.end(), spline.knots().begin(), spline.knots().end());
      coefficients.insert(coefficients.end(), spline.coefficients().begin(), spline.coefficients().end());
    } else {
      append_float_knots(spline, float_knots, curve);
    }
    device.curves.push_back(curve);
  }
  if (precision == Precision::f64) {
    for (DeviceCurve& curve : device.curves) curve.windows[0] = {0, coefficients.size()};
  } else {
    const std::size_t align = std::max<std::size_t>(context.info().min_storage_buffer_offset_alignment / 4, 1);
    append_float_coefficients(splines, align, coefficients, device.curves);
  }
  check_size(std::max({knots.size(), float_knots.size() / 4, coefficients.size()}));
  check_windows(device.curves.front(), precision == Precision::f64 ? 8 : 4, context.info().max_storage_buffer_range);
  if (precision == Precision::f64) {
    device.knots = upload(context, precision, knots);
  } else {
    device.knots = Buffer(context, std::max<VkDeviceSize>(float_knots.size() * sizeof(float), 16),
                          VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, true);
    std::copy(float_knots.begin(), float_knots.end(), static_cast<float*>(device.knots.mapped()));
  }
  device.coefficients = upload(context, precision, coefficients);
  return device;
}

}  // namespace bspline::vulkan::detail
