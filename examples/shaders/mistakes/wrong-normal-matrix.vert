#version 430
// A planted mistake: the normal transformed by mv_matrix, not by its inverse transpose (mistake catalogue: wrong-normal-matrix).
// Per-pixel lighting, the vertex stage: the textbook's conventions (attributes 0 and 1
// in object space; mv_matrix, proj_matrix, norm_matrix; one positional light whose
// position is in eye space). It hands the fragment stage the eye-space position, normal
// and direction to the light.
layout (location = 0) in vec3 vertPos;
layout (location = 1) in vec3 vertNormal;
out vec3 varyingNormal;
out vec3 varyingLightDir;
out vec3 varyingVertPos;

struct PositionalLight { vec4 ambient; vec4 diffuse; vec4 specular; vec3 position; };
struct Material { vec4 ambient; vec4 diffuse; vec4 specular; float shininess; };
uniform vec4 globalAmbient;
uniform PositionalLight light;
uniform Material material;
uniform mat4 mv_matrix;
uniform mat4 proj_matrix;
uniform mat4 norm_matrix;

void main(void) {
  varyingVertPos = (mv_matrix * vec4(vertPos, 1.0)).xyz;
  varyingLightDir = light.position - varyingVertPos;
  varyingNormal = (mv_matrix * vec4(vertNormal, 0.0)).xyz;  // MISTAKE: wrong under non-uniform scale
  gl_Position = proj_matrix * mv_matrix * vec4(vertPos, 1.0);
}
