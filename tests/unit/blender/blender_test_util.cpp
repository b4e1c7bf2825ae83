#include "blender_test_util.h"

#include "core/transform.h"
#include "exporters/common/process.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <unistd.h>

namespace adsx::testing {

namespace fs = std::filesystem;

Scene make_torus_scene(int width, int height, int rings, int sides) {
  Scene s;
  s.name = "blender-test";
  s.image.width = width;
  s.image.height = height;
  s.camera.eye = Vec3(0.3, 1.6, 3.8);
  s.camera.target = Vec3(0.0, -0.1, 0.0);
  s.camera.up = Vec3(0.0, 1.0, 0.0);
  s.camera.fov_y_deg = 42.0;
  s.global_ambient = Rgb(0.1, 0.08, 0.06);
  Material m;
  m.name = "test-gold";
  m.ambient = Rgb(0.25, 0.2, 0.07);
  m.diffuse = Rgb(0.75, 0.6, 0.23);
  m.specular = Rgb(0.63, 0.56, 0.37);
  m.shininess = 24.0;
  s.materials.push_back(m);
  Light positional;
  positional.type = LightType::positional;
  positional.position = Vec3(2.5, 3.0, 2.0);
  positional.ambient = Rgb(0.05);
  positional.diffuse = Rgb(0.9, 0.85, 0.8);
  positional.attenuation = {1.0, 0.05, 0.01};
  Light spot;
  spot.type = LightType::spot;
  spot.position = Vec3(-1.5, 3.0, 1.0);
  spot.direction = Vec3(0.4, -1.0, -0.3);
  spot.cutoff_deg = 30.0;
  spot.exponent = 4.0;
  spot.diffuse = Rgb(0.4, 0.5, 0.9);
  spot.specular = Rgb(0.5);
  Light directional;
  directional.direction = Vec3(-1.0, -0.5, -1.0);
  directional.diffuse = Rgb(0.3, 0.3, 0.35);
  directional.specular = Rgb(0.4);
  s.lights = {positional, spot, directional};
  TorusObject torus;
  torus.major_radius = 1.0;
  torus.minor_radius = 0.4;
  torus.material = 0;
  torus.world_from_object = make_world_from_object(Vec3(1.0), Vec3(0.0), Vec3(0.0));
  if (rings > 0) torus.tessellation = Tessellation{rings, sides};
  s.objects.push_back(torus);
  s.effects = derive_effects(s);
  return s;
}

std::string run_python(const std::string& code, const std::string& file, int* status) {
  const std::string python = find_executable("python3");
  if (python.empty()) {
    *status = -1;
    return "";
  }
  const std::string log = file + ".python-out";
  ProcessOptions options;
  options.log_path = log;
  options.timeout_seconds = 60.0;  // a parse of a few MB takes well under a second
  const ProcessResult r = run_process({python, "-c", code, file}, options);
  *status = r.succeeded() ? 0 : (r.exit_status != 0 ? r.exit_status : 1);
  std::ifstream in(log, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace adsx::testing
