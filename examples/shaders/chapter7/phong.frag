#version 430
// The textbook's Phong shading as its chapter 7 prints it (docs/model.md, "Conventions":
// the "textbook" profile). Against adsx's model it makes two choices: the highlight is
// not gated on N·L > 0 (specular-not-gated: it is pow(max(dot(V, R), 0), n) for every
// light), and the interpolated normal is used as it faces (one-sided: never turned to
// the viewer). A scene with "conventions": "textbook" adopts both as its model; under
// adsx's default conventions this shader fails where a light is behind the surface or
// the camera sees back faces, and the diagnosis names the convention.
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
  // the light's reflection about the normal
  vec3 R = normalize(reflect(-L, N));
  // the angle between the light and the normal, and between the view and the reflection
  float cosTheta = dot(L, N);
  float cosPhi = dot(V, R);
  // the ADS contributions, per pixel
  vec3 ambient = ((globalAmbient * material.ambient) + (light.ambient * material.ambient)).xyz;
  vec3 diffuse = light.diffuse.xyz * material.diffuse.xyz * max(cosTheta, 0.0);
  vec3 specular = light.specular.xyz * material.specular.xyz * pow(max(cosPhi, 0.0), material.shininess);
  fragColor = vec4((ambient + diffuse + specular), 1.0);
}
