// bspline demo: the seed's worked example (CIS462/562 notes), printed step by step.
#include <cstdio>
#include <string>
#include <vector>

#include "bspline/interpolate.hpp"
#include "bspline/knots.hpp"
#include "commands.hpp"
#include "spline_json.hpp"

namespace bspline::cli {
namespace {

void print_row(const char* label, std::span<const double> values) {
  std::string line = label;
  for (double v : values) {
    line += ' ';
    append_number(line, v);
  }
  std::puts(line.c_str());
}

}  // namespace

void run_demo() {
  const std::vector<double> t = {0, 2, 4, 6, 8, 10, 12};
  const std::vector<double> p = {1, 2, 2.5, 1.5, 0.5, 0.25, 0};
  const Points points{t, p, 1};
  std::puts("The worked example of the seed: a cubic (n = 3) with natural ends through 7 points.");
  print_row("t:", t);
  print_row("p:", p);
  print_row("knots, n = 1:", make_knots(t, 1, false));

  const CollocationSystem system = assemble(points, 3, Boundary::natural());
  print_row("knots, n = 3:", system.knots);
  const std::size_t size = system.matrix.size();
  std::printf("A (%zu x %zu; rows 0 and %zu are the second-derivative rows):\n", size, size, size - 1);
  const std::vector<double> dense = system.matrix.to_dense();
  for (std::size_t i = 0; i < size; ++i) {
    for (std::size_t j = 0; j < size; ++j) std::printf("%9.4f", dense[i * size + j]);
    std::puts("");
  }
  print_row("d:", system.rhs);
  const Spline spline = interpolate(points, 3, Boundary::natural());
  print_row("c:", spline.coefficients());
  std::string f7 = "f(7) = ";
  append_number(f7, spline.evaluate(7.0)[0]);
  std::puts(f7.c_str());
  std::puts("samples (t, f(t)), 25 from 0 to 12:");
  for (int i = 0; i <= 24; ++i) {
    const double x = 0.5 * i;
    std::string line;
    append_number(line, x);
    line += ',';
    append_number(line, spline.evaluate(x)[0]);
    std::puts(line.c_str());
  }
}

}  // namespace bspline::cli
