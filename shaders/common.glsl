// What the compute shaders share: the precision switch, the buffers and the push constants.
// The host mirrors the push constants in host/src/kernel.hpp (struct PushConstants) and the
// batch table in host/src/kernel.hpp (CurveInts, CurveReals).
#ifndef BSPLINE_COMMON_GLSL
#define BSPLINE_COMMON_GLSL

#ifdef BSPLINE_FLOAT64
#define REAL double
#define REAL4 dvec4
#else
#define REAL float
#define REAL4 vec4
#endif

layout(local_size_x_id = 3) in;  // the workgroup size is a specialization constant

// This invocation's first dispatch sample where each takes `run` samples and `lanes`
// neighbouring invocations (a team) interleave theirs: lane l takes samples l, l + lanes, ...
// of the team's lanes * run consecutive ones. evaluate.comp and write_only.comp share it, so
// the write bound writes from the same invocations to the same places.
uint first_sample_of_invocation(int run, int lanes) {
  const uint team = gl_LocalInvocationID.x / uint(lanes);
  const uint lane = gl_LocalInvocationID.x % uint(lanes);
  return (gl_WorkGroupID.x * gl_WorkGroupSize.x + team * uint(lanes)) * uint(run) + lane;
}

layout(std430, binding = 0) readonly buffer Knots { REAL knots[]; };
layout(std430, binding = 1) readonly buffer Coefficients { REAL coefficients[]; };
layout(std430, binding = 2) readonly buffer Positions { REAL positions[]; };
layout(std430, binding = 3) writeonly buffer Values { REAL values[]; };
// The same buffer as blocks of four values (evaluate.comp's VEC4_BLOCKS): lavapipe stores a
// vector's components in one pass over a SIMD vector's lanes, half the cost of four passes.
layout(std430, binding = 3) writeonly buffer Values4 { REAL4 values4[]; };
// Batches: per curve CURVE_INTS uints and CURVE_REALS reals (the same fields as the push
// constants below, in the same order).
layout(std430, binding = 4) readonly buffer CurveInts { uint curve_ints[]; };
layout(std430, binding = 5) readonly buffer CurveReals { REAL curve_reals[]; };
const uint CURVE_INTS = 13u;
const uint SAMPLE_START_FIELD = 10u;  // a row's sample_start, among its ints
const uint CURVE_REALS = 5u;

// Extrapolation modes, as bspline::Extrapolation (error is checked on the host).
const uint EXTEND = 0u;
const uint CLAMP = 1u;
const uint NAN_OUTSIDE = 2u;
const uint PERIODIC = 4u;

layout(push_constant) uniform Job {
  // One curve (ignored by batches, which read the same fields from their table):
  REAL range_a;       // uniform samples: t = index * step + range_a, the last one range_b
  REAL range_b;
  REAL step;
  REAL domain_a;      // [t_0, t_m]
  REAL domain_b;
  uint degree;
  uint dimension;
  uint intervals;     // m
  uint knot_base;     // where its knots and coefficients start in the shared buffers
  uint coefficient_base;
  uint periodic;      // 1: a periodic spline (t_m takes the value at t_0)
  uint extrapolation;
  uint output_base;   // element index of its first value in values[]
  uint stride;        // elements from one sample's values to the next
  uint tangent_base;  // element index of its first tangent (when TANGENTS)
  uint sample_start;  // its first sample among this dispatch's
  uint total_lo;      // samples in its whole job (64 bits)
  uint total_hi;
  // The dispatch:
  uint count;         // samples in this dispatch (all curves)
  uint first_lo;      // index of the dispatch's first sample in the whole job (64 bits)
  uint first_hi;
  uint explicit_positions;  // 1: t from positions[] (read as evaluate.comp's EXPLICIT specialization)
  uint curves;        // batches: curves in the table
}
job;

#endif
