#include "povray_test_util.h"

#include <cstdlib>
#include <sstream>

namespace adsx::test {

Scene scene_from_json(const std::string& json) { return parse_scene(json, "test.json"); }

std::string basic_scene_json(int width, int height, const std::string& extra,
                             const std::string& light) {
  const std::string l =
      light.empty() ? R"({ "type": "positional", "position": [3, 4, 5] })" : light;
  return R"({ "adsx": 1, "name": "t",
    "image": { "width": )" + std::to_string(width) + R"(, "height": )" + std::to_string(height) +
         R"( },
    "camera": { "eye": [0.7, 1.5, 4], "target": [0.2, 0, 0], "up": [0, 1, 0], "fov_y_deg": 40 },
    "global_ambient": [0.1, 0.1, 0.1],
    "lights": [ )" + l + R"( ],
    "materials": { "m": { "ambient": [0.2, 0.1, 0.05], "diffuse": [0.7, 0.5, 0.3],
                          "specular": [0.6, 0.6, 0.6], "shininess": 30 } },
    )" + extra + R"(
    "objects": [ { "type": "torus", "major_radius": 1.0, "minor_radius": 0.35, "material": "m",
                   "transform": { "rotate_deg": [35, 20, 0], "translate": [0.3, 0, 0] } } ] })";
}

std::vector<double> numbers_after(const std::string& text, const std::string& keyword) {
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    const std::size_t start = line.find_first_not_of(' ');
    if (start == std::string::npos || line.compare(start, keyword.size(), keyword) != 0) continue;
    std::vector<double> values;
    const char* p = line.c_str() + start + keyword.size();
    while (*p) {
      if ((*p >= '0' && *p <= '9') || *p == '-' || *p == '.') {
        char* end = nullptr;
        values.push_back(std::strtod(p, &end));
        p = end;
      } else {
        ++p;
      }
    }
    return values;
  }
  return {};
}

}  // namespace adsx::test
