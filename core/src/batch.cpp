#include "bspline/batch.hpp"

#include <algorithm>
#include <exception>
#include <optional>
#include <string>

#include "bspline/error.hpp"
#include "bspline/parallel.hpp"

namespace bspline {

std::vector<Spline> interpolate_all(std::span<const CurveProblem> problems, unsigned threads) {
  std::vector<std::optional<Spline>> results(problems.size());
  std::vector<std::exception_ptr> failures(problems.size());
  parallel_for(problems.size(), 1, threads, [&](std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; ++i) {
      try {
        results[i].emplace(interpolate(problems[i].points, problems[i].degree, problems[i].boundary));
      } catch (...) {
        failures[i] = std::current_exception();  // the first failing curve by index is reported
      }
    }
  });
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
