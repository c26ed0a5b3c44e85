// Internal: BSPLINE_VECTOR_CLONES compiles a function for the widest vectors the processor has
// (AVX-512, AVX2 or the baseline, chosen at load time). Only for loops whose every operation is
// exact or correctly rounded (comparisons, maxima, divisions), so every width gives the same
// results.
#pragma once

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define BSPLINE_VECTOR_CLONES [[gnu::target_clones("avx512f", "avx2", "default")]]
#else
#define BSPLINE_VECTOR_CLONES
#endif
