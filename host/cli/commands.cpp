#include "commands.hpp"

#include <sys/statvfs.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <future>
#include <iterator>
#include <optional>
#include <string>
#include <system_error>
#include <vector>

#include "bspline/basis.hpp"
#include "bspline/error.hpp"
#include "bspline/grid.hpp"
#include "bspline/interpolate.hpp"
#include "bspline/parallel.hpp"
#include "bspline/vulkan/context.hpp"
#include "bspline/vulkan/evaluator.hpp"
#include "io.hpp"
#include "output.hpp"
#include "spline_json.hpp"

namespace bspline::cli {
namespace {

// Samples the CPU path evaluates (on all its threads) before writing them: large enough that
// starting the threads is negligible, small enough to stay in the last-level cache's reach.
constexpr std::size_t chunk_samples = 1 << 18;
// Samples one thread evaluates, encodes and writes at a time where chunks go to the threads
// whole: its buffers stay in its own cache from the evaluation to the copy into the file.
constexpr std::size_t thread_chunk_samples = 1 << 16;

Error usage(const std::string& message) { return Error(ErrorKind::parameter, message); }

}  // namespace

Boundary boundary_for(const SplineSource& source, int degree) {
  if (source.boundary) return parse_boundary(*source.boundary);
  if (degree % 2 == 0 && degree >= 1 && degree <= max_degree) {  // out of range: the core says so
    throw usage("--degree " + std::to_string(degree) +
                ": even degrees must name their end conditions with --bc (natural needs an odd "
                "degree), e.g. --bc \"L1=0\" or --bc periodic");
  }
  return Boundary::natural();
}

namespace {

// --count K: a positive integer, also written like 1e7.
std::size_t parse_count(const std::string& text) {
  double value = 0.0;
  if (!parse_double(text, value) || !(value >= 1) || value != std::floor(value) || value > 9.007199254740992e15) {
    throw usage("--count " + text + ": expected a whole number of samples >= 1");
  }
  return static_cast<std::size_t>(value);
}

// --threads N: a whole number >= 1 (the CPU path's threads).
unsigned parse_threads(const std::string& text) {
  double value = 0.0;
  if (!parse_double(text, value) || !(value >= 1) || value != std::floor(value) || value > 4096) {
    throw usage("--threads " + text + ": expected a whole number of threads from 1 to 4096");
  }
  return static_cast<unsigned>(value);
}

// Refuses a job whose output cannot fit on its file system, before anything is written.
void check_space(const std::string& output, SampleFormat format, std::size_t count, std::size_t dimension) {
  if (output.empty() || output == "-") return;
  const std::size_t slash = output.rfind('/');
  const std::string folder = slash == std::string::npos ? "." : output.substr(0, slash + 1);
  struct statvfs info {};
  if (::statvfs(folder.c_str(), &info) != 0) return;  // unknown: let the writes report it
  const double available = static_cast<double>(info.f_bavail) * static_cast<double>(info.f_frsize);
  const double needed = sample_output_bytes(format, static_cast<double>(count), dimension);
  if (needed > available) {
    throw Error(ErrorKind::data, output + ": the output needs " + format_number(needed) + " bytes" +
                                     (format == SampleFormat::csv ? " or more" : "") + ", the file system has " +
                                     format_number(available) + " free");
  }
}

std::string csv_header(std::size_t dimension) {
  std::string header = "t";
  for (std::size_t k = 1; k <= dimension; ++k) header += ",v" + std::to_string(k);
  return header;
}

// The Vulkan device for --device, or nothing for the CPU. `auto` falls back to the CPU with a
// one-line note when there is no loader or no device; gpu and gpu:N make that an error.
struct DeviceChoice {
  std::optional<vulkan::Context> context;
  std::string fallback_note;  // why `auto` evaluates on the CPU, if it does
};

DeviceChoice open_device(const std::string& device) {
  std::string note;
  std::optional<vulkan::Context> context = vulkan::open_named_device(device, &note);
  return {std::move(context), std::move(note)};
}

// Opens the device on a second thread while the caller loads and fits the points: creating a
// Vulkan instance loads the drivers, which takes about as long as fitting 10^6 points. Where no
// thread can be started, it opens when asked for.
class DeviceOpening {
 public:
  explicit DeviceOpening(const std::string& device) : device_(device) {
    if (device == "cpu") return;
    try {
      opening_ = std::async(std::launch::async, open_device, device);
    } catch (const std::system_error&) {
    }
  }
  // The device, with `auto`'s note (if any) on stderr. Rethrows what opening it threw.
  std::optional<vulkan::Context> get() {
    DeviceChoice choice = opening_.valid() ? opening_.get() : open_device(device_);
    if (!choice.fallback_note.empty()) {
      std::fprintf(stderr, "bspline: note: %s; evaluating on the CPU\n", choice.fallback_note.c_str());
    }
    return std::move(choice.context);
  }

