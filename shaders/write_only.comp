#version 450
// The device's write bound for the benchmark: as many values written as evaluate.comp writes,
// with no work to compute them.
#extension GL_GOOGLE_include_directive : require
#include "common.glsl"

layout(constant_id = 1) const int DIMENSION = 1;
layout(constant_id = 4) const int RUN = 1;  // samples per invocation, as in evaluate.comp

void main() {
  for (int s = 0; s < RUN; ++s) {
    const uint local = gl_GlobalInvocationID.x * uint(RUN) + uint(s);
    if (local >= job.count) return;
    for (int k = 0; k < DIMENSION; ++k) values[local * uint(DIMENSION) + uint(k)] = REAL(local);
  }
}
