#version 330 core
// Markers: round points of a fixed pixel size, pulled slightly towards the camera so skin does not hide them.
layout(location = 0) in vec3 aPosition;
layout(location = 2) in vec3 aColor;
layout(location = 3) in vec3 aOutline;

uniform mat4 uView;
uniform mat4 uProjection;
uniform float uPointSize;
uniform float uDepthBias;

out vec3 vColor;
out vec3 vOutline;

void main() {
  gl_Position = uProjection * uView * vec4(aPosition, 1.0);
  gl_Position.z -= uDepthBias * gl_Position.w;
  gl_PointSize = uPointSize;
  vColor = aColor;
  vOutline = aOutline;
}
