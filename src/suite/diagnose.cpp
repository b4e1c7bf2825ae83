// The highlight check (diagnose.h).

#include "suite/diagnose.h"

#include "core/text.h"

#include "render/renderer.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <vector>

namespace adsx {

namespace {

const char* const rgb[3] = {"R", "G", "B"};

// The scene's specular term alone, every material at exponent n, under `model`; with
// `light` ≥ 0 only that light's highlight.
Image specular_at(const Scene& scene, SpecularModel model, double n, int light = -1) {
  Scene s = scene;
  s.specular_model = model;
  s.conventions.blinn_exponent_times_3 = false;  // n is the exponent itself (model_shininess)
  for (Material& m : s.materials) m.shininess = n;
  if (light >= 0)
    for (std::size_t i = 0; i < s.lights.size(); ++i)
      if (static_cast<int>(i) != light) s.lights[i].specular = Rgb(0.0);
  std::vector<std::string> effects = {"specular"};
  if (scene.effects.shadows) effects.push_back("shadows");
  s.effects_requested = effects;
  s.effects = derive_effects(s);
  RenderOptions o;
  o.samples_per_pixel = scene.image.samples_per_pixel;
  return render(s, o);
}

double linear(double v, const std::string& quantisation) { return quantisation == "srgb8" ? srgb_decode(v) : v; }

// One value of B's highlight to explain: pixel p, channel k; v is B's highlight (its
// specular, or its combined less its own ambient and diffuse channels), amb and dif the
// reference's terms B has no channel for (0 when it has).
struct Sample {
  std::size_t p;
  int k;
  double v, amb, dif;
};

struct Samples {
  std::vector<Sample> list;
  bool fit_ambient = false, fit_diffuse = false;  // B lacks that term's channels: fitted alongside
};

Samples collect(const Image& reference, const Image& b) {
  Samples out;
  int own_spec[3], own_amb[3], own_dif[3], comb[3], ref_amb[3], ref_dif[3];
  bool has_spec = true, has_amb = true, has_dif = true, has_comb = true;
  for (int k = 0; k < 3; ++k) {
    own_spec[k] = b.channel_index(std::string("specular.") + rgb[k]);
    own_amb[k] = b.channel_index(std::string("ambient.") + rgb[k]);
    own_dif[k] = b.channel_index(std::string("diffuse.") + rgb[k]);
    comb[k] = b.channel_index(rgb[k]);
    ref_amb[k] = reference.channel_index(std::string("ambient.") + rgb[k]);
    ref_dif[k] = reference.channel_index(std::string("diffuse.") + rgb[k]);
    has_spec = has_spec && own_spec[k] >= 0;
    has_amb = has_amb && own_amb[k] >= 0;
    has_dif = has_dif && own_dif[k] >= 0;
    has_comb = has_comb && comb[k] >= 0 && ref_amb[k] >= 0 && ref_dif[k] >= 0;
  }
  if (!has_spec && !has_comb) return out;
  out.fit_ambient = !has_spec && !has_amb;
  out.fit_diffuse = !has_spec && !has_dif;
  // The interior, as compare defines it (B without alpha: the reference's coverage).
  const std::vector<std::uint8_t> classes =
      classify_pixels(reference, b.has_channel("A") ? b : reference, {});
  std::vector<int> used;
  for (int k = 0; k < 3; ++k) {
    if (has_spec) {
      used.push_back(own_spec[k]);
      continue;
    }
    used.push_back(comb[k]);
    if (has_amb) used.push_back(own_amb[k]);
    if (has_dif) used.push_back(own_dif[k]);
  }
  const bool eight_bit = !b.quantisation.empty();
  for (int y = 0; y < b.height; ++y)
    for (int x = 0; x < b.width; ++x) {
      const std::size_t p = static_cast<std::size_t>(y) * b.width + x;
      if (classes[p] != 1) continue;
      bool usable = true;
      for (int ch : used) {
        const float v = b.at(x, y, ch);
        usable = usable && std::isfinite(v) && !(eight_bit && v >= 254.5f / 255);  // 255: clamped
      }
      if (!usable) continue;
      for (int k = 0; k < 3; ++k) {
        Sample s{p, k, 0.0, 0.0, 0.0};
        if (has_spec) {
          s.v = linear(b.at(x, y, own_spec[k]), b.quantisation);
        } else {
          s.v = linear(b.at(x, y, comb[k]), b.quantisation);
          if (has_amb) s.v -= linear(b.at(x, y, own_amb[k]), b.quantisation);
          else s.amb = reference.at(x, y, ref_amb[k]);
          if (has_dif) s.v -= linear(b.at(x, y, own_dif[k]), b.quantisation);
          else s.dif = reference.at(x, y, ref_dif[k]);
        }
        out.list.push_back(s);
      }
    }
  return out;
}

// Least squares of v on (amb, dif when fitted, and the model's highlight h); returns the
// highlight's scale and the residual relative to B's highlight (v less the fitted
// ambient and diffuse). `model(i)` is the model's highlight at sample i.
template <class Model>
HighlightFit fit(const Samples& s, const Model& model) {
  // Unknowns in order: ambient, diffuse, highlight; `on` says which are fitted.
  const bool on[3] = {s.fit_ambient, s.fit_diffuse, true};
  double m[3][3] = {}, r[3] = {};
  for (std::size_t i = 0; i < s.list.size(); ++i) {
    const Sample& x = s.list[i];
    const double t[3] = {x.amb, x.dif, model(i)};
    for (int a = 0; a < 3; ++a) {
      if (!on[a]) continue;
      for (int b = 0; b < 3; ++b)
        if (on[b]) m[a][b] += t[a] * t[b];
      r[a] += t[a] * x.v;
    }
  }
  // Gaussian elimination over the fitted unknowns.
  int index[3], n = 0;
  for (int a = 0; a < 3; ++a)
    if (on[a]) index[n++] = a;
  double g[3] = {0.0, 0.0, 0.0}, e[3][4];
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) e[i][j] = m[index[i]][index[j]];
    e[i][n] = r[index[i]];
  }
  HighlightFit f;
  f.residual = INFINITY;
  for (int col = 0; col < n; ++col) {
    int pivot = col;
    for (int row = col + 1; row < n; ++row)
      if (std::fabs(e[row][col]) > std::fabs(e[pivot][col])) pivot = row;
    if (!(std::fabs(e[pivot][col]) > 0.0)) return f;
    for (int j = 0; j <= n; ++j) std::swap(e[col][j], e[pivot][j]);
    for (int row = 0; row < n; ++row) {
      if (row == col) continue;
      const double q = e[row][col] / e[col][col];
      for (int j = col; j <= n; ++j) e[row][j] -= q * e[col][j];
    }
  }
  for (int i = 0; i < n; ++i) g[index[i]] = e[i][n] / e[i][i];
  // B's highlight h = v − a·amb − d·dif; the residual h − k·model.
  double rss = 0.0, hh = 0.0;
  for (std::size_t i = 0; i < s.list.size(); ++i) {
    const Sample& x = s.list[i];
    const double h = x.v - g[0] * x.amb - g[1] * x.dif;
    const double d = h - g[2] * model(i);
    rss += d * d;
    hh += h * h;
  }
  f.scale = g[2];
  f.residual = hh > 0.0 ? std::sqrt(rss / hh) : INFINITY;
  f.b_rms = std::sqrt(hh / static_cast<double>(std::max<std::size_t>(1, s.list.size())));
  return f;
}

