// The mistake catalogue (catalogue.h); docs/mistakes.md describes every entry.

#include "diagnosis/catalogue.h"

#include "core/error.h"

#include <algorithm>
#include <cmath>

namespace adsx {

namespace {

using Plan = MistakePlan;

// --- What a scene holds (the applicability tests) -------------------------------------

bool any_light(const Scene& s, LightType type) {
  return std::any_of(s.lights.begin(), s.lights.end(), [&](const Light& l) { return l.type == type; });
}
bool any_mesh(const Scene& s) {
  return std::any_of(s.objects.begin(), s.objects.end(), [](const TorusObject& o) { return o.tessellation.has_value(); });
}
bool all_mesh(const Scene& s) {
  return std::all_of(s.objects.begin(), s.objects.end(), [](const TorusObject& o) { return o.tessellation.has_value(); });
}
bool non_uniform_scale(const Scene& s) {
  return std::any_of(s.objects.begin(), s.objects.end(), [](const TorusObject& o) {
    const Vec3 k = o.transform.scale;
    return !(std::fabs(k.x) == std::fabs(k.y) && std::fabs(k.y) == std::fabs(k.z));
  });
}
bool any_transform(const Scene& s) {
  return std::any_of(s.objects.begin(), s.objects.end(),
                     [](const TorusObject& o) { return !o.world_from_object.is_identity(); });
}
bool lights_anything(const Scene& s) { return s.effects.diffuse || s.effects.specular; }

// Model switches re-shade the reference's hits without shadow rays (variant.h).
std::string switch_needs(const Scene& s, bool ok, const char* why) {
  if (s.effects.shadows) return "the scene has shadows, and the diagnosis re-shades without shadow rays";
  return ok ? "" : why;
}

std::string needs_lights(const Scene& s) {
  return switch_needs(s, lights_anything(s), "the scene has no diffuse or specular term");
}
std::string needs_specular(const Scene& s) { return switch_needs(s, s.effects.specular, "the scene has no specular term"); }
std::string needs_phong_switch(const Scene& s) {
  if (s.specular_model != SpecularModel::phong) return "the scene asks for Blinn–Phong";
  return needs_specular(s);
}
std::string needs_blinn_switch(const Scene& s) {
  if (s.specular_model != SpecularModel::blinn_phong) return "the scene asks for Phong";
  return needs_specular(s);
}
std::string edit_needs(bool ok, const char* why) { return ok ? "" : why; }
std::string needs_attenuation(const Scene& s) {
  return edit_needs(s.effects.attenuation && lights_anything(s), "no light of the scene is attenuated");
}
std::string needs_spot(const Scene& s) {
  return edit_needs(s.effects.spot && lights_anything(s), "the scene has no spot light");
}
std::string always(const Scene&) { return ""; }

// --- Scene edits ----------------------------------------------------------------------

// Sets a plan's flag once; a second entry setting it conflicts.
bool set_once(bool& flag) {
  if (flag) return false;
  flag = true;
  return true;
}

void for_local_lights(Scene& s, void (*edit)(Attenuation&)) {
  for (Light& l : s.lights)
    if (l.type != LightType::directional) edit(l.attenuation);
}

bool refresh(Plan& p) {
  p.scene.effects = derive_effects(p.scene);
  return true;
}

// Each edit marks what it changed in the scene's description, so that two edits of the
// same thing conflict (the description is rebuilt by plan_mistakes).
bool mark(Plan& p, const char* what) {
  const std::string tag = std::string("[") + what + "]";
  if (p.scene.description.find(tag) != std::string::npos) return false;
  p.scene.description += tag;
  return true;
}

bool swap_highlight(Plan& p) {
  if (!mark(p, "highlight")) return false;
  p.scene.specular_model = p.scene.specular_model == SpecularModel::phong ? SpecularModel::blinn_phong
                                                                          : SpecularModel::phong;
  return refresh(p);
}

bool swap_interpolation(Plan& p) {
  if (!mark(p, "interpolation")) return false;
  p.scene.interpolation = p.scene.interpolation == Interpolation::per_pixel ? Interpolation::gouraud
                                                                            : Interpolation::per_pixel;
  return refresh(p);
}

bool attenuation_edit(Plan& p, void (*edit)(Attenuation&)) {
  if (!mark(p, "attenuation")) return false;
  for_local_lights(p.scene, edit);
  return refresh(p);
}

bool no_attenuation(Plan& p) {
  return attenuation_edit(p, [](Attenuation& a) { a = Attenuation{}; });
}
bool attenuation_after_normalise(Plan& p) {
  return attenuation_edit(p, [](Attenuation& a) { a = Attenuation{a.constant + a.linear + a.quadratic, 0.0, 0.0}; });
}
bool attenuation_linear_for_quadratic(Plan& p) {
  return attenuation_edit(p, [](Attenuation& a) { a = Attenuation{a.constant, a.linear + a.quadratic, 0.0}; });
}
bool attenuation_reversed(Plan& p) {
  return attenuation_edit(p, [](Attenuation& a) { std::swap(a.constant, a.quadratic); });
}

bool directional_sign(Plan& p) {
  if (!mark(p, "direction")) return false;
  for (Light& l : p.scene.lights)
    if (l.type == LightType::directional) l.direction = -l.direction;
  return refresh(p);
}

bool spot_cone_ignored(Plan& p) {
  if (p.spot_test != Plan::SpotTest::cutoff || !mark(p, "spot")) return false;
  for (Light& l : p.scene.lights)
    if (l.type == LightType::spot) l.type = LightType::positional;
  return refresh(p);
}

// The mistake is the convention: the plan's scene adopts it, and the reference renders it.
bool blinn_exponent_times_3(Plan& p) {
  if (!mark(p, "exponent")) return false;
  p.scene.conventions.blinn_exponent_times_3 = true;
  return refresh(p);
}

bool specular_tinted(Plan& p) {
  if (!mark(p, "specular colour")) return false;
  for (Material& m : p.scene.materials) m.specular = m.specular * m.diffuse;
  return refresh(p);
}

// --- Model switches -------------------------------------------------------------------

template <bool Plan::*Flag>
bool switch_on(Plan& p) {
  return set_once(p.*Flag);
}

bool light_space(Plan& p, Plan::LightSpace space) {
  if (p.light_space != Plan::LightSpace::world) return false;
  p.light_space = space;
  return true;
}
bool light_in_eye_space(Plan& p) { return light_space(p, Plan::LightSpace::eye); }
bool lighting_in_object_space(Plan& p) { return light_space(p, Plan::LightSpace::object); }

bool spot_test(Plan& p, Plan::SpotTest test) {
  if (p.spot_test != Plan::SpotTest::cutoff || p.scene.description.find("[spot]") != std::string::npos) return false;
  p.spot_test = test;
  return true;
}
bool spot_cutoff_radians(Plan& p) { return spot_test(p, Plan::SpotTest::cutoff_as_radians); }
bool spot_cutoff_as_cosine(Plan& p) { return spot_test(p, Plan::SpotTest::cutoff_as_cosine); }

// --- Image transforms -----------------------------------------------------------------

template <Plan::Transform T>
bool transform(Plan& p) {
  if (std::find(p.transforms.begin(), p.transforms.end(), T) != p.transforms.end()) return false;
  // sRGB twice and never are one choice of the writer's transfer function.
  for (Plan::Transform other : p.transforms)
    if (other != Plan::Transform::alpha_premultiplied && T != Plan::Transform::alpha_premultiplied) return false;
  p.transforms.push_back(T);
  return true;
}

const std::vector<Mistake>& catalogue() {
  using F = MistakeForm;
  static const std::vector<Mistake> entries = {
      {"no-renormalise", "interpolated normal not renormalised",
       "shading dims toward triangle centres (|N| < 1): scalloped diffuse, a dimmer and broader highlight",
       "a coarse mesh with a sharp highlight", F::model_switch,
       [](const Scene& s) {
         if (s.interpolation == Interpolation::gouraud) return std::string("the scene is lit per vertex");
         return switch_needs(s, any_mesh(s) && lights_anything(s), "no object of the scene is a mesh");
       },
       switch_on<&Plan::no_renormalise>},
      {"wrong-normal-matrix", "normal transformed by the model(-view) matrix, not its inverse transpose",
       "under a non-uniform scale the shading bends: normals lean toward the stretched axis",
       "a non-uniformly scaled torus", F::model_switch,
       [](const Scene& s) { return switch_needs(s, non_uniform_scale(s) && lights_anything(s), "no object is scaled non-uniformly"); },
       switch_on<&Plan::wrong_normal_matrix>},
      {"normal-as-point", "normal transformed as a point (w = 1: the translation added)",
       "the terminator shifts with where the object sits relative to the eye",
       "any scene; a torus off the view axis shows it most", F::model_switch, needs_lights,
       switch_on<&Plan::normal_as_point>},
      {"light-in-eye-space", "light not moved into eye space (its world coordinates used as eye coordinates)",
       "the lit side follows the camera: a light that moves when the view does",
       "a camera away from the origin or not looking down −z", F::model_switch, needs_lights, light_in_eye_space},
      {"lighting-in-object-space", "lighting in object space (the light not moved with the object)",
       "the lit side turns with the object", "a rotated or translated torus", F::model_switch,
       [](const Scene& s) { return switch_needs(s, any_transform(s) && lights_anything(s), "no object is transformed"); },
       lighting_in_object_space},
      {"directional-sign", "directional light's direction not negated",
       "lit and unlit halves swapped", "a directional light at 45°", F::scene_edit,
       [](const Scene& s) {
         return edit_needs(any_light(s, LightType::directional) && lights_anything(s), "the scene has no directional light");
       },
       directional_sign},
      {"gamma-twice", "sRGB encoding applied twice", "washed out: midtones lifted, no single gain fits",
       "any scene; a long diffuse ramp shows it best", F::image_transform, always,
       transform<Plan::Transform::gamma_twice>},
      {"gamma-never", "no sRGB encoding (linear values written to an 8-bit image)",
       "too dark, with a harsh falloff", "any scene; a long diffuse ramp shows it best", F::image_transform, always,
       transform<Plan::Transform::gamma_never>,
       [](const Image& b) -> const char* {
         return b.quantisation.empty() ? "B holds float values, which a correct writer does not encode" : nullptr;
       }},
      {"specular-not-gated", "specular not gated on N·L > 0",
       "highlights on the unlit side, shining through the object", "a light behind or grazing the torus",
       F::model_switch, needs_specular, switch_on<&Plan::specular_not_gated>},
      {"specular-times-ndotl", "specular multiplied by N·L instead of gated",
       "the highlight fades toward the terminator and its shape distorts", "a light to the side, a low exponent",
       F::model_switch, needs_specular, switch_on<&Plan::specular_times_ndotl>},
      {"reflect-sign", "reflection or view vector negated (reflect(L, N) for reflect(−L, N), or normalize(P) for −P)",
       "the highlight vanishes or appears where the mirror of the light would be", "an off-axis light",
       F::model_switch, needs_phong_switch, switch_on<&Plan::reflect_sign>},
      {"diffuse-not-clamped", "negative N·L not clamped",
       "past the terminator the surface goes darker than its ambient", "ambient > 0 with a light to the side",
       F::model_switch, needs_lights, switch_on<&Plan::diffuse_not_clamped>},
      {"viewer-at-infinity", "view vector fixed at the camera's axis (viewer at infinity)",
       "the highlight is pulled toward where a distant viewer would see it", "a wide field of view, the torus off-centre",
       F::model_switch, needs_specular, switch_on<&Plan::viewer_at_infinity>},
      // Under Phong, (−R)·V = R·(−V): the same image as reflect-sign, whose entry names both.
      {"view-sign", "view vector negated (normalize(P) for −P)", "the highlight vanishes or moves to the far side",
       "any Blinn–Phong highlight", F::model_switch, needs_blinn_switch, switch_on<&Plan::view_sign>},
      {"blinn-for-phong", "Blinn–Phong's halfway vector where Phong was asked (exponent not adjusted)",
       "the highlight about four times too wide", "any Phong highlight", F::scene_edit,
       [](const Scene& s) {
         return edit_needs(s.effects.specular && s.specular_model == SpecularModel::phong, "the scene asks for no Phong highlight");
       },
       swap_highlight},
      {"phong-for-blinn", "Phong's reflection vector where Blinn–Phong was asked",
       "the highlight about four times too tight", "any Blinn–Phong highlight", F::scene_edit,
       [](const Scene& s) {
         return edit_needs(s.effects.specular && s.specular_model == SpecularModel::blinn_phong,
                           "the scene asks for no Blinn–Phong highlight");
       },
       swap_highlight},
      {"halfway-not-normalised", "halfway vector not normalised (H = L + V)",
       "N·H reaches 2: a huge saturated highlight", "any Blinn–Phong highlight", F::model_switch, needs_blinn_switch,
       switch_on<&Plan::halfway_not_normalised>},
      {"blinn-exponent-times-3", "Blinn–Phong exponent multiplied by 3",
       "the Blinn–Phong highlight too tight: nearly the width of Phong's at the same n",
       "any Blinn–Phong highlight", F::scene_edit,
       [](const Scene& s) {
         return edit_needs(s.effects.specular && s.specular_model == SpecularModel::blinn_phong,
                           "the scene asks for no Blinn–Phong highlight");
       },
       blinn_exponent_times_3},
      {"gouraud-for-per-pixel", "lit per vertex where per-pixel was asked",
       "highlights missing inside triangles, polygonal highlight shapes", "a coarse mesh with a sharp highlight",
       F::scene_edit,
       [](const Scene& s) {
         if (s.interpolation == Interpolation::gouraud) return std::string("the scene is already lit per vertex");
         return edit_needs(all_mesh(s) && lights_anything(s), "not every object of the scene is a mesh");
       },
       swap_interpolation},
      {"per-pixel-for-gouraud", "lit per pixel where per-vertex was asked",
       "highlights inside triangles that per-vertex lighting would miss", "a coarse mesh lit per vertex",
       F::scene_edit,
       [](const Scene& s) {
         return edit_needs(s.interpolation == Interpolation::gouraud && lights_anything(s), "the scene is lit per pixel");
       },
       swap_interpolation},
      {"no-attenuation", "attenuation left out", "lights never fade with distance",
       "a close positional light with attenuation", F::scene_edit, needs_attenuation, no_attenuation},
      {"attenuation-after-normalise", "distance taken after normalising L (d = 1)",
       "a uniform dimming instead of a falloff", "a close positional light with linear or quadratic attenuation",
       F::scene_edit, needs_attenuation, attenuation_after_normalise},
      {"attenuation-linear-for-quadratic", "1/d where 1/d² was asked (kq used as a linear coefficient)",
       "the falloff too weak far away", "a close positional light with quadratic attenuation", F::scene_edit,
       [](const Scene& s) {
         const bool kq = std::any_of(s.lights.begin(), s.lights.end(), [](const Light& l) {
           return l.type != LightType::directional && l.attenuation.quadratic != 0.0;
         });
         return edit_needs(kq && lights_anything(s), "no light of the scene has quadratic attenuation");
       },
       attenuation_linear_for_quadratic},
      {"attenuation-reversed", "attenuation coefficients in the wrong order (kc and kq swapped)",
       "the falloff of the wrong shape", "a positional light with kc ≠ kq", F::scene_edit,
       [](const Scene& s) {
         const bool differ = std::any_of(s.lights.begin(), s.lights.end(), [](const Light& l) {
           return l.type != LightType::directional && l.attenuation.constant != l.attenuation.quadratic;
         });
         return edit_needs(differ && lights_anything(s), "no local light has kc ≠ kq");
       },
       attenuation_reversed},
      {"ambient-attenuated", "ambient attenuated with distance", "the ambient term dims away from a light",
       "a close attenuated light with its own ambient colour", F::model_switch,
       [](const Scene& s) {
         const bool la = std::any_of(s.lights.begin(), s.lights.end(), [](const Light& l) {
           return l.type != LightType::directional && !l.attenuation.is_identity() && l.ambient != Rgb(0.0);
         });
         return switch_needs(s, la && s.effects.ambient, "no attenuated light has an ambient colour");
       },
       switch_on<&Plan::ambient_attenuated>},
      {"spot-cutoff-radians", "spot cutoff in degrees passed to a cosine of radians",
       "the cone far too wide or too narrow", "a spot with a small cutoff (12.5°)", F::model_switch,
       [](const Scene& s) { return switch_needs(s, s.effects.spot && lights_anything(s), "the scene has no spot light"); },
       spot_cutoff_radians},
      {"spot-cutoff-as-cosine", "spot cutoff angle compared with a cosine",
       "no spot light at all (cosθ never reaches a cutoff of 1 or more)", "any spot light", F::model_switch,
       [](const Scene& s) { return switch_needs(s, s.effects.spot && lights_anything(s), "the scene has no spot light"); },
       spot_cutoff_as_cosine},
      {"spot-cone-ignored", "spot cone ignored (lit as a positional light)", "the spot shines everywhere",
       "a spot with a small cutoff", F::scene_edit, needs_spot, spot_cone_ignored},
      {"specular-tinted", "specular tinted by the diffuse colour",
       "the highlight takes the object's hue instead of the light's", "a saturated diffuse colour with a white highlight",
       F::scene_edit,
       [](const Scene& s) { return edit_needs(s.effects.specular, "the scene has no specular term"); },
       specular_tinted},
      {"one-sided", "normal not turned toward the viewer (one-sided lighting)",
       "back faces dark: the inside of the tube, surfaces seen from behind", "the camera inside the tube",
       F::model_switch, needs_lights, switch_on<&Plan::one_sided>},
      {"alpha-premultiplied", "colour premultiplied by coverage in a straight-alpha image",
       "dark fringes at silhouettes, the interior exact", "any anti-aliased silhouette", F::image_transform, always,
       transform<Plan::Transform::alpha_premultiplied>,
       [](const Image& b) -> const char* { return b.has_channel("A") ? nullptr : "B has no alpha"; }},
  };
  return entries;
}

}  // namespace

bool MistakePlan::any_switch() const {
  return reshade || no_renormalise || wrong_normal_matrix || normal_as_point || specular_not_gated || specular_times_ndotl ||
         reflect_sign || diffuse_not_clamped || viewer_at_infinity || view_sign || halfway_not_normalised ||
         one_sided || ambient_attenuated || light_space != LightSpace::world || spot_test != SpotTest::cutoff;
}

const std::vector<Mistake>& mistake_catalogue() { return catalogue(); }

const Mistake* find_mistake(const std::string& id) {
  for (const Mistake& m : catalogue())
    if (id == m.id) return &m;
  return nullptr;
}

std::string mistake_ids() {
  std::string out;
  for (const Mistake& m : catalogue()) out += std::string(out.empty() ? "" : ", ") + m.id;
  return out;
}

MistakePlan plan_mistakes(const Scene& scene, const std::vector<const Mistake*>& mistakes) {
  MistakePlan plan;
  plan.scene = scene;
  plan.scene.description.clear();  // apply() marks what each edit changed here
  std::string names;
  for (const Mistake* m : mistakes) {
    if (scene.conventions.has(m->id))
      throw InputError(std::string("\"") + m->id + "\" is a convention the scene " + scene.name +
                       " adopts (its \"conventions\"), not a mistake");
    if (!m->apply(plan)) throw InputError("the mistakes " + names + " and " + m->id + " change the same thing");
    names += std::string(names.empty() ? "" : ", ") + m->id;
  }
  plan.scene.description = scene.description;
  return plan;
}

}  // namespace adsx
