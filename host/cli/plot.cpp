#include "plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string_view>

#include "bspline/error.hpp"
#include "bspline/grid.hpp"
#include "bspline/vulkan/context.hpp"
#include "output.hpp"

namespace bspline::cli {
namespace {

// Five to eight ticks at 1, 2 or 5 times a power of ten, inside [lo, hi].
std::vector<double> nice_ticks(double lo, double hi) {
  const double raw = (hi - lo) / 6;
  const double power = std::pow(10.0, std::floor(std::log10(raw)));
  double step = power;
  for (double factor : {2.0, 5.0, 10.0}) {
    if (step < 0.8 * raw) step = factor * power;
  }
  std::vector<double> ticks;
  for (double k = std::ceil(lo / step); k * step <= hi * (1 + 1e-12) && ticks.size() < 20; ++k) {
    ticks.push_back(std::abs(k * step) < step * 1e-9 ? 0.0 : k * step);
  }
  return ticks;
}

// The range of values, padded by 5% (or by 1 when it is one value).
void frame(std::vector<double> values, double& lo, double& hi) {
  lo = *std::min_element(values.begin(), values.end());
  hi = *std::max_element(values.begin(), values.end());
  const double pad = hi > lo ? 0.05 * (hi - lo) : std::max(1.0, std::abs(lo) * 0.05);
  lo -= pad;
  hi += pad;
}

// 5x7 glyphs for tick labels and axis names: 7 rows of 5 columns, '#' lit; others blank.
std::string_view glyph(char c) {
  switch (c) {
    case '0':
      return " ### #   ##  ### # ###  ##   # ### ";
    case '1':
      return "  #   ##    #    #    #    #   ### ";
    case '2':
      return " ### #   #    #   #   #   #   #####";
    case '3':
      return "#####   #   #     #     ##   # ### ";
    case '4':
      return "   #   ##  # # #  # #####   #    # ";
    case '5':
      return "######    ####     #    ##   # ### ";
    case '6':
      return "  ##  #   #    #### #   ##   # ### ";
    case '7':
      return "#####    #   #   #   #    #    #   ";
    case '8':
      return " ### #   ##   # ### #   ##   # ### ";
    case '9':
      return " ### #   ##   # ####    #   #  ##  ";
    case '.':
      return "                          ##   ##  ";
    case '-':
      return "               #####               ";
    case '+':
      return "       #    #  #####  #    #       ";
    case 'e':
      return "           ### #   #######     ### ";
    case 't':
      return "  #    #  #####  #    #    #     ##";
    case 'f':
      return "   ##  #    #  ####   #    #    #  ";
    case 'x':
      return "          #   # # #   #   # # #   #";
    case 'y':
      return "          #   ##   # ####    # ### ";
    case '(':
      return "   #   #   #    #    #     #     # ";
    case ')':
      return " #     #     #    #    #   #   #   ";
    default:
      return "";
  }
}

void add_rectangle(std::vector<std::array<float, 2>>& out, double x0, double y0, double x1, double y1) {
  const float a = static_cast<float>(x0), b = static_cast<float>(y0), c = static_cast<float>(x1),
              d = static_cast<float>(y1);
  out.insert(out.end(), {{a, b}, {c, b}, {c, d}, {a, b}, {c, d}, {a, d}});
}

constexpr double glyph_scale = 2;  // pixels per glyph dot
constexpr double glyph_advance = 6 * glyph_scale;

// Text at (x, y) = its top-left corner.
void add_text(std::vector<std::array<float, 2>>& out, std::string_view text, double x, double y) {
  for (std::size_t i = 0; i < text.size(); ++i) {
    const std::string_view rows = glyph(text[i]);
    for (std::size_t dot = 0; dot < rows.size() && dot < 35; ++dot) {
      if (rows[dot] != '#') continue;
      const double gx = x + static_cast<double>(i) * glyph_advance + static_cast<double>(dot % 5) * glyph_scale;
      const double gy = y + static_cast<double>(dot / 5) * glyph_scale;
      add_rectangle(out, gx, gy, gx + glyph_scale, gy + glyph_scale);
    }
  }
}

double text_width(std::string_view text) { return static_cast<double>(text.size()) * glyph_advance; }

std::string escape(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c == '<') {
      out += "&lt;";
    } else if (c == '>') {
      out += "&gt;";
    } else if (c == '&') {
      out += "&amp;";
    } else {
      out += c;
    }
  }
  return out;
}

