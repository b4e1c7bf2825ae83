#version 300 es
// A planted mistake (no-renormalise): the interpolated normal used as it comes.
precision highp float;
in vec3 N, L, E;
out vec4 fColor;
uniform vec4 ambientProduct, diffuseProduct, specularProduct;
uniform float shininess;

void main() {
  vec3 n = N, l = normalize(L), e = normalize(E);  // planted: N not renormalised
  if (dot(n, e) < 0.0) n = -n;  // both faces lit: the normal turned to the eye
  float Kd = max(dot(l, n), 0.0);
  float Ks = dot(l, n) > 0.0 ? pow(max(dot(reflect(-l, n), e), 0.0), shininess) : 0.0;
  fColor = vec4((ambientProduct + Kd * diffuseProduct + Ks * specularProduct).rgb, 1.0);
}