 private:
  std::string device_;
  std::future<DeviceChoice> opening_;
};

}  // namespace

std::pair<double, double> parse_range(const std::string& text) {
  const std::size_t colon = text.find(':');
  double a = 0.0;
  double b = 0.0;
  if (colon == std::string::npos || !parse_double(std::string_view(text).substr(0, colon), a) ||
      !parse_double(std::string_view(text).substr(colon + 1), b) || !std::isfinite(a) || !std::isfinite(b)) {
    throw usage("--range " + text + ": expected A:B with finite numbers A and B");
  }
  return {a, b};
}

Spline load_spline(const SplineSource& source) {
  if (!source.spline_file.empty()) {
    if (!source.input.empty()) throw usage("give either INPUT or --spline FILE, not both");
    if (source.degree || source.boundary) throw usage("--degree and --bc apply to INPUT points, not to --spline");
    return spline_from_json(source.spline_file, std::string(view(read_file(source.spline_file))));
  }
  if (source.input.empty()) throw usage("no input: give a points file (INPUT) or --spline FILE.json");
  const int degree = source.degree.value_or(3);
  const Boundary boundary = boundary_for(source, degree);  // the options' errors before the file's
  return fit_points(read_points(source.input), degree, boundary);
}

Spline fit_points(const PointTable& table, int degree, const Boundary& boundary) {
  try {
    return interpolate(table.points(), degree, boundary);
  } catch (const Error& e) {
    rethrow_located(e, table);
  }
}

void run_fit(const SplineSource& source, const std::string& output) {
  if (!source.spline_file.empty()) throw usage("fit takes a points file, not --spline");
  const Spline spline = load_spline(source);
  OutputFile file(output);
  file.write(spline_to_json(spline));
  file.commit();
}

namespace {

// A uniform grid: count samples over [a, b].
struct GridRange {
  std::size_t count = 0;
  double a = 0, b = 0;
};

// What the device refuses of the job (float32's range), before the output exists.
void check_device_job(const vulkan::Evaluator& evaluator, const SampleOptions& options,
                      const std::vector<double>& positions, const GridRange& grid, Extrapolation how) {
  try {
    if (options.at) {
      evaluator.check_at(positions, options.derivative, how);
    } else {
      evaluator.check_uniform(grid.count, grid.a, grid.b, options.derivative, how);
    }
  } catch (const Error& e) {
    if (evaluator.precision() != vulkan::Precision::f32) throw;
    throw Error(e.kind(), std::string(e.what()) + " (use --precision f64)");
  }
}

// A sampling job: its explicit positions (--at), or where there are none, the grid.
struct SampleJob {
  std::span<const double> positions;
  GridRange grid;
  int derivative;
  Extrapolation how;
  unsigned threads;

