// bspline integral, bspline roots and sample --antiderivative: their output equals the
// library's, bit for bit where it prints 17 digits, and their errors and exit codes.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "bspline/interpolate.hpp"
#include "cli_runner.hpp"

using namespace cli_runner;
using CliCalculus = CliTest;

namespace {

// The seed's points as the fixture writes them (seed.csv).
bspline::Spline seed_spline(int degree, const bspline::Boundary& boundary) {
  const std::vector<double> t{0, 2, 4, 6, 8, 10, 12}, p{1, 2, 2.5, 1.5, 0.5, 0.25, 0};
  return bspline::interpolate({t, p, 1}, degree, boundary);
}

std::string exact(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.17g", v);
  return text;
}

}  // namespace

TEST_F(CliCalculus, IntegralPrintsTheLibrarysIntegralsWithSeventeenDigits) {
  const bspline::Spline s = seed_spline(3, bspline::Boundary::not_a_knot());
  Result r = run("integral seed.csv --bc not-a-knot");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out, exact(s.integral(0, 12)[0]) + "\n");
  r = run("integral seed.csv --bc not-a-knot --range 13:-2.5 --extrapolate clamp");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out, exact(s.integral(13, -2.5, bspline::Extrapolation::clamp)[0]) + "\n");
  write("curve.csv", "0,1,2\n1,0,3\n2,1,5\n3,4,4\n");
  r = run("integral curve.csv --degree 1");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out, "3.5,11\n");  // the trapezoids of each component
  expect_failure("integral seed.csv --range -1:5 --extrapolate error", 1, "is not inside the domain [0, 12]");
  expect_failure("integral seed.csv --range 1", 2, "--range 1: expected A:B");
  expect_failure("integral seed.csv --extrapolate periodic", 2, "periodic extrapolation needs a periodic spline");
  expect_failure("integral seed.csv --bogus", 2, "--bogus");
}

TEST_F(CliCalculus, RootsPrintOneRootOrIntervalPerLine) {
  write("line.csv", "0,1\n1,-1\n2,0\n3,0\n4,0\n5,1\n");
  Result r = run("roots line.csv --degree 1");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out, "0.5\n2:4\n");
  r = run("roots line.csv --degree 1 --value 0.5 --range 1:5 -o roots.txt");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out, "");
  EXPECT_EQ(read("roots.txt"), "4.5\n");  // in [1, 5], f = 0.5 at 4.5 only
  const bspline::Spline s = seed_spline(3, bspline::Boundary::natural());
  r = run("roots seed.csv --value 1.25");
  ASSERT_EQ(r.code, 0) << r.err;
  std::string want;
  for (const auto& root : s.roots(1.25)) want += exact(root.begin) + "\n";
  EXPECT_EQ(r.out, want);
  expect_failure("roots seed.csv --component 2", 2, "--component 2: expected 1..1");
  expect_failure("roots seed.csv --range -1:3", 1, "not an interval inside the domain");
  expect_failure("roots seed.csv --value abc", 2, "--value");
  expect_no_files_but({"seed.csv", "line.csv", "roots.txt"});
}

TEST_F(CliCalculus, SampleTakesTheAntiderivative) {
  const bspline::Spline F = seed_spline(3, bspline::Boundary::natural()).antiderivative(2);
  const Result r = run("sample seed.csv --antiderivative 2 --count 3 --range -1:13");
  ASSERT_EQ(r.code, 0) << r.err;
  const std::vector<std::string> lines = lines_of(r.out);
  ASSERT_EQ(lines.size(), 4u);
  EXPECT_EQ(lines[1], "-1," + exact(F.evaluate(-1.0)[0]));
  EXPECT_EQ(lines[3], "13," + exact(F.evaluate(13.0)[0]));
  expect_failure("sample seed.csv --antiderivative 1 --derivative 1 --count 3", 2, "exclude each other");
  expect_failure("sample seed.csv --antiderivative 0 --count 3", 2, "--antiderivative 0: must be >= 1");
  expect_failure("sample seed.csv --antiderivative 13 --count 3", 2, "has degree 16");
  expect_failure("sample seed.csv --bc not-a-knot --degree 4 --count 3", 2, "need an odd degree");
}
