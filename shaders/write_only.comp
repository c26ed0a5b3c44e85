#version 450
// The device's write bound for the benchmark: as many values written as evaluate.comp writes,
// with no work to compute them.
#extension GL_GOOGLE_include_directive : require
#include "common.glsl"

layout(constant_id = 1) const int DIMENSION = 1;

void main() {
  const uint local = gl_GlobalInvocationID.x;
  if (local >= job.count) return;
  for (int k = 0; k < DIMENSION; ++k) values[local * uint(DIMENSION) + uint(k)] = REAL(local);
}
