// bspline plot: the curve, its points and labelled axes, as SVG (written from the CPU's
// samples) or PNG (drawn by an offscreen Vulkan graphics pipeline whose vertex buffer the
// evaluator's compute shader fills, on a device it adopts from the renderer). Either way the
// curve is evaluated once, on `bspline sample`'s grid. A one-dimensional spline is drawn as
// f(t) against t; two or more dimensions as the planar curve of the first two components.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "bspline/spline.hpp"
#include "commands.hpp"
#include "io.hpp"

namespace bspline::cli {

struct PlotOptions {
  SplineSource source;               // points (INPUT), --degree, --bc
  std::optional<std::string> count;  // --count K (default 1000)
  std::string output;                // .png or .svg
};

void run_plot(const PlotOptions& options);

// What is drawn, in pixels (y down): the plot area, the axes' ticks and labels, the curve's
// samples (CPU) and the points.
struct Figure {
  int width = 800, height = 500;
  double left = 80, right = 780, top = 36, bottom = 440;  // the plot area
  double x_min = 0, x_max = 1, y_min = 0, y_max = 1;      // data at its edges
  bool function_of_t = true;                              // d = 1: f(t) against t
  std::string x_name, y_name;
  std::vector<double> x_ticks, y_ticks;
  std::vector<std::array<double, 2>> curve;   // data coordinates
  std::vector<std::array<double, 2>> points;  // data coordinates
  double t_begin = 0, t_end = 1;              // the sampling grid
  std::size_t count = 0;

  double px(double x) const { return left + (x - x_min) / (x_max - x_min) * (right - left); }
  double py(double y) const { return top + (y_max - y) / (y_max - y_min) * (bottom - top); }
};

// Frames the curve's `count` samples over [t_begin, t_end] with the points: value(i, k) is
// component k of sample i (k < 2).
Figure make_figure(const PointTable& table, std::size_t dimension, double t_begin, double t_end, std::size_t count,
                   const std::function<double(std::size_t, std::size_t)>& value);
// The SVG's figure: the spline sampled `count` times over its domain on the CPU.
Figure cpu_figure(const Spline& spline, const PointTable& table, std::size_t count);

std::string render_svg(const Figure& figure);

struct Image {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgba;  // row-major, top row first
};

// The PNG path: a Vulkan renderer of its own (its own instance and device, reached through
// its own volk), the evaluator adopting its device to fill the curve's vertex buffer with
// `count` samples, which also frame the figure. Throws vulkan::VulkanError when there is no
// device.
struct PngPlot {
  Figure figure;
  Image image;
};
PngPlot render_png_plot(const Spline& spline, const PointTable& table, std::size_t count);
std::string encode_png(const Image& image);

// The overlay the PNG draws with triangles: axes, ticks, tick labels and axis names (5x7
// glyphs), and a square marker per point; pixel coordinates, three per triangle.
std::vector<std::array<float, 2>> overlay_triangles(const Figure& figure);
std::vector<std::array<float, 2>> marker_triangles(const Figure& figure);

// A tick label's text ("%g" of the value).
std::string tick_label(double value);

}  // namespace bspline::cli