// Per sample and light, the highlight cosine and its weight under one form.
struct Cosines {
  std::vector<std::array<double, 2>> per_light;  // {ln c, w} per sample × light; w = 0: no highlight
  std::size_t lights = 0;
};

Cosines cosines(const Scene& scene, SpecularModel model, const Samples& s) {
  Cosines out;
  out.lights = scene.lights.size();
  out.per_light.assign(s.list.size() * out.lights, {0.0, 0.0});
  for (std::size_t l = 0; l < out.lights; ++l) {
    const int light = out.lights == 1 ? -1 : static_cast<int>(l);
    const Image s1 = specular_at(scene, model, 1.0, light), s2 = specular_at(scene, model, 2.0, light);
    int c1[3], c2[3];
    for (int k = 0; k < 3; ++k) {
      c1[k] = s1.channel_index(std::string("specular.") + rgb[k]);
      c2[k] = s2.channel_index(std::string("specular.") + rgb[k]);
    }
    for (std::size_t i = 0; i < s.list.size(); ++i) {
      const Sample& x = s.list[i];
      const double v1 = s1.pixels[x.p * s1.channels.size() + static_cast<std::size_t>(c1[x.k])];
      const double v2 = s2.pixels[x.p * s2.channels.size() + static_cast<std::size_t>(c2[x.k])];
      if (!(v1 > 1e-12) || !(v2 > 0.0)) continue;
      out.per_light[i * out.lights + l] = {std::log(v2 / v1), v1 * v1 / v2};
    }
  }
  return out;
}

