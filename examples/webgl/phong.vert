#version 300 es
// Per-fragment lighting in the WebGL textbook's convention (Angel and Shreiner): the
// vertex stage passes the eye-space normal, light and eye vectors on.
in vec4 aPosition;
in vec4 aNormal;
out vec3 N, L, E;
uniform mat4 modelViewMatrix;
uniform mat4 projectionMatrix;
uniform mat3 normalMatrix;
uniform vec4 lightPosition;  // eye space

void main() {
  vec3 pos = (modelViewMatrix * aPosition).xyz;
  L = lightPosition.xyz - pos;
  E = -pos;
  N = normalMatrix * aNormal.xyz;
  gl_Position = projectionMatrix * modelViewMatrix * aPosition;
}
