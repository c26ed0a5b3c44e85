#version 450
// One colour per draw (curve, axes and labels, point markers).
layout(push_constant) uniform Draw {
  vec4 transform;
  vec4 color;
}
draw;

layout(location = 0) out vec4 color;

void main() { color = draw.color; }
