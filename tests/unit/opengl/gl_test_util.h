#pragma once
// Helpers shared by the OpenGL backend's tests: scenes from JSON text, the job files
// parsed back, the helper found or the test skipped.

#include "compare/tolerances.h"
#include "exporters/common/backend.h"
#include "scene/scene.h"

#include <nlohmann/json.hpp>

#include <string>

namespace adsx::gltest {

// A valid scene from JSON text (throws on a mistake in the test itself).
Scene scene(const std::string& json);

// A wide (so a horizontal/vertical mix-up shows), asymmetric scene: one mesh torus
// (rings × sides), a positional and a spot light, `shading` spliced in as the
// "shading" object, `extra` spliced into the top level.
std::string control_json(const std::string& shading = R"({ "specular": "phong" })", int rings = 48,
                         int sides = 24, const std::string& extra = "");

// The job files of `scene` for `spec` ("opengl", "opengl:fixed-function") written to a
// fresh directory `name`; returns the job JSON.
nlohmann::json exported_job(const Scene& scene, const std::string& spec, const std::string& name,
                            const BackendSettings& settings = {});

// The suite's float set of a rasteriser (golden/suite.json's opengl-float, webgl-float,
// which give every number's reason): mesh tolerances, edge pixels not judged, at most
// `fail_percent` % of a term's pixels beyond them, 16 pixels of coverage apart.
ToleranceSet raster_float_set(const std::string& name, double fail_percent);

// "v"/"vn" lines of an OBJ, as numbers.
struct ObjData {
  std::vector<Vec3> v, vn;
  int faces = 0;
};
ObjData read_obj(const std::string& path);

}  // namespace adsx::gltest
