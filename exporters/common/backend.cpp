// The backend interface's shared pieces (backend.h).

#include "exporters/common/backend.h"

#include <nlohmann/json.hpp>

#include <algorithm>

namespace adsx {

TermSupport TermSupport::all(const Expressibility& x) {
  TermSupport support;
  support.terms.fill(x);
  return support;
}

bool TermSupport::any() const {
  for (Component c : all_components())
    if (c != Component::coverage && renders(c)) return true;
  return false;
}

std::vector<Component> TermSupport::absent() const {
  std::vector<Component> out;
  for (Component c : all_components())
    if (!renders(c)) out.push_back(c);
  return out;
}

Expressibility TermSupport::first_problem() const {
  const Expressibility* first = nullptr;
  bool one_reason = true;  // every problem the same: it needs no component's name
  Component where = Component::coverage;
  for (Component c : all_components()) {
    const Expressibility& x = (*this)[c];
    if (x.exact()) continue;
    if (!first) {
      first = &x;
      where = c;
    } else if (x.reason != first->reason) {
      one_reason = false;
    }
  }
  if (!first) return Expressibility::exactly();
  return {first->fidelity, one_reason ? first->reason : std::string(component_name(where)) + ": " + first->reason};
}

std::string Backend::spec() const {
  return settings_.mode.empty() ? name() : name() + ":" + settings_.mode;
}

std::string Backend::compared_with() const {
  return renders_tessellated() ? "reference render of the tessellated scene it drew"
                               : "reference render of the scene";
}

std::vector<AccuracyVariant> Backend::accuracy_variants(const Scene& base) const {
  AccuracyVariant v;
  v.setting = "1 spp";
  v.scene = base;
  v.scene.image.samples_per_pixel = 1;
  v.mode = settings_.mode;
  v.is_default = true;
  return {v};
}

bool Backend::refuse_if_inexpressible(const TermSupport& terms, BackendRun& run) {
  run.terms = terms;
  if (terms.any()) return true;
  run.outcome = RunOutcome::not_expressible;
  run.message = terms.first_problem().reason;
  return false;
}

Scene tessellated_scene(const Scene& scene, const Tessellation& for_analytic) {
  Scene out = scene;
  for (TorusObject& object : out.objects)
    if (!object.tessellation) object.tessellation = for_analytic;
  return out;
}

std::string tessellated_comparison(const Tessellation& for_analytic, const std::string& why) {
  return "reference render of the tessellated scene (objects without a tessellation get " +
         std::to_string(for_analytic.rings) + "x" + std::to_string(for_analytic.sides) + ")" +
         (why.empty() ? "" : ", under the tolerance: " + why);
}

void lit_terms_not_expressible(TermSupport& terms, const Scene& scene, const std::string& reason) {
  const Expressibility x = Expressibility::not_expressible(reason);
  if (scene.effects.diffuse && terms.renders(Component::diffuse)) terms[Component::diffuse] = x;
  if (scene.effects.specular && terms.renders(Component::specular)) terms[Component::specular] = x;
  if ((scene.effects.diffuse || scene.effects.specular) && terms.renders(Component::combined))
    terms[Component::combined] = x;
}

void undrawn_light_types_not_expressible(TermSupport& terms, const Scene& scene,
                                         std::initializer_list<LightType> drawn, const std::string& backend) {
  for (std::size_t i = 0; i < scene.lights.size(); ++i) {
    const LightType type = scene.lights[i].type;
    if (std::find(drawn.begin(), drawn.end(), type) != drawn.end()) continue;
    lit_terms_not_expressible(terms, scene, "light " + std::to_string(i) + ": " + backend +
                                                " does not draw a light of type " + light_type_name(type) + " (" +
                                                std::to_string(static_cast<int>(type)) + ")");
  }
}

void undrawn_conventions_not_expressible(TermSupport& terms, const Scene& scene, const Conventions& drawn,
                                         const std::string& backend) {
  for (const ConventionEntry& e : convention_entries()) {
    if (!(scene.conventions.*(e.flag)) || drawn.*(e.flag)) continue;
    if (e.flag == &Conventions::blinn_exponent_times_3 && scene.specular_model != SpecularModel::blinn_phong) continue;
    const std::string reason =
        "the scene's convention \"" + std::string(e.id) + "\" (" + e.what + "): " + backend + " cannot draw it";
    if (!e.specular_only) {
      lit_terms_not_expressible(terms, scene, reason);
      continue;
    }
    const Expressibility x = Expressibility::not_expressible(reason);
    if (!scene.effects.specular) continue;
    if (terms.renders(Component::specular)) terms[Component::specular] = x;
    if (terms.renders(Component::combined)) terms[Component::combined] = x;
  }
}

void keep_rendered_terms(Image& image, const TermSupport& terms) {
  std::vector<std::string> drop;
  for (Component c : terms.absent())
    if (c != Component::coverage)
      for (const std::string& name : component_channels(c)) drop.push_back(name);
  if (drop.empty()) return;
  std::vector<int> keep;
  std::vector<std::string> names;
  std::vector<bool> half;
  for (int c = 0; c < image.channel_count(); ++c) {
    const std::string& name = image.channels[static_cast<std::size_t>(c)];
    if (std::find(drop.begin(), drop.end(), name) != drop.end()) continue;
    keep.push_back(c);
    names.push_back(name);
    half.push_back(static_cast<std::size_t>(c) < image.from_half.size() && image.from_half[c]);
  }
  Image out(image.width, image.height, names);
  const std::size_t from = image.channels.size(), to = names.size();
  const std::size_t pixels = static_cast<std::size_t>(image.width) * image.height;
  for (std::size_t p = 0; p < pixels; ++p)
    for (std::size_t k = 0; k < to; ++k) out.pixels[p * to + k] = image.pixels[p * from + keep[k]];
  out.from_half = half;
  out.quantisation = image.quantisation;
  image = std::move(out);
}

std::string backend_run_json(const Backend& backend, const Scene& scene, const BackendRun& run) {
  nlohmann::ordered_json j;
  j["backend"] = backend.spec();
  j["renderer"] = backend.renderer_name();
  j["renderer_version"] = run.renderer_version;
  j["outcome"] = to_string(run.outcome);
  j["message"] = run.message;
  nlohmann::ordered_json terms = nlohmann::ordered_json::object();
  for (Component c : all_components()) {
    const Expressibility& x = run.terms[c];
    terms[component_name(c)] = {{"fidelity", x.fidelity == Fidelity::exact         ? "exact"
                                             : x.fidelity == Fidelity::approximate ? "approximate"
                                                                                   : "not expressible"},
                                {"reason", x.reason}};
  }
  j["terms"] = terms;
  j["scene"] = scene.name;
  j["effects"] = scene.effects.to_string();
  j["compared_with"] = backend.compared_with();
  nlohmann::ordered_json tessellation = nlohmann::ordered_json::array();
  for (const TorusObject& o : backend.reference_scene(scene).objects)
    tessellation.push_back(o.tessellation ? nlohmann::ordered_json{{"rings", o.tessellation->rings},
                                                                   {"sides", o.tessellation->sides}}
                                          : nlohmann::ordered_json(nullptr));
  j["tessellation"] = tessellation;
  return j.dump(2) + "\n";
}

std::string backend_file_stem(const std::string& spec) {
  std::string stem = spec;
  std::replace(stem.begin(), stem.end(), ':', '-');
  return stem;
}

std::pair<std::string, std::string> split_backend_spec(const std::string& spec) {
  const std::size_t colon = spec.find(':');
  if (colon == std::string::npos) return {spec, ""};
  return {spec.substr(0, colon), spec.substr(colon + 1)};
}

}  // namespace adsx
