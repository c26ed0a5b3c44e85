// The host's side of shaders/interface.h: one curve's record and the push constants in the
// shader's precision, and the specialization constants, each tied to the GLSL layout by
// static_asserts. Adding a field to what a curve tells the shader is one line in interface.h,
// where the host fills it (curve_job.cpp) and where the shader reads it.
#pragma once

#include <cstddef>
#include <cstdint>
#include <type_traits>

#include "bspline/spline.hpp"
#include "interface.h"

namespace bspline::vulkan::detail {

// float32's points: a float pair whose exact sum is the point minus the curve's origin t_0
// (shaders/pairs.glsl). 8 bytes, as float64's double.
struct alignas(8) FloatPair {
  float hi = 0, lo = 0;
};
// The pair of x: hi the float nearest x, lo the float nearest the rest.
inline FloatPair pair_of(double x) {
  const float hi = static_cast<float>(x);
  return {hi, static_cast<float>(x - static_cast<double>(hi))};
}
template <typename Real>
using PointOf = std::conditional_t<std::is_same_v<Real, double>, double, FloatPair>;

template <typename Real>
struct CurveRecord {
  BSPLINE_CURVE_FIELDS(PointOf<Real>, std::uint32_t)
};

// The push constants: a single curve's record, then the dispatch's fields.
template <typename Real>
struct PushConstants {
  CurveRecord<Real> curve;
  BSPLINE_DISPATCH_FIELDS(std::uint32_t)
};

// std430 (storage buffers and push constants) lays out scalars at their own alignment and a
// struct at its largest member's: with the reals first, that is C++'s layout. These asserts
// fail where a field is added to interface.h without its count, or in an order that pads.
// (float32's pair is a vec2, 8 bytes aligned to 8, as FloatPair.)
template <typename Real>
constexpr std::size_t std430_record_bytes() {
  const std::size_t bytes = BSPLINE_CURVE_POINTS * 8 + BSPLINE_CURVE_UINTS * 4;
  return (bytes + 7) / 8 * 8;
}
template <typename Real>
constexpr bool matches_std430() {
  return std::is_standard_layout_v<CurveRecord<Real>> && sizeof(PointOf<Real>) == 8 &&
         sizeof(CurveRecord<Real>) == std430_record_bytes<Real>() &&
         offsetof(CurveRecord<Real>, degree) == BSPLINE_CURVE_POINTS * 8 &&
         offsetof(PushConstants<Real>, count) == std430_record_bytes<Real>() &&
         sizeof(PushConstants<Real>) <= 128;  // what Vulkan guarantees of push constants
}
static_assert(matches_std430<float>() && matches_std430<double>());

static_assert(static_cast<int>(Extrapolation::extend) == BSPLINE_MODE_EXTEND);
static_assert(static_cast<int>(Extrapolation::clamp) == BSPLINE_MODE_CLAMP);
static_assert(static_cast<int>(Extrapolation::nan) == BSPLINE_MODE_NAN);
static_assert(static_cast<int>(Extrapolation::periodic) == BSPLINE_MODE_PERIODIC);

// The specialization constants of evaluate.comp, one int each in the order of their ids (the
// pipeline maps id i to bytes 4i..4i+3), and the module.
struct Specialization {
  std::int32_t degree = 0, dimension = 0, derivative = 0, workgroup = 64, run = 1, max_degree = 1, max_dimension = 1,
               batch = 0, tangents = 0, lanes = 1, explicit_positions = 0, extrapolation = -1, walk = 1, wide_index = 1,
               any_periodic = 1, vector_store = 0;
  // Not constants: the module. vec4_blocks: the one built with BSPLINE_VEC4_BLOCKS; double_grid
  // (float32) the one built with BSPLINE_DOUBLE_GRID; vector_store 3 the one built with
  // BSPLINE_SCALAR_STORES.
  std::int32_t vec4_blocks = 0, double_grid = 0;
  auto operator<=>(const Specialization&) const = default;
};
#define BSPLINE_SPEC_AT(field, id) static_assert(offsetof(Specialization, field) == 4 * (id))
BSPLINE_SPEC_AT(degree, BSPLINE_SPEC_DEGREE);
BSPLINE_SPEC_AT(dimension, BSPLINE_SPEC_DIMENSION);
BSPLINE_SPEC_AT(derivative, BSPLINE_SPEC_DERIVATIVE);
BSPLINE_SPEC_AT(workgroup, BSPLINE_SPEC_WORKGROUP);
BSPLINE_SPEC_AT(run, BSPLINE_SPEC_RUN);
BSPLINE_SPEC_AT(max_degree, BSPLINE_SPEC_MAX_DEGREE);
BSPLINE_SPEC_AT(max_dimension, BSPLINE_SPEC_MAX_DIMENSION);
BSPLINE_SPEC_AT(batch, BSPLINE_SPEC_BATCH);
BSPLINE_SPEC_AT(tangents, BSPLINE_SPEC_TANGENTS);
BSPLINE_SPEC_AT(lanes, BSPLINE_SPEC_LANES);
BSPLINE_SPEC_AT(explicit_positions, BSPLINE_SPEC_EXPLICIT);
BSPLINE_SPEC_AT(extrapolation, BSPLINE_SPEC_EXTRAPOLATION);
BSPLINE_SPEC_AT(walk, BSPLINE_SPEC_WALK);
BSPLINE_SPEC_AT(wide_index, BSPLINE_SPEC_WIDE_INDEX);
BSPLINE_SPEC_AT(any_periodic, BSPLINE_SPEC_ANY_PERIODIC);
BSPLINE_SPEC_AT(vector_store, BSPLINE_SPEC_VECTOR_STORE);
BSPLINE_SPEC_AT(vec4_blocks, BSPLINE_SPEC_COUNT);
#undef BSPLINE_SPEC_AT

}  // namespace bspline::vulkan::detail
