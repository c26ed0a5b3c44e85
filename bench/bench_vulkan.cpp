// The Vulkan evaluator's figures, all on one device in one run: uniform sampling of an
// m = 1e6 natural cubic (the data of bench_core) in float32 and float64, beside the
// write-only shader (the device's write bound) and the single-thread CPU path (each the best of
// five rounds, the CPU path's turns alternated with float32's); the pipeline creation time and
// the first-dispatch latency; and a 1e9-sample float32 stream with its peak memory.
// Usage: bench_vulkan [samples = 1e8] [--intervals m = 1e6] [--rounds R = 5] [--chunk-bytes B]
//                     [--device SELECTOR] [--billion]
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "args.hpp"
#include "bspline/interpolate.hpp"
#include "bspline/vulkan/context.hpp"
#include "bspline/vulkan/evaluator.hpp"
#include "bspline/vulkan/testing.hpp"

namespace {

using Clock = std::chrono::steady_clock;
using namespace bspline;

double seconds_since(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

double peak_rss_gib() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_maxrss) / (1024.0 * 1024.0);
}

// Streams `count` uniform samples through the evaluator into host memory, in the evaluator's
// precision (floats or doubles, as a caller that keeps them would); returns samples per second.
double stream(vulkan::Evaluator& evaluator, std::size_t count, double a, double b, double& checksum) {
  auto add = [&](std::size_t, auto values) { checksum += static_cast<double>(values[values.size() / 2]); };
  const auto start = Clock::now();
  if (evaluator.precision() == vulkan::Precision::f32) {
    evaluator.evaluate_uniform(count, a, b, 0, {}, vulkan::FloatSampleSink(add));
  } else {
    evaluator.evaluate_uniform(count, a, b, 0, {}, vulkan::SampleSink(add));
  }
  return static_cast<double>(count) / seconds_since(start);
}

