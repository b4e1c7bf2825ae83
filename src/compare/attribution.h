#pragma once
// Attribution (docs/comparing.md, section 9): which term of B is wrong, and by how much.
// Over the interior pixels (both covered, and their neighbours) whose used values of B
// are finite and, for an 8-bit B, not clamped (no used channel at code 255), all three
// colour channels pooled, by least squares:
// - a term B has its own channels for (ambient.R … specular.B) is fitted on them alone:
//     B.term_k ≈ g_k · A.term_k
//   so a wrong ambient channel says so and does not confound the other gains;
// - only the terms B has no channels for are fitted to its combined image, less B's own
//   term channels, together:
//     B.R/G/B − Σ_own B.term_k ≈ Σ_rest g_k · A.term_k
// with A the reference. Each gain has its standard error, from the fit's residual
// (σ² = RSS / (values − unknowns), error_k = σ·√((TᵀT)⁻¹)_kk): a formal error that
// treats neighbouring pixels as independent, so it understates a little; for an 8-bit B
// the most its rounding can move the gain (Σ |∂g/∂b|·half a code step, a bias on a flat
// term, not noise) is added to it. A gain outside
// [gain_min, gain_max] or with an error above max_gain_error is "not determined", not a
// number. A term zero everywhere in A is not fitted ("×— (none in the reference)"), nor
// one B has neither channels nor a combined image for ("not in B"). An 8-bit B is decoded to
// linear first (sRGB or linear, Image::quantisation); its rounding shows in the
// residual. With fewer than min_pixels usable pixels there are no gains, and the line
// says so: "attribution: not enough unclamped interior pixels (37 of 24142)".

#include "image/image.h"

#include <cstdint>
#include <string>
#include <vector>

namespace adsx {

// The bounds of a determined gain: a term is at most ten times too bright (a gain of 10
// is already a different term) and at most subtracted once (−1: a sign error).
inline constexpr double attribution_gain_min = -1.0, attribution_gain_max = 10.0;
// A gain known no better than ±0.25 cannot tell a half-strength term (0.5) from a right
// one (1.0) at two standard errors: not determined.
inline constexpr double attribution_max_gain_error = 0.25;
// 100 pixels (a 10×10 patch, 300 values) at least: fewer, and three unknowns rest on so
// few, strongly correlated neighbours that the formal error means little.
inline constexpr long attribution_min_pixels = 100;
// A term's shape differs from the reference's when its fit leaves more than 2 % of it
// (RMS): three times what 8-bit rounding leaves (≤ 0.6 % on the example tracer's terms),
// half what the mildest planted shape mistake leaves (no-attenuation: 4 %;
// docs/comparing.md, section 9).
inline constexpr double attribution_shape_residual = 0.02;

struct Attribution {
  // Something to say: the gains, or (`unavailable`) why there are none. False when A
  // lacks the term channels, or B has neither a combined image nor a term channel.
  bool present = false;
  std::string unavailable;            // "" when fitted, else the reason, e.g. "not enough unclamped interior pixels (37 of 24142)"
  double gain[3] = {0.0, 0.0, 0.0};   // ambient, diffuse, specular
  double error[3] = {0.0, 0.0, 0.0};  // their standard errors
  bool fitted[3] = {false, false, false};      // nonzero in A, and B has a channel or a combined image for it
  bool determined[3] = {false, false, false};  // fitted, within the bounds, error ≤ the limit
  bool own_channel[3] = {false, false, false}; // fitted on B's own channel of the term
  bool in_b[3] = {false, false, false};        // B has the term's channels or a combined image to fit it on
  bool from_combined = false;         // some term was fitted on the combined image
  double residual_rms = 0.0;          // of the combined fit (linear), when from_combined
  // Per fitted term, the RMS residual of its fit relative to the RMS of what it fitted
  // (B's term channel, or the combined target): a gain measures a strength only when
  // the shapes agree; above attribution_shape_residual the line says the shape differs.
  double shape_residual[3] = {0.0, 0.0, 0.0};
  long pixels = 0;                    // usable pixels
  long interior_pixels = 0;           // interior pixels before the finite / clamp test
  // "attribution: ambient ×1.00±0.00, diffuse ×1.00±0.00, specular ×0.50±0.01 (each term on its own channel, 24184 pixels)"
  std::string line() const;
};

// `interior` has width·height entries, nonzero where a pixel is interior.
Attribution attribute(const Image& a, const Image& b, const std::vector<std::uint8_t>& interior);

}  // namespace adsx
