#pragma once
// Helpers shared by the POV-Ray tests: scenes from JSON text, numbers pulled back out
// of the written .pov, POV-Ray's camera recomputed from those numbers.

#include "scene/load.h"
#include "scene/scene.h"

#include <string>
#include <vector>

namespace adsx::test {

// A valid scene from JSON text (throws on a mistake in the test itself).
Scene scene_from_json(const std::string& json);

// A small asymmetric scene with one positional light; `extra` is spliced into the top
// level object (e.g. R"("shading": {"specular": "blinn-phong"},)").
std::string basic_scene_json(int width, int height, const std::string& extra = "",
                             const std::string& light = "");

// The numbers of the first line in `text` that starts (after spaces) with `keyword`,
// in order, e.g. "  right <-1.5, 0, 0>" → {-1.5, 0, 0}.
std::vector<double> numbers_after(const std::string& text, const std::string& keyword);

}  // namespace adsx::test
