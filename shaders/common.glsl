// What the compute shaders share: the precision switch, the buffers and the push constants.
// Their layout and constants come from shaders/interface.h, which the host includes too
// (host/src/curve_record.hpp).
#ifndef BSPLINE_COMMON_GLSL
#define BSPLINE_COMMON_GLSL

#include "interface.h"

// POINT: a point or length on the t axis (shaders/interface.h).
#ifdef BSPLINE_FLOAT64
#define REAL double
#define REAL2 dvec2
#define REAL3 dvec3
#define REAL4 dvec4
#define POINT double
#else
#define REAL float
#define REAL2 vec2
#define REAL3 vec3
#define REAL4 vec4
#define POINT vec2
#endif

layout(local_size_x_id = BSPLINE_SPEC_WORKGROUP) in;  // the workgroup size is a specialization constant

// This invocation's first dispatch sample where each takes `run` samples and `lanes`
// neighbouring invocations (a team) interleave theirs: lane l takes samples l, l + lanes, ...
// of the team's lanes * run consecutive ones. evaluate.comp and write_only.comp share it, so
// the write bound writes from the same invocations to the same places.
uint first_sample_of_invocation(int run, int lanes) {
  const uint team = gl_LocalInvocationID.x / uint(lanes);
  const uint lane = gl_LocalInvocationID.x % uint(lanes);
  return (gl_WorkGroupID.x * gl_WorkGroupSize.x + team * uint(lanes)) * uint(run) + lane;
}

#ifdef BSPLINE_FLOAT64
layout(std430, binding = BSPLINE_BINDING_KNOTS) readonly buffer Knots { double knots[]; };
#else
// float32's knot records (shaders/interface.h: the pair lambda_i - t_0, then the width
// lambda_{i+1} - lambda_i and its remainder) as halves: record i's pair at 2i, its width and
// remainder at 2i + 1, each read as two floats (lavapipe loads all four floats of a vec4 for
// any part of it).
layout(std430, binding = BSPLINE_BINDING_KNOTS) readonly buffer KnotHalves { vec2 knot_halves[]; };
vec2 knot_pair(uint i) { return knot_halves[2u * i]; }
vec2 width_record(uint i) { return knot_halves[2u * i + 1u]; }
#endif
layout(std430, binding = BSPLINE_BINDING_COEFFICIENTS) readonly buffer Coefficients { REAL coefficients[]; };
layout(std430, binding = BSPLINE_BINDING_POSITIONS) readonly buffer Positions { POINT positions[]; };
layout(std430, binding = BSPLINE_BINDING_VALUES) writeonly buffer Values { REAL values[]; };
// The same buffer as vectors of two, three and four values (evaluate.comp's VECTOR_STORE and
// VEC4_BLOCKS): lavapipe stores a vector's components in one pass over a SIMD vector's lanes,
// not one pass each. std430 pads vec3 to four values; packed vec3 arrays need the scalar layout
// (the module built with BSPLINE_SCALAR_STORES, for devices with scalarBlockLayout enabled).
layout(std430, binding = BSPLINE_BINDING_VALUES) writeonly buffer Values2 { REAL2 values2[]; };
layout(std430, binding = BSPLINE_BINDING_VALUES) writeonly buffer Values3Std430 { REAL3 values3_std430[]; };
layout(std430, binding = BSPLINE_BINDING_VALUES) writeonly buffer Values4 { REAL4 values4[]; };
#ifdef BSPLINE_SCALAR_STORES  // (evaluate.comp enables GL_EXT_scalar_block_layout)
layout(scalar, binding = BSPLINE_BINDING_VALUES) writeonly buffer Values3 { REAL3 values3[]; };
#endif

// One curve's record (shaders/interface.h): a single curve's in the push constants, a batch's
// in its table, and each workgroup's first curve in group_first_curve (one entry more than
// there are groups).
struct CurveRecord {
  BSPLINE_CURVE_FIELDS(POINT, uint)
};
layout(std430, binding = BSPLINE_BINDING_CURVES) readonly buffer Curves { CurveRecord curves[]; };
layout(std430, binding = BSPLINE_BINDING_GROUP_CURVES) readonly buffer GroupCurves { uint group_first_curve[]; };

layout(push_constant) uniform Job {
  CurveRecord curve;  // one curve (batches read their table instead)
  BSPLINE_DISPATCH_FIELDS(uint)
}
job;

// Extrapolation modes, as bspline::Extrapolation.
const uint EXTEND = BSPLINE_MODE_EXTEND;
const uint CLAMP = BSPLINE_MODE_CLAMP;
const uint NAN_OUTSIDE = BSPLINE_MODE_NAN;
const uint PERIODIC = BSPLINE_MODE_PERIODIC;

#endif
