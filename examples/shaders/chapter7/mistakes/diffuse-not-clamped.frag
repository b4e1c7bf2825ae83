#version 430
// A planted mistake on top of the textbook's chapter-7 Phong shader (../phong.frag):
// N·L < 0 not clamped in the diffuse term (mistake catalogue: diffuse-not-clamped). The
// "textbook" profile adopts the book's own choices, not this one: the shader fails on
// scenes with "conventions": "textbook" too, and the diagnosis names the mistake.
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
  vec3 R = normalize(reflect(-L, N));
  float cosTheta = dot(L, N);
  float cosPhi = dot(V, R);
  vec3 ambient = ((globalAmbient * material.ambient) + (light.ambient * material.ambient)).xyz;
  // MISTAKE: cosTheta used as it is, negative behind the surface.
  vec3 diffuse = light.diffuse.xyz * material.diffuse.xyz * cosTheta;
  vec3 specular = light.specular.xyz * material.specular.xyz * pow(max(cosPhi, 0.0), material.shininess);
  fragColor = vec4((ambient + diffuse + specular), 1.0);
}
