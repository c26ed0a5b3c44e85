// The subcommands of the `bspline` executable. Each throws bspline::Error on failure; main()
// alone turns errors into a message and an exit code.
#pragma once

#include <optional>
#include <string>
#include <utility>

#include "bspline/spline.hpp"
#include "io.hpp"

namespace bspline::cli {

// Where the spline comes from: points to interpolate, or a spline file from `bspline fit`.
struct SplineSource {
  std::string input;        // points file (.npy or text)
  std::string spline_file;  // --spline FILE.json
  std::optional<int> degree;
  std::optional<std::string> boundary;  // --bc SPEC
};

struct SampleOptions {
  SplineSource source;
  std::optional<std::string> count;  // --count K
  std::optional<std::string> range;  // --range A:B
  std::optional<std::string> at;     // --at FILE
  int derivative = 0;
  std::optional<int> antiderivative;  // --antiderivative K: sample the K-th antiderivative
  std::optional<std::string> extrapolate;
  std::string device = "auto";           // auto | cpu | gpu | gpu:N
  std::optional<std::string> precision;  // f32 | f64 (default: f64 where the device has it)
  std::optional<std::string> threads;    // --threads N >= 1 for the CPU path (default: all)
  std::string output;                    // "" or "-" = stdout (CSV)
};

// bspline integral: the d integrals over --range (default: the domain).
struct IntegralOptions {
  SplineSource source;
  std::optional<std::string> range;  // --range A:B
  std::optional<std::string> extrapolate;
};

// bspline roots: where component --component (1-based) equals --value, one per line.
struct RootsOptions {
  SplineSource source;
  double value = 0.0;
  int component = 1;
  std::optional<std::string> range;  // --range A:B, inside the domain
  std::string output;                // "" or "-" = stdout
};

// --range A:B: two finite numbers. Throws Error(parameter).
std::pair<double, double> parse_range(const std::string& text);

// Reads the points (or the spline file) and returns the spline. Throws Error.
Spline load_spline(const SplineSource& source);
// The --bc conditions of `source` for `degree` (natural by default for odd degrees). Throws
// Error(parameter).
Boundary boundary_for(const SplineSource& source, int degree);
// The spline through points already read; errors name the file's lines.
Spline fit_points(const PointTable& table, int degree, const Boundary& boundary);

// bspline fit: writes the spline JSON to `output` (stdout when empty).
void run_fit(const SplineSource& source, const std::string& output);

// bspline sample: evaluates the spline and streams the samples to the output.
void run_sample(const SampleOptions& options);

// bspline integral and bspline roots (host/cli/calculus.cpp): one line of d integrals, or one
// root (or interval A:B) per line, 17 significant digits.
void run_integral(const IntegralOptions& options);
void run_roots(const RootsOptions& options);

// bspline demo: the seed's worked example, step by step, on stdout.
void run_demo();

// bspline devices: every Vulkan device, its type, API version, float64 support and limits.
void run_devices();

}  // namespace bspline::cli
