#version 450
// The PNG plot's vertices. The curve's come straight from the buffer the evaluator's compute
// shader filled (std430: one value for d = 1, then t comes from the vertex index on the
// sampling grid; two or more: the first two components); the overlay's (axes, labels, point
// markers) are pixel coordinates made on the CPU.
layout(location = 0) in vec2 value;  // R32_SFLOAT gives (f, 0)

layout(push_constant) uniform Draw {
  vec4 transform;  // ndc = (x * transform.x + transform.y, y * transform.z + transform.w)
  vec4 color;
  float grid_a;    // SOURCE_GRID: x = grid_a + index * grid_step
  float grid_step;
  uint source;
}
draw;

const uint SOURCE_GRID = 0u;    // (t on the grid, value.x)
const uint SOURCE_VALUES = 1u;  // (value.x, value.y)

void main() {
  const vec2 xy = draw.source == SOURCE_GRID ? vec2(draw.grid_a + float(gl_VertexIndex) * draw.grid_step, value.x)
                                             : value;
  gl_Position = vec4(xy.x * draw.transform.x + draw.transform.y, xy.y * draw.transform.z + draw.transform.w, 0, 1);
}
