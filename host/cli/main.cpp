// The `bspline` executable: subcommands fit, sample, plot, integral, roots, demo, devices. This is the one place where errors
// become a one-line message on stderr and an exit code: 1 for bad input (files, data,
// numerics), 2 for bad usage (options).
#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>
#include <string>

#include "bspline/error.hpp"
#include "bspline/vulkan/context.hpp"
#include "commands.hpp"
#include "plot.hpp"

namespace {

constexpr int exit_bad_input = 1;
constexpr int exit_bad_usage = 2;

int fail(const std::string& message, int code) {
  std::string line = message;
  for (char& c : line) {
    if (c == '\n') c = ' ';
  }
  std::fprintf(stderr, "bspline: error: %s\n", line.c_str());
  return code;
}

void add_source_options(CLI::App& command, bspline::cli::SplineSource& source) {
  command.add_option("--degree", source.degree, "degree n of the spline, 1..15 (default 3)");
  command.add_option("--bc", source.boundary,
                     "end conditions: natural (default for odd degrees) | not-a-knot | clamped | periodic | "
                     "items L<order>=<v> / R<order>=<v>, e.g. \"L1=0.5 R1=-2\"");
}

// INPUT or --spline FILE, with the fit's options: the sources of sample, integral and roots.
void add_points_or_spline(CLI::App& command, bspline::cli::SplineSource& source) {
  command.add_option("INPUT", source.input, "points file, as for fit");
  command.add_option("--spline", source.spline_file, "a spline JSON file from bspline fit");
  add_source_options(command, source);
}

}  // namespace

int main(int argc, char** argv) {
  using namespace bspline::cli;
  CLI::App app{
      "bspline: interpolating B-splines (seed: CIS462/562 notes). "
      "See README.md for the formats."};
  app.require_subcommand(1);

  SplineSource fit_source;
  std::string fit_output;
  CLI::App* fit = app.add_subcommand("fit", "interpolate points and write the spline as JSON");
  fit->add_option("INPUT", fit_source.input, "points: .npy (float64, rows t,v1..vd) or text rows t,v1,...,vd")
      ->required();
  add_source_options(*fit, fit_source);
  fit->add_option("-o,--output", fit_output, "spline JSON file (default: stdout)");

  SampleOptions sample_options;
  CLI::App* sample = app.add_subcommand("sample", "evaluate the spline (or a derivative) at many t");
  add_points_or_spline(*sample, sample_options.source);
  sample->add_option("--count", sample_options.count, "K samples A + i(B-A)/(K-1), both ends included");
  sample->add_option("--range", sample_options.range, "A:B for --count (default: the domain)");
  sample->add_option("--at", sample_options.at, "a file of sample positions, one t per line");
  sample->add_option("--derivative", sample_options.derivative, "derivative order D (default 0)");
  sample->add_option("--antiderivative", sample_options.antiderivative,
                     "sample the K-th antiderivative (zero at t_0) instead, K >= 1; not with --derivative");
  sample->add_option("--extrapolate", sample_options.extrapolate,
                     "outside the domain: extend (default) | clamp | nan | error | periodic "
                     "(default for periodic splines)");
  sample->add_option("--device", sample_options.device,
                     "where to evaluate: auto (a Vulkan device if there is one, else the CPU; the default) | "
                     "cpu | gpu | gpu:N (see bspline devices)");
  sample->add_option("--precision", sample_options.precision,
                     "Vulkan arithmetic: f32 | f64 (default: f64 where the device has shaderFloat64)");
  sample->add_option("--threads", sample_options.threads,
                     "threads of the CPU path, N >= 1 (default: one per hardware thread); the same bits for any N");
  sample->add_option("-o,--output", sample_options.output, "output .csv | .f32 | .f64 | .npy (default: CSV on stdout)");

  PlotOptions plot_options;
  CLI::App* plot = app.add_subcommand("plot", "draw the curve, its points and labelled axes as PNG or SVG");
  plot->add_option("INPUT", plot_options.source.input, "points file, as for fit")->required();
  add_source_options(*plot, plot_options.source);
  plot->add_option("--count", plot_options.count, "samples along the curve (default 1000)");
  plot->add_option("-o,--output", plot_options.output,
                   "out.png (drawn on a Vulkan device) | out.svg (written from the CPU samples)")
      ->required();

  IntegralOptions integral_options;
  CLI::App* integral = app.add_subcommand("integral", "the integral of each component over a range");
  add_points_or_spline(*integral, integral_options.source);
  integral->add_option("--range", integral_options.range, "A:B (default: the domain; B < A gives the negative)");
  integral->add_option("--extrapolate", integral_options.extrapolate,
                       "outside the domain: extend | clamp | nan | error | periodic (default: as sample)");

  RootsOptions roots_options;
  CLI::App* roots = app.add_subcommand("roots", "where a component equals a value, one root per line");
  add_points_or_spline(*roots, roots_options.source);
  roots->add_option("--value", roots_options.value, "Y: the value to find (default 0)");
  roots->add_option("--component", roots_options.component, "J: the component, 1-based (default 1)");
  roots->add_option("--range", roots_options.range, "A:B inside the domain (default: the domain)");
  roots->add_option("-o,--output", roots_options.output, "output text file (default: stdout)");

  CLI::App* demo = app.add_subcommand("demo", "the seed's worked example, step by step");
  CLI::App* devices = app.add_subcommand("devices", "list the Vulkan devices and their limits");

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    return fail(std::string(e.what()) + " (see bspline --help)", exit_bad_usage);
  }

  try {
    if (fit->parsed()) run_fit(fit_source, fit_output);
    if (sample->parsed()) run_sample(sample_options);
    if (plot->parsed()) run_plot(plot_options);
    if (integral->parsed()) run_integral(integral_options);
    if (roots->parsed()) run_roots(roots_options);
    if (demo->parsed()) run_demo();
    if (devices->parsed()) run_devices();
    return 0;
  } catch (const bspline::Error& e) {
    return fail(e.what(), e.kind() == bspline::ErrorKind::parameter ? exit_bad_usage : exit_bad_input);
  } catch (const bspline::vulkan::VulkanError& e) {
    return fail(e.what(), exit_bad_input);
  } catch (const std::bad_alloc&) {
    return fail("out of memory", exit_bad_input);
  } catch (const std::exception& e) {
    return fail(e.what(), exit_bad_input);
  }
}
