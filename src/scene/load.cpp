// The scene reader (load.h): an explicit walk over the JSON, in the style of pbrt's
// ReportUnused and Mitsuba's "unreferenced properties". Each reader carries the JSON
// pointer of the value it looks at, marks every key it asks for, and adds a problem
// instead of throwing; keys nobody asked for are reported as unknown at the end. Only
// when the whole file has been walked is one SceneError thrown with every problem.

#include "scene/load.h"


#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

namespace adsx {

namespace {

using nlohmann::json;
using namespace strict;

// Scene files are a few kilobytes; anything this large is a mistake (a wrong path, an
// image), and reading it whole would only waste memory.
constexpr std::uintmax_t max_scene_bytes = std::uintmax_t{64} << 20;

// --- sections of the file -----------------------------------------------------------

bool is_perfect_square_up_to_16(int n) {
  for (int k = 1; k <= 16; ++k)
    if (k * k == n) return true;
  return false;
}

void read_image(ObjectReader& obj, ImageSettings& image, Problems& p) {
  read_required(obj, "width", image.width, p, int_in(1, 16384));
  read_required(obj, "height", image.height, p, int_in(1, 16384));
  if (const json* v = obj.optional("samples_per_pixel")) {
    const std::string pointer = obj.at("samples_per_pixel");
    if (const std::optional<int> n = read_int(*v, pointer, p, 1, 256)) {
      if (is_perfect_square_up_to_16(*n)) image.samples_per_pixel = *n;
      else p.add(pointer, "must be a perfect square n*n (1, 4, 9, ..., 256), got " + v->dump());
    }
  }
  std::string pattern = "grid";
  read_optional(obj, "sample_pattern", pattern, p, choice_of({"grid", "grid+centre"}));
  image.sample_pattern = pattern == "grid" ? SamplePattern::grid : SamplePattern::grid_centre;
}

// Below this sine of the angle between up and the view direction the camera basis
// (a cross product of the two) keeps fewer than ~7 significant digits of 16.
constexpr double parallel_sine = 1e-9;

void read_camera(ObjectReader& obj, Camera& camera, Problems& p) {
  std::optional<Vec3> eye, target, up;
  if (const json* v = obj.required("eye")) eye = read_vec3(*v, obj.at("eye"), p);
  if (const json* v = obj.required("target")) target = read_vec3(*v, obj.at("target"), p);
  if (const json* v = obj.required("up")) up = read_direction(*v, obj.at("up"), p);
  read_required(obj, "fov_y_deg", camera.fov_y_deg, p, number_in({0.0, 180.0, true, true}));
  if (eye) camera.eye = *eye;
  if (target) camera.target = *target;
  if (up) camera.up = *up;
  if (!eye || !target) return;
  // The renderer normalises target - eye, so its length must be a positive finite double.
  const Vec3 view = *target - *eye;
  const double view_length = glm::length(view);
  if (is_zero(view)) {
    p.add(obj.at("target"), "must differ from the eye");
  } else if (!(view_length > 0.0 && std::isfinite(view_length))) {
    p.add(obj.at("target"), "the length of target - eye under- or overflows a double");
  } else if (up && glm::length(glm::cross(glm::normalize(*up), view / view_length)) < parallel_sine) {
    p.add(obj.at("up"), "must not be parallel to target - eye");
  }
}

void read_attenuation(const json& v, const std::string& pointer, Attenuation& a, Problems& p) {
  with_object(v, pointer, p, [&](ObjectReader& obj) {
    read_optional(obj, "constant", a.constant, p, number_in(non_negative));
    read_optional(obj, "linear", a.linear, p, number_in(non_negative));
    read_optional(obj, "quadratic", a.quadratic, p, number_in(non_negative));
    if (a.constant == 0.0 && a.linear == 0.0 && a.quadratic == 0.0)
      p.add(pointer, "constant, linear and quadratic must not all be 0 (infinite light)");
  });
}

// Which light types each type-specific key belongs to.
struct LightKey {
  const char* key;
  bool directional, positional, spot;
  const char* owners;
};
constexpr LightKey light_keys[] = {
    {"direction", true, false, true, "directional and spot lights"},
    {"position", false, true, true, "positional and spot lights"},
    {"attenuation", false, true, true, "positional and spot lights"},
    {"cutoff_deg", false, false, true, "spot lights"},
    {"exponent", false, false, true, "spot lights"},
};

bool key_belongs(const LightKey& k, LightType type) {
  return type == LightType::directional ? k.directional
         : type == LightType::positional ? k.positional : k.spot;
}

void read_light_key(ObjectReader& obj, const std::string& key, Light& light, bool required,
                    Problems& p) {
  const json* v = required ? obj.required(key) : obj.optional(key);
  if (!v) return;
  const std::string pointer = obj.at(key);
  if (key == "direction") {
    if (auto d = read_direction(*v, pointer, p)) light.direction = *d;
  } else if (key == "position") {
    if (auto x = read_vec3(*v, pointer, p)) light.position = *x;
  } else if (key == "attenuation") {
    read_attenuation(*v, pointer, light.attenuation, p);
  } else if (key == "cutoff_deg") {
    if (auto x = read_number(*v, pointer, p, {0.0, 90.0, true, false})) light.cutoff_deg = *x;
  } else if (key == "exponent") {
    if (auto x = read_number(*v, pointer, p, non_negative)) light.exponent = *x;
  }
}

Light read_light(ObjectReader& obj, Problems& p) {
  Light light;
  std::optional<std::string> type;
  if (const json* v = obj.required("type")) {
    std::vector<std::string> names;
    for (const LightTypeName& t : light_type_names) names.emplace_back(t.name);
    type = read_choice(*v, obj.at("type"), p, names);
  }
  for (const LightTypeName& t : light_type_names)
    if (type && *type == t.name) light.type = t.type;
  read_optional(obj, "ambient", light.ambient, p, colour_reader);
  read_optional(obj, "diffuse", light.diffuse, p, colour_reader);
  read_optional(obj, "specular", light.specular, p, colour_reader);
  for (const LightKey& k : light_keys) {
    const std::string key = k.key;
    if (!type) {
      read_light_key(obj, key, light, false, p);  // unknown type: still check the values
    } else if (key_belongs(k, light.type)) {
      const bool required = key == "direction" || key == "position" || key == "cutoff_deg";
      read_light_key(obj, key, light, required, p);
    } else {
      obj.forbid(key, "not allowed on a " + *type + " light (only " + k.owners + " have it)");
    }
  }
  return light;
}

void read_material(ObjectReader& obj, Material& m, Problems& p) {
  read_required(obj, "ambient", m.ambient, p, colour_reader);
  read_required(obj, "diffuse", m.diffuse, p, colour_reader);
  read_required(obj, "specular", m.specular, p, colour_reader);
  read_required(obj, "shininess", m.shininess, p, number_in(non_negative));
}

std::map<std::string, Material> read_materials(const json& v, const std::string& pointer, Problems& p) {
  std::map<std::string, Material> out;
  if (!expect_object(v, pointer, p)) return out;
  for (const auto& item : v.items()) {
    Material m;
    m.name = item.key();
    with_object(item.value(), child(pointer, item.key()), p,
                [&](ObjectReader& obj) { read_material(obj, m, p); });
    out[item.key()] = m;
  }
  return out;
}

// A scale component must be non-zero and have a finite reciprocal: the inverse
// transform divides by it.
std::optional<Vec3> read_scale(const json& v, const std::string& pointer, Problems& p) {
  const std::optional<Vec3> s = read_vec3(v, pointer, p);
  if (!s) return std::nullopt;
  bool ok = true;
  for (int i = 0; i < 3; ++i) {
    if (std::isfinite(1.0 / (*s)[i])) continue;
    p.add(child(pointer, static_cast<std::size_t>(i)),
          (*s)[i] == 0.0 ? "must not be 0" : "is too close to 0 (its reciprocal overflows)");
    ok = false;
  }
  return ok ? s : std::nullopt;
}

void read_transform(ObjectReader& obj, ObjectTransform& t, Problems& p) {
  read_optional(obj, "scale", t.scale, p, read_scale);
  read_optional(obj, "rotate_deg", t.rotate_deg, p, vec3_reader);
  read_optional(obj, "translate", t.translate, p, vec3_reader);
}

// Tessellations finer than this are never needed for a smooth torus and would cost
// 2*4096*4096 triangles of memory.
constexpr int max_tessellation = 4096;

void read_tessellation(ObjectReader& obj, Tessellation& t, Problems& p) {
  read_required(obj, "rings", t.rings, p, int_in(3, max_tessellation));
  read_required(obj, "sides", t.sides, p, int_in(3, max_tessellation));
}

// An object's material is resolved after all materials are read.
struct MaterialReference {
  std::string name;
  std::string pointer;
};

TorusObject read_object(ObjectReader& obj, std::optional<MaterialReference>& material, Problems& p) {
  TorusObject torus;
  std::string type;
  read_required(obj, "type", type, p, choice_of({"torus"}));
  read_required(obj, "major_radius", torus.major_radius, p, number_in(positive));
  read_required(obj, "minor_radius", torus.minor_radius, p, number_in(positive));
  if (const json* v = obj.required("material"))
    if (auto s = read_string(*v, obj.at("material"), p)) material = MaterialReference{*s, obj.at("material")};
  if (const json* v = obj.optional("transform"))
    with_object(*v, obj.at("transform"), p, [&](ObjectReader& t) { read_transform(t, torus.transform, p); });
  if (const json* v = obj.optional("tessellation")) {
    Tessellation tess;
    with_object(*v, obj.at("tessellation"), p, [&](ObjectReader& t) { read_tessellation(t, tess, p); });
    torus.tessellation = tess;
  }
  return torus;
}

std::vector<std::string> read_effects(const json& v, const std::string& pointer, Problems& p) {
  std::vector<std::string> out;
  if (!expect_array(v, pointer, p)) return out;
  const std::vector<std::string> names{"ambient", "diffuse", "specular", "shadows"};
  for (std::size_t i = 0; i < v.size(); ++i) {
    const std::string at = child(pointer, i);
    const std::optional<std::string> name = read_choice(v[i], at, p, names);
    if (!name) continue;
    const auto first = std::find(out.begin(), out.end(), *name);
    if (first != out.end()) {
      p.add(at, quoted(*name) + " is listed twice");
      continue;
    }
    out.push_back(*name);
  }
  return out;
}

bool is_valid_name(const std::string& name) {
  if (name.empty()) return false;
  // Spelled out rather than std::isalnum, which depends on the locale.
  return std::all_of(name.begin(), name.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
           c == '.' || c == '_' || c == '-';
  });
}

// --- the whole file -----------------------------------------------------------------

void read_header(ObjectReader& top, Scene& scene, Problems& p) {
  if (const json* v = top.required("adsx")) {
    if (auto version = read_int(*v, top.at("adsx"), p, 0, 1 << 30)) {
      if (*version == 1) scene.format_version = 1;
      else p.add(top.at("adsx"), "unsupported format version " + v->dump() + " (this adsx reads version 1)");
    }
  }
  if (const json* v = top.required("name")) {
    if (auto name = read_string(*v, top.at("name"), p)) {
      if (is_valid_name(*name)) scene.name = *name;
      else p.add(top.at("name"), "must match [A-Za-z0-9._-]+ (it is used in file names), got " + describe(*v));
    }
  }
  read_optional(top, "description", scene.description, p, string_reader);
}

void read_lights(const json& v, const std::string& pointer, Scene& scene, Problems& p) {
  if (!expect_array(v, pointer, p)) return;
  for (std::size_t i = 0; i < v.size(); ++i)
    with_object(v[i], child(pointer, i), p,
                [&](ObjectReader& obj) { scene.lights.push_back(read_light(obj, p)); });
}

// The classic materials and the user's, as candidates for "did you mean".
std::vector<std::string> material_names(const std::map<std::string, Material>& defined) {
  std::vector<std::string> names = classic_material_names();
  for (const auto& item : defined) names.push_back(item.first);
  return names;
}

// Scene::materials: the materials the objects use, in the order of first use, then the
// defined but unused ones (in name order). A name defined in the file wins over a
// classic material of the same name.
int material_index(const MaterialReference& ref, const std::map<std::string, Material>& defined,
                   Scene& scene, Problems& p) {
  for (std::size_t i = 0; i < scene.materials.size(); ++i)
    if (scene.materials[i].name == ref.name) return static_cast<int>(i);
  std::optional<Material> m;
  if (const auto it = defined.find(ref.name); it != defined.end()) m = it->second;
  else m = classic_material(ref.name);
  if (!m) {
    p.add(ref.pointer, "unknown material " + quoted(ref.name) +
                           ": not in /materials and not a classic material" +
                           suggestion(ref.name, material_names(defined)));
    return 0;
  }
  scene.materials.push_back(*m);
  return static_cast<int>(scene.materials.size()) - 1;
}

void read_objects(const json& v, const std::string& pointer, const std::map<std::string, Material>& defined,
                  Scene& scene, Problems& p) {
  if (!expect_array(v, pointer, p)) return;
  if (v.empty()) p.add(pointer, "must hold at least one object");
  for (std::size_t i = 0; i < v.size(); ++i) {
    with_object(v[i], child(pointer, i), p, [&](ObjectReader& obj) {
      std::optional<MaterialReference> ref;
      TorusObject torus = read_object(obj, ref, p);
      if (ref) torus.material = material_index(*ref, defined, scene, p);
      scene.objects.push_back(torus);
    });
  }
  for (const auto& item : defined) {
    const bool used = std::any_of(scene.materials.begin(), scene.materials.end(),
                                  [&](const Material& m) { return m.name == item.first; });
    if (!used) scene.materials.push_back(item.second);
  }
}

void read_scene(const json& root, Scene& scene, Problems& p) {
  if (!root.is_object()) {
    p.add("", "the file must hold one JSON object, got " + describe(root));
    return;
  }
  ObjectReader top(root, "", p);
  read_header(top, scene, p);
  if (const json* v = top.required("image"))
    with_object(*v, top.at("image"), p, [&](ObjectReader& obj) { read_image(obj, scene.image, p); });
  if (const json* v = top.required("camera"))
    with_object(*v, top.at("camera"), p, [&](ObjectReader& obj) { read_camera(obj, scene.camera, p); });
  read_optional(top, "global_ambient", scene.global_ambient, p, colour_reader);
  if (const json* v = top.optional("lights")) read_lights(*v, top.at("lights"), scene, p);
  std::map<std::string, Material> defined;
  if (const json* v = top.optional("materials")) defined = read_materials(*v, top.at("materials"), p);
  if (const json* v = top.required("objects")) read_objects(*v, top.at("objects"), defined, scene, p);
  if (const json* v = top.optional("shading")) {
    with_object(*v, top.at("shading"), p, [&](ObjectReader& obj) {
      std::string model = "phong";
      read_optional(obj, "specular", model, p, choice_of({"phong", "blinn-phong"}));
      scene.specular_model = model == "phong" ? SpecularModel::phong : SpecularModel::blinn_phong;
      std::string interpolation = "per-pixel";
      read_optional(obj, "interpolation", interpolation, p, choice_of({"per-pixel", "gouraud"}));
      if (interpolation == "gouraud") {
        scene.interpolation = Interpolation::gouraud;
        // Lighting at the vertices needs vertices: every object must be a mesh torus.
        for (std::size_t i = 0; i < scene.objects.size(); ++i)
          if (!scene.objects[i].tessellation) {
            p.add(obj.at("interpolation"), "\"gouraud\" needs tessellated tori, but /objects/" + std::to_string(i) +
                                               " is analytic (give it a \"tessellation\")");
            break;
          }
      }
    });
  }
  if (const json* v = top.optional("effects")) scene.effects_requested = read_effects(*v, top.at("effects"), p);
  if (const json* v = top.optional("conventions")) read_conventions(*v, top.at("conventions"), p, scene.conventions);
  top.report_unknown_keys();
}

}  // namespace

Scene parse_scene(const std::string& text, const std::string& file) {
  Problems problems;
  const std::optional<json> parsed = parse_strict(text, max_scene_bytes, "scene file", problems);
  if (!parsed) throw SceneError(file, problems.take());
  const json& root = *parsed;
  Scene scene;
  scene.source_path = file;
  read_scene(root, scene, problems);
  if (!problems.empty()) throw SceneError(file, problems.take());
  // Only now: dump() recurses, and only a valid scene is known to be shallow.
  scene.content_hash = fnv1a_hex(root.dump());  // std::map keeps the keys sorted
  for (TorusObject& object : scene.objects) {
    const ObjectTransform& t = object.transform;
    object.world_from_object = make_world_from_object(t.scale, t.rotate_deg, t.translate);
  }
  scene.effects = derive_effects(scene);
  return scene;
}

Scene load_scene(const std::string& path) {
  return parse_scene(read_file_limited(path, max_scene_bytes, "scene file"), path);
}

}  // namespace adsx
