// Benchmarks of the CPU path, single thread, printing figures (never a timed test):
//   fit      m = 1e6 natural cubic, non-uniform t
//   sorted   1e7 sorted samples of that spline
//   random   1e6 samples in random order
//   memory   peak RSS of fitting m = 1e7 scalar points (run in a child process)
// The data is the same as bench/scipy_bench.py makes: t_i = i + 0.5 sin(i), p_i = sin(t_i / 7)
// + 0.1 cos(3 t_i), so the two programs time the same job.
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "args.hpp"
#include "bspline/interpolate.hpp"

namespace {

using Clock = std::chrono::steady_clock;

struct Data {
  std::vector<double> t, p;
};

Data make_data(std::size_t count) {
  Data data{std::vector<double>(count), std::vector<double>(count)};
  for (std::size_t i = 0; i < count; ++i) {
    const double x = static_cast<double>(i);
    data.t[i] = x + 0.5 * std::sin(x);
    data.p[i] = std::sin(data.t[i] / 7) + 0.1 * std::cos(3 * data.t[i]);
  }
  return data;
}

// Best of `repeats` wall times of f(), in seconds.
template <typename F>
double best_time(int repeats, F&& f) {
  double best = 1e300;
  for (int r = 0; r < repeats; ++r) {
    const auto start = Clock::now();
    f();
    best = std::min(best, std::chrono::duration<double>(Clock::now() - start).count());
  }
  return best;
}

double peak_fit_memory_gib(std::size_t count) {
  const pid_t child = fork();
  if (child == 0) {
    const Data data = make_data(count);
    const bspline::Spline s = bspline::interpolate({data.t, data.p, 1}, 3, bspline::Boundary::natural());
    std::_Exit(s.coefficient_count() == count + 2 ? 0 : 1);
  }
  int status = 0;
  rusage usage{};
  wait4(child, &status, 0, &usage);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) return -1;
  return static_cast<double>(usage.ru_maxrss) / (1024.0 * 1024.0);  // ru_maxrss is in KiB
}

int run(int argc, char** argv) {
  const char* program = "bench_core";
  const char* usage = "bench_core [m = 1e6] [--no-memory]";
  std::size_t m = 1000000;
  bool memory = true;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--no-memory") == 0) {
      memory = false;
    } else if (i == 1 && argv[i][0] != '-') {
      m = bench::count_argument(program, usage, "m", argv[i], 1e9);
    } else {
      bench::usage_error(program, std::string("unexpected argument '") + argv[i] + "'", usage);
    }
  }
  const std::size_t sorted_count = 10 * m;
  const Data data = make_data(m + 1);
  const bspline::Points points{data.t, data.p, 1};

  bspline::Spline spline = bspline::interpolate(points, 3, bspline::Boundary::natural());
  const double fit = best_time(5, [&] { spline = bspline::interpolate(points, 3, bspline::Boundary::natural()); });

  std::vector<double> x(sorted_count);
  const double a = data.t.front();
  const double b = data.t.back();
  const double step = (b - a) / static_cast<double>(sorted_count - 1);
  for (std::size_t i = 0; i < sorted_count; ++i) x[i] = static_cast<double>(i) * step + a;
  std::vector<double> y(sorted_count);
  const double sorted = best_time(3, [&] { spline.evaluate(x, y); });

  std::vector<double> shuffled(m);
  std::mt19937_64 random(1);
  std::uniform_real_distribution<double> where(a, b);
  for (double& v : shuffled) v = where(random);
  std::vector<double> z(m);
  const double unsorted = best_time(3, [&] { spline.evaluate(shuffled, z); });

  std::printf("bspline core, single thread, m = %zu natural cubic\n", m);
  std::printf("fit            %10.4f s\n", fit);
  std::printf("sorted eval    %10.4f s  %8.1f Msamples/s  (%zu samples)\n", sorted, sorted_count / sorted / 1e6,
              sorted_count);
  std::printf("random eval    %10.4f s  %8.1f Msamples/s  (%zu samples)\n", unsorted, m / unsorted / 1e6, m);
  std::printf("checksum       %.17g %.17g\n", y[sorted_count / 3], z[m / 2]);

  // Calculus on the same spline: not-a-knot's fit beside natural's (target: within 10%), the
  // integral over the domain and the roots of f (targets: each at most the fit's time).
  bspline::Spline not_a_knot = bspline::interpolate(points, 3, bspline::Boundary::not_a_knot());
  const double knot_fit = best_time(5, [&] { not_a_knot = bspline::interpolate(points, 3, bspline::Boundary::not_a_knot()); });
  std::vector<double> integral;
  const double integral_time = best_time(3, [&] { integral = spline.integral(a, b); });
  std::vector<bspline::Spline::Root> roots;
  const double roots_time = best_time(3, [&] { roots = spline.roots(0.0); });
  std::printf("calculus       not-a-knot fit %.4f s (%.2fx natural's)   integral %.4f s (%.2fx the fit)   "
              "roots %.4f s (%.2fx the fit, %zu roots)   checksum %.17g\n",
              knot_fit, knot_fit / fit, integral_time, integral_time / fit, roots_time, roots_time / fit, roots.size(),
              integral[0]);
  if (memory) {
    std::printf("peak memory    %10.3f GiB  (fit of m = 1e7 scalar points, cubic, whole process)\n",
                peak_fit_memory_gib(10000001));
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return bench::run_main("bench_core", [&] { return run(argc, argv); });
}
