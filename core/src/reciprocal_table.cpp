#include "reciprocal_table.hpp"

namespace bspline {

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
[[gnu::target_clones("avx512f", "avx2", "default")]]
#endif
void reciprocal_differences(const double* lambda, std::size_t count, std::size_t p, double* out) {
  for (std::size_t q = 0; q < count; ++q) out[q] = 1.0 / (lambda[q + p] - lambda[q]);
}

}  // namespace bspline
