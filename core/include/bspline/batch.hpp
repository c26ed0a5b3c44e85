// Many independent interpolation problems (a batch of curves for the GPU's Batch), solved on
// several threads: each is the seed's whole procedure, and none shares state with another.
#pragma once

#include <span>
#include <vector>

#include "bspline/boundary.hpp"
#include "bspline/interpolate.hpp"
#include "bspline/spline.hpp"

namespace bspline {

struct CurveProblem {
  Points points;
  int degree = 3;
  Boundary boundary = Boundary::natural();
};

// interpolate() for every problem, in order, on up to `threads` threads (0: one per hardware
// thread). Throws the Error of the first problem (by index) that fails, its message prefixed
// with "curve <index>: ".
std::vector<Spline> interpolate_all(std::span<const CurveProblem> problems, unsigned threads = 0);

}  // namespace bspline
