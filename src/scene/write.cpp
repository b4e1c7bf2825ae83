// Scene → scene file text (write.h).

#include "scene/write.h"

#include <nlohmann/json.hpp>

namespace adsx {

namespace {

using json = nlohmann::ordered_json;

json vec(const Vec3& v) { return json::array({v.x, v.y, v.z}); }

json light_json(const Light& l) {
  json j;
  j["type"] = light_type_name(l.type);
  if (l.type != LightType::positional) j["direction"] = vec(l.direction);
  if (l.type != LightType::directional) j["position"] = vec(l.position);
  j["ambient"] = vec(l.ambient);
  j["diffuse"] = vec(l.diffuse);
  j["specular"] = vec(l.specular);
  if (l.type != LightType::directional)
    j["attenuation"] = {{"constant", l.attenuation.constant},
                        {"linear", l.attenuation.linear},
                        {"quadratic", l.attenuation.quadratic}};
  if (l.type == LightType::spot) {
    j["cutoff_deg"] = l.cutoff_deg;
    j["exponent"] = l.exponent;
  }
  return j;
}

json object_json(const TorusObject& o, const Scene& scene) {
  json j;
  j["type"] = "torus";
  j["major_radius"] = o.major_radius;
  j["minor_radius"] = o.minor_radius;
  j["material"] = scene.materials.at(static_cast<std::size_t>(o.material)).name;
  j["transform"] = {{"scale", vec(o.transform.scale)},
                    {"rotate_deg", vec(o.transform.rotate_deg)},
                    {"translate", vec(o.transform.translate)}};
  if (o.tessellation) j["tessellation"] = {{"rings", o.tessellation->rings}, {"sides", o.tessellation->sides}};
  return j;
}

}  // namespace

std::string write_scene_json(const Scene& scene) {
  json j;
  j["adsx"] = 1;
  j["name"] = scene.name;
  j["description"] = scene.description;
  j["image"] = {{"width", scene.image.width},
                {"height", scene.image.height},
                {"samples_per_pixel", scene.image.samples_per_pixel},
                {"sample_pattern", scene.image.sample_pattern == SamplePattern::grid ? "grid" : "grid+centre"}};
  j["camera"] = {{"eye", vec(scene.camera.eye)},
                 {"target", vec(scene.camera.target)},
                 {"up", vec(scene.camera.up)},
                 {"fov_y_deg", scene.camera.fov_y_deg}};
  j["global_ambient"] = vec(scene.global_ambient);
  j["lights"] = json::array();
  for (const Light& l : scene.lights) j["lights"].push_back(light_json(l));
  j["materials"] = json::object();
  for (const Material& m : scene.materials)
    j["materials"][m.name] = {{"ambient", vec(m.ambient)},
                              {"diffuse", vec(m.diffuse)},
                              {"specular", vec(m.specular)},
                              {"shininess", m.shininess}};
  j["objects"] = json::array();
  for (const TorusObject& o : scene.objects) j["objects"].push_back(object_json(o, scene));
  j["shading"] = {{"specular", scene.specular_model == SpecularModel::phong ? "phong" : "blinn-phong"},
                  {"interpolation", scene.interpolation == Interpolation::gouraud ? "gouraud" : "per-pixel"}};
  if (scene.effects_requested) j["effects"] = *scene.effects_requested;
  // The entries themselves, never a profile's name: a renderer need not know the profiles.
  if (scene.conventions.any()) j["conventions"] = scene.conventions.ids();
  return j.dump(2) + "\n";
}

}  // namespace adsx
