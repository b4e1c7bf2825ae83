#version 430
// A planted mistake: the highlight not gated by N·L (mistake catalogue: specular-not-gated).
// Phong shading with the Phong highlight (R·V)^n, the model's rules: the normal is
// normalised after interpolation and turned to face the viewer, and a light behind the
// surface (N·L <= 0) adds neither diffuse nor specular.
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
  vec3 L = normalize(varyingLightDir);
  vec3 N = normalize(varyingNormal);
  vec3 V = normalize(-varyingVertPos);
  if (dot(N, V) < 0.0) N = -N;
  float cosTheta = dot(L, N);
  vec3 ambient = ((globalAmbient * material.ambient) + (light.ambient * material.ambient)).xyz;
  // MISTAKE (the textbook's own listing does this): the highlight is not gated by
  // N·L > 0, so a light behind the surface still adds specular.
  vec3 R = reflect(-L, N);
  float cosPhi = max(dot(V, R), 0.0);
  vec3 diffuse = light.diffuse.xyz * material.diffuse.xyz * max(cosTheta, 0.0);
  vec3 specular = light.specular.xyz * material.specular.xyz * pow(cosPhi, material.shininess);
  fragColor = vec4(ambient + diffuse + specular, 1.0);
}
