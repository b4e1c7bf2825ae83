// The term-by-term mapping of the model onto POV-Ray (mapping.h). Each check that fails
// names the first problem in one line; docs/exporters.md explains every case.

#include "exporters/povray/mapping.h"

#include "exporters/common/format.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace adsx::povray_detail {
namespace {

// Relative tolerance for "the same colour ratio": POV-Ray holds colours as float
// (6e-8 relative), so two ratios closer than 1e-12 give identical float inputs up to
// one rounding; anything further apart is a genuinely different colour.
constexpr double same_ratio_tolerance = 1e-12;
// POV-Ray skips a light whose colour is below 1e-10 in every channel. A pigment of at
// most 100 keeps what that skips below 1e-8, which rounds to 0 in half (< 2^-25).
constexpr double max_combined_pigment = 100.0;
// Colours must survive the conversion to float without overflow or flushing to zero.
constexpr double min_float_colour = 1e-30;
constexpr double max_float_colour = 1e30;
// Fade is applied only when |fade_distance| > 1e-10 (Attenuate_Light).
constexpr double min_fade_distance = 1e-9;

// Marks `c` not expressible with x's reason unless x is exact or c already is.
void not_expressible(TermSupport& support, Component c, const Expressibility& x) {
  if (!x.exact() && support.renders(c)) support[c] = x;
}

const char* channel_name(int c) { return c == 0 ? "red" : c == 1 ? "green" : "blue"; }

double max_channel(const Rgb& v) { return std::max({v.x, v.y, v.z}); }

bool close_relative(double a, double b) {
  return std::abs(a - b) <= same_ratio_tolerance * std::max(std::abs(a), std::abs(b));
}

std::string light_label(std::size_t i) { return "light " + std::to_string(i); }

Expressibility map_attenuation(const Light& light, std::size_t i, LightFade& fade) {
  fade = LightFade{};
  if (light.type == LightType::directional) return Expressibility::exactly();
  const Attenuation& a = light.attenuation;
  if (!(a.constant > 0.0))
    return Expressibility::not_expressible(
        light_label(i) + ": attenuation constant must be > 0 for POV-Ray's fade (kc = " +
        format_number(a.constant) + ")");
  if (a.linear != 0.0 && a.quadratic != 0.0)
    return Expressibility::not_expressible(
        light_label(i) + ": attenuation with both linear and quadratic terms; POV-Ray's fade "
        "2/(1+(d/fd)^p) has one power only");
  if (a.linear == 0.0 && a.quadratic == 0.0) {
    fade.fold = 1.0 / a.constant;
    return Expressibility::exactly();
  }
  // 1/(kc + k d^p) = 1/(2 kc) · 2/(1 + (d/fd)^p) with fd = (kc/k)^(1/p).
  const bool linear = a.linear != 0.0;
  fade.fade_power = linear ? 1.0 : 2.0;
  fade.fade_distance = linear ? a.constant / a.linear : std::sqrt(a.constant / a.quadratic);
  fade.fold = 1.0 / (2.0 * a.constant);
  if (!(fade.fade_distance > min_fade_distance) || !std::isfinite(fade.fade_distance))
    return Expressibility::not_expressible(light_label(i) +
                                           ": fade_distance out of POV-Ray's range");
  return Expressibility::exactly();
}

std::vector<bool> used_materials(const Scene& scene) {
  std::vector<bool> used(scene.materials.size(), false);
  for (const TorusObject& o : scene.objects)
    if (o.material >= 0 && o.material < static_cast<int>(used.size())) used[o.material] = true;
  return used;
}

// Ks_m = k_m · s for one colour s shared by all materials: POV-Ray's highlight colour
// comes from the light alone, so only a scalar (`phong k_m`) can differ per material.
Expressibility specular_basis(const Scene& scene, const std::vector<bool>& used, Rgb& s,
                              std::vector<double>& k) {
  s = Rgb(0.0);
  k.assign(scene.materials.size(), 0.0);
  int first = -1;
  for (std::size_t m = 0; m < scene.materials.size(); ++m) {
    const Material& mat = scene.materials[m];
    if (!used[m] || max_channel(mat.specular) == 0.0) continue;
    if (!(mat.shininess > 0.0))
      return Expressibility::not_expressible(
          "material '" + mat.name + "': shininess 0 (the model's 0^0 = 1 lights all of "
          "N·L > 0; POV-Ray's highlight needs c > 0)");
    k[m] = max_channel(mat.specular);
    if (first < 0) {
      first = static_cast<int>(m);
      s = mat.specular / k[m];
      continue;
    }
    for (int c = 0; c < 3; ++c)
      if (!close_relative(mat.specular[c], k[m] * s[c]))
        return Expressibility::not_expressible(
            "materials '" + scene.materials[first].name + "' and '" + mat.name +
            "': specular colours are not multiples of each other (POV-Ray highlights take "
            "their colour from the light only)");
  }
  return Expressibility::exactly();
}

void resize_term(TermSetup& t, std::size_t lights, std::size_t materials) {
  t.light_colour.assign(lights, Rgb(0.0));
  t.pigment.assign(materials, Rgb(1.0));
  t.finish_ambient.assign(materials, Rgb(0.0));
  t.finish_diffuse.assign(materials, 0.0);
  t.finish_highlight.assign(materials, 0.0);
}

Rgb ambient_sum(const Scene& scene) {
  Rgb sum = scene.global_ambient;
  for (const Light& l : scene.lights) sum += l.ambient;
  return sum;
}

// The combined render: one light colour per light must give both Ld ⊙ Kd (through the
// pigment) and Ls ⊙ Ks (alone). With C_i = Ls_i ⊙ s and pigment Kd ⊙ q ⊘ s this holds
// exactly when q = Ld_i ⊘ Ls_i is the same for every light.
Expressibility combined_diffuse_specular(const Scene& scene, const std::vector<bool>& used,
                                         const Rgb& s, const Mapping& mapping, TermSetup& t) {
  for (int c = 0; c < 3; ++c) {
    bool have_q = false;
    double q = 0.0;
    for (std::size_t i = 0; i < scene.lights.size(); ++i) {
      const Light& l = scene.lights[i];
      if (l.specular[c] * s[c] == 0.0) {
        if (l.diffuse[c] == 0.0) continue;
        for (std::size_t m = 0; m < scene.materials.size(); ++m)
          if (used[m] && scene.materials[m].diffuse[c] != 0.0)
            return Expressibility::not_expressible(
                std::string("combined render: ") + light_label(i) + " lights the " +
                channel_name(c) + " channel diffusely but its highlight colour there is 0");
        continue;
      }
      const double qi = l.diffuse[c] / l.specular[c];
      if (have_q && !close_relative(q, qi))
        return Expressibility::not_expressible(
            "combined render: lights have different diffuse/specular colour ratios; one "
            "POV-Ray light colour cannot carry both (each term alone would be exact)");
      q = qi;
      have_q = true;
    }
    for (std::size_t i = 0; i < scene.lights.size(); ++i)
      t.light_colour[i][c] = scene.lights[i].specular[c] * s[c] * mapping.fades[i].fold;
    for (std::size_t m = 0; m < scene.materials.size(); ++m) {
      t.pigment[m][c] = (have_q && s[c] != 0.0) ? scene.materials[m].diffuse[c] * q / s[c] : 1.0;
      t.finish_diffuse[m] = 1.0;
      if (used[m] && t.pigment[m][c] > max_combined_pigment)
        return Expressibility::not_expressible(
            "combined render: material '" + scene.materials[m].name +
            "' needs a pigment above 100 (specular colour far below diffuse)");
    }
  }
  return Expressibility::exactly();
}

Expressibility build_combined(const Scene& scene, const std::vector<bool>& used, const Rgb& s,
                              const std::vector<double>& k, const Mapping& mapping,
                              TermSetup& t) {
  const Effects& e = scene.effects;
  if (e.diffuse && e.specular) {
    const Expressibility x = combined_diffuse_specular(scene, used, s, mapping, t);
    if (!x.exact()) return x;
  } else if (e.diffuse) {
    for (std::size_t i = 0; i < scene.lights.size(); ++i)
      t.light_colour[i] = scene.lights[i].diffuse * mapping.fades[i].fold;
    for (std::size_t m = 0; m < scene.materials.size(); ++m) {
      t.pigment[m] = scene.materials[m].diffuse;
      t.finish_diffuse[m] = 1.0;
    }
  } else if (e.specular) {
    for (std::size_t i = 0; i < scene.lights.size(); ++i)
      t.light_colour[i] = mul(scene.lights[i].specular, s) * mapping.fades[i].fold;
  }
  if (e.specular) t.finish_highlight = k;
  t.rendered = true;
  if (!e.ambient) return Expressibility::exactly();
  t.ambient_light = ambient_sum(scene);
  for (std::size_t m = 0; m < scene.materials.size(); ++m)
    for (int c = 0; c < 3; ++c) {
      const double ka = scene.materials[m].ambient[c];
      if (ka == 0.0) continue;
      if (t.pigment[m][c] == 0.0) {
        if (!used[m]) continue;
        return Expressibility::not_expressible(
            "combined render: material '" + scene.materials[m].name + "' has ambient but no "
            "diffuse in the " + channel_name(c) + " channel (the pigment scales both)");
      }
      t.finish_ambient[m][c] = ka / t.pigment[m][c];
    }
  return Expressibility::exactly();
}

Expressibility check_float_range(const Rgb& v, const std::string& what) {
  for (int c = 0; c < 3; ++c) {
    const double a = std::abs(v[c]);
    if (a != 0.0 && (a < min_float_colour || a > max_float_colour || !std::isfinite(a)))
      return Expressibility::not_expressible(what + ": a colour value outside float range");
  }
  return Expressibility::exactly();
}

// Colour values outside float range make that term's render not expressible.
void check_ranges(Mapping& mapping, TermSupport& support) {
  static const char* names[4] = {"combined", "ambient", "diffuse", "specular"};
  for (int term = 0; term < 4; ++term) {
    TermSetup& t = mapping.terms[term];
    if (!t.rendered) continue;
    const std::string what = std::string(names[term]) + " render";
    Expressibility x = check_float_range(t.ambient_light, what);
    for (const Rgb& v : t.light_colour)
      if (x.exact()) x = check_float_range(v, what);
    for (std::size_t m = 0; m < t.pigment.size() && x.exact(); ++m) {
      x = check_float_range(t.pigment[m], what);
      if (x.exact()) x = check_float_range(t.finish_ambient[m], what);
      if (x.exact()) x = check_float_range(Rgb(t.finish_highlight[m]), what);
    }
    if (x.exact()) continue;
    t.rendered = false;
    not_expressible(support, term_component(static_cast<PovrayTerm>(term)), x);
  }
}

// Parallel lights need a source position outside the scene (it bounds their shadow
// rays). A power of two keeps −k·direction and the point_at difference exact.
double parallel_light_distance(const Scene& scene) {
  double extent = glm::length(scene.camera.eye);
  for (const TorusObject& o : scene.objects) {
    const Vec3 s = glm::abs(o.transform.scale);
    extent = std::max(extent, glm::length(o.transform.translate) +
                                  std::max({s.x, s.y, s.z}) *
                                      (o.major_radius + o.minor_radius));
  }
  return std::ldexp(1.0, std::max(8, std::ilogb(std::max(extent, 1.0)) + 8));
}

}  // namespace

