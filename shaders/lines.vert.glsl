#version 330 core
// Error vectors: coloured segments, with the same depth bias as the markers.
layout(location = 0) in vec3 aPosition;
layout(location = 2) in vec3 aColor;

uniform mat4 uView;
uniform mat4 uProjection;
uniform float uDepthBias;

out vec3 vColor;

void main() {
  gl_Position = uProjection * uView * vec4(aPosition, 1.0);
  gl_Position.z -= uDepthBias * gl_Position.w;
  vColor = aColor;
}
