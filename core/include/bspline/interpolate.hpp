// Seed step 4: assemble A c = d from the points and the end conditions, solve it, and return
// the interpolating spline. This is the public entry point of the core: it validates its
// inputs once, and the kernels below it only assert.
#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include "bspline/banded.hpp"
#include "bspline/boundary.hpp"
#include "bspline/detail/memory.hpp"
#include "bspline/spline.hpp"

namespace bspline {

// The points (t_i, p_i), i = 0..m: t strictly increasing, p row-major, (m + 1) rows of
// `dimension` values.
struct Points {
  std::span<const double> t;
  std::span<const double> values;
  std::size_t dimension = 1;
};

// The linear system of seed step 4, before it is solved.
struct CollocationSystem {
  detail::Vector<double> knots;  // lambda_0 .. lambda_{m+2n}
  BandedMatrix matrix;           // open: rows = left conditions, the m + 1 points, right conditions
  detail::Vector<double> rhs;    // one row of `dimension` values per matrix row
  // Periodic systems are cyclic, m x m: unknown q is coefficient (q + shift) mod m, a shift
  // that centres the band. Open systems have shift 0 and m + n unknowns.
  std::size_t shift = 0;
};

// Validates the problem and builds its system, exactly as the seed writes it (derivative rows
// unscaled; the solver equilibrates rows itself).
// Throws Error(parameter) for a degree outside 1..max_degree or bad conditions (see
// resolve_conditions), Error(data) for fewer than 2 points, a wrong number of values,
// non-finite or non-increasing t, non-finite p, or a periodic problem with p_m != p_0; each
// message names the index and value.
CollocationSystem assemble(const Points& points, int degree, const Boundary& boundary);

// The interpolating spline of the given degree (1..15) through the points: f(t_i) = p_i and
// the boundary's conditions. Throws what assemble() throws, and Error(numerical) when the
// system is singular to working precision.
Spline interpolate(const Points& points, int degree = 3, const Boundary& boundary = Boundary::natural());

}  // namespace bspline