  std::size_t count() const { return positions.empty() ? grid.count : positions.size(); }
  // The positions of samples [first, first + rows): the explicit ones, or the grid's worked out
  // into t.
  std::span<const double> positions_of(std::size_t first, std::size_t rows, std::vector<double>& t) const {
    if (!positions.empty()) return positions.subspan(first, rows);
    t.resize(rows);
    grid_positions(first, grid.count, grid.a, grid.b, t);
    return t;
  }
};

// Evaluates the job's samples [first, first + rows) on `threads` threads into values (resized);
// returns their positions where the writer needs them (empty otherwise).
std::span<const double> evaluate_chunk(const Spline& spline, const SampleJob& job, const SampleWriter& writer,
                                       std::size_t first, std::size_t rows, unsigned threads, std::vector<double>& t,
                                       std::vector<double>& values) {
  values.resize(rows * spline.dimension());
  if (!job.positions.empty()) {
    spline.evaluate(job.positions_of(first, rows, t), values, job.derivative, job.how, threads);
  } else {  // evaluate_grid works out its own positions
    spline.evaluate_grid(job.grid.count, job.grid.a, job.grid.b, first, values, job.derivative, job.how, threads);
  }
  return writer.writes_positions() ? job.positions_of(first, rows, t) : std::span<const double>();
}

// The job on the CPU, chunk by chunk. Where the writer can place each chunk in the file by
// itself (a binary format into a file), whole chunks go to the threads, each evaluated,
// encoded and written by one: the conversion and the copies into the file run side by side
// too, and the threads start once. Otherwise each chunk is evaluated on every thread, then
// written in order. Either way every sample has the bits of one thread.
void sample_on_cpu(const Spline& spline, const SampleJob& job, SampleWriter& writer) {
  const std::size_t total = job.count();
  const bool by_threads = writer.writes_at_positions() && resolve_threads(job.threads) > 1;
  const std::size_t chunk = by_threads ? thread_chunk_samples : chunk_samples;
  const std::size_t chunks = (total + chunk - 1) / chunk;
  auto rows_of = [&](std::size_t k) { return std::min(chunk, total - k * chunk); };
  if (by_threads) {
    parallel_for(chunks, 1, job.threads, [&](std::size_t begin, std::size_t end) {
      std::vector<double> t, values;
      detail::Vector<char> bytes;
      for (std::size_t k = begin; k < end; ++k) {
        const auto at = evaluate_chunk(spline, job, writer, k * chunk, rows_of(k), 1, t, values);
        writer.write_at(k * chunk, at, values, bytes);
      }
    });
    return;
  }
  std::vector<double> t, values;
  for (std::size_t k = 0; k < chunks; ++k) {
    const auto at = evaluate_chunk(spline, job, writer, k * chunk, rows_of(k), job.threads, t, values);
    writer.write(at, values);
  }
}

// The job on the device, written as its chunks come back.
void sample_on_device(vulkan::Evaluator& evaluator, std::size_t dimension, const SampleJob& job, SampleWriter& writer) {
  auto evaluate = [&](const auto& sink) {
    if (!job.positions.empty()) {
      evaluator.evaluate_at(job.positions, job.derivative, job.how, sink);
    } else {
      evaluator.evaluate_uniform(job.grid.count, job.grid.a, job.grid.b, job.derivative, job.how, sink);
    }
  };
  if (writer.format() == SampleFormat::f32) {  // floats: from float32 work, written without a conversion
    evaluate(vulkan::FloatSampleSink([&](std::size_t, std::span<const float> values) { writer.write(values); }));
    return;
  }
  // The device computes its own positions: the host works them out only for formats that hold them.
  std::vector<double> t;
  evaluate(vulkan::SampleSink([&](std::size_t first, std::span<const double> values) {
    const std::size_t rows = values.size() / dimension;
    writer.write(writer.writes_positions() ? job.positions_of(first, rows, t) : std::span<const double>(), values);
  }));
}

// The option combinations `sample` refuses, before any file is read.
void check_sample_options(const SampleOptions& options) {
  const bool device_named = options.device == "cpu" || options.device == "auto" || options.device == "gpu" ||
                            (options.device.starts_with("gpu:") && options.device.size() > 4);
  if (!device_named) throw usage("--device " + options.device + ": expected auto, cpu, gpu or gpu:N");
  if (options.precision && *options.precision != "f32" && *options.precision != "f64") {
    throw usage("--precision " + *options.precision + ": expected f32 or f64");
  }
  if (options.precision == "f32" && options.device == "cpu") {
    throw usage("--precision f32 needs a Vulkan device: the CPU path computes in float64");
  }
  if (options.count.has_value() == options.at.has_value()) {
    throw usage("give exactly one of --count K or --at FILE");
  }
  if (options.range && !options.count) throw usage("--range applies to --count, not to --at");
  if (options.derivative < 0) throw usage("--derivative " + std::to_string(options.derivative) + ": must be >= 0");
  if (options.antiderivative && *options.antiderivative < 1) {
    throw usage("--antiderivative " + std::to_string(*options.antiderivative) + ": must be >= 1");
  }
  if (options.antiderivative && options.derivative != 0) {
    throw usage("--antiderivative and --derivative exclude each other");
  }
}

}  // namespace

void run_sample(const SampleOptions& options) {
  check_sample_options(options);
  const SampleFormat format = sample_format_for(options.output);
  std::optional<Extrapolation> mode;
  if (options.extrapolate) mode = parse_extrapolation(*options.extrapolate);
  const std::size_t count = options.count ? parse_count(*options.count) : 0;
  std::optional<std::pair<double, double>> range;
  if (options.range) range.emplace(parse_range(*options.range));
  const unsigned threads = options.threads ? parse_threads(*options.threads) : 0;

  DeviceOpening opening(options.device);
  const Spline fitted = load_spline(options.source);
  const Spline spline = options.antiderivative ? fitted.antiderivative(*options.antiderivative) : fitted;
  std::vector<double> positions;  // --at
  std::size_t total = count;
  auto [a, b] = range.value_or(std::pair(spline.domain_begin(), spline.domain_end()));
  if (options.at) {
    positions = read_sample_positions(*options.at);
    total = positions.size();
    a = *std::min_element(positions.begin(), positions.end());
    b = *std::max_element(positions.begin(), positions.end());
  }
  // Refuse before writing anything: a mode or order the spline cannot take, a sample outside
  // the domain under --extrapolate error, or an output that cannot fit.
  const double ends[2] = {a, b};
  Extrapolation how{};
  try {
    how = check_sampling(spline.sampling_domain(), options.derivative, mode,
                         options.at ? std::span<const double>(positions) : std::span<const double>(ends));
  } catch (const Error& e) {
    if (e.kind() != ErrorKind::domain || !e.index()) {
      throw usage((mode ? "--extrapolate " + std::string(to_string(*mode)) + ": " : std::string()) + e.what());
    }
    const std::size_t i = *e.index();
    const std::string where = options.at ? *options.at + ": sample " + std::to_string(i + 1) : std::string("--range");
    throw Error(ErrorKind::domain, where + ": t = " + format_number(options.at ? positions[i] : ends[i]) +
                                       " is outside the domain [" + format_number(spline.domain_begin()) + ", " +
                                       format_number(spline.domain_end()) + "] (--extrapolate error)");
  }
  check_space(options.output, format, total, spline.dimension());

  // Where to evaluate, settled before the output file exists.
  std::optional<vulkan::Context> device = opening.get();
  if (device && options.device == "auto" && vulkan::auto_prefers_cpu(device->info(), options.precision == "f32")) {
    device.reset();  // lavapipe alone: the CPU path is the faster (see the README on --device auto)
  }
  const vulkan::Precision precision =
      options.precision == "f32" || (device && !options.precision && !device->info().float64) ? vulkan::Precision::f32
                                                                                              : vulkan::Precision::f64;
  std::optional<vulkan::Evaluator> evaluator;
  if (device) {
    try {
      evaluator.emplace(*device, spline, precision);
    } catch (const vulkan::VulkanError& e) {
      if (e.failure() != vulkan::Failure::unsupported) throw;
      throw vulkan::VulkanError(e.failure(), std::string(e.what()) + " (use --precision f32)", e.result());
    }
  }
  if (evaluator) check_device_job(*evaluator, options, positions, {total, a, b}, how);

  OutputFile file(options.output);
  SampleWriter writer(file, format, spline.dimension(), total, csv_header(spline.dimension()));
  const SampleJob job{positions, {total, a, b}, options.derivative, how, threads};
  if (evaluator) {
    sample_on_device(*evaluator, spline.dimension(), job, writer);
  } else {
    sample_on_cpu(spline, job, writer);
  }
  file.commit();
}

}  // namespace bspline::cli
