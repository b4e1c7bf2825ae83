#pragma once
// adsx's own GLSL ES 3.00 programs for the webgl backend (docs/exporters.md, "WebGL"):
// the opengl backend's light loop (exporters/opengl/shaders.h: the same uniforms, the
// same #defines) with a main() of their own, because SwiftShader snaps vertices to 1/16
// of a pixel (Vulkan's subPixelPrecisionBits = 4; measured: varyings off by up to 0.021
// pixel, which moves an interpolated normal by ~1e-3): the fragment stage does not take
// the rasteriser's interpolation but intersects its sample's ray with the triangle
// (flat varyings of its three vertices, page.js's attributes 2–7) and interpolates with
// those barycentrics, as the reference does. The rasteriser still decides which triangle
// a sample sees (coverage, depth).
// - Per-pixel: the three positions and normals, the normal interpolated, normalised,
//   turned to face the eye, then the light loop.
// - Gouraud: the vertex stage lights the triangle's three vertices (each with its own V
//   and normal facing the eye); the fragment stage interpolates their terms.
// The sample's ray: x/(−z) = (x_ndc + P[2][0]) / P[0][0] and likewise for y, from
// gl_FragCoord and the `viewport` uniform (width, height), P the pass's proj_matrix.

#include "exporters/opengl/shaders.h"

#include <string>

namespace adsx {

std::string webgl_vertex_shader(const GlslOptions& options);
std::string webgl_fragment_shader(const GlslOptions& options);

}  // namespace adsx
