// The derived effect set and the classic material table (scene.h).

#include "scene/scene.h"

#include "core/error.h"
#include <cstdio>

#include <algorithm>
#include <array>

namespace adsx {

const LightTypeName light_type_names[3] = {
    {LightType::directional, "directional"},
    {LightType::positional, "positional"},
    {LightType::spot, "spot"},
};

const char* light_type_name(LightType type) {
  for (const LightTypeName& t : light_type_names)
    if (t.type == type) return t.name;
  return "unknown";
}

std::string Effects::to_string() const {
  const std::array<std::pair<bool, const char*>, 6> flags{{{ambient, "ambient"},
                                                           {diffuse, "diffuse"},
                                                           {specular, "specular"},
                                                           {attenuation, "attenuation"},
                                                           {spot, "spot"},
                                                           {shadows, "shadows"}}};
  std::string text;
  for (const auto& [on, name] : flags) {
    if (!on) continue;
    if (!text.empty()) text += '+';
    text += name;
  }
  return text.empty() ? "none" : text;
}

namespace {

// True when some channel c has a[c] * b[c] != 0: the product, not the factors, is what
// reaches the image, so a term whose every product underflows is correctly absent.
bool some_channel_nonzero(const Rgb& a, const Rgb& b) {
  return a.x * b.x != 0.0 || a.y * b.y != 0.0 || a.z * b.z != 0.0;
}

// The materials some object uses (Scene::materials may also hold unused ones).
std::vector<const Material*> used_materials(const Scene& scene) {
  std::vector<const Material*> used;
  for (const TorusObject& object : scene.objects) {
    const int index = object.material;
    if (index < 0 || index >= static_cast<int>(scene.materials.size())) continue;
    const Material* m = &scene.materials[static_cast<std::size_t>(index)];
    if (std::find(used.begin(), used.end(), m) == used.end()) used.push_back(m);
  }
  return used;
}

bool requested(const Scene& scene, const char* name) {
  if (!scene.effects_requested) return true;  // no list: every term the content needs
  const auto& list = *scene.effects_requested;
  return std::find(list.begin(), list.end(), name) != list.end();
}

}  // namespace

Effects derive_effects(const Scene& scene) {
  const std::vector<const Material*> materials = used_materials(scene);
  Rgb ambient_light = scene.global_ambient;
  for (const Light& light : scene.lights) ambient_light += light.ambient;

  Effects e;
  for (const Material* m : materials) {
    e.ambient = e.ambient || some_channel_nonzero(ambient_light, m->ambient);
    for (const Light& light : scene.lights) {
      e.diffuse = e.diffuse || some_channel_nonzero(light.diffuse, m->diffuse);
      e.specular = e.specular || some_channel_nonzero(light.specular, m->specular);
    }
  }
  for (const Light& light : scene.lights) {
    if (light.type != LightType::directional && !light.attenuation.is_identity())
      e.attenuation = true;
    if (light.type == LightType::spot) e.spot = true;
  }
  e.ambient = e.ambient && requested(scene, "ambient");
  e.diffuse = e.diffuse && requested(scene, "diffuse");
  e.specular = e.specular && requested(scene, "specular");
  // Shadows are never implied by content: only an explicit "shadows" turns them on,
  // and without a light there is nothing to block.
  e.shadows = scene.effects_requested && requested(scene, "shadows") && !scene.lights.empty();
  return e;
}

namespace {

// Devernay's "OpenGL/VRML Materials", taken from the OpenGL teapots demo (SGI, 1994,
// Mark J. Kilgard). The table lists shininess as a fraction of 128; OpenGL's
// GL_SHININESS, and our n, is that fraction times 128.
struct ClassicEntry {
  const char* name;
  Rgb ambient;
  Rgb diffuse;
  Rgb specular;
  double shininess_fraction;
};

const std::array<ClassicEntry, 10>& classic_table() {
  static const std::array<ClassicEntry, 10> table{{
      {"gold", Rgb(0.24725, 0.1995, 0.0745), Rgb(0.75164, 0.60648, 0.22648),
       Rgb(0.628281, 0.555802, 0.366065), 0.4},
      {"silver", Rgb(0.19225, 0.19225, 0.19225), Rgb(0.50754, 0.50754, 0.50754),
       Rgb(0.508273, 0.508273, 0.508273), 0.4},
      {"bronze", Rgb(0.2125, 0.1275, 0.054), Rgb(0.714, 0.4284, 0.18144),
       Rgb(0.393548, 0.271906, 0.166721), 0.2},
      {"copper", Rgb(0.19125, 0.0735, 0.0225), Rgb(0.7038, 0.27048, 0.0828),
       Rgb(0.256777, 0.137622, 0.086014), 0.1},
      {"jade", Rgb(0.135, 0.2225, 0.1575), Rgb(0.54, 0.89, 0.63),
       Rgb(0.316228, 0.316228, 0.316228), 0.1},
      {"pearl", Rgb(0.25, 0.20725, 0.20725), Rgb(1.0, 0.829, 0.829),
       Rgb(0.296648, 0.296648, 0.296648), 0.088},
      {"ruby", Rgb(0.1745, 0.01175, 0.01175), Rgb(0.61424, 0.04136, 0.04136),
       Rgb(0.727811, 0.626959, 0.626959), 0.6},
      {"emerald", Rgb(0.0215, 0.1745, 0.0215), Rgb(0.07568, 0.61424, 0.07568),
       Rgb(0.633, 0.727811, 0.633), 0.6},
      {"chrome", Rgb(0.25, 0.25, 0.25), Rgb(0.4, 0.4, 0.4),
       Rgb(0.774597, 0.774597, 0.774597), 0.6},
      {"obsidian", Rgb(0.05375, 0.05, 0.06625), Rgb(0.18275, 0.17, 0.22525),
       Rgb(0.332741, 0.328634, 0.346435), 0.3},
  }};
  return table;
}

}  // namespace

std::optional<Material> classic_material(const std::string& name) {
  for (const ClassicEntry& entry : classic_table()) {
    if (name != entry.name) continue;
    Material m;
    m.name = entry.name;
    m.ambient = entry.ambient;
    m.diffuse = entry.diffuse;
    m.specular = entry.specular;
    m.shininess = entry.shininess_fraction * 128.0;
    return m;
  }
  return std::nullopt;
}

std::vector<std::string> classic_material_names() {
  std::vector<std::string> names;
  for (const ClassicEntry& entry : classic_table()) names.emplace_back(entry.name);
  return names;
}

std::string tessellation_key(const Scene& scene) {
  std::string key;
  for (const TorusObject& o : scene.objects)
    key += o.tessellation ? std::to_string(o.tessellation->rings) + "x" + std::to_string(o.tessellation->sides) + ";"
                          : std::string("analytic;");
  return key;
}

Scene with_tessellation_key(const Scene& scene, const std::string& key, const std::string& what) {
  Scene out = scene;
  std::size_t at = 0;
  for (TorusObject& o : out.objects) {
    const std::size_t end = key.find(';', at);
    if (end == std::string::npos)
      throw InputError(what + ": names the meshes of fewer objects than the scene's " +
                       std::to_string(scene.objects.size()));
    const std::string word = key.substr(at, end - at);
    at = end + 1;
    if (word == "analytic") {
      o.tessellation.reset();
      continue;
    }
    int rings = 0, sides = 0;
    char x = 0, extra = 0;
    if (std::sscanf(word.c_str(), "%d%c%d%c", &rings, &x, &sides, &extra) != 3 || x != 'x' || rings < 3 || sides < 3)
      throw InputError(what + ": \"" + word + "\" is not RINGSxSIDES (each at least 3) or \"analytic\"");
    o.tessellation = Tessellation{rings, sides};
  }
  if (at != key.size())
    throw InputError(what + ": names the meshes of more objects than the scene's " + std::to_string(scene.objects.size()));
  return out;
}

}  // namespace adsx
