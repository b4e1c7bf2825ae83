#pragma once
// Diagnosing a wrong highlight (docs/comparing.md, section 9): which form (Phong or
// Blinn–Phong) and exponent explain B's highlight, if any does.
// - It runs only for a comparison whose specular term fails on interior pixels (or, when
//   B has no specular channels, whose combined term does): highlight_check_applies.
// - B's highlight is its specular channels, or its combined image less its own ambient
//   and diffuse channels, with the reference's ambient and diffuse it lacks fitted
//   alongside (their gains are unknowns of the same least squares).
// - Per form, a first estimate of the exponent: the reference renders the scene's
//   specular term of each light alone at exponents 1 and 2; per pixel and channel these
//   give that light's highlight cosine c = s₂/s₁ and weight w = s₁²/s₂, and k·Σ w·cⁿ is
//   fitted for n on a logarithmic grid (0.5 … 10⁴, 2 % steps). Then the exponent is
//   refined on real renders of the specular term at n (golden section on log n within
//   ×/÷1.3 of the estimate, and the scene's own exponent when it lies there), so the fit
//   is exact for every sample pattern, light type and attenuation.
// - The residual of a fit is the RMS of B's highlight minus k·S_n over the pixels used
//   (every interior pixel, not only those the reference's highlight reaches: a highlight
//   where the scene has none counts against every fit), relative to the RMS of B's
//   highlight there.
// - A form is reported only when its residual is at most highlight_explained_residual
//   and at most 1/highlight_form_ratio of the other form's; otherwise the line says that
//   no model explains B, or that the form cannot be told, with the best fit's numbers.
// - Every material is given the one exponent fitted; the scene's is the largest of its
//   objects' materials' (a scene whose materials differ in shininess is fitted as one).
// - A Gouraud-shaded scene is not checked: its highlight is interpolated from the
//   vertices, which c = s₂/s₁ does not describe (the line says so).

#include "compare/attribution.h"
#include "compare/compare.h"
#include "image/image.h"
#include "scene/scene.h"

#include <string>

namespace adsx {

// A fit explains B's highlight when its residual is at most 1 % of the highlight's RMS:
// twice what an 8-bit sRGB image's rounding leaves (0.3–0.55 % on the example tracer's
// scenes), under half of what the wrong form leaves at its best exponent (2.3–11 % on
// the suite's scenes; docs/comparing.md, section 9, has the measurements).
inline constexpr double highlight_explained_residual = 0.01;
// …and the other form leaves at least twice its residual: otherwise the form is not
// told apart.
inline constexpr double highlight_form_ratio = 2.0;

struct HighlightFit {
  double exponent = 0.0;
  double scale = 0.0;     // k: 1 when B's highlight has the scene's strength
  double residual = 0.0;  // RMS of B's highlight − the fit, relative to the RMS of B's highlight
  double b_rms = 0.0;     // the RMS of B's highlight over the values fitted
};

struct HighlightCheck {
  bool present = false;   // false without a specular term in the scene, or no pixel to fit
  bool checked = false;   // the fits were made (false for a Gouraud scene, or B without a highlight)
  HighlightFit phong, blinn;
  bool blinn_fits_better = false;
  bool explained = false;  // the better form explains B (below), and is told from the other
  // "highlight: looks like Blinn–Phong with n ≈ 26 (strength ×1.00, residual 3.0e-03 of
  // the highlight); the scene asks for Phong with n = 30", or
  // "highlight: no highlight model explains B (best: Phong n ≈ 40, residual 3.1e-02 of the highlight)"
  std::string line;
};

// True when the comparison's specular term fails on interior pixels, or (B has no
// specular channels) its combined term does; else false, and `why` (when given) says why.
bool highlight_check_applies(const ComparisonResult& result, std::string* why = nullptr);

// `scene` is the scene B rendered as the reference renders it (the compared scene);
// `reference` its reference render (for the ambient and diffuse of a combined-only B).
// The attribution is no longer used (B's ambient and diffuse are fitted here); the
// parameter stays for the callers.
HighlightCheck check_highlight(const Scene& scene, const Image& reference, const Image& b,
                               const Attribution& attribution);

}  // namespace adsx
