#version 300 es
// Blinn-Phong's highlight, H = normalize(L + E), per fragment (the WebGL textbook's names).
precision highp float;
in vec3 N, L, E;
out vec4 fColor;
uniform vec4 ambientProduct, diffuseProduct, specularProduct;
uniform float shininess;

void main() {
  vec3 n = normalize(N), l = normalize(L), e = normalize(E);
  if (dot(n, e) < 0.0) n = -n;  // both faces lit: the normal turned to the eye
  float Kd = max(dot(l, n), 0.0);
  float Ks = dot(l, n) > 0.0 ? pow(max(dot(normalize(l + e), n), 0.0), shininess) : 0.0;
  fColor = vec4((ambientProduct + Kd * diffuseProduct + Ks * specularProduct).rgb, 1.0);
}
