#version 430
// A planted mistake: Phong's reflection vector where the scene asks for Blinn-Phong, the exponent unchanged (mistake catalogue: phong-for-blinn).
// Phong shading with the Blinn-Phong highlight (N·H)^n, H = normalize(L + V); the same
// rules as phong.frag.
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
    vec3 R = reflect(-L, N);  // MISTAKE: Phong's R·V, with Blinn-Phong's exponent
    float cosPhi = max(dot(V, R), 0.0);
    diffuse = light.diffuse.xyz * material.diffuse.xyz * cosTheta;
    specular = light.specular.xyz * material.specular.xyz * pow(cosPhi, material.shininess);
  }
  fragColor = vec4(ambient + diffuse + specular, 1.0);
}
