#version 450
// The device's write bound for the benchmark: as many values written as evaluate.comp writes,
// to the same places from the same invocations (RUN samples each, LANES of them interleaved),
// with no work to compute them, one value a store. (evaluate.comp's vec4 blocks, on CPU
// devices, store four of a lane's values at once: the README gives that bound too.)
#extension GL_GOOGLE_include_directive : require
#include "common.glsl"

layout(constant_id = BSPLINE_SPEC_DIMENSION) const int DIMENSION = 1;
layout(constant_id = BSPLINE_SPEC_RUN) const int RUN = 1;
layout(constant_id = BSPLINE_SPEC_LANES) const int LANES = 1;

void main() {
  const uint first_sample = first_sample_of_invocation(RUN, LANES);
  for (int s = 0; s < RUN; ++s) {
    const uint g = first_sample + uint(s * LANES);
    if (g >= job.count) return;
    for (int k = 0; k < DIMENSION; ++k) values[g * uint(DIMENSION) + uint(k)] = REAL(g);
  }
}
