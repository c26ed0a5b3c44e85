// bspline integral and bspline roots: Spline::integral and Spline::roots on the command line.
#include <cstdio>
#include <string>

#include "bspline/error.hpp"
#include "commands.hpp"
#include "output.hpp"
#include "spline_json.hpp"

namespace bspline::cli {
namespace {

Error usage_error(const std::string& message) { return Error(ErrorKind::parameter, message); }

std::string exact(double value) {
  std::string text;
  append_number(text, value);
  return text;
}

}  // namespace

void run_integral(const IntegralOptions& options) {
  std::optional<Extrapolation> mode;
  if (options.extrapolate) mode = parse_extrapolation(*options.extrapolate);
  std::optional<std::pair<double, double>> range;
  if (options.range) range.emplace(parse_range(*options.range));
  const Spline spline = load_spline(options.source);
  const double a = range ? range->first : spline.domain_begin();
  const double b = range ? range->second : spline.domain_end();
  std::vector<double> integrals;
  try {
    integrals = spline.integral(a, b, mode);
  } catch (const Error& e) {
    if (e.kind() != ErrorKind::domain) {
      throw usage_error((mode ? "--extrapolate " + *options.extrapolate + ": " : std::string()) + e.what());
    }
    throw Error(ErrorKind::domain, "--range " + exact(a) + ":" + exact(b) + " is not inside the domain [" +
                                       format_number(spline.domain_begin()) + ", " +
                                       format_number(spline.domain_end()) + "] (--extrapolate error)");
  }
  std::string line;
  for (std::size_t k = 0; k < integrals.size(); ++k) {
    if (k > 0) line += ',';
    append_number(line, integrals[k]);
  }
  std::printf("%s\n", line.c_str());
}

void run_roots(const RootsOptions& options) {
  std::optional<std::pair<double, double>> range;
  if (options.range) range.emplace(parse_range(*options.range));
  const Spline spline = load_spline(options.source);
  if (options.component < 1 || static_cast<std::size_t>(options.component) > spline.dimension()) {
    throw usage_error("--component " + std::to_string(options.component) + ": expected 1.." +
                      std::to_string(spline.dimension()) + " (the spline's dimension)");
  }
  std::vector<Spline::Root> roots;
  try {
    roots = spline.roots(options.value, static_cast<std::size_t>(options.component - 1), range);
  } catch (const Error& e) {
    if (e.kind() != ErrorKind::domain) throw usage_error(std::string("--value: ") + e.what());
    throw Error(ErrorKind::domain, std::string("--range: ") + e.what());
  }
  std::string text;
  for (const Spline::Root& root : roots) {
    append_number(text, root.begin);
    if (root.end != root.begin) {
      text += ':';
      append_number(text, root.end);
    }
    text += '\n';
  }
  OutputFile file(options.output);
  file.write(text);
  file.commit();
}

}  // namespace bspline::cli
