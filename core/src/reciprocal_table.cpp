#include "reciprocal_table.hpp"

#include "vector_clones.hpp"

namespace bspline {

BSPLINE_VECTOR_CLONES
void reciprocal_differences(const double* lambda, std::size_t count, std::size_t p, double* out) {
  for (std::size_t q = 0; q < count; ++q) out[q] = 1.0 / (lambda[q + p] - lambda[q]);
}

}  // namespace bspline
