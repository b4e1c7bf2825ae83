#pragma once
// The GLSL 4.50 programs of the opengl backend (docs/exporters.md, "OpenGL"), written to
// the textbook's conventions: attributes at location 0 (vertPos) and 1 (vertNormal);
// uniforms mv_matrix, proj_matrix, norm_matrix, globalAmbient, material.ambient/diffuse/
// specular/shininess and, for the several lights of a scene, lights[i] with the
// textbook's light fields plus type, direction, attenuation, cos_cutoff and exponent.
// Lighting is in eye space. Outputs: combined (location 0, A = 1 where covered),
// ambient, diffuse, specular (locations 1–3).
// Per-pixel: the vertex stage passes the eye-space position and normal on; the fragment
// stage normalises the interpolated normal, turns it to face the eye and runs the light
// loop. Gouraud: the vertex stage runs the light loop with the vertex's own V and
// normal; the fragment stage writes the interpolated (perspective-correct) terms.
// The scene's effect set, highlight model, light count and conventions are #defines at
// the top, so a term the scene does not use is not computed.

#include <string>

namespace adsx {

struct GlslOptions {
  bool gouraud = false;
  bool blinn = false;
  bool ambient = true, diffuse = true, specular = true, attenuation = true, spot = true;
  int lights = 1;  // the size of the lights[] array (at least 1)
  // The scene's conventions (scene/conventions.h; the Blinn–Phong exponent ×3 is in the
  // material.shininess uniform).
  bool specular_not_gated = false, specular_times_ndotl = false, viewer_at_infinity = false, one_sided = false;
  // Negative controls (tests only): each is a mistake a student makes.
  bool fault_no_renormalise = false;   // the interpolated normal used as it comes
  bool fault_phong_blinn_vector = false;  // "Phong" computed with Blinn's half vector
  bool fault_syntax_error = false;     // a fragment shader that does not compile
};

std::string glsl_vertex_shader(const GlslOptions& options);
std::string glsl_fragment_shader(const GlslOptions& options);

// The first two parts of both: #version and the options as #defines, then the light loop
// (Light, Material, Terms, shade(P, N, V), the uniforms): for the webgl backend's own main().
std::string glsl_lighting(const GlslOptions& options);

}  // namespace adsx
