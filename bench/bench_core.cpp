// Benchmarks of the CPU path, single thread unless stated, printing figures (never a timed test):
//   fit      m = 1e6 natural cubic, non-uniform t, beside the Thomas algorithm's natural cubic
//            (bench/limits.hpp); degrees 1, 5, 7 and the periodic cubic
//   sorted   1e7 sorted samples of that spline, beside a loop that only stores 1e7 doubles;
//            d = 3, degree 5, and on every hardware thread
//   random   1e6 samples in random order
//   memory   peak RSS of fitting m = 1e7 scalar points (run in a child process)
// The jobs of a ratio (the fits and Thomas; the evaluations and the write bound) take alternated
// turns, each figure the best of its turns. The data is the same as bench/scipy_bench.py makes:
// t_i = i + 0.5 sin(i), p_i = sin(t_i / 7) + 0.1 cos(3 t_i), so the two programs time the same job.
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "args.hpp"
#include "bspline/grid.hpp"
#include "bspline/interpolate.hpp"
#include "bspline/parallel.hpp"
#include "limits.hpp"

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

// The same for jobs compared with each other, their turns alternated (f, g, ..., f, g, ...):
// a slow phase of the machine then weighs on all of them, not on one side of a ratio.
template <typename... F>
std::array<double, sizeof...(F)> best_times(int repeats, F&&... f) {
  std::array<double, sizeof...(F)> best;
  best.fill(1e300);
  for (int r = 0; r < repeats; ++r) {
    std::size_t k = 0;
    ((best[k] = std::min(best[k], best_time(1, f)), ++k), ...);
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

// Fits of m + 1 points against the Thomas algorithm's natural cubic on the same points.
double bench_fits(const Data& data) {
  const bspline::Points points{data.t, data.p, 1};
  std::vector<double> second;
  bspline::Spline spline = bspline::interpolate(points, 3, bspline::Boundary::natural());
  Data periodic = data;
  periodic.p.back() = periodic.p.front();
  const bspline::Points closed{periodic.t, periodic.p, 1};
  const auto fit_of = [&](const bspline::Points& on, int degree, const bspline::Boundary& boundary) {
    return [&spline, &on, degree, boundary] { spline = bspline::interpolate(on, degree, boundary); };
  };
  const auto [thomas, fit, linear, quintic, septic, cyclic] = best_times(
      5, [&] { second = bench::thomas_natural_cubic(data.t, data.p); }, fit_of(points, 3, bspline::Boundary::natural()),
      fit_of(points, 1, bspline::Boundary::natural()), fit_of(points, 5, bspline::Boundary::natural()),
      fit_of(points, 7, bspline::Boundary::natural()), fit_of(closed, 3, bspline::Boundary::periodic()));
  std::printf("thomas         %10.4f s  (natural cubic, second derivatives by the Thomas algorithm)  checksum %.17g\n",
              thomas, second[second.size() / 3]);
  std::printf("fit            %10.4f s  (%.2fx Thomas)\n", fit, fit / thomas);
  std::printf(
      "fits           degree 1 %.4f s (%.2fx Thomas)   degree 5 %.4f s (%.2fx)   degree 7 %.4f s (%.2fx)   "
      "periodic cubic %.4f s (%.2fx)\n",
      linear, linear / thomas, quintic, quintic / thomas, septic, septic / thomas, cyclic, cyclic / thomas);
  return fit;
}

// Sorted evaluation against the write bound, 3D and quintic beside it, and all threads.
void bench_sorted(const Data& data, const bspline::Spline& spline, std::size_t count) {
  const double a = data.t.front();
  const double b = data.t.back();
  std::vector<double> x(count);
  bspline::grid_positions(0, count, a, b, x);
  std::vector<double> y(3 * count);
  const std::span<double> scalar(y.data(), count);
  std::vector<double> p3(3 * data.p.size());
  for (std::size_t i = 0; i < data.p.size(); ++i) {
    for (std::size_t k = 0; k < 3; ++k) p3[3 * i + k] = data.p[i] * static_cast<double>(k + 1) + static_cast<double>(k);
  }
  const bspline::Spline space = bspline::interpolate({data.t, p3, 3}, 3, bspline::Boundary::natural());
  const bspline::Spline quintic = bspline::interpolate({data.t, data.p, 1}, 5, bspline::Boundary::natural());
  std::vector<double> check(count);
  const auto [bound, sorted, spatial, fifth, all] = best_times(
      5, [&] { bench::store_doubles(scalar, a); }, [&] { spline.evaluate(x, scalar, 0, {}, 1); },
      [&] { space.evaluate(x, y, 0, {}, 1); }, [&] { quintic.evaluate(x, scalar, 0, {}, 1); },
      [&] { spline.evaluate(x, check, 0, {}, 0); });
  std::printf("write bound    %10.4f s  %8.1f Mdoubles/s  (one core storing %zu doubles)\n", bound, count / bound / 1e6,
              count);
  std::printf("sorted eval    %10.4f s  %8.1f Msamples/s  (%zu samples, %.0f%% of the write bound; vectors: %s)\n",
              sorted, count / sorted / 1e6, count, 100 * bound / sorted,
              std::string(bspline::vector_variant()).c_str());
  std::printf(
      "sorted others  d = 3 cubic %.4f s (%.0f%% of 3x the write bound)   degree 5 %.4f s (%.0f%% of the bound)\n",
      spatial, 300 * bound / spatial, fifth, 100 * bound / fifth);
  const unsigned threads = bspline::resolve_threads(0);
  spline.evaluate(x, scalar, 0, {}, 1);
  std::printf("sorted threads %10.4f s  %8.1f Msamples/s  (%u threads: %.2fx one; %s)\n", all, count / all / 1e6,
              threads, sorted / all,
              std::equal(check.begin(), check.end(), scalar.begin()) ? "same bits" : "DIFFERENT BITS");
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
  const Data data = make_data(m + 1);
  const bspline::Points points{data.t, data.p, 1};
  std::printf("bspline core, single thread unless a line says otherwise, m = %zu natural cubic\n", m);
  const double fit = bench_fits(data);
  const bspline::Spline spline = bspline::interpolate(points, 3, bspline::Boundary::natural());
  bench_sorted(data, spline, 10 * m);

  const double a = data.t.front();
  const double b = data.t.back();
  std::vector<double> shuffled(m);
  std::mt19937_64 random(1);
  std::uniform_real_distribution<double> where(a, b);
  for (double& v : shuffled) v = where(random);
  std::vector<double> z(m);
  const double unsorted = best_time(3, [&] { spline.evaluate(shuffled, z, 0, {}, 1); });
  std::printf("random eval    %10.4f s  %8.1f Msamples/s  (%zu samples)\n", unsorted, m / unsorted / 1e6, m);
  std::printf("checksum       %.17g %.17g\n", spline.evaluate(b / 3)[0], z[m / 2]);

  // Calculus on the same spline: not-a-knot's fit beside natural's (target: within 10%), the
  // integral over the domain and the roots of f (targets: each at most the fit's time).
  bspline::Spline not_a_knot = bspline::interpolate(points, 3, bspline::Boundary::not_a_knot());
  const double knot_fit =
      best_time(5, [&] { not_a_knot = bspline::interpolate(points, 3, bspline::Boundary::not_a_knot()); });
  std::vector<double> integral;
  const double integral_time = best_time(3, [&] { integral = spline.integral(a, b); });
  std::vector<bspline::Spline::Root> roots;
  const double roots_time = best_time(3, [&] { roots = spline.roots(0.0); });
  std::printf(
      "calculus       not-a-knot fit %.4f s (%.2fx natural's)   integral %.4f s (%.2fx the fit)   "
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
