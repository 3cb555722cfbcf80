#version 330 core
// The face: positions and normals in rig space, a colour per vertex.
layout(location = 0) in vec3 aPosition;
layout(location = 1) in vec3 aNormal;
layout(location = 2) in vec3 aColor;

uniform mat4 uView;
uniform mat4 uProjection;

out vec3 vViewPosition;
out vec3 vViewNormal;
out vec3 vColor;
flat out vec3 vFlatColor;  // categorical colourings (pose sets) take one vertex's colour per triangle

void main() {
  vec4 p = uView * vec4(aPosition, 1.0);
  vViewPosition = p.xyz;
  vViewNormal = mat3(uView) * aNormal;
  vColor = aColor;
  vFlatColor = aColor;
  gl_Position = uProjection * p;
}
