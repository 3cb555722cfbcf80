#version 330 core
// Two-sided headlight shading (key + fill + a little specular), or the colours unlit; or a flat wire colour.
in vec3 vViewPosition;
in vec3 vViewNormal;
in vec3 vColor;
flat in vec3 vFlatColor;

uniform int uCategorical;  // 1: use the flat (per-triangle) colour
uniform int uLit;          // 0: output the colour exactly
uniform int uWire;         // 1: wireframe pass, output uWireColor
uniform vec3 uWireColor;

out vec4 fragColor;

void main() {
  if (uWire == 1) {
    fragColor = vec4(uWireColor, 1.0);
    return;
  }
  vec3 base = uCategorical == 1 ? vFlatColor : vColor;
  if (uLit == 0) {
    fragColor = vec4(base, 1.0);
    return;
  }
  vec3 n = normalize(vViewNormal);
  if (!gl_FrontFacing) n = -n;
  vec3 v = normalize(-vViewPosition);
  vec3 key = normalize(vec3(0.35, 0.45, 1.0));
  vec3 fill = normalize(vec3(-0.6, -0.2, 0.6));
  float diffuse = max(dot(n, key), 0.0) * 0.75 + max(dot(n, fill), 0.0) * 0.2;
  float spec = pow(max(dot(n, normalize(key + v)), 0.0), 40.0) * 0.12;
  vec3 c = base * (0.22 + diffuse) + vec3(spec);
  fragColor = vec4(min(c, vec3(1.0)), 1.0);
}
