// CPU work on several threads: the one mechanism the core's evaluation, the batch fit and the
// tools' samplers share. A piece of work is a range of indices; results must not depend on how
// the range is split (each index is computed alone), so any thread count gives the same bits.
#pragma once

#include <cstddef>
#include <functional>
#include <string_view>

namespace bspline {

// The threads a request for `threads` means: 0 is one per hardware thread (at least 1).
unsigned resolve_threads(unsigned threads);

namespace detail {
// parallel_for's pieces on threads (count >= 2 * grain, threads != 1).
void parallel_pieces(std::size_t count, std::size_t grain, unsigned threads,
                     const std::function<void(std::size_t begin, std::size_t end)>& work);
}  // namespace detail

// Runs work(begin, end) over disjoint pieces covering [0, count), each at least `grain` long
// (but the last), on up to `threads` threads (0: one per hardware thread), the caller's among
// them. Pieces are handed out one at a time, so a thread slowed by its neighbours takes fewer.
// Below two pieces' worth, or with one thread, work(0, count) runs on the caller's thread at
// the cost of a call (no thread, no allocation). After every thread has finished, rethrows the
// exception of the first piece (in index order) that threw; the other pieces still ran.
// Preconditions: grain >= 1.
template <typename Work>
void parallel_for(std::size_t count, std::size_t grain, unsigned threads, Work&& work) {
  if (count < 2 * grain || threads == 1) {
    if (count > 0) work(std::size_t{0}, count);
    return;
  }
  detail::parallel_pieces(count, grain, threads, work);
}

// Which of the core's SIMD builds the evaluation kernels run on this processor: "avx512f",
// "avx2" or "baseline" (one binary carries all three and picks at load time).
std::string_view vector_variant();

}  // namespace bspline
