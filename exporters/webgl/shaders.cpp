// The GLSL ES programs (shaders.h).

#include "exporters/webgl/shaders.h"

#include "exporters/webgl/page.h"

namespace adsx {

namespace {

const char* vertex_source = R"(
layout(location = 0) in vec3 vertPos;
layout(location = 2) in vec3 triPos0;
layout(location = 3) in vec3 triPos1;
layout(location = 4) in vec3 triPos2;
layout(location = 5) in vec3 triNormal0;
layout(location = 6) in vec3 triNormal1;
layout(location = 7) in vec3 triNormal2;
uniform mat4 proj_matrix;  // this pass's projection; vertices come in eye space
flat out vec3 p0, p1, p2;
#ifdef ADSX_GOURAUD
flat out vec3 ambient0, ambient1, ambient2, diffuse0, diffuse1, diffuse2, specular0, specular1, specular2;

#else
flat out vec3 n0, n1, n2;
#endif

void main() {
  p0 = triPos0;
  p1 = triPos1;
  p2 = triPos2;
#ifdef ADSX_GOURAUD
  // The corners shaded in a loop: each call of shade_seen is a copy of the model in the
  // compiled program (SwiftShader inlines calls), and three copies cost ~0.1 s more of
  // its JIT per program.
  vec3 corner_position[3] = vec3[3](triPos0, triPos1, triPos2);
  vec3 corner_normal[3] = vec3[3](triNormal0, triNormal1, triNormal2);
  Terms t[3];
  for (int c = 0; c < 3; ++c) t[c] = shade_seen(corner_position[c], normalize(corner_normal[c]));
  ambient0 = t[0].ambient; ambient1 = t[1].ambient; ambient2 = t[2].ambient;
  diffuse0 = t[0].diffuse; diffuse1 = t[1].diffuse; diffuse2 = t[2].diffuse;
  specular0 = t[0].specular; specular1 = t[1].specular; specular2 = t[2].specular;
#else
  n0 = triNormal0;
  n1 = triNormal1;
  n2 = triNormal2;
#endif
  gl_Position = proj_matrix * vec4(vertPos, 1.0);
}
)";

const char* fragment_source = R"(
uniform mat4 proj_matrix;
uniform vec2 viewport;  // width, height in pixels
flat in vec3 p0, p1, p2;
#ifdef ADSX_GOURAUD
flat in vec3 ambient0, ambient1, ambient2, diffuse0, diffuse1, diffuse2, specular0, specular1, specular2;
#else
flat in vec3 n0, n1, n2;
#endif
layout(location = 0) out vec4 combined;
layout(location = 1) out vec4 ambient;
layout(location = 2) out vec4 diffuse;
layout(location = 3) out vec4 specular;

void main() {
  // The sample's ray from the eye (the origin), and its hit on the plane of p0 p1 p2
  // (Moller-Trumbore): barycentrics b = (1 - u - v, u, v), point P = t d.
  vec2 ndc = 2.0 * gl_FragCoord.xy / viewport - 1.0;
  vec3 d = vec3((ndc.x + proj_matrix[2][0]) / proj_matrix[0][0], (ndc.y + proj_matrix[2][1]) / proj_matrix[1][1], -1.0);
  vec3 e1 = p1 - p0, e2 = p2 - p0;
  vec3 pv = cross(d, e2);
  float inv = 1.0 / dot(e1, pv);
  vec3 s = -p0;
  vec3 qv = cross(s, e1);
  float u = dot(s, pv) * inv, v = dot(d, qv) * inv;
  float w = 1.0 - u - v;
#ifdef ADSX_GOURAUD
  Terms t = Terms(w * ambient0 + u * ambient1 + v * ambient2, w * diffuse0 + u * diffuse1 + v * diffuse2,
                  w * specular0 + u * specular1 + v * specular2);
#else
  vec3 P = (dot(e2, qv) * inv) * d;
#ifdef ADSX_FAULT_NO_RENORMALISE
  vec3 N = w * n0 + u * n1 + v * n2;
#else
  vec3 N = normalize(w * n0 + u * n1 + v * n2);
#endif
  Terms t = shade_seen(P, N);
#endif
  ambient = vec4(t.ambient, 1.0);
  diffuse = vec4(t.diffuse, 1.0);
  specular = vec4(t.specular, 1.0);
  combined = vec4(t.ambient + t.diffuse + t.specular, 1.0);
}
)";

}  // namespace

std::string webgl_vertex_shader(const GlslOptions& options) {
  return glsl_es(glsl_lighting(options)) + vertex_source;
}

std::string webgl_fragment_shader(const GlslOptions& options) {
  std::string source = glsl_es(glsl_lighting(options)) + fragment_source;
  if (options.fault_syntax_error) source += "\nthis is not GLSL;\n";
  return source;
}

}  // namespace adsx
