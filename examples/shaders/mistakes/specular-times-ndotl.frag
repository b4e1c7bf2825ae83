#version 430
// A planted mistake: the highlight multiplied by N·L (mistake catalogue: specular-times-ndotl).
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
  vec3 diffuse = vec3(0.0), specular = vec3(0.0);
  if (cosTheta > 0.0) {
    vec3 R = reflect(-L, N);
    float cosPhi = max(dot(V, R), 0.0);
    diffuse = light.diffuse.xyz * material.diffuse.xyz * cosTheta;
    specular = light.specular.xyz * material.specular.xyz * pow(cosPhi, material.shininess) * cosTheta;  // MISTAKE
  }
  fragColor = vec4(ambient + diffuse + specular, 1.0);
}
