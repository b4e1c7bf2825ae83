#pragma once
// Diagnosing a wrong highlight (docs/comparing.md, "Attribution"): which exponent, under
// Phong and under Blinn–Phong, best explains B's specular term, and which form fits
// better — "highlight looks like Blinn–Phong with n ≈ 26; the scene asks for Phong".
// B's specular term is its specular channels, or (from a combined image alone) its
// combined minus the reference's ambient and diffuse times their attributed gains.
// The reference renders the scene's specular term at exponents 1 and 2 for both forms;
// per pixel and channel these give the highlight cosine c = s₂/s₁ and its weight
// w = s₁²/s₂ (exact for one light; with several, each pixel's brightest highlight
// dominates). Over the interior pixels that a highlight reaches, k·w·cⁿ is fitted to B's
// specular by least squares in k for each n of a logarithmic grid (0.5 … 10⁴, 2 % steps);
// the n with the least residual wins, and the form with the lesser residual.

#include "compare/attribution.h"
#include "image/image.h"
#include "scene/scene.h"

#include <string>

namespace adsx {

struct HighlightFit {
  double exponent = 0.0;
  double scale = 0.0;     // k: 1 when B's highlight has the scene's strength
  double residual = 0.0;  // RMS, linear
};

struct HighlightCheck {
  bool present = false;  // false without a specular term, or no pixel it reaches
  HighlightFit phong, blinn;
  bool blinn_fits_better = false;
  // "highlight: looks like Blinn–Phong with n ≈ 26 (strength ×1.00); the scene asks for Phong with n = 30"
  std::string line;
};

// `scene` is the scene B rendered as the reference renders it (the compared scene);
// `reference` its reference render (for the ambient and diffuse of a combined-only B).
HighlightCheck check_highlight(const Scene& scene, const Image& reference, const Image& b,
                               const Attribution& attribution);

}  // namespace adsx
