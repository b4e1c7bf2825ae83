// The GLSL sources (shaders.h). Each is one string: #version, the options as #defines,
// then the code, so an exported shader compiles on its own.

#include "exporters/opengl/shaders.h"

namespace adsx {

namespace {

std::string header(const GlslOptions& o) {
  std::string h = "#version 450 core\n// adsx opengl backend (docs/exporters.md, \"OpenGL\").\n";
  const auto define = [&h](bool on, const char* name) {
    if (on) h += std::string("#define ") + name + "\n";
  };
  define(o.gouraud, "ADSX_GOURAUD");
  define(o.blinn, "ADSX_BLINN");
  define(o.ambient, "ADSX_AMBIENT");
  define(o.diffuse, "ADSX_DIFFUSE");
  define(o.specular, "ADSX_SPECULAR");
  define(o.attenuation, "ADSX_ATTENUATION");
  define(o.spot, "ADSX_SPOT");
  define(o.specular_not_gated, "ADSX_SPECULAR_NOT_GATED");
  define(o.specular_times_ndotl, "ADSX_SPECULAR_TIMES_NDOTL");
  define(o.viewer_at_infinity, "ADSX_VIEWER_AT_INFINITY");
  define(o.one_sided, "ADSX_ONE_SIDED");
  define(o.fault_no_renormalise, "ADSX_FAULT_NO_RENORMALISE");
  define(o.fault_phong_blinn_vector, "ADSX_FAULT_PHONG_BLINN_VECTOR");
  h += "#define ADSX_LIGHTS " + std::to_string(o.lights < 1 ? 1 : o.lights) + "\n";
  return h;
}

// The model's light loop in eye space, shared by both programs.
const char* lighting_source = R"(
const int DIRECTIONAL = 0, POSITIONAL = 1, SPOT = 2;
struct Light {
  int type;
  vec3 position;     // eye space (positional, spot)
  vec3 direction;    // unit, eye space: towards the light (directional), the cone's axis (spot)
  vec4 ambient;      // 0: the lights' ambient is in globalAmbient (it is never attenuated)
  vec4 diffuse, specular;
  vec3 attenuation;  // kc, kl, kq
  float cos_cutoff;  // cos of the cone's half angle, exactly 0 at 90 degrees
  float exponent;
};
struct Material {
  vec4 ambient, diffuse, specular;
  float shininess;
};
uniform vec4 globalAmbient;  // global_ambient + the lights' ambient colours
uniform Light lights[ADSX_LIGHTS];
uniform int light_count;
uniform Material material;

struct Terms {
  vec3 ambient, diffuse, specular;
};

// c^n for c = 1 - x in [0, 1] and n >= 0, with 0^0 = 1. x comes in directly (as half
// the squared distance of two unit vectors), because 1 - c computed from c loses its
// digits near a highlight's peak: there pow(c, n) = exp2(n log2 c) would err by n times
// log2's absolute error (~1.5e-7), 7.5e-4 at n = 5000. log(1 - x) is 2 atanh(x/(2 - x)),
// whose series needs terms up to u^13 for 4e-8 at x = 1/2.
float power_one_minus(float x, float n) {
  x = clamp(x, 0.0, 1.0);
  if (n == 0.0) return 1.0;
  if (x >= 1.0) return 0.0;
  float log_c;
  if (x < 0.5) {
    float u = x / (2.0 - x), u2 = u * u;
    log_c = -2.0 * u * (1.0 + u2 * (1.0 / 3.0 + u2 * (1.0 / 5.0 + u2 * (1.0 / 7.0 + u2 * (1.0 / 9.0 +
            u2 * (1.0 / 11.0 + u2 * (1.0 / 13.0)))))));
  } else {
    log_c = log(1.0 - x);
  }
  return exp(n * log_c);
}

// The highlight's c^n: Phong c = max(R.V, 0), R = 2(N.L)N - L; Blinn-Phong
// c = max(N.H, 0), H = normalize(L + V), and c = 0 when L + V = 0.
float highlight(vec3 N, vec3 L, vec3 V, float n) {
#if defined(ADSX_BLINN) || defined(ADSX_FAULT_PHONG_BLINN_VECTOR)
  vec3 h = L + V;
  float len = length(h);
  if (!(len > 0.0)) return power_one_minus(1.0, n);
  vec3 d = N - h / len;
#else
  vec3 d = (2.0 * dot(N, L)) * N - L - V;
#endif
  return power_one_minus(0.5 * dot(d, d), n);
}

// The model at eye-space point P with N facing the eye (the outward normal of a
// one-sided scene) and V the highlight's view vector: towards the eye, or (0, 0, 1) for
// a viewer at infinity.
Terms shade(vec3 P, vec3 N, vec3 V) {
  Terms t;
  t.ambient = vec3(0.0);
  t.diffuse = vec3(0.0);
  t.specular = vec3(0.0);
#ifdef ADSX_AMBIENT
  t.ambient = (globalAmbient * material.ambient).rgb;
#endif
  for (int i = 0; i < light_count; ++i) {
    vec3 L;
    float f = 1.0;  // attenuation * spot
    if (lights[i].type == DIRECTIONAL) {
      L = lights[i].direction;
    } else {
      vec3 to_light = lights[i].position - P;
      float d = length(to_light);
      if (!(d > 0.0)) continue;  // a light at the point has no direction
      L = to_light / d;
#ifdef ADSX_ATTENUATION
      vec3 k = lights[i].attenuation;
      f = 1.0 / (k.x + k.y * d + k.z * d * d);
#endif
    }
    float n_dot_l = dot(N, L);
#ifdef ADSX_SPECULAR_NOT_GATED
    bool lit = n_dot_l > 0.0;  // the diffuse term's gate; the highlight has none
#else
    if (!(n_dot_l > 0.0)) continue;
#endif
#ifdef ADSX_SPOT
    if (lights[i].type == SPOT) {
      if (!(dot(-L, lights[i].direction) >= lights[i].cos_cutoff)) continue;
      vec3 d = -L - lights[i].direction;
      f *= power_one_minus(0.5 * dot(d, d), lights[i].exponent);
    }
#endif
#ifdef ADSX_DIFFUSE
#ifdef ADSX_SPECULAR_NOT_GATED
    if (lit)
#endif
    t.diffuse += (f * n_dot_l) * (lights[i].diffuse * material.diffuse).rgb;
#endif
#ifdef ADSX_SPECULAR
    float k = f * highlight(N, L, V, material.shininess);
#ifdef ADSX_SPECULAR_TIMES_NDOTL
    k *= max(n_dot_l, 0.0);
#endif
    t.specular += k * (lights[i].specular * material.specular).rgb;
#endif
  }
  return t;
}

// The model at eye-space point P with the interpolated normal N, the scene's
// conventions applied (scene/conventions.h): N turned to face the eye unless the scene
// is one-sided; the highlight's V towards the eye, or the camera's backward axis for a
// viewer at infinity.
Terms shade_seen(vec3 P, vec3 N) {
  vec3 V = normalize(-P);
#ifndef ADSX_ONE_SIDED
  if (dot(N, V) < 0.0) N = -N;
#endif
#ifdef ADSX_VIEWER_AT_INFINITY
  V = vec3(0.0, 0.0, 1.0);
#endif
  return shade(P, N, V);
}
)";

const char* vertex_source = R"(
layout(location = 0) in vec3 vertPos;
layout(location = 1) in vec3 vertNormal;
uniform mat4 mv_matrix;    // the identity: adsx uploads eye-space vertices, transformed in double
uniform mat4 proj_matrix;  // this pass's projection (shifted by the sample's offset)
uniform mat4 norm_matrix;  // the identity, as mv_matrix
#ifdef ADSX_GOURAUD
out vec3 varyingAmbient, varyingDiffuse, varyingSpecular;
#else
out vec3 varyingPos;     // eye space
out vec3 varyingNormal;  // eye space, normalised per fragment
#endif

void main() {
  vec4 p = mv_matrix * vec4(vertPos, 1.0);
  vec3 n = (norm_matrix * vec4(vertNormal, 0.0)).xyz;
#ifdef ADSX_GOURAUD
  Terms t = shade_seen(p.xyz, normalize(n));
  varyingAmbient = t.ambient;
  varyingDiffuse = t.diffuse;
  varyingSpecular = t.specular;
#else
  varyingPos = p.xyz;
  varyingNormal = n;
#endif
  gl_Position = proj_matrix * p;
}
)";

