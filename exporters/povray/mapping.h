#pragma once
// Internal to the POV-Ray exporter: how the model's terms become POV-Ray colours and
// finish values, per render (docs/exporters.md, "POV-Ray", mapping table).
//   POV-Ray:  ambient  = pigment ⊙ finish_ambient ⊙ ambient_light
//             diffuse  = pigment · finish_diffuse · (N·L) ⊙ light_colour · fade
//             highlight = finish_highlight · c^n ⊙ light_colour · fade   (no pigment)
//   model:    ambient  = (global + Σ La) ⊙ Ka
//             diffuse  = Ld ⊙ Kd · (N·L) · att,   specular = Ls ⊙ Ks · c^n · att
// Attenuation 1/(kc + k·d^p) is POV-Ray's fade 2/(1 + (d/fd)^p) times the constant
// 1/(2 kc) folded into the light colour (fold).

#include "exporters/common/backend.h"
#include "exporters/povray/writer.h"
#include "scene/scene.h"

#include <vector>

namespace adsx::povray_detail {

struct TermSetup {
  bool rendered = false;  // in the effect set (combined: always) and expressible
  Rgb ambient_light{0.0};
  std::vector<Rgb> light_colour;         // per light, fold included
  std::vector<Rgb> pigment;              // per material
  std::vector<Rgb> finish_ambient;       // per material
  std::vector<double> finish_diffuse;    // per material
  std::vector<double> finish_highlight;  // per material: `phong` or `specular` amount
};

struct LightFade {
  double fold = 1.0;            // constant factor folded into the light colour
  double fade_distance = 0.0;   // 0: no fade
  double fade_power = 0.0;
};

struct Mapping {
  std::vector<LightFade> fades;  // per light
  TermSetup terms[4];            // indexed by PovrayTerm
  double parallel_distance = 0.0;  // how far parallel lights sit from the origin
};

// Fills `mapping` and says per component what POV-Ray can render exactly. A term that is
// not expressible has rendered = false; coverage follows the terms (exact when any is).
TermSupport build_mapping(const Scene& scene, Mapping& mapping);

// The canonical component of a term render.
Component term_component(PovrayTerm term);

}  // namespace adsx::povray_detail
