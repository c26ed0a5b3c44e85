#include "device_splines.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>

#include "bspline/derivative.hpp"
#include "bspline/error.hpp"
#include "bspline/knot_insertion.hpp"
#include "curve_record.hpp"
#include "kernel.hpp"

namespace bspline::vulkan::detail {
namespace {

double largest_magnitude(std::span<const double> values) {
  double largest = 0;
  for (double v : values) largest = std::max(largest, std::abs(v));
  return largest;
}

// The form float32 evaluates: a periodic spline's own knots and coefficients, an open one's
// clamped form (bspline/knot_insertion.hpp: end coefficients no larger than the interior's).
KnotsAndCoefficients float_form(const Spline& spline) {
  if (spline.periodic()) {
    return {{spline.knots().begin(), spline.knots().end()},
            {spline.coefficients().begin(), spline.coefficients().end()}};  // widened exactly
  }
  return clamped_form(spline);
}

// float32's knots of one spline (`form`'s): (hi, lo) of lambda_i - t_0 and the pair of the
// width lambda_{i+1} - lambda_i per knot, appended to `out`; the curve's limits from the
// spline's own knots.
void append_float_knots(const Spline& spline, const KnotsAndCoefficients& form, std::vector<float>& out,
                        DeviceCurve& curve) {
  const std::span<const double> own = spline.knots();
  const double origin = curve.domain.begin;
  const std::size_t n = static_cast<std::size_t>(spline.degree());
  curve.narrowest = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < own.size(); ++i) {
    if (i + 1 < own.size()) curve.narrowest = std::min(curve.narrowest, own[i + 1] - own[i]);
    curve.farthest_knot = std::max(curve.farthest_knot, std::abs(own[i] - origin));
  }
  curve.end_width = std::min(own[n + 1] - own[n], own[own.size() - n - 1] - own[own.size() - n - 2]);
  const std::span<const double> knots = form.knots;
  for (std::size_t i = 0; i < knots.size(); ++i) {
    const FloatPair at = pair_of(knots[i] - origin);
    const FloatPair span = pair_of(i + 1 < knots.size() ? knots[i + 1] - knots[i] : 0.0);
    out.insert(out.end(), {at.hi, at.lo, span.hi, span.lo});
  }
}

// f^(q) at an end for q = 0..n, row q of d values: the first real span's at t_0, the last's at
// t_m (its left limit, whatever a periodic spline's seam takes). From `form`'s n + 1 rows and
// 2n + 2 knots around the end span: each order's coefficients differenced in long double, and
// summed against that order's basis at the end.
std::vector<double> end_derivatives(const KnotsAndCoefficients& form, int degree, std::size_t d, bool right) {
  const auto n = static_cast<std::size_t>(degree);
  const std::size_t count = 2 * n + 2;
  const std::span<const double> all_knots = form.knots;
  const std::span<const long double> all_rows = form.coefficients;
  const std::span<const double> knots = right ? all_knots.last(count) : all_knots.first(count);
  const std::span<const long double> rows = right ? all_rows.last((n + 1) * d) : all_rows.first((n + 1) * d);
  const double t = knots[right ? n + 1 : n];
  std::vector<double> out((n + 1) * d, 0.0);
  std::array<double, max_degree + 1> basis{};
  std::vector<long double> c(rows.begin(), rows.end());  // f^(q)'s, order by order
  for (std::size_t q = 0; q <= n; ++q) {
    const std::size_t p = n - q;  // the degree of f^(q)
    if (q > 0) differentiate_coefficients(knots, degree, d, c, static_cast<int>(q));
    basis_functions(knots.subspan(q, count - 2 * q), static_cast<int>(p), p, t, 0, basis);
    for (std::size_t k = 0; k < d; ++k) {
      long double sum = 0;
      for (std::size_t r = 0; r <= p; ++r) sum += c[r * d + k] * basis[r];
      out[q * d + k] = static_cast<double>(sum);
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
// above its degree the zero spline's m rows and end pieces. `form` holds f^(k)'s coefficients
// (over its knots from lambda_k), and is left holding f^(k+1)'s.
void append_float_order(const Spline& spline, KnotsAndCoefficients& form,
                        const std::array<std::vector<double>, 2>& ends, std::size_t k, std::vector<double>& out,
                        DeviceCurve& curve) {
  const std::size_t n = static_cast<std::size_t>(spline.degree()), d = spline.dimension();
  curve.order_base[k] = out.size();
  if (k > n) {
    curve.end_base[k] = out.size();  // the zero spline's end pieces: its own zeros
    out.resize(out.size() + std::max<std::size_t>(spline.intervals(), 2) * d, 0.0);
    return;
  }
  const std::size_t first = out.size();
  out.insert(out.end(), form.coefficients.begin(), form.coefficients.end());
  curve.coefficient_bound[k] = largest_magnitude(std::span<const double>(out).subspan(first));
  if (k < n) differentiate_coefficients(form.knots, spline.degree(), d, form.coefficients, static_cast<int>(k) + 1);
  curve.end_base[k] = out.size();
  append_end_pieces(spline, ends, k, out);
}

// float32's coefficients of all splines, window by window (each aligned for a descriptor).
void append_float_coefficients(std::span<const Spline> splines, std::span<KnotsAndCoefficients> forms,
                               std::size_t align, std::vector<double>& out, std::vector<DeviceCurve>& curves) {
  int largest = 0;
  for (const Spline& spline : splines) largest = std::max(largest, spline.degree());
  std::vector<std::array<std::vector<double>, 2>> ends;
  for (std::size_t i = 0; i < splines.size(); ++i) {
    const int n = splines[i].degree();
    const std::size_t d = splines[i].dimension();
    ends.push_back({end_derivatives(forms[i], n, d, false), end_derivatives(forms[i], n, d, true)});
  }
  const std::size_t windows = static_cast<std::size_t>(largest) + 2;
  std::size_t per_window = align;  // at most: every f's rows and end pieces, and the alignment
  for (const Spline& spline : splines) {
    per_window += (spline.coefficient_count() + 2 * static_cast<std::size_t>(spline.degree() + 1)) * spline.dimension();
  }
  out.reserve(out.size() + windows * per_window);  // one allocation: growing copies it over and over
  std::array<Window, max_degree + 2> bounds{};
  for (std::size_t k = 0; k < windows; ++k) {
    out.resize((out.size() + align - 1) / align * align, 0.0);
    bounds[k].begin = out.size();
    for (std::size_t i = 0; i < splines.size(); ++i)
      append_float_order(splines[i], forms[i], ends[i], k, out, curves[i]);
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
  std::vector<KnotsAndCoefficients> forms;
  if (precision == Precision::f32) {
    std::size_t all_knots = 0;
    for (const Spline& spline : splines) all_knots += spline.knots().size();
    float_knots.reserve(4 * all_knots);
  }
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
      forms.push_back(float_form(spline));
      append_float_knots(spline, forms.back(), float_knots, curve);
    }
    device.curves.push_back(curve);
  }
  if (precision == Precision::f64) {
    for (DeviceCurve& curve : device.curves) curve.windows[0] = {0, coefficients.size()};
  } else {
    const std::size_t align = std::max<std::size_t>(context.info().min_storage_buffer_offset_alignment / 4, 1);
    append_float_coefficients(splines, forms, align, coefficients, device.curves);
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
