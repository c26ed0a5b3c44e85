// How many cores two threads get at this moment: the host throttles this kind of VM for
// seconds at a time, sometimes one virtual CPU and not the other, which slows lavapipe's two
// threads while a one-thread program runs on at full speed. The benchmarks print it beside
// their rates so a slow phase shows as one.
#pragma once

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <thread>

namespace bench {

// A dependent chain of `steps` multiply-adds (the same work at any vector width).
inline std::uint64_t spin(std::uint64_t steps) {
  std::uint64_t x = 1;
  for (std::uint64_t i = 0; i < steps; ++i) {
    x = x * 6364136223846793005u + 1442695040888963407u;
    asm volatile("" : "+r"(x));  // keeps the chain from being folded
  }
  return x;
}

// Two threads' chains run together, against one alone: 2.0 where both got a whole core.
// About 0.15 s.
inline double cores_for_two_threads(std::uint64_t steps = 20000000) {
  using Clock = std::chrono::steady_clock;
  auto seconds = [](auto&& work) {
    const auto start = Clock::now();
    work();
    return std::chrono::duration<double>(Clock::now() - start).count();
  };
  std::uint64_t sink[2] = {0, 0};
  auto alone = [&] { return seconds([&] { sink[0] = spin(steps); }); };
  const double before = alone();
  const double two = seconds([&] {
    std::thread other([&] { sink[1] = spin(steps); });
    sink[0] = spin(steps);
    other.join();
  });
  const double after = alone();  // the faster of the two, so a slow moment alone does not count
  asm volatile("" : : "r"(sink[0] + sink[1]));
  return 2 * std::min(before, after) / two;
}

}  // namespace bench
