#pragma once
// The OpenGL backend (exporters/common/backend.h): OpenGL 4.5 through Mesa's llvmpipe,
// headless (EGL surfaceless), in the child process adsx-gl, on the tessellated scene
// (docs/exporters.md, "OpenGL").
// Modes: "" (GLSL: per-pixel or Gouraud as the scene says, Phong or Blinn–Phong, every
// light type), "fixed-function" (the GL 1.x lighting equation: Blinn, per vertex, at most
// 8 lights, shininess and spot exponent at most 128).
// Faults (negative controls): half_pixel, fov_horizontal, no_renormalise,
// phong_blinn_vector, shader_syntax_error, context_refused, library_missing.
// Settings: executable (the helper; default adsx-gl next to the running program, else
// the one this build made), timeout_seconds (per scene, default 60), threads
// (LP_NUM_THREADS; the bits do not depend on it).
// Throws InputError for an unknown mode or fault.

#include "exporters/common/backend.h"

#include <memory>

namespace adsx {

std::unique_ptr<Backend> make_opengl_backend(const BackendSettings& settings);

}  // namespace adsx