// The first estimate: the grid exponent of least residual under the cosine model.
double estimate(const Samples& s, const Cosines& c) {
  double best_n = 1.0, best = INFINITY;
  for (double n = 0.5; n <= 1e4; n *= 1.05) {
    const HighlightFit f = fit(s, [&](std::size_t i) {
      double h = 0.0;
      for (std::size_t l = 0; l < c.lights; ++l) {
        const auto& [log_c, w] = c.per_light[i * c.lights + l];
        if (w > 0.0) h += w * std::exp(n * log_c);
      }
      return h;
    });
    if (f.residual < best) {
      best = f.residual;
      best_n = n;
    }
  }
  return best_n;
}

// The fit on the reference's real render of the specular term at exponent n.
HighlightFit fit_rendered(const Scene& scene, SpecularModel model, const Samples& s, double n) {
  const Image img = specular_at(scene, model, n);
  int ch[3];
  for (int k = 0; k < 3; ++k) ch[k] = img.channel_index(std::string("specular.") + rgb[k]);
  const std::size_t nc = img.channels.size();
  HighlightFit f = fit(s, [&](std::size_t i) {
    const Sample& x = s.list[i];
    return static_cast<double>(img.pixels[x.p * nc + static_cast<std::size_t>(ch[x.k])]);
  });
  f.exponent = n;
  return f;
}

// The estimate refined on real renders: golden section on ln n within ×/÷1.3, and the
// scene's exponent when it lies there.
HighlightFit best_fit(const Scene& scene, SpecularModel model, const Samples& s, double asked) {
  const double n0 = estimate(s, cosines(scene, model, s));
  const double phi = (std::sqrt(5.0) - 1.0) / 2.0;
  double lo = std::log(n0 / 1.3), hi = std::log(n0 * 1.3);
  double u1 = hi - phi * (hi - lo), u2 = lo + phi * (hi - lo);
  HighlightFit f1 = fit_rendered(scene, model, s, std::exp(u1)), f2 = fit_rendered(scene, model, s, std::exp(u2));
  HighlightFit best = f1.residual < f2.residual ? f1 : f2;
  for (int iteration = 0; iteration < 10; ++iteration) {
    if (f1.residual < f2.residual) {
      hi = u2;
      u2 = u1;
      f2 = f1;
      u1 = hi - phi * (hi - lo);
      f1 = fit_rendered(scene, model, s, std::exp(u1));
      if (f1.residual < best.residual) best = f1;
    } else {
      lo = u1;
      u1 = u2;
      f1 = f2;
      u2 = lo + phi * (hi - lo);
      f2 = fit_rendered(scene, model, s, std::exp(u2));
      if (f2.residual < best.residual) best = f2;
    }
  }
  if (asked > n0 / 1.3 && asked < n0 * 1.3) {
    const HighlightFit at_asked = fit_rendered(scene, model, s, asked);
    if (at_asked.residual <= best.residual) best = at_asked;
  }
  return best;
}

std::string model_name(bool blinn) { return blinn ? "Blinn–Phong" : "Phong"; }

std::string fixed(double v, int digits) { return fixed_digits(v, digits); }

std::string exponent_text(double n) { return fixed(n, n < 10 ? 1 : 0); }

std::string sci(double v) {
  char s[32];
  std::snprintf(s, sizeof s, "%.1e", v);
  return s;
}

}  // namespace

bool highlight_check_applies(const ComparisonResult& result, std::string* why) {
  const ComponentResult* c = result.find(Component::specular);
  const char* which = "specular";
  if (!c) {
    c = result.find(Component::combined);
    which = "combined";
  }
  std::string reason;
  if (!c) reason = "neither the specular nor the combined term was compared";
  else if (c->verdict != Verdict::fail) reason = std::string("the ") + which + " term does not fail";
  else if (c->interior_fail_pixels() == 0) reason = std::string("the ") + which + " term fails on no interior pixel";
  if (why) *why = reason;
  return reason.empty();
}

