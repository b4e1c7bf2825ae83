#version 430
// A planted mistake: gouraud.vert with V fixed at (0, 0, 1).
// Gouraud shading: the Phong model lit at each vertex (its own V and normal, the normal
// turned to face the viewer), the colour interpolated across the triangle.
layout (location = 0) in vec3 vertPos;
layout (location = 1) in vec3 vertNormal;
out vec4 varyingColor;

struct PositionalLight { vec4 ambient; vec4 diffuse; vec4 specular; vec3 position; };
struct Material { vec4 ambient; vec4 diffuse; vec4 specular; float shininess; };
uniform vec4 globalAmbient;
uniform PositionalLight light;
uniform Material material;
uniform mat4 mv_matrix;
uniform mat4 proj_matrix;
uniform mat4 norm_matrix;

void main(void) {
  vec4 P = mv_matrix * vec4(vertPos, 1.0);
  vec3 N = normalize((norm_matrix * vec4(vertNormal, 1.0)).xyz);
  vec3 L = normalize(light.position - P.xyz);
  vec3 V = vec3(0.0, 0.0, 1.0);  // MISTAKE: a viewer at infinity, not the eye
  if (dot(N, V) < 0.0) N = -N;
  float cosTheta = dot(L, N);
  vec3 ambient = ((globalAmbient * material.ambient) + (light.ambient * material.ambient)).xyz;
  vec3 diffuse = vec3(0.0), specular = vec3(0.0);
  if (cosTheta > 0.0) {
    vec3 R = reflect(-L, N);
    diffuse = light.diffuse.xyz * material.diffuse.xyz * cosTheta;
    specular = light.specular.xyz * material.specular.xyz * pow(max(dot(R, V), 0.0), material.shininess);
  }
  varyingColor = vec4(ambient + diffuse + specular, 1.0);
  gl_Position = proj_matrix * P;
}
