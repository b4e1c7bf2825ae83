#version 430
// The textbook's Blinn–Phong shading as its chapter 7 prints it (docs/model.md,
// "Conventions": the "textbook" profile): the highlight is pow(max(dot(H, N), 0), 3n),
// with the exponent multiplied by 3 to bring the halfway vector's highlight near
// Phong's (blinn-exponent-times-3), not gated on N·L > 0 (specular-not-gated), and the
// interpolated normal used as it faces (one-sided). The book computes the halfway
// vector in its vertex stage and interpolates it; here it is normalize(L + V) at every
// fragment, the per-pixel form of the same equation.
in vec3 varyingNormal;
in vec3 varyingLightDir;
in vec3 varyingVertPos;
out vec4 fragColor;

struct PositionalLight { vec4 ambient; vec4 diffuse; vec4 specular; vec3 position; };
struct Material { vec4 ambient; vec4 diffuse; vec4 specular; float shininess; };
uniform vec4 globalAmbient;
uniform PositionalLight light;
uniform Material material;

void main(void) {
  // normalize the light, normal, and view vectors
  vec3 L = normalize(varyingLightDir);
  vec3 N = normalize(varyingNormal);
  vec3 V = normalize(-varyingVertPos);
  // the halfway vector between the light and the view
  vec3 H = normalize(L + V);
  // the angle between the light and the normal, and between the normal and H
  float cosTheta = dot(L, N);
  float cosPhi = dot(H, N);
  // the ADS contributions, per pixel; the exponent tripled
  vec3 ambient = ((globalAmbient * material.ambient) + (light.ambient * material.ambient)).xyz;
  vec3 diffuse = light.diffuse.xyz * material.diffuse.xyz * max(cosTheta, 0.0);
  vec3 specular = light.specular.xyz * material.specular.xyz * pow(max(cosPhi, 0.0), material.shininess * 3.0);
  fragColor = vec4((ambient + diffuse + specular), 1.0);
}
