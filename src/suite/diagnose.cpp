// The highlight check (diagnose.h).

#include "suite/diagnose.h"

#include "render/renderer.h"

#include <cmath>
#include <cstdio>
#include <vector>

namespace adsx {

namespace {

// The scene's specular term alone, every material at exponent n, under `model`.
Image specular_at(const Scene& scene, SpecularModel model, double n) {
  Scene s = scene;
  s.specular_model = model;
  for (Material& m : s.materials) m.shininess = n;
  s.effects_requested = std::vector<std::string>{"specular"};
  s.effects = derive_effects(s);
  RenderOptions o;
  o.samples_per_pixel = scene.image.samples_per_pixel;
  return render(s, o);
}

struct Sample {
  double c, w, b;  // highlight cosine, its weight, B's specular value
};

double linear(double v, const std::string& quantisation) { return quantisation == "srgb8" ? srgb_decode(v) : v; }

// B's specular value at (x, y, channel k): its own channel, or what its combined leaves.
bool b_specular(const Image& reference, const Image& b, const Attribution& at, int x, int y, int k, double& out) {
  const char* rgb[3] = {"R", "G", "B"};
  const int own = b.channel_index(std::string("specular.") + rgb[k]);
  if (own >= 0) {
    out = linear(b.at(x, y, own), b.quantisation);
    return true;
  }
  const int combined = b.channel_index(rgb[k]);
  const int amb = reference.channel_index(std::string("ambient.") + rgb[k]);
  const int dif = reference.channel_index(std::string("diffuse.") + rgb[k]);
  if (combined < 0 || amb < 0 || dif < 0 || !at.present) return false;
  out = linear(b.at(x, y, combined), b.quantisation) - (at.fitted[0] ? at.gain[0] : 1.0) * reference.at(x, y, amb) -
        (at.fitted[1] ? at.gain[1] : 1.0) * reference.at(x, y, dif);
  return true;
}

std::vector<Sample> samples(const Scene& scene, SpecularModel model, const Image& reference, const Image& b,
                            const Attribution& at) {
  const Image s1 = specular_at(scene, model, 1.0), s2 = specular_at(scene, model, 2.0);
  std::vector<Sample> out;
  const int a = reference.channel_index("A"), ab = b.channel_index("A");
  const char* names[3] = {"specular.R", "specular.G", "specular.B"};
  for (int y = 0; y < b.height; ++y)
    for (int x = 0; x < b.width; ++x) {
      if (reference.at(x, y, a) != 1.0f || (ab >= 0 && b.at(x, y, ab) != 1.0f)) continue;
      if (!b.quantisation.empty() && b.channel_index("R") >= 0 && b.at(x, y, b.channel_index("R")) >= 254.5f / 255)
        continue;  // clamped
      for (int k = 0; k < 3; ++k) {
        const double v1 = s1.at(x, y, s1.channel_index(names[k])), v2 = s2.at(x, y, s2.channel_index(names[k]));
        double v = 0.0;
        if (!(v1 > 1e-6) || !(v2 > 0.0) || !b_specular(reference, b, at, x, y, k, v)) continue;
        out.push_back({v2 / v1, v1 * v1 / v2, v});
      }
    }
  return out;
}

HighlightFit best_exponent(const std::vector<Sample>& samples) {
  HighlightFit best;
  best.residual = INFINITY;
  for (double n = 0.5; n <= 1e4; n *= 1.02) {
    double wb = 0.0, ww = 0.0, bb = 0.0;
    for (const Sample& s : samples) {
      const double f = s.w * std::pow(s.c, n);
      wb += f * s.b;
      ww += f * f;
      bb += s.b * s.b;
    }
    if (!(ww > 0.0)) continue;
    const double k = wb / ww;
    const double residual = std::sqrt(std::max(0.0, bb - k * wb) / static_cast<double>(samples.size()));
    if (residual < best.residual) best = {n, k, residual};
  }
  return best;
}

std::string model_name(bool blinn) { return blinn ? "Blinn–Phong" : "Phong"; }

std::string fixed(double v, int digits) {
  char s[32];
  std::snprintf(s, sizeof s, "%.*f", digits, v);
  return s;
}

}  // namespace

HighlightCheck check_highlight(const Scene& scene, const Image& reference, const Image& b, const Attribution& at) {
  HighlightCheck out;
  if (!scene.effects.specular) return out;
  const std::vector<Sample> phong = samples(scene, SpecularModel::phong, reference, b, at);
  const std::vector<Sample> blinn = samples(scene, SpecularModel::blinn_phong, reference, b, at);
  if (phong.size() < 16 || blinn.size() < 16) return out;
  out.phong = best_exponent(phong);
  out.blinn = best_exponent(blinn);
  out.blinn_fits_better = out.blinn.residual < out.phong.residual;
  out.present = true;
  const HighlightFit& fit = out.blinn_fits_better ? out.blinn : out.phong;
  const bool scene_blinn = scene.specular_model == SpecularModel::blinn_phong;
  double asked = 0.0;
  for (const TorusObject& o : scene.objects) asked = std::max(asked, scene.materials[o.material].shininess);
  const bool same = out.blinn_fits_better == scene_blinn && std::fabs(fit.exponent - asked) <= 0.05 * asked + 0.5;
  out.line = "highlight: " + std::string(same ? "" : "looks like ") + model_name(out.blinn_fits_better) +
             " with n ≈ " + fixed(fit.exponent, fit.exponent < 10 ? 1 : 0) + " (strength ×" + fixed(fit.scale, 2) +
             "); the scene asks for " + model_name(scene_blinn) + " with n = " + fixed(asked, asked < 10 ? 1 : 0);
  return out;
}

}  // namespace adsx
