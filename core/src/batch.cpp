#include "bspline/batch.hpp"

#include <algorithm>
#include <atomic>
#include <exception>
#include <optional>
#include <string>
#include <thread>

#include "bspline/error.hpp"

namespace bspline {

std::vector<Spline> interpolate_all(std::span<const CurveProblem> problems, unsigned threads) {
  if (threads == 0) threads = std::max(1u, std::thread::hardware_concurrency());
  threads = static_cast<unsigned>(std::min<std::size_t>(threads, std::max<std::size_t>(problems.size(), 1)));
  std::vector<std::optional<Spline>> results(problems.size());
  std::vector<std::exception_ptr> failures(problems.size());
  std::atomic<std::size_t> next{0};
  // Curves are handed out one at a time: their sizes differ, so static slices would not balance.
  auto work = [&] {
    for (std::size_t i = next++; i < problems.size(); i = next++) {
      try {
        results[i].emplace(interpolate(problems[i].points, problems[i].degree, problems[i].boundary));
      } catch (...) {
        failures[i] = std::current_exception();
      }
    }
  };
  {
    std::vector<std::jthread> pool;
    for (unsigned t = 1; t < threads; ++t) pool.emplace_back(work);
    work();
  }
  for (std::size_t i = 0; i < problems.size(); ++i) {
    if (!failures[i]) continue;
    try {
      std::rethrow_exception(failures[i]);
    } catch (const Error& error) {
      throw Error(error.kind(), "curve " + std::to_string(i) + ": " + error.what(), error.index());
    }
  }
  std::vector<Spline> splines;
  splines.reserve(problems.size());
  for (auto& result : results) splines.push_back(std::move(*result));
  return splines;
}

}  // namespace bspline
