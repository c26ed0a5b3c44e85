// Batches: 1e4 animation curves (natural cubics in 3-D, 10..1000 points each) x 1e3 uniform
// samples in one dispatch, beside one curve with as many points as the whole batch sampled as
// many times (the same samples per knot interval, so the same work per sample), and beside a
// 1000-point curve (10^4 samples per interval: the span cached almost always); all float32 in
// one dispatch into a device buffer on the same device. Also the CPU fit of the batch on one
// thread and on all. Usage: bench_batch [curves = 10000] [samples per curve = 1000] [--device S]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "args.hpp"
#include "bspline/batch.hpp"
#include "bspline/interpolate.hpp"
#include "bspline/vulkan/batch.hpp"
#include "bspline/vulkan/buffer.hpp"
#include "bspline/vulkan/context.hpp"
#include "bspline/vulkan/evaluator.hpp"

namespace {

using Clock = std::chrono::steady_clock;
using namespace bspline;

double seconds_since(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

// The best of `runs` timings of f().
template <typename F>
double best_seconds(int runs, F&& f) {
  double best = 1e300;
  for (int r = 0; r < runs; ++r) {
    const auto start = Clock::now();
    f();
    best = std::min(best, seconds_since(start));
  }
  return best;
}

int run(int argc, char** argv) {
  const char* program = "bench_batch";
  const char* usage = "bench_batch [curves = 10000] [samples per curve = 1000] [--device SELECTOR]";
  std::size_t curves = 10000, per_curve = 1000;
  std::string device;
  int positional = 0;
  for (int a = 1; a < argc; ++a) {
    if (std::strcmp(argv[a], "--device") == 0 && a + 1 < argc) {
      device = argv[++a];
    } else if (argv[a][0] != '-' && positional == 0) {
      curves = bench::count_argument(program, usage, "the curve count", argv[a], 1e7);
      ++positional;
    } else if (argv[a][0] != '-' && positional == 1) {
      per_curve = bench::count_argument(program, usage, "the samples per curve", argv[a], 1e9);
      ++positional;
    } else {
      bench::usage_error(program, std::string("unexpected argument '") + argv[a] + "'", usage);
    }
  }
  constexpr std::size_t d = 3;

  // The batch's problems: 10..1000 points each, irregular t, random 3-D points.
  std::mt19937_64 random(7);
  std::uniform_int_distribution<std::size_t> length(10, 1000);
  std::uniform_real_distribution<double> gap(0.5, 1.5), value(-1, 1);
  std::vector<std::vector<double>> ts(curves), ps(curves);
  std::vector<CurveProblem> problems;
  std::size_t points = 0;
  for (std::size_t i = 0; i < curves; ++i) {
    const std::size_t n = length(random);
    points += n;
    double t = 0;
    for (std::size_t k = 0; k < n; ++k) ts[i].push_back(t += gap(random));
    for (std::size_t k = 0; k < n * d; ++k) ps[i].push_back(value(random));
    problems.push_back({{ts[i], ps[i], d}, 3, Boundary::natural()});
  }
  const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
  std::vector<Spline> splines;
  const double fit_one = best_seconds(2, [&] { splines = interpolate_all(problems, 1); });
  const double fit_all = best_seconds(2, [&] { splines = interpolate_all(problems, cores); });
  std::printf("CPU fit of %zu curves (%zu points, d = 3): %.1f ms on 1 thread, %.1f ms on %u (%.2fx)\n", curves,
              points, fit_one * 1e3, fit_all * 1e3, cores, fit_one / fit_all);

  vulkan::ContextOptions options;
  options.device = device;
  vulkan::Context context(options);
  std::printf("device: %s\n", context.info().name.c_str());
  const std::size_t total = curves * per_curve;

  // The batch: one dispatch of curves x per_curve samples, packed, into a device buffer.
  vulkan::Batch batch(context, splines, vulkan::Precision::f32);
  const std::vector<vulkan::CurveRequest> requests(curves, vulkan::CurveRequest{per_curve, {}, {}});
  vulkan::BatchPlan plan = batch.plan(requests, vulkan::Layout::packed);
  vulkan::Buffer batch_out(context, plan.placement().end, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, false);
  batch.evaluate_into(plan, batch_out.handle());  // first use: pipeline creation

  // Single curves, the same number of samples in one dispatch each.
  struct Single {
    vulkan::Evaluator evaluator;
    vulkan::Buffer out;
    double a, b;
  };
  auto make_single = [&](const Spline& spline, std::uint32_t samples_per_invocation) {
    vulkan::EvaluatorOptions single_options;
    single_options.chunk_bytes = total * d * sizeof(float);
    single_options.samples_per_invocation = samples_per_invocation;
    Single single{vulkan::Evaluator(context, spline, vulkan::Precision::f32, single_options),
                  vulkan::Buffer(context, total * d * sizeof(float), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, false),
                  spline.domain_begin(), spline.domain_end()};
    single.evaluator.evaluate_uniform_into(single.out.handle(), 0, total, single.a, single.b);  // pipeline
    return single;
  };
  auto time_single = [&](Single& single) {
    return best_seconds(1, [&] {
      single.evaluator.evaluate_uniform_into(single.out.handle(), 0, total, single.a, single.b);
    });
  };
  std::vector<double> long_t, long_p;
  double t = 0;
  for (std::size_t k = 0; k < points; ++k) long_t.push_back(t += gap(random));
  for (std::size_t k = 0; k < points * d; ++k) long_p.push_back(value(random));
  const Spline long_curve = interpolate({long_t, long_p, d}, 3, Boundary::natural());
  // The same density at the single curve's own run length (0: its default) and at the batch's.
  Single equal = make_single(long_curve, 0);
  Single equal_run = make_single(long_curve, batch.samples_per_invocation());
  const Spline& short_curve = *std::max_element(
      splines.begin(), splines.end(), [](const Spline& x, const Spline& y) { return x.intervals() < y.intervals(); });
  Single dense_single = make_single(short_curve, 0);
  // The best of five alternated rounds: the host throttles this kind of VM for seconds at a time.
  double batch_seconds = INFINITY, equal_seconds = INFINITY, equal_run_seconds = INFINITY, dense_seconds = INFINITY;
  for (int round = 0; round < 5; ++round) {
    batch_seconds = std::min(batch_seconds, best_seconds(1, [&] { batch.evaluate_into(plan, batch_out.handle()); }));
    equal_seconds = std::min(equal_seconds, time_single(equal));
    equal_run_seconds = std::min(equal_run_seconds, time_single(equal_run));
    dense_seconds = std::min(dense_seconds, time_single(dense_single));
  }
  const double equal_density = static_cast<double>(total) / equal_seconds / 1e6;
  const double equal_density_run = static_cast<double>(total) / equal_run_seconds / 1e6;
  const double dense = static_cast<double>(total) / dense_seconds / 1e6;

  const double batch_rate = static_cast<double>(total) / batch_seconds / 1e6;
  std::printf("batch   %zu curves x %zu samples, one dispatch:        %7.1f Msamples/s\n", curves, per_curve, batch_rate);
  std::printf(
      "single  1 curve of %zu points x %zu samples (same density): %7.1f Msamples/s   (%u samples an invocation)\n",
      points, total, equal_density, equal.evaluator.samples_per_invocation());
  std::printf("single  the same, at the batch's %u samples an invocation:      %7.1f Msamples/s\n",
              batch.samples_per_invocation(), equal_density_run);
  std::printf("single  1 curve of %zu points x %zu samples (dense):        %7.1f Msamples/s\n", short_curve.intervals() + 1,
              total, dense);
  std::printf(
      "batch / single at the same density and run length: %.0f%% (target >= 80%%); at the single's own: %.0f%%; "
      "batch pipeline %.1f ms\n",
      100 * batch_rate / equal_density_run, 100 * batch_rate / equal_density, batch.pipeline_seconds() * 1e3);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return bench::run_main("bench_batch", [&] { return run(argc, argv); });
}
