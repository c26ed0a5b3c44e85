// Against SciPy where /usr/bin/python3 has it (Debian python3-scipy): not-a-knot, clamped and
// periodic fits of degrees 3, 5 and 7 on random data, their first two derivatives, their
// antiderivatives and an integral, to 1e-10 of the largest value compared.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "bspline/interpolate.hpp"
#include "oracles.hpp"

using namespace bspline;

namespace {

bool scipy_present() { return std::system("/usr/bin/python3 -c 'import scipy' >/dev/null 2>&1") == 0; }

// SciPy's lines for the points in `data` (tests/scipy_reference.py).
std::vector<std::vector<double>> scipy_lines(const std::string& data, int degree, const std::string& name, double a,
                                             double b) {
  const std::string output = data + ".out";
  char limits[64];
  std::snprintf(limits, sizeof limits, "%.17g %.17g", a, b);  // exactly these doubles
  const std::string command = "/usr/bin/python3 '" BSPLINE_TEST_SOURCE_DIR "/scipy_reference.py' '" + data + "' " +
                              std::to_string(degree) + " " + name + " " + limits + " > '" + output + "'";
  EXPECT_EQ(std::system(command.c_str()), 0) << command;
  std::ifstream in(output);
  std::vector<std::vector<double>> lines;
  for (std::string line; std::getline(in, line);) {
    std::istringstream words(line);
    lines.emplace_back();
    for (double v; words >> v;) lines.back().push_back(v);
  }
  return lines;
}

double worst_relative(const std::vector<double>& got, const std::vector<double>& want) {
  double scale = 0, worst = 0;
  for (double v : want) scale = std::max(scale, std::abs(v));
  for (std::size_t i = 0; i < want.size(); ++i) worst = std::max(worst, std::abs(got[i] - want[i]));
  return worst / scale;
}

}  // namespace

TEST(SciPy, FitsDerivativesAntiderivativesAndIntegralsAgree) {
  if (!scipy_present()) GTEST_SKIP() << "/usr/bin/python3 has no scipy (Debian python3-scipy)";
  const std::string data = (std::filesystem::temp_directory_path() / "bspline_scipy_points.csv").string();
  double worst = 0;
  for (int degree : {3, 5, 7}) {
    for (const Boundary& boundary : {Boundary::not_a_knot(), Boundary::clamped(), Boundary::periodic()}) {
      const std::vector<double> t = oracle::irregular_t(40, 90u + static_cast<unsigned>(degree));
      std::vector<double> p = oracle::random_values(40, 91u + static_cast<unsigned>(degree));
      if (boundary == Boundary::periodic()) p.back() = p.front();
      {
        std::ofstream out(data);
        out.precision(17);
        for (std::size_t i = 0; i < t.size(); ++i) out << t[i] << "," << p[i] << "\n";
      }
      const double a = t[3] + 0.25, b = t[30] - 0.5;
      const auto lines = scipy_lines(data, degree, to_string(boundary), a, b);
      ASSERT_EQ(lines.size(), 5u) << to_string(boundary) << " degree " << degree;
      const Spline s = interpolate({t, p, 1}, degree, boundary);
      std::vector<double> x(401);
      const double reach = boundary == Boundary::periodic() ? 0.0 : 0.5;
      for (std::size_t i = 0; i < x.size(); ++i) {
        x[i] = (t.front() - reach) + static_cast<double>(i) * ((t.back() + reach - (t.front() - reach)) / 400.0);
      }
      x.back() = t.back() + reach;
      const Spline F = s.antiderivative();
      for (int row = 0; row < 4; ++row) {
        std::vector<double> got(x.size());
        if (row < 3) {
          s.evaluate(x, got, row, Extrapolation::extend);
        } else {
          F.evaluate(x, got);
        }
        const double miss = worst_relative(got, lines[static_cast<std::size_t>(row)]);
        worst = std::max(worst, miss);
        EXPECT_LE(miss, 1e-10) << to_string(boundary) << " degree " << degree << " row " << row;
      }
      const double integral = s.integral(a, b)[0];
      EXPECT_LE(std::abs(integral - lines[4][0]), 1e-10 * std::abs(lines[4][0])) << to_string(boundary) << " " << degree;
    }
  }
  std::printf("[ measured ] against SciPy (degrees 3, 5, 7; not-a-knot, clamped, periodic): worst %.3g\n", worst);
}