int run(int argc, char** argv) {
  const char* program = "bench_vulkan";
  const char* usage =
      "bench_vulkan [samples = 1e8] [--intervals m = 1e6] [--rounds R = 5] [--chunk-bytes B] [--device SELECTOR] "
      "[--billion]";
  std::size_t samples = 100000000;
  std::string selector = "auto";
  bool billion = false;
  std::size_t m = 1000000;
  std::size_t rounds = 5;
  std::size_t chunk_bytes = vulkan::EvaluatorOptions{}.chunk_bytes;
  bool have_samples = false;
  for (int i = 1; i < argc; ++i) {
    const bool has_value = i + 1 < argc;
    if (std::strcmp(argv[i], "--device") == 0 && has_value) {
      selector = argv[++i];
    } else if (std::strcmp(argv[i], "--intervals") == 0 && has_value) {
      m = bench::count_argument(program, usage, "--intervals", argv[++i], 1e9);
    } else if (std::strcmp(argv[i], "--rounds") == 0 && has_value) {
      rounds = bench::count_argument(program, usage, "--rounds", argv[++i], 100);
    } else if (std::strcmp(argv[i], "--chunk-bytes") == 0 && has_value) {
      chunk_bytes = bench::count_argument(program, usage, "--chunk-bytes", argv[++i], 1e10);
    } else if (std::strcmp(argv[i], "--billion") == 0) {
      billion = true;
    } else if (argv[i][0] != '-' && !have_samples) {
      samples = bench::count_argument(program, usage, "the sample count", argv[i]);
      have_samples = true;
    } else {
      bench::usage_error(program, std::string("unexpected argument '") + argv[i] + "'", usage);
    }
  }
  std::vector<double> t(m + 1), p(m + 1);
  for (std::size_t i = 0; i <= m; ++i) {
    const double x = static_cast<double>(i);
    t[i] = x + 0.5 * std::sin(x);
    p[i] = std::sin(t[i] / 7) + 0.1 * std::cos(3 * t[i]);
  }
  const Spline spline = interpolate({t, p, 1}, 3, Boundary::natural());
  const double a = spline.domain_begin();
  const double b = spline.domain_end();

  vulkan::ContextOptions options;
  options.device = selector;
  const vulkan::Context context(options);
  const vulkan::DeviceInfo& info = context.info();
  std::printf("device: %s (%s, Vulkan %s)\n", info.name.c_str(), std::string(vulkan::type_name(info.type)).c_str(),
              vulkan::api_version_text(info.api_version).c_str());
  std::printf(
      "job: %zu uniform samples of an m = %zu natural cubic, values back into host memory (as floats or doubles)\n",
      samples, m);
  double checksum = 0;
  // One pass of the CPU path (one thread, the same samples), its rate.
  auto cpu_pass = [&] {
    const std::size_t chunk = 1 << 16;
    std::vector<double> x(chunk), y(chunk);
    const double step = samples > 1 ? (b - a) / static_cast<double>(samples - 1) : 0.0;
    const auto start = Clock::now();
    for (std::size_t first = 0; first < samples; first += chunk) {
      const std::size_t n = std::min(chunk, samples - first);
      for (std::size_t i = 0; i < n; ++i) x[i] = static_cast<double>(first + i) * step + a;
      spline.evaluate(std::span<const double>(x.data(), n), std::span<double>(y.data(), n), 0, {}, 1);
      checksum += y[n / 2];
    }
    return static_cast<double>(samples) / seconds_since(start);
  };
  double cpu_rate = 0, f32_rate = 0;
  for (vulkan::Precision precision : {vulkan::Precision::f32, vulkan::Precision::f64}) {
    if (precision == vulkan::Precision::f64 && !info.float64) continue;
    const char* name = precision == vulkan::Precision::f32 ? "float32" : "float64";
    vulkan::EvaluatorOptions evaluator_options;
    evaluator_options.chunk_bytes = chunk_bytes;
    vulkan::Evaluator writer =
        vulkan::testing::make_evaluator(context, spline, precision, evaluator_options, {.write_only = true});
    vulkan::Evaluator evaluator(context, spline, precision, evaluator_options);
    stream(evaluator, 1000, a, b, checksum);  // pipeline creation and a first small dispatch
    const double pipeline = evaluator.stats().pipeline_seconds;
    const double first = evaluator.stats().first_chunk_seconds;
    stream(writer, 1000, a, b, checksum);
    // The best of `rounds` alternations: the host throttles this kind of VM for seconds at a time
    // (one core's rate varies 1.8x within a minute). The CPU path takes its turns beside
    // float32's, so the ratio of the two is not one side's fast phase against the other's slow one.
    double write_rate = 0, rate = 0;
    for (std::size_t round = 0; round < rounds; ++round) {
      write_rate = std::max(write_rate, stream(writer, samples, a, b, checksum));
      rate = std::max(rate, stream(evaluator, samples, a, b, checksum));
      if (precision == vulkan::Precision::f32) cpu_rate = std::max(cpu_rate, cpu_pass());
    }
    if (precision == vulkan::Precision::f32) f32_rate = rate;
    std::printf("%s  cubic %8.1f Msamples/s   write-only %8.1f Msamples/s   ratio %5.1f%%   "
                "(pipeline %.1f ms, first dispatch of 1000 samples %.2f ms, %zu samples a chunk)\n",
                name, rate / 1e6, write_rate / 1e6, 100 * rate / write_rate, pipeline * 1e3, (first - pipeline) * 1e3,
                evaluator.chunk_samples());
  }
  std::printf("CPU     cubic %8.1f Msamples/s   (single thread, float64)   float32 / CPU %.2fx\n", cpu_rate / 1e6,
              f32_rate / cpu_rate);
  if (billion) {
    vulkan::Evaluator evaluator(context, spline, vulkan::Precision::f32);
    const std::size_t count = 1000000000;
    const double rate = stream(evaluator, count, a, b, checksum);
    std::printf("1e9 samples float32: %.1f s, %.1f Msamples/s, %zu chunks, peak memory of the process %.2f GiB\n",
                static_cast<double>(count) / rate, rate / 1e6, evaluator.stats().chunks, peak_rss_gib());
  }
  std::printf("checksum %.6g\n", checksum);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return bench::run_main("bench_vulkan", [&] { return run(argc, argv); });
}
