#version 330 core
// A disc with a dark rim, so markers read on any colouring.
in vec3 vColor;
out vec4 fragColor;

void main() {
  vec2 d = gl_PointCoord * 2.0 - 1.0;
  float r = dot(d, d);
  if (r > 1.0) discard;
  fragColor = vec4(r > 0.55 ? vColor * 0.25 : vColor, 1.0);
}
