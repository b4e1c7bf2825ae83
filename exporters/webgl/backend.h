#pragma once
// The WebGL backend (exporters/common/backend.h): WebGL 2 with GLSL ES 3.00 in headless
// Chromium (ANGLE on SwiftShader's Vulkan, on the CPU), on the tessellated scene
// (docs/exporters.md, "WebGL"). It is the opengl backend's sibling: the same job (mesh,
// uniforms, one single-sample pass per sample offset, gl_job.h), the same programs as
// GLSL ES 3.00 (page.h), drawn by a page (page.js), averaged in double, read back as
// float32 into the canonical image. One page per batch of scenes, one browser per
// process (runner.h).
// Faults (negative controls): half_pixel, fov_horizontal, no_renormalise,
// phong_blinn_vector, shader_syntax_error, context_refused, page_exception, hang.
// Settings: executable (default chromium on PATH), timeout_seconds (per scene, default
// 60; the launch gets one more).
// Throws InputError for a mode or an unknown fault.

#include "exporters/common/backend.h"

#include <memory>

namespace adsx {

std::unique_ptr<Backend> make_webgl_backend(const BackendSettings& settings);

}  // namespace adsx