TermSupport build_mapping(const Scene& scene, Mapping& mapping) {
  mapping = Mapping{};
  TermSupport support;
  const ImageSettings& image = scene.image;
  if (image.samples_per_pixel > 1 && image.sample_pattern == SamplePattern::grid)
    return TermSupport::all(Expressibility::not_expressible(
        "image: plain grid supersampling; POV-Ray's anti-aliasing always adds the pixel "
        "centre (use sample_pattern \"grid+centre\")"));
  mapping.parallel_distance = parallel_light_distance(scene);
  if (mapping.parallel_distance > 1e6)  // POV-Ray's MAX_DISTANCE is 1e7
    return TermSupport::all(
        Expressibility::not_expressible("scene too large for POV-Ray's parallel lights"));
  const Effects& e = scene.effects;
  undrawn_light_types_not_expressible(support, scene, {LightType::directional, LightType::positional, LightType::spot},
                                      "POV-Ray");
  if (scene.interpolation == Interpolation::gouraud)
    lit_terms_not_expressible(support, scene,
                              "Gouraud shading (lighting at the vertices, interpolated): POV-Ray lights every "
                              "sample with its interpolated normal");
  // POV-Ray turns every normal to the viewer, gates its highlights and takes V from the
  // ray; the written exponent is model_shininess.
  Conventions drawn;
  drawn.blinn_exponent_times_3 = true;
  undrawn_conventions_not_expressible(support, scene, drawn, "POV-Ray");
  // A problem of the lights (their fade) concerns every term they light.
  mapping.fades.resize(scene.lights.size());
  for (std::size_t i = 0; i < scene.lights.size(); ++i) {
    const Expressibility x = map_attenuation(scene.lights[i], i, mapping.fades[i]);
    if (x.exact() || !(e.diffuse || e.specular)) continue;
    if (e.diffuse) not_expressible(support, Component::diffuse, x);
    if (e.specular) not_expressible(support, Component::specular, x);
    not_expressible(support, Component::combined, x);
  }
  const std::vector<bool> used = used_materials(scene);
  Rgb s(0.0);
  std::vector<double> k;
  if (e.specular) {
    const Expressibility x = specular_basis(scene, used, s, k);
    not_expressible(support, Component::specular, x);
    not_expressible(support, Component::combined, x);
  }
  const std::size_t nl = scene.lights.size(), nm = scene.materials.size();
  for (TermSetup& t : mapping.terms) resize_term(t, nl, nm);
  if (support.renders(Component::combined)) {
    const Expressibility x = build_combined(scene, used, s, k, mapping, mapping.terms[0]);
    if (!x.exact()) mapping.terms[0].rendered = false;
    not_expressible(support, Component::combined, x);
  }

  TermSetup& ambient = mapping.terms[1];
  ambient.rendered = e.ambient;
  ambient.ambient_light = ambient_sum(scene);
  for (std::size_t m = 0; m < nm; ++m) ambient.finish_ambient[m] = scene.materials[m].ambient;

  TermSetup& diffuse = mapping.terms[2];
  diffuse.rendered = e.diffuse && support.renders(Component::diffuse);
  for (std::size_t i = 0; i < nl && diffuse.rendered; ++i)
    diffuse.light_colour[i] = scene.lights[i].diffuse * mapping.fades[i].fold;
  for (std::size_t m = 0; m < nm; ++m) {
    diffuse.pigment[m] = scene.materials[m].diffuse;
    diffuse.finish_diffuse[m] = 1.0;
  }

  TermSetup& specular = mapping.terms[3];
  specular.rendered = e.specular && support.renders(Component::specular);
  if (specular.rendered) {
    for (std::size_t i = 0; i < nl; ++i)
      specular.light_colour[i] = mul(scene.lights[i].specular, s) * mapping.fades[i].fold;
    specular.finish_highlight = k;
  }
  check_ranges(mapping, support);
  return support;
}

}  // namespace adsx::povray_detail
