#pragma once
// A scene as the OpenGL helper draws it (exporters/opengl/helper/job.h): the files of one
// job — the job JSON (passes, uniforms, fixed-function lights), the mesh as an OBJ and,
// for GLSL, the two shaders. The same files are what `adsx export --to opengl` writes.
// Conventions (docs/exporters.md, "OpenGL"; docs/conventions.md, "OpenGL"):
// - Everything is in eye space, transformed by adsx in double and rounded to float once:
//   eye at the origin, x = the camera's right, y = its true up, −z = forward. So the
//   textbook's mv_matrix and norm_matrix are the identity, and a far camera loses no
//   digits in a float view matrix.
// - The mesh is the reference's mesh torus (geometry/torus_mesh.h) of every object, its
//   vertices world_from_object · p and its normals M^-T n (normalised per fragment, as the
//   reference normalises after interpolating). Fixed-function jobs get unit normals
//   turned to face the eye per vertex, the reference's Gouraud rule, since GL 1.x
//   lighting is one-sided here.
// - One pass per sample offset of the scene's pattern (scene/camera.h), each with its
//   projection: x_ndc = x/(−z·half_width) and y likewise, shifted by (−2dx/W, +2dy/H) so
//   that GL's pixel centre samples the reference's ray through (i + ½ + dx, j + ½ + dy);
//   reversed depth with an infinite far plane.
// - The scene must be tessellated (tessellated_scene) and expressible; InputError else.

#include "exporters/common/backend.h"
#include "exporters/opengl/shaders.h"
#include "scene/scene.h"

#include <string>

namespace adsx {

enum class GlMode { glsl, fixed_function };

// Deliberate mistakes for the negative controls (tests only).
struct GlFaults {
  bool half_pixel = false;         // the projection off by half a pixel in x
  bool fov_horizontal = false;     // the vertical field of view used as the horizontal one
  bool no_renormalise = false;     // GLSL: the interpolated normal not renormalised
  bool phong_blinn_vector = false; // GLSL: Phong's c computed with Blinn's half vector
  bool syntax_error = false;       // GLSL: a fragment shader that does not compile
};

struct GlJobFiles {
  std::string job;       // JSON
  std::string mesh;      // OBJ
  std::string vertex;    // GLSL (empty in fixed-function mode)
  std::string fragment;
};

// A user's shaders (gl_user_job_files) draw one positional light without attenuation or
// cone: the lit terms of any other scene are not expressible (the ambient term is).
void gl_user_shader_limits(const Scene& scene, TermSupport& t);

// The GLSL programs' options for `scene`: its interpolation, highlight, effects, lights.
GlslOptions gl_glsl_options(const Scene& scene, const GlFaults& faults);

// The files of `scene` named <stem>.json, <stem>.obj, <stem>.vert and <stem>.frag (the
// job names the others by these names).
GlJobFiles gl_job_files(const Scene& scene, GlMode mode, const GlFaults& faults, const std::string& stem);

// The job of a user's shaders written to the textbook's conventions (docs/own-renderer.md):
// the mesh in OBJECT space (attributes 0 position, 1 normal), per object mv_matrix (view ·
// model, float) and norm_matrix (its inverse transpose), proj_matrix per pass; uniforms
// globalAmbient (global + the lights' ambient), light.ambient (0), light.diffuse,
// light.specular (vec4), light.position (vec3, eye space), material.ambient/diffuse/
// specular (vec4) and material.shininess; one vec4 output, rendered four times with
// uniforms zeroed so that each term comes alone (combined, ambient, diffuse, specular),
// and a coverage pass of adsx's own. The shaders are named by their (absolute) paths;
// `files.vertex` and `files.fragment` stay empty. The scene must have at most one
// positional light (the backend's expressibility says so).
GlJobFiles gl_user_job_files(const Scene& scene, const std::string& vertex_path, const std::string& fragment_path,
                             const GlFaults& faults, const std::string& stem);

}  // namespace adsx
