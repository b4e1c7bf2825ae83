#pragma once
// Blender's multilayer EXR → the canonical image (image/image.h). Blender names its
// channels "<view layer>.<pass>.<channel>": ViewLayer.Combined.R/G/B/A, the shader AOVs
// ViewLayer.adsx_ambient.R/G/B (and .A = coverage), and in the physical mode
// ViewLayer.DiffDir.R/G/B, DiffCol, GlossDir, GlossCol. A render at n× the resolution
// (n×n grid supersampling) is averaged over n×n blocks, which is exactly the grid
// pattern of scene/camera.h. Errors: ExternalError (message starts "bad output: ")
// for a missing channel, a wrong size or a non-finite value.

#include "image/image.h"

#include <string>
#include <vector>

namespace adsx {

// The AOV names the driver registers, in the order ambient, diffuse, specular.
const std::vector<std::string>& blender_aov_names();

// Shader-node mode: Combined and the three AOVs. `width`/`height` is the scene's image;
// the Blender image must be n·width × n·height.
Image canonical_from_blender_shader(const Image& blender, int width, int height, int n);

// Physical mode: one Blender image per light. diffuse = Σ DiffDir·DiffCol, specular =
// Σ GlossDir·GlossCol, ambient = 0 (not rendered), R/G/B = diffuse + specular,
// A = Combined.A of the first image.
Image canonical_from_blender_physical(const std::vector<Image>& per_light, int width, int height, int n);

}  // namespace adsx
