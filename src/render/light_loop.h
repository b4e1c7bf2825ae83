#pragma once
// The light loop of docs/model.md, one light at a time, written once for the scalar
// sample path (sample_path.h: one point, ScalarLane) and the lanes (shade_lanes_impl.h:
// simd_width points, VectorLane), so that the two cannot drift. Per light, its caller
// runs: light_sight (direction, distance, n · l > 0), light_factor (attenuation, spot),
// its shadow test on the lanes still lit, then add_light (the diffuse and specular
// terms). A lane type is shading/ads_lanes.h's, plus
//   spot_factor(cos_theta, cos_cutoff, exponent, lit)   spot_factor in the lit lanes
//   highlight_power(c, shininess, lit)                  highlight_power in the lit lanes
// (the out-of-line functions of shading/ads.cpp, or their lane forms).
// The scene's conventions (scene/conventions.h) are LightRules, set once per render: the
// gate and the N·L weight of the highlight are the loop's, the normal (one-sided: never
// turned to the viewer) and the highlight's view vector (viewer at infinity: the
// camera's backward axis) its callers'. Each function comes in two forms: Rules = false
// reads no rule and is the default model's operations alone, what every scene without
// conventions runs; Rules = true follows `rules`. They are always inlined, so that each
// loop compiles as one piece whatever its callers' size.
// Internal linkage, as ads_lanes.h. Internal to src/render.

#include "core/vec.h"
#include "shading/ads.h"
#include "shading/ads_lanes.h"

#include <cmath>

