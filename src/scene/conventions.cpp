// The conventions a scene may adopt (conventions.h); docs/model.md describes each entry
// and profile, docs/scene-format.md the key.

#include "scene/conventions.h"

#include "scene/scene.h"

#include <algorithm>

namespace adsx {

namespace {

using C = Conventions;

const std::vector<ConventionEntry> entries = {
    {"specular-not-gated", &C::specular_not_gated, "the highlight not gated on N·L > 0", true},
    {"specular-times-ndotl", &C::specular_times_ndotl, "the highlight multiplied by N·L", true},
    {"viewer-at-infinity", &C::viewer_at_infinity, "the view vector of the highlight fixed at the camera's axis", true},
    {"blinn-exponent-times-3", &C::blinn_exponent_times_3, "the Blinn–Phong exponent multiplied by 3", true},
    {"one-sided", &C::one_sided, "the normal not turned toward the viewer (one-sided lighting)", false},
};

const std::vector<ConventionProfile> profiles = {
    {"textbook",
     {"specular-not-gated", "one-sided", "blinn-exponent-times-3"},
     "V. S. Gordon and J. Clevenger, Computer Graphics Programming in OpenGL with Java / with C++, chapter 7 "
     "(Lighting): its Phong and Blinn–Phong fragment shaders"},
    {"gl-fixed-function",
     {"viewer-at-infinity", "one-sided"},
     "The OpenGL 2.1 specification, section 2.14.1 (Lighting), equation 2.1, in its initial state: "
     "LIGHT_MODEL_LOCAL_VIEWER and LIGHT_MODEL_TWO_SIDE false (the initial values of its lighting parameters)"},
};

const std::vector<RefusedConvention> refused = {
    {"no-renormalise", "it depends on the mesh's triangles, not on the surface: no model of light"},
    {"wrong-normal-matrix", "a transform error: the normal is no longer the surface's"},
    {"normal-as-point", "a transform error: the normal is no longer the surface's"},
    {"light-in-eye-space", "it says where the file's coordinates live: give the light in world space"},
    {"lighting-in-object-space", "it says where the file's coordinates live: give the light in world space"},
    {"directional-sign", "a sign of the file: write the direction the light travels"},
    {"gamma-twice", "what a writer does to the image file, not the lighting model"},
    {"gamma-never", "what a writer does to the image file, not the lighting model"},
    {"alpha-premultiplied", "what a writer does to the image file, not the lighting model"},
    {"reflect-sign", "no model's highlight: it vanishes or moves to the mirror position"},
    {"view-sign", "no model's highlight: it vanishes or moves to the far side"},
    {"halfway-not-normalised", "no model's highlight: c reaches 2, and c^n has no bound"},
    {"diffuse-not-clamped", "negative light: the surface goes darker than its ambient"},
    {"blinn-for-phong", "the scene's own \"shading\": {\"specular\"} says the highlight's form"},
    {"phong-for-blinn", "the scene's own \"shading\": {\"specular\"} says the highlight's form"},
    {"gouraud-for-per-pixel", "the scene's own \"shading\": {\"interpolation\"} says where the light loop runs"},
    {"per-pixel-for-gouraud", "the scene's own \"shading\": {\"interpolation\"} says where the light loop runs"},
    {"no-attenuation", "the light's own \"attenuation\" says its falloff: write the coefficients meant"},
    {"attenuation-after-normalise", "the light's own \"attenuation\" says its falloff: write the coefficients meant"},
    {"attenuation-linear-for-quadratic",
     "the light's own \"attenuation\" says its falloff: write the coefficients meant"},
    {"attenuation-reversed", "the light's own \"attenuation\" says its falloff: write the coefficients meant"},
    {"ambient-attenuated",
     "GL's fixed-function lighting attenuates a light's own ambient by its spot factor too (equation 2.1) and "
     "this entry does not, so it would be neither GL's rule nor the model's: give the light's ambient to "
     "global_ambient"},
    {"spot-cutoff-radians", "a unit error: the cone is the spot's cutoff_deg"},
    {"spot-cutoff-as-cosine", "a unit error: the cone is the spot's cutoff_deg"},
    {"spot-cone-ignored", "a spot without its cone is a positional light: write it as one"},
    {"specular-tinted", "the material's own \"specular\" is Ks: write Ks ⊙ Kd there"},
};

std::string join(const std::vector<std::string>& names, const char* separator) {
  std::string out;
  for (const std::string& n : names) out += (out.empty() ? "" : separator) + n;
  return out;
}

const ConventionProfile* find_profile(const std::string& name) {
  for (const ConventionProfile& p : profiles)
    if (name == p.name) return &p;
  return nullptr;
}

std::vector<std::string> valid_names() {
  std::vector<std::string> names;
  for (const ConventionProfile& p : profiles) names.emplace_back(p.name);
  for (const ConventionEntry& e : entries) names.emplace_back(e.id);
  return names;
}

// Adopts the entry `id` reached at `pointer` (through `via`, a profile's name, or
// directly); a second adoption of the same entry is a problem.
void adopt(const std::string& id, const std::string& via, const std::string& pointer, strict::Problems& p,
           Conventions& out, std::vector<std::string>& seen_via) {
  const ConventionEntry* e = find_convention(id);
  const auto k = static_cast<std::size_t>(e - entries.data());
  if (out.*(e->flag)) {
    const std::string first = seen_via[k].empty() ? "directly" : "through " + strict::quoted(seen_via[k]);
    p.add(pointer, strict::quoted(id) + " is adopted twice (" + first + " already)");
    return;
  }
  out.*(e->flag) = true;
  seen_via[k] = via;
}

void read_name(const nlohmann::json& v, const std::string& pointer, strict::Problems& p, Conventions& out,
               std::vector<std::string>& seen_via) {
  const std::optional<std::string> name = strict::read_string(v, pointer, p);
  if (!name) return;
  if (const ConventionProfile* profile = find_profile(*name)) {
    for (const char* id : profile->ids) adopt(id, profile->name, pointer, p, out, seen_via);
    return;
  }
  if (find_convention(*name)) {
    adopt(*name, "", pointer, p, out, seen_via);
    return;
  }
  const std::string valid =
      "a profile (" + convention_profile_names() + ") or one of the conventions " + convention_ids();
  for (const RefusedConvention& r : refused)
    if (*name == r.id) {
      p.add(pointer, strict::quoted(*name) + " is a mistake of the catalogue that cannot be a convention: " + r.why +
                         " (must be " + valid + ")");
      return;
    }
  p.add(pointer, "unknown convention " + strict::quoted(*name) + ": must be " + valid +
                     strict::suggestion(*name, valid_names()));
}

}  // namespace

bool Conventions::any() const { return *this != Conventions{}; }

bool Conventions::operator==(const Conventions& o) const {
  return std::all_of(entries.begin(), entries.end(), [&](const ConventionEntry& e) { return this->*(e.flag) == o.*(e.flag); });
}

bool Conventions::has(const std::string& id) const {
  const ConventionEntry* e = find_convention(id);
  return e && this->*(e->flag);
}

std::vector<std::string> Conventions::ids() const {
  std::vector<std::string> out;
  for (const ConventionEntry& e : entries)
    if (this->*(e.flag)) out.emplace_back(e.id);
  return out;
}

std::string Conventions::to_string() const {
  if (!any()) return "default";
  for (const ConventionProfile& p : profiles) {
    Conventions c;
    for (const char* id : p.ids) c.*(find_convention(id)->flag) = true;
    if (c == *this) return p.name;
  }
  return join(ids(), "+");
}

const std::vector<ConventionEntry>& convention_entries() { return entries; }

const ConventionEntry* find_convention(const std::string& id) {
  for (const ConventionEntry& e : entries)
    if (id == e.id) return &e;
  return nullptr;
}

const std::vector<ConventionProfile>& convention_profiles() { return profiles; }

std::vector<const ConventionProfile*> profiles_of(const std::string& id) {
  std::vector<const ConventionProfile*> out;
  for (const ConventionProfile& p : profiles)
    if (std::find_if(p.ids.begin(), p.ids.end(), [&](const char* x) { return id == x; }) != p.ids.end())
      out.push_back(&p);
  return out;
}

const std::vector<RefusedConvention>& refused_conventions() { return refused; }

std::string convention_profile_names() {
  std::vector<std::string> names;
  for (const ConventionProfile& p : profiles) names.emplace_back(p.name);
  return join(names, ", ");
}

std::string convention_ids() {
  std::vector<std::string> names;
  for (const ConventionEntry& e : entries) names.emplace_back(e.id);
  return join(names, ", ");
}

void read_conventions(const nlohmann::json& value, const std::string& pointer, strict::Problems& p,
                      Conventions& out) {
  out = Conventions{};
  std::vector<std::string> seen_via(entries.size());
  if (value.is_string()) {
    read_name(value, pointer, p, out, seen_via);
  } else if (value.is_array()) {
    for (std::size_t i = 0; i < value.size(); ++i) read_name(value[i], strict::child(pointer, i), p, out, seen_via);
  } else {
    p.add(pointer, "must be a profile name or an array of profile names and conventions, got " +
                       strict::describe(value));
    return;
  }
  // Specular × max(N·L, 0) is 0 wherever N·L <= 0: nothing of the ungated highlight is left.
  if (out.specular_not_gated && out.specular_times_ndotl)
    p.add(pointer, "\"specular-times-ndotl\" and \"specular-not-gated\" cannot be adopted together: the "
                   "highlight × max(N·L, 0) is 0 wherever N·L <= 0, so nothing of the ungated highlight is left");
}

nlohmann::json conventions_value(const std::string& text, const std::string& what) {
  nlohmann::json names = nlohmann::json::array();
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t comma = std::min(text.find(',', start), text.size());
    names.push_back(text.substr(start, comma - start));
    start = comma + 1;
  }
  const nlohmann::json value = names.size() == 1 ? names.front() : names;
  strict::Problems p;
  Conventions c;
  read_conventions(value, "", p, c);
  if (!p.empty()) {
    const std::vector<JsonProblem> problems = p.take();
    throw InputError(what + ": " + problems.front().message);
  }
  return value;
}

double model_shininess(const Scene& scene, const Material& material) {
  const bool tripled = scene.conventions.blinn_exponent_times_3 && scene.specular_model == SpecularModel::blinn_phong;
  return tripled ? 3.0 * material.shininess : material.shininess;
}

}  // namespace adsx
