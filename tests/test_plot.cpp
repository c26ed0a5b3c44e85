// bspline plot: the PNG of the seed example, drawn on lavapipe by the renderer that lends its
// device to the evaluator, shows the CPU-computed curve and nothing far from it; the SVG holds
// the same curve, points and axes.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "bspline/interpolate.hpp"
#include "io.hpp"
#include "oracles.hpp"
#include "plot.hpp"

using namespace bspline;
using namespace bspline::cli;

namespace {

PointTable seed_table() {
  PointTable table;
  table.path = "seed";
  table.t.assign(oracle::seed_t.begin(), oracle::seed_t.end());
  table.values.assign(oracle::seed_p.begin(), oracle::seed_p.end());
  table.dimension = 1;
  return table;
}

bool is_white(const Image& image, int x, int y) {
  const std::uint8_t* pixel = image.rgba.data() + (static_cast<std::size_t>(y) * image.width + x) * 4;
  return pixel[0] == 255 && pixel[1] == 255 && pixel[2] == 255;
}

// The curve's colour (blue dominant) somewhere in the 3x3 pixels around (x, y), or a point
// marker (drawn over the curve) there.
bool curve_near(const Image& image, const Figure& figure, double x, double y) {
  for (const auto& [px, py] : figure.points) {
    if (std::abs(figure.px(px) - x) < 6 && std::abs(figure.py(py) - y) < 6) return true;
  }
  for (int dy = -1; dy <= 1; ++dy) {
    for (int dx = -1; dx <= 1; ++dx) {
      const int px = static_cast<int>(std::lround(x)) + dx, py = static_cast<int>(std::lround(y)) + dy;
      const std::uint8_t* pixel = image.rgba.data() + (static_cast<std::size_t>(py) * image.width + px) * 4;
      if (pixel[2] > 150 && pixel[0] < 120) return true;
    }
  }
  return false;
}

}  // namespace

TEST(Plot, PngOfTheSeedExampleDrawsTheCpuCurveAndNothingFarFromIt) {
  const PointTable table = seed_table();
  const Spline spline = interpolate(table.points(), 3, Boundary::natural());
  const PngPlot plot = render_png_plot(spline, table, 1000);
  const Figure& figure = plot.figure;
  const Image& image = plot.image;
  ASSERT_EQ(image.width, figure.width);
  // The figure is framed by the device's float32 samples, on the CPU's grid and close to its values.
  const Figure cpu = cpu_figure(spline, table, 1000);
  ASSERT_EQ(cpu.curve.size(), figure.curve.size());
  for (std::size_t i = 0; i < cpu.curve.size(); ++i) {
    EXPECT_EQ(cpu.curve[i][0], figure.curve[i][0]) << i;
    EXPECT_NEAR(cpu.curve[i][1], figure.curve[i][1], 1e-5) << i;
  }
  ASSERT_EQ(image.rgba.size(), static_cast<std::size_t>(figure.width) * figure.height * 4);
  // Every 10th CPU sample lies on drawn curve pixels.
  std::size_t missed = 0;
  for (std::size_t i = 0; i < cpu.curve.size(); i += 10) {
    missed += curve_near(image, figure, figure.px(cpu.curve[i][0]), figure.py(cpu.curve[i][1])) ? 0 : 1;
  }
  EXPECT_EQ(missed, 0u);
  // Inside the plot area, pixels more than 12 px from every sample and point are background.
  std::size_t checked = 0, drawn = 0;
  for (int y = static_cast<int>(figure.top) + 4; y < static_cast<int>(figure.bottom) - 4; y += 7) {
    for (int x = static_cast<int>(figure.left) + 4; x < static_cast<int>(figure.right) - 4; x += 7) {
      double nearest = 1e9;
      for (const auto& [cx, cy] : figure.curve) nearest = std::min(nearest, std::hypot(figure.px(cx) - x, figure.py(cy) - y));
      for (const auto& [cx, cy] : figure.points) nearest = std::min(nearest, std::hypot(figure.px(cx) - x, figure.py(cy) - y));
      if (nearest < 12) continue;
      ++checked;
      EXPECT_TRUE(is_white(image, x, y)) << "pixel (" << x << ", " << y << "), " << nearest << " px from the curve";
      drawn += is_white(image, x, y) ? 0 : 1;
    }
  }
  EXPECT_GT(checked, 1000u);
  EXPECT_EQ(drawn, 0u);
  // The axes are drawn: the corner of the plot area is black.
  const std::uint8_t* corner =
      image.rgba.data() + (static_cast<std::size_t>(figure.bottom) * image.width + static_cast<std::size_t>(figure.left)) * 4;
  EXPECT_LT(corner[0], 50);
  // And it encodes as a PNG.
  const std::string png = encode_png(image);
  EXPECT_EQ(png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
}

TEST(Plot, SvgHoldsTheCurveThePointsAndLabelledAxes) {
  const PointTable table = seed_table();
  const Spline spline = interpolate(table.points(), 3, Boundary::natural());
  const Figure figure = cpu_figure(spline, table, 200);
  const std::string svg = render_svg(figure);
  EXPECT_NE(svg.find("<polyline"), std::string::npos);
  std::size_t circles = 0;
  for (std::size_t at = svg.find("<circle"); at != std::string::npos; at = svg.find("<circle", at + 1)) ++circles;
  EXPECT_EQ(circles, 7u);
  for (double tick : figure.x_ticks) {
    EXPECT_NE(svg.find(std::string(">").append(tick_label(tick)).append("</text>")), std::string::npos);
  }
  EXPECT_NE(svg.find(">f(t)</text>"), std::string::npos);
  EXPECT_NE(svg.find(">t</text>"), std::string::npos);
  EXPECT_EQ(figure.x_ticks, (std::vector<double>{0, 2, 4, 6, 8, 10, 12}));
}

TEST(Plot, PlanarCurvesPlotTheirFirstTwoComponents) {
  PointTable table;
  table.path = "circle";
  for (int i = 0; i <= 8; ++i) {
    table.t.push_back(i);
    table.values.push_back(std::cos(i * M_PI / 4));
    table.values.push_back(std::sin(i * M_PI / 4));
  }
  table.values[16] = table.values[0];  // closed exactly
  table.values[17] = table.values[1];
  table.dimension = 2;
  const Spline spline = interpolate(table.points(), 3, Boundary::periodic());
  const PngPlot plot = render_png_plot(spline, table, 400);
  const Figure& figure = plot.figure;
  EXPECT_FALSE(figure.function_of_t);
  const Image& image = plot.image;
  std::size_t missed = 0;
  for (std::size_t i = 0; i < figure.curve.size(); i += 8) {
    missed += curve_near(image, figure, figure.px(figure.curve[i][0]), figure.py(figure.curve[i][1])) ? 0 : 1;
  }
  EXPECT_EQ(missed, 0u);
}