std::string number(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.2f", value);
  return text;
}

}  // namespace

std::string tick_label(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", value);
  return text;
}

Figure make_figure(const PointTable& table, std::size_t dimension, double t_begin, double t_end, std::size_t count,
                   const std::function<double(std::size_t, std::size_t)>& value) {
  Figure figure;
  figure.count = count;
  figure.t_begin = t_begin;
  figure.t_end = t_end;
  const std::size_t d = dimension;
  figure.function_of_t = d == 1;
  // (std::string constructed, not assigned from a literal: GCC 12's -Wrestrict misfires there)
  figure.x_name = std::string(d == 1 ? "t" : "x");
  figure.y_name = std::string(d == 1 ? "f(t)" : "y");
  std::vector<double> t(count);
  grid_positions(0, count, t_begin, t_end, t);
  std::vector<double> xs, ys;
  for (std::size_t i = 0; i < count; ++i) {
    const double x = d == 1 ? t[i] : value(i, 0);
    const double y = d == 1 ? value(i, 0) : value(i, 1);
    figure.curve.push_back({x, y});
    xs.push_back(x);
    ys.push_back(y);
  }
  for (std::size_t i = 0; i < table.t.size(); ++i) {
    const double x = d == 1 ? table.t[i] : table.values[i * d];
    const double y = d == 1 ? table.values[i] : table.values[i * d + 1];
    figure.points.push_back({x, y});
    xs.push_back(x);
    ys.push_back(y);
  }
  frame(xs, figure.x_min, figure.x_max);
  frame(ys, figure.y_min, figure.y_max);
  figure.x_ticks = nice_ticks(figure.x_min, figure.x_max);
  figure.y_ticks = nice_ticks(figure.y_min, figure.y_max);
  return figure;
}

Figure cpu_figure(const Spline& spline, const PointTable& table, std::size_t count) {
  const double a = spline.domain_begin(), b = spline.domain_end();
  const std::size_t d = spline.dimension();
  std::vector<double> t(count), values(count * d);
  grid_positions(0, count, a, b, t);
  spline.evaluate(t, values);
  return make_figure(table, d, a, b, count, [&](std::size_t i, std::size_t k) { return values[i * d + k]; });
}

std::string render_svg(const Figure& f) {
  std::string svg = "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + std::to_string(f.width) + "\" height=\"" +
                    std::to_string(f.height) + "\" viewBox=\"0 0 " + std::to_string(f.width) + " " +
                    std::to_string(f.height) + "\" font-family=\"sans-serif\" font-size=\"12\">\n";
  svg += "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  svg += "<g stroke=\"black\" fill=\"none\"><path d=\"M" + number(f.left) + " " + number(f.top) + " V" +
         number(f.bottom) + " H" + number(f.right) + "\"/>\n";
  for (double x : f.x_ticks) {
    svg += "<path d=\"M" + number(f.px(x)) + " " + number(f.bottom) + " v5\"/>\n";
  }
  for (double y : f.y_ticks) {
    svg += "<path d=\"M" + number(f.left) + " " + number(f.py(y)) + " h-5\"/>\n";
  }
  svg += "</g>\n<g fill=\"black\">\n";
  for (double x : f.x_ticks) {
    svg += "<text x=\"" + number(f.px(x)) + "\" y=\"" + number(f.bottom + 20) + "\" text-anchor=\"middle\">" +
           tick_label(x) + "</text>\n";
  }
  for (double y : f.y_ticks) {
    svg += "<text x=\"" + number(f.left - 8) + "\" y=\"" + number(f.py(y) + 4) + "\" text-anchor=\"end\">" +
           tick_label(y) + "</text>\n";
  }
  svg += "<text x=\"" + number((f.left + f.right) / 2) + "\" y=\"" + number(f.bottom + 45) +
         "\" text-anchor=\"middle\">" + escape(f.x_name) + "</text>\n";
  svg += "<text x=\"" + number(15) + "\" y=\"" + number((f.top + f.bottom) / 2) +
         "\" text-anchor=\"middle\" transform=\"rotate(-90 15 " + number((f.top + f.bottom) / 2) + ")\">" +
         escape(f.y_name) + "</text>\n</g>\n";
  svg += "<polyline fill=\"none\" stroke=\"#1f5fbf\" stroke-width=\"2\" points=\"";
  for (const auto& [x, y] : f.curve) svg += number(f.px(x)) + "," + number(f.py(y)) + " ";
  svg += "\"/>\n<g fill=\"#d03020\">\n";
  for (const auto& [x, y] : f.points) {
    svg += "<circle cx=\"" + number(f.px(x)) + "\" cy=\"" + number(f.py(y)) + "\" r=\"3.5\"/>\n";
  }
  svg += "</g>\n</svg>\n";
  return svg;
}

