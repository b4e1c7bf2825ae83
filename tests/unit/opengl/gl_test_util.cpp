#include "gl_test_util.h"

#include "backends/registry.h"
#include "common/scratch.h"
#include "scene/load.h"

#include <fstream>
#include <sstream>

namespace adsx::gltest {

Scene scene(const std::string& json) { return parse_scene(json, "test.json"); }

std::string control_json(const std::string& shading, int rings, int sides, const std::string& extra) {
  return R"({ "adsx": 1, "name": "gl-control", )" + extra + R"(
    "image": { "width": 96, "height": 64 },
    "camera": { "eye": [0.4, 1.6, 3.4], "target": [0.1, 0, 0], "up": [0, 1, 0], "fov_y_deg": 40 },
    "global_ambient": [0.1, 0.1, 0.1],
    "lights": [ { "type": "positional", "position": [2.5, 3, 2], "ambient": [0.05, 0.05, 0.05],
                  "attenuation": { "constant": 1, "linear": 0.05, "quadratic": 0.01 } },
                { "type": "spot", "position": [-1.5, 2.5, 1.5], "direction": [0.5, -1, -0.4],
                  "cutoff_deg": 30, "exponent": 6, "diffuse": [0.6, 0.7, 0.9], "specular": [0.5, 0.5, 0.6] } ],
    "materials": { "m": { "ambient": [0.3, 0.2, 0.1], "diffuse": [0.7, 0.5, 0.3],
                          "specular": [0.8, 0.8, 0.8], "shininess": 40 } },
    "objects": [ { "type": "torus", "major_radius": 1.0, "minor_radius": 0.4, "material": "m",
                   "transform": { "rotate_deg": [25, 0, 15], "translate": [0.2, 0, 0] },
                   "tessellation": { "rings": )" + std::to_string(rings) + R"(, "sides": )" + std::to_string(sides) + R"( } } ],
    "shading": )" + shading + " }";
}

nlohmann::json exported_job(const Scene& scene, const std::string& spec, const std::string& name,
                            const BackendSettings& settings) {
  const std::string dir = adsx::testing::fresh_dir(name);
  const std::vector<std::string> files = create_backend(spec, settings)->export_scene(scene, dir);
  std::ifstream in(files.front());
  return nlohmann::json::parse(in);
}

ObjData read_obj(const std::string& path) {
  ObjData d;
  std::ifstream in(path);
  for (std::string line; std::getline(in, line);) {
    std::istringstream words(line);
    std::string tag;
    words >> tag;
    Vec3 p(0.0);
    if (tag == "v" || tag == "vn") {
      words >> p.x >> p.y >> p.z;
      (tag == "v" ? d.v : d.vn).push_back(p);
    } else if (tag == "f") {
      ++d.faces;
    }
  }
  return d;
}

ToleranceSet raster_float_set(const std::string& name, double fail_percent) {
  ToleranceSet t = tolerance_preset("mesh");
  t.name = name;
  for (Component c : all_components()) {
    t[c].fail_percent = fail_percent;
    t[c].edge = EdgePolicy::ignore;
  }
  t.geometry.max_pixels = 16;
  return t;
}

}  // namespace adsx::gltest
