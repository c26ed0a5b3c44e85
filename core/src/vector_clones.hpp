// Internal: BSPLINE_VECTOR_CLONES compiles a function for the widest vectors the processor has
// (AVX-512, AVX2 or the baseline, chosen at load time). Only for loops whose every operation is
// exact or correctly rounded (comparisons, maxima, divisions), so every width gives the same
// results. And Block, the vector of doubles such loops compute with where GCC's own
// vectorization does not reach (a basis triangle per lane).
#pragma once

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define BSPLINE_VECTOR_CLONES [[gnu::target_clones("avx512f", "avx2", "default")]]
#else
#define BSPLINE_VECTOR_CLONES
#endif

#include <cstddef>

namespace bspline {

// Values side by side, one per lane: one SIMD vector of doubles (AVX2's width; two SSE2
// registers on the baseline build). The loops over Blocks give each lane the arithmetic of one
// double, so the bits of the scalar path.
constexpr std::size_t block_lanes = 4;
using Block = double __attribute__((vector_size(block_lanes * sizeof(double))));

}  // namespace bspline