std::vector<std::array<float, 2>> overlay_triangles(const Figure& f) {
  std::vector<std::array<float, 2>> out;
  add_rectangle(out, f.left - 1, f.top, f.left + 1, f.bottom + 1);     // y axis
  add_rectangle(out, f.left - 1, f.bottom - 1, f.right, f.bottom + 1);  // x axis
  for (double x : f.x_ticks) {
    const double p = f.px(x);
    add_rectangle(out, p - 1, f.bottom, p + 1, f.bottom + 6);
    const std::string label = tick_label(x);
    add_text(out, label, p - text_width(label) / 2, f.bottom + 10);
  }
  for (double y : f.y_ticks) {
    const double p = f.py(y);
    add_rectangle(out, f.left - 6, p - 1, f.left, p + 1);
    const std::string label = tick_label(y);
    add_text(out, label, f.left - 10 - text_width(label), p - 7);
  }
  add_text(out, f.x_name, (f.left + f.right) / 2 - text_width(f.x_name) / 2, f.bottom + 32);
  add_text(out, f.y_name, 4, f.top - 26);
  return out;
}

std::vector<std::array<float, 2>> marker_triangles(const Figure& f) {
  std::vector<std::array<float, 2>> out;
  for (const auto& [x, y] : f.points) add_rectangle(out, f.px(x) - 3.5, f.py(y) - 3.5, f.px(x) + 3.5, f.py(y) + 3.5);
  return out;
}

void run_plot(const PlotOptions& options) {
  std::size_t count = 1000;
  if (options.count) {
    double value = 0;
    if (!parse_double(*options.count, value) || !(value >= 2) || value > 1e7 || value != std::floor(value)) {
      throw Error(ErrorKind::parameter, "--count " + *options.count + ": a plot takes 2 to 10000000 samples");
    }
    count = static_cast<std::size_t>(value);
  }
  const bool png = options.output.size() > 4 && options.output.ends_with(".png");
  const bool svg = options.output.size() > 4 && options.output.ends_with(".svg");
  if (!png && !svg) {
    throw Error(ErrorKind::parameter, "-o " + (options.output.empty() ? std::string("(missing)") : options.output) +
                                          ": a plot is written to a .png or .svg file");
  }
  const int degree = options.source.degree.value_or(3);
  const Boundary boundary = boundary_for(options.source, degree);
  const PointTable table = read_points(options.source.input);
  const Spline spline = fit_points(table, degree, boundary);
  std::string bytes;
  if (png) {
    try {
      bytes = encode_png(render_png_plot(spline, table, count).image);
    } catch (const vulkan::VulkanError& error) {
      throw vulkan::VulkanError(error.failure(),
                                std::string("a PNG plot is drawn on a Vulkan device: ") + error.what() +
                                    " (write an .svg instead, which needs none)",
                                error.result());
    }
  } else {
    bytes = render_svg(cpu_figure(spline, table, count));
  }
  OutputFile file(options.output);
  file.write(bytes);
  file.commit();
}

}  // namespace bspline::cli
