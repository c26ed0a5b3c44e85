// What the compute shaders share: the precision switch, the buffers and the push constants.
// The host mirrors the push constants in host/src/evaluator.cpp (struct Job).
#ifndef BSPLINE_COMMON_GLSL
#define BSPLINE_COMMON_GLSL

#ifdef BSPLINE_FLOAT64
#define REAL double
#else
#define REAL float
#endif

layout(local_size_x_id = 3) in;  // the workgroup size is a specialization constant

layout(std430, binding = 0) readonly buffer Knots { REAL knots[]; };
layout(std430, binding = 1) readonly buffer Coefficients { REAL coefficients[]; };
layout(std430, binding = 2) readonly buffer Positions { REAL positions[]; };
layout(std430, binding = 3) writeonly buffer Values { REAL values[]; };

// Extrapolation modes, as bspline::Extrapolation (error is checked on the host).
const uint EXTEND = 0u;
const uint CLAMP = 1u;
const uint NAN_OUTSIDE = 2u;
const uint PERIODIC = 4u;

layout(push_constant) uniform Job {
  REAL range_a;       // uniform samples: t = index * step + range_a, the last one range_b
  REAL range_b;
  REAL step;
  REAL domain_a;      // [t_0, t_m]
  REAL domain_b;
  uint count;         // samples in this dispatch
  uint first_lo;      // index of its first sample in the whole job (64 bits)
  uint first_hi;
  uint total_lo;      // samples in the whole job (64 bits)
  uint total_hi;
  uint explicit_positions;  // 1: t from positions[], 0: the uniform grid
  uint extrapolation;
  uint intervals;     // m
  uint periodic;      // 1: a periodic spline (t_m takes the value at t_0)
}
job;

#endif
