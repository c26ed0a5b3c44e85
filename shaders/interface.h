// What the host and the compute shaders agree on, written once and included by both sides:
// shaders/common.glsl (GLSL) and host/src/curve_record.hpp (C++). Only the preprocessor's
// common ground is used here: #define with plain integers and field lists.
#ifndef BSPLINE_INTERFACE_H
#define BSPLINE_INTERFACE_H

// Specialization constant ids of evaluate.comp (write_only.comp reads DIMENSION, RUN, LANES).
#define BSPLINE_SPEC_DEGREE 0
#define BSPLINE_SPEC_DIMENSION 1
#define BSPLINE_SPEC_DERIVATIVE 2
#define BSPLINE_SPEC_WORKGROUP 3
#define BSPLINE_SPEC_RUN 4
#define BSPLINE_SPEC_MAX_DEGREE 5
#define BSPLINE_SPEC_MAX_DIMENSION 6
#define BSPLINE_SPEC_BATCH 7
#define BSPLINE_SPEC_TANGENTS 8
#define BSPLINE_SPEC_LANES 9
#define BSPLINE_SPEC_EXPLICIT 10
#define BSPLINE_SPEC_EXTRAPOLATION 11
#define BSPLINE_SPEC_WALK 12
#define BSPLINE_SPEC_WIDE_INDEX 13
#define BSPLINE_SPEC_ANY_PERIODIC 14
#define BSPLINE_SPEC_VECTOR_STORE 15
#define BSPLINE_SPEC_COUNT 16

// Extrapolation modes, the values of bspline::Extrapolation (error is checked on the host).
#define BSPLINE_MODE_EXTEND 0
#define BSPLINE_MODE_CLAMP 1
#define BSPLINE_MODE_NAN 2
#define BSPLINE_MODE_PERIODIC 4

// Descriptor bindings: the shared knot and coefficient buffers, explicit sample positions, the
// output, a batch's curve records and each workgroup's first curve.
#define BSPLINE_BINDING_KNOTS 0
#define BSPLINE_BINDING_COEFFICIENTS 1
#define BSPLINE_BINDING_POSITIONS 2
#define BSPLINE_BINDING_VALUES 3
#define BSPLINE_BINDING_CURVES 4
#define BSPLINE_BINDING_GROUP_CURVES 5
#define BSPLINE_BINDING_COUNT 6

// One curve's record: what the shader is told about a curve and its samples, the same for a
// single curve (in the push constants) and for each curve of a batch (its table). P is a point
// or a length on the t axis, 8 bytes in both precisions: float64 a double (t itself); float32 a
// float pair (hi, lo) whose sum is the point minus the curve's origin t_0 (a length: itself),
// about 48 bits. U is a 32-bit unsigned integer. The P fields come first, so that std430 lays
// the record out as C++ does (the host checks it with static_asserts).
#define BSPLINE_CURVE_POINTS 5
#define BSPLINE_CURVE_UINTS 16
#define BSPLINE_CURVE_FIELDS(P, U)                                                                  \
  P range_a;          /* uniform samples: t = index * step + range_a, the last one range_b */      \
  P range_b;          /* (float32: range_a is the dispatch's first sample, index from there) */    \
  P step;                                                                                            \
  P domain_a;         /* [t_0, t_m] */                                                              \
  P domain_b;                                                                                        \
  U degree;           /* of the spline the shader evaluates (float32: n - order, see below) */     \
  U dimension;                                                                                       \
  U intervals;        /* m */                                                                        \
  U knot_base;        /* where its knots and coefficients start in the shared buffers */            \
  U coefficient_base;                                                                                \
  U tangent_coefficient_base; /* float32 with TANGENTS: the coefficients of f' */                   \
  U end_base;         /* float32: the end pieces in Taylor form (below) */                          \
  U flags;            /* BSPLINE_FLAG_* and float32 grids' lattice (below) */                      \
  U extrapolation;    /* BSPLINE_MODE_* */                                                           \
  U output_base;      /* element index of its first value (a batch's: from target_base) */          \
  U stride;           /* elements from one sample's values to the next */                           \
  U tangent_base;     /* the same for its first tangent (TANGENTS) */                               \
  U sample_start;     /* its first sample among the dispatch's */                                   \
  U samples;          /* a batch curve's sample count (one curve: unused) */                        \
  U last_lo;          /* index of its last sample, which is range_b exactly (64 bits; */            \
  U last_hi;          /* all bits set: fewer than two samples) */

// float32 evaluates d^k f / dt^k as the spline of degree n - k whose coefficients the host
// computed in long double (bspline/derivative.hpp) over the knots from lambda_k, so the float32
// shader never differences: its record names that spline (knot_base moved on by k,
// coefficient_base at c^(k)), with DERIVATIVE 0. Orders above n evaluate a zero spline of
// degree 0. An open spline's knots and coefficients are its clamped form's (t_0 and t_m each
// n + 1 times: end coefficients no larger than the interior's). Its knots are (hi, lo, width
// hi, width lo): the pairs of lambda_i - t_0 and of lambda_{i+1} - lambda_i, both from doubles.
// In the outer half of the end spans and past the ends it evaluates that spline's end pieces in
// Taylor form about the end, in units of the end span's width h: sum_i b_i ((t - end) / h)^i
// with b_i = f^(k+i)(end) h^i / i! from the host, n - k + 1 rows of d at end_base for t_0, as
// many after them for t_m (evaluate.comp's near_an_end).

// A record's flags: BSPLINE_FLAG_PERIODIC, a periodic spline (t_m takes the value at t_0). float32
// grids whose t lie where doubles are sparse (host/src/curve_job.cpp's grid_lattice) compute
// each t as the CPU does (the module built with BSPLINE_DOUBLE_GRID, shaders/double_grid.glsl),
// their range_a and step then the 64 bits
// of the doubles a - t_0 and step: bits BSPLINE_LATTICE_SHIFT.. hold the float exponent (biased)
// of double's spacing q at those t (0: not such a grid), and BSPLINE_FLAG_ORIGIN_ODD says that
// t_0 / q is odd.
#define BSPLINE_FLAG_PERIODIC 1
#define BSPLINE_FLAG_ORIGIN_ODD 2
#define BSPLINE_LATTICE_SHIFT 8

// The dispatch's own fields, after the single curve's record in the push constants.
#define BSPLINE_DISPATCH_UINTS 5
#define BSPLINE_DISPATCH_FIELDS(U)                                                                  \
  U count;            /* samples in this dispatch (all curves, with a batch's gaps) */              \
  U first_lo;         /* index of the dispatch's first sample in the whole job (64 bits) */         \
  U first_hi;                                                                                        \
  U target_base;      /* element index of a batch's target in the bound output range */           \
  U curves;           /* batches: curves in the table */

#endif