const char* fragment_source = R"(
#ifdef ADSX_GOURAUD
in vec3 varyingAmbient, varyingDiffuse, varyingSpecular;
#else
in vec3 varyingPos;
in vec3 varyingNormal;
#endif
layout(location = 0) out vec4 combined;
layout(location = 1) out vec4 ambient;
layout(location = 2) out vec4 diffuse;
layout(location = 3) out vec4 specular;

void main() {
#ifdef ADSX_GOURAUD
  Terms t = Terms(varyingAmbient, varyingDiffuse, varyingSpecular);
#else
#ifdef ADSX_FAULT_NO_RENORMALISE
  vec3 N = varyingNormal;
#else
  vec3 N = normalize(varyingNormal);
#endif
  Terms t = shade_seen(varyingPos, N);
#endif
  ambient = vec4(t.ambient, 1.0);
  diffuse = vec4(t.diffuse, 1.0);
  specular = vec4(t.specular, 1.0);
  combined = vec4(t.ambient + t.diffuse + t.specular, 1.0);
}
)";

}  // namespace

std::string glsl_vertex_shader(const GlslOptions& options) {
  // The fragment stage of a Gouraud program needs no lighting code, the vertex stage of a
  // per-pixel one none either; both get it, so the uniforms are the same in every program.
  return header(options) + lighting_source + vertex_source;
}

std::string glsl_lighting(const GlslOptions& options) { return header(options) + lighting_source; }

std::string glsl_fragment_shader(const GlslOptions& options) {
  std::string source = header(options) + lighting_source + fragment_source;
  if (options.fault_syntax_error) source += "\nthis is not GLSL;\n";
  return source;
}

}  // namespace adsx
