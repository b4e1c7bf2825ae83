#pragma once
// The catalogue of classic ADS mistakes (docs/mistakes.md): each a named, documented
// variant of the model that the reference can render on any scene (diagnosis/variant.h).
// Conventions: world space and the notation of docs/model.md (N faces the viewer, L and
// V are unit vectors away from the point); each entry changes exactly what its
// definition says and nothing else. Three forms:
//   scene edit      the correct model on an edited scene (a light moved, a coefficient
//                   or colour changed, the highlight form or interpolation switched):
//                   rendered by the reference renderer itself, shadows included;
//   model switch    the light loop run with one rule changed (normal not renormalised,
//                   specular not gated, …): re-shaded from the reference's own hits,
//                   never in the renderer's hot path; not on scenes with shadows;
//   image transform the reference's image transformed (sRGB twice or never, alpha).
// Some entries are conventions a scene may adopt as its model (scene/conventions.h, the
// same ids and definitions): a scene that adopts one is drawn with it by the reference,
// and the entry is no mistake there (plan_mistakes refuses it; the diagnosis does not
// offer it). The switches then compose with the scene's conventions.
// The catalogue is static data; nothing here renders.

#include "image/image.h"
#include "scene/scene.h"

#include <string>
#include <vector>

namespace adsx {

enum class MistakeForm { scene_edit, model_switch, image_transform };

// What a renderer with some mistakes does differently, gathered from the entries
// (each entry's apply() sets its part; two entries that set the same part conflict).
struct MistakePlan {
  Scene scene;  // the scene as the mistaken renderer draws it (lights, materials, switches)
  // Model switches (docs/mistakes.md has each one's definition).
  bool no_renormalise = false;
  bool wrong_normal_matrix = false;
  bool normal_as_point = false;
  bool specular_not_gated = false;
  bool specular_times_ndotl = false;
  bool reflect_sign = false;
  bool diffuse_not_clamped = false;
  bool viewer_at_infinity = false;
  bool view_sign = false;
  bool halfway_not_normalised = false;
  bool one_sided = false;
  bool ambient_attenuated = false;
  enum class LightSpace { world, eye, object } light_space = LightSpace::world;
  enum class SpotTest { cutoff, cutoff_as_radians, cutoff_as_cosine } spot_test = SpotTest::cutoff;
  // Image transforms, applied in order after rendering.
  enum class Transform { gamma_twice, gamma_never, alpha_premultiplied };
  std::vector<Transform> transforms;
  // Re-shade from the reference's samples even with no switch on: for the test that
  // holds the re-shading light loop to the renderer's terms.
  bool reshade = false;

  bool any_switch() const;
};

struct Mistake {
  const char* id;          // "no-renormalise": what docs, suites and --mistake use
  const char* title;       // "interpolated normal not renormalised": in the author's words
  const char* looks_like;  // what it does to the image
  const char* exposed_by;  // the kind of scene that shows it
  MistakeForm form;
  // "" when the mistake can change this scene's image; else why it cannot
  // ("the scene has no spot light").
  std::string (*not_applicable)(const Scene& scene);
  // Adds the mistake to the plan; false when it conflicts with what the plan holds.
  bool (*apply)(MistakePlan& plan);
  // A mistake only some images can show (sRGB never applied: an 8-bit file): nullptr
  // when B can show it, else why not. Unset: any image.
  const char* (*not_shown_by)(const Image& b) = nullptr;
};

// Every entry, in the order of docs/mistakes.md.
const std::vector<Mistake>& mistake_catalogue();
// nullptr for an unknown id.
const Mistake* find_mistake(const std::string& id);
// "a, b, c": every id, for messages and --help.
std::string mistake_ids();

// The plan of a renderer with these mistakes on `scene` (its conventions kept in
// plan.scene); throws InputError when two of them conflict (e.g. "blinn-for-phong" with
// "phong-for-blinn"), or when the scene adopts one as a convention.
MistakePlan plan_mistakes(const Scene& scene, const std::vector<const Mistake*>& mistakes);

}  // namespace adsx
