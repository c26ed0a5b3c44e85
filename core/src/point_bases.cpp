#include "point_bases.hpp"

#include <algorithm>
#include <cstring>

#include "vector_clones.hpp"

namespace bspline {

namespace {

// Four consecutive entries of an array from `at + k` on, as one Block (lane l: at[k + l]).
struct Lanes {
  const double* at;
  Block operator[](int k) const {
    Block v;
    std::memcpy(&v, at + k, sizeof v);
    return v;
  }
};

template <int Degree>
BSPLINE_VECTOR_CLONES void point_bases_of(const double* knots, int runtime_degree, std::size_t first_span,
                                          std::size_t count, const double* t,
                                          const std::array<const double*, max_degree>& levels, double* out) {
  const int n = Degree > 0 ? Degree : runtime_degree;
  const auto width = static_cast<std::size_t>(n + 1);
  std::size_t q = 0;
  for (; q + block_lanes <= count; q += block_lanes) {
    Block tq;
    std::memcpy(&tq, t + q, sizeof tq);
    const Lanes lambda{knots + first_span + q};
    // Inlined: a lambda is not cloned with its function, so as a call it would run the baseline.
    const auto level_of = [&](int p) __attribute__((always_inline)) {
      return Lanes{levels[static_cast<std::size_t>(p - 1)] + q};
    };
    std::array<Block, max_degree + 1> N;
    basis_triangle<Degree, TrianglePoint::first_knot>(n, lambda, level_of, tq, 0, N.data());
    for (std::size_t l = 0; l < block_lanes; ++l) {
      for (std::size_t r = 0; r < width; ++r) out[(q + l) * width + r] = N[r][l];
    }
  }
  for (; q < count; ++q) {
    const auto level_of = [&](int p) __attribute__((always_inline)) {
      return levels[static_cast<std::size_t>(p - 1)] + q;
    };
    basis_triangle<Degree, TrianglePoint::first_knot>(n, knots + first_span + q, level_of, t[q], 0, out + q * width);
  }
}

}  // namespace

void point_bases(const double* knots, int degree, std::size_t first_span, std::size_t count, const double* t,
                 const std::array<const double*, max_degree>& levels, double* out) {
  assert(degree >= 1 && degree <= max_degree && first_span >= static_cast<std::size_t>(degree));
  assert(std::equal(t, t + count, knots + first_span));
  with_fixed_degree(degree,
                    [&]<int Degree>() { point_bases_of<Degree>(knots, degree, first_span, count, t, levels, out); });
}

}  // namespace bspline
