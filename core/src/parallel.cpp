#include "bspline/parallel.hpp"

#include <algorithm>
#include <atomic>
#include <cassert>
#include <exception>
#include <system_error>
#include <thread>
#include <vector>

namespace bspline {

unsigned resolve_threads(unsigned threads) {
  return threads != 0 ? threads : std::max(1u, std::thread::hardware_concurrency());
}

namespace detail {

void parallel_pieces(std::size_t count, std::size_t grain, unsigned threads,
                     const std::function<void(std::size_t, std::size_t)>& work) {
  assert(grain >= 1 && count >= 2 * grain && threads != 1);
  const std::size_t most = resolve_threads(threads);
  // About four pieces a thread: enough to even out a noisy neighbour, few enough that each
  // piece's start-up (a span search, a buffer) stays negligible.
  const std::size_t piece = std::max(grain, count / (4 * most) + 1);
  const std::size_t pieces = (count + piece - 1) / piece;
  if (most == 1 || pieces < 2) {
    if (count > 0) work(0, count);
    return;
  }
  std::vector<std::exception_ptr> failures(pieces);
  std::atomic<std::size_t> next{0};
  auto run = [&] {
    for (std::size_t k = next++; k < pieces; k = next++) {
      try {
        work(k * piece, std::min(count, (k + 1) * piece));
      } catch (...) {
        failures[k] = std::current_exception();
      }
    }
  };
  {
    std::vector<std::jthread> pool;
    const std::size_t helpers = std::min(most, pieces) - 1;
    for (std::size_t h = 0; h < helpers; ++h) {
      try {
        pool.emplace_back(run);
      } catch (const std::system_error&) {
        break;  // no more threads to be had: the ones started (and this one) do the rest
      }
    }
    run();
  }
  for (const std::exception_ptr& failure : failures) {
    if (failure) std::rethrow_exception(failure);
  }
}

}  // namespace detail

std::string_view vector_variant() {
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
  // The order of BSPLINE_VECTOR_CLONES' resolver: the widest the processor has.
  if (__builtin_cpu_supports("avx512f")) return "avx512f";
  if (__builtin_cpu_supports("avx2")) return "avx2";
#endif
  return "baseline";
}

}  // namespace bspline
