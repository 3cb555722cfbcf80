#version 330 core
// A disc inside a rim of its own colour (vOutline: chosen against the colour under the point), so markers read on
// any colouring.
in vec3 vColor;
in vec3 vOutline;
out vec4 fragColor;

void main() {
  vec2 d = gl_PointCoord * 2.0 - 1.0;
  float r = dot(d, d);
  if (r > 1.0) discard;
  fragColor = vec4(r > 0.45 ? vOutline : vColor, 1.0);
}