HighlightCheck check_highlight(const Scene& scene, const Image& reference, const Image& b, const Attribution&) {
  HighlightCheck out;
  if (!scene.effects.specular) return out;
  const bool scene_blinn = scene.specular_model == SpecularModel::blinn_phong;
  double asked = 0.0;
  for (const TorusObject& o : scene.objects)
    asked = std::max(asked, model_shininess(scene, scene.materials[o.material]));
  std::string asks = "the scene asks for " + model_name(scene_blinn) + " with n = " + exponent_text(asked);
  if (scene_blinn && scene.conventions.blinn_exponent_times_3)
    asks += " (its shininess × 3: the scene adopts blinn-exponent-times-3)";
  if (scene.interpolation == Interpolation::gouraud) {
    out.present = true;
    out.line = "highlight: not checked: the scene is Gouraud-shaded, and the check fits per-pixel highlights only";
    return out;
  }
  const Samples s = collect(reference, b);
  out.present = true;
  if (s.list.size() < 48) {  // 16 pixels × 3 channels at least
    out.line = "highlight: not checked: " + std::to_string(s.list.size() / 3) +
               " usable interior pixels (unclamped, finite), fewer than 16";
    return out;
  }
  // B without a highlight: its highlight's RMS under 1 % of the reference's.
  const HighlightFit at_scene = fit_rendered(scene, scene.specular_model, s, asked);
  {
    const Image ref = specular_at(scene, scene.specular_model, asked);
    const std::size_t nc = ref.channels.size();
    const int ch[3] = {ref.channel_index("specular.R"), ref.channel_index("specular.G"), ref.channel_index("specular.B")};
    double rr = 0.0;
    for (const Sample& x : s.list) {
      const double v = ref.pixels[x.p * nc + static_cast<std::size_t>(ch[x.k])];
      rr += v * v;
    }
    const double ref_rms = std::sqrt(rr / static_cast<double>(s.list.size()));
    if (ref_rms > 0.0 && !(at_scene.b_rms >= 0.01 * ref_rms)) {
      out.line = "highlight: B has none (its RMS is " + fixed(100.0 * at_scene.b_rms / ref_rms, 2) +
                 " % of the reference's); " + asks;
      return out;
    }
  }
  out.checked = true;
  out.phong = best_fit(scene, SpecularModel::phong, s, scene_blinn ? 0.0 : asked);
  out.blinn = best_fit(scene, SpecularModel::blinn_phong, s, scene_blinn ? asked : 0.0);
  out.blinn_fits_better = out.blinn.residual < out.phong.residual;
  const HighlightFit& fit = out.blinn_fits_better ? out.blinn : out.phong;
  const HighlightFit& other = out.blinn_fits_better ? out.phong : out.blinn;
  const bool explains = fit.residual <= highlight_explained_residual;
  const bool told_apart = other.residual >= highlight_form_ratio * fit.residual;
  out.explained = explains && told_apart;
  if (!explains) {
    out.line = "highlight: no highlight model explains B (best: " + model_name(out.blinn_fits_better) + " n ≈ " +
               exponent_text(fit.exponent) + ", residual " + sci(fit.residual) + " of the highlight)";
    return out;
  }
  if (!told_apart) {
    out.line = "highlight: the form cannot be told: Phong n ≈ " + exponent_text(out.phong.exponent) + " and Blinn–Phong n ≈ " +
               exponent_text(out.blinn.exponent) + " explain B alike (residuals " + sci(out.phong.residual) + " and " +
               sci(out.blinn.residual) + " of the highlight); " + asks;
    return out;
  }
  const bool same = out.blinn_fits_better == scene_blinn && std::fabs(fit.exponent - asked) <= 0.05 * asked + 0.5;
  out.line = "highlight: " + std::string(same ? "" : "looks like ") + model_name(out.blinn_fits_better) + " with n ≈ " +
             exponent_text(fit.exponent) + " (strength ×" + fixed(fit.scale, 2) + ", residual " + sci(fit.residual) +
             " of the highlight); " + asks;
  return out;
}

}  // namespace adsx
