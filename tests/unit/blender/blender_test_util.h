#pragma once
// Helpers shared by the Blender tests: scenes built in code (no loader needed), and
// running python3 on a file. Their files go in fresh_dir (common/scratch.h).

#include "common/scratch.h"
#include "scene/scene.h"

#include <string>

namespace adsx::testing {

// A torus scene: one Phong material, a positional light with attenuation, a spot light
// and a directional light; tessellation as given (rings/sides 0: analytic).
Scene make_torus_scene(int width, int height, int rings = 32, int sides = 16);

// Runs `python3 -c code file` and returns its stdout; exit status in *status.
std::string run_python(const std::string& code, const std::string& file, int* status);

}  // namespace adsx::testing