namespace adsx {

// One light with its colours multiplied by one material's: what the loop reads
// (render/prepare.cpp makes them).
struct ShadingLight {
  bool directional = true;
  bool spot = false;
  Vec3 to_light{0.0};   // directional: unit vector towards the light
  Vec3 position{0.0};   // positional and spot
  Vec3 spot_axis{0.0};  // spot: unit, the direction it points
  double cos_cutoff = 0.0, exponent = 0.0;
  double constant = 1.0, linear = 0.0, quadratic = 0.0;  // attenuation
  Rgb diffuse{0.0};   // Ld ⊙ Kd
  Rgb specular{0.0};  // Ls ⊙ Ks
};

// Which parts of the loop run (the kernel's effect set).
struct LightEffects {
  bool diffuse = false, specular = false, attenuation = false, spot = false, blinn = false;
};

// The scene's conventions, once per render (render/prepare.cpp).
struct LightRules {
  bool gated = true;                // specular only where N·L > 0; false: "specular-not-gated"
  bool times_n_dot_l = false;       // specular × max(N·L, 0): "specular-times-ndotl"
  bool one_sided = false;           // the callers': normals never turned to the viewer
  bool viewer_at_infinity = false;  // the callers': the highlight's V is the camera's backward axis
  // Some rule differs from the model's: the kernels take their Rules = true forms (one
  // flag, so that the default form costs one test per call).
  bool any = false;
};

namespace {
namespace light_loop {

// One light seen from the lanes' points; lit: the light reaches them and n · l > 0 (not
// asked under ungated rules: then the diffuse term asks it itself), and, after
// light_factor, a spot factor above 0; after the caller's shadow test, not blocked.
template <class L>
struct LightSight {
  V3<typename L::D> l;  // unit, towards the light
  typename L::D distance, n_dot_l;
  typename L::M lit;
};

template <class L, bool Rules>
__attribute__((always_inline)) inline LightSight<L> light_sight(const LightRules& rules,
                                                                const ShadingLight& light,
                                                                const V3<typename L::D>& p,
                                                                const V3<typename L::D>& n) {
  using D = typename L::D;
  V3<D> l{D{} + light.to_light.x, D{} + light.to_light.y, D{} + light.to_light.z};
  D distance = D{} + INFINITY;
  typename L::M lit = L::mask(D{} == 0.0);  // every lane
  if (!light.directional) {
    const V3<D> to_light{light.position.x - p.x, light.position.y - p.y, light.position.z - p.z};
    distance = L::sqrt(dot(to_light, to_light));
    lit = L::both(lit, L::mask(distance > 0.0));  // light at the point: no direction, no light
    l = {to_light.x / distance, to_light.y / distance, to_light.z / distance};
  }
  const D n_dot_l = dot(n, l);
  const bool gated = !Rules || rules.gated;
  return {l, distance, n_dot_l, gated ? L::both(lit, L::mask(n_dot_l > 0.0)) : lit};
}

// f = attenuation · spot where the light reaches; lanes whose spot factor is 0 leave
// sight.lit.
template <class L>
__attribute__((always_inline)) inline typename L::D light_factor(const LightEffects& effects,
                                                                 const ShadingLight& light,
                                                                 LightSight<L>& sight) {
  using D = typename L::D;
  D factor = D{} + 1.0;
  if (!L::any(sight.lit)) return factor;
  if (effects.attenuation && !light.directional)
    factor = distance_attenuation_on<L>(light.constant, light.linear, light.quadratic,
                                        sight.distance);
  if (effects.spot && light.spot) {
    const V3<D> axis{D{} + light.spot_axis.x, D{} + light.spot_axis.y, D{} + light.spot_axis.z};
    factor = factor * L::spot_factor(-dot(sight.l, axis), light.cos_cutoff, light.exponent,
                                     sight.lit);
    sight.lit = L::and_not(sight.lit, L::mask(factor == 0.0));
  }
  return factor;
}

// The terms of one light in the lanes it reaches, added into diffuse and specular.
// v is the view vector of the highlight (the caller's: towards the eye, or the camera's
// backward axis for a viewer at infinity).
template <class L, bool Rules>
__attribute__((always_inline)) inline void add_light(const LightEffects& effects, const LightRules& rules,
                                                     double shininess, const ShadingLight& light,
                                                     const LightSight<L>& sight, typename L::D factor,
                                                     const V3<typename L::D>& n, const V3<typename L::D>& v,
                                                     V3<typename L::D>& diffuse, V3<typename L::D>& specular) {
  using D = typename L::D;
  const typename L::M lit = sight.lit;
  if (!L::any(lit)) return;
  if (effects.diffuse) {
    const bool gated = !Rules || rules.gated;
    const typename L::M on = gated ? lit : L::both(lit, L::mask(sight.n_dot_l > 0.0));
    const D k = factor * sight.n_dot_l;
    diffuse.x = L::select(on, diffuse.x + k * light.diffuse.x, diffuse.x);
    diffuse.y = L::select(on, diffuse.y + k * light.diffuse.y, diffuse.y);
    diffuse.z = L::select(on, diffuse.z + k * light.diffuse.z, diffuse.z);
  }
  if (effects.specular) {
    const D c = highlight_cosine_on<L>(effects.blinn, n, sight.l, v);
    D k = factor * L::highlight_power(c, shininess, lit);
    if (Rules && rules.times_n_dot_l)  // × max(N·L, 0) (under gated rules the lit lanes have N·L > 0)
      k = k * L::select(L::mask(sight.n_dot_l > 0.0), sight.n_dot_l, D{} + 0.0);
    specular.x = L::select(lit, specular.x + k * light.specular.x, specular.x);
    specular.y = L::select(lit, specular.y + k * light.specular.y, specular.y);
    specular.z = L::select(lit, specular.z + k * light.specular.z, specular.z);
  }
}

// ScalarLane with the out-of-line functions of shading/ads.cpp.
struct ScalarShadingLane : ScalarLane {
  static double spot_factor(double cos_theta, double cos_cutoff, double exponent, bool) {
    return adsx::spot_factor(cos_theta, cos_cutoff, exponent);
  }
  static double highlight_power(double c, double shininess, bool) {
    return adsx::highlight_power(c, shininess);
  }
};

}  // namespace light_loop
}  // namespace
}  // namespace adsx
