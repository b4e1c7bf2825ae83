#pragma once
// The ADS terms of the normative model (docs/model.md), as pure
// functions of core types. Conventions: every vector argument is unit length and points
// away from the surface point: n the normal (already facing the viewer), l towards the
// light, v towards the eye. Colours are linear RGB in double. Nothing here allocates,
// throws or reads global state; every edge case has the one answer of docs/model.md.

#include "core/vec.h"

namespace adsx {

enum class HighlightModel { phong, blinn_phong };

// Phong: max(R·V, 0) with R = 2(N·L)N − L.
double phong_cosine(const Vec3& n, const Vec3& l, const Vec3& v);

// Blinn–Phong: max(N·H, 0) with H = normalize(L + V); 0 when |L + V| = 0.
double blinn_cosine(const Vec3& n, const Vec3& l, const Vec3& v);

inline double highlight_cosine(HighlightModel model, const Vec3& n, const Vec3& l, const Vec3& v) {
  return model == HighlightModel::phong ? phong_cosine(n, l, v) : blinn_cosine(n, l, v);
}

// c^n for c in [0, 1] and n >= 0, with 0^0 = 1 (the limit of c^n as n → 0, and IEEE
// pow). Results below 1e-300 are returned as 0: they are 250 orders of magnitude below
// the smallest float32 the image can hold, and keeping them would mean subnormal
// arithmetic in every later product (docs/model.md, "huge shininess"). Computed by
// shading/unit_power.h, not the C library's pow (docs/model.md, "Powers").
double highlight_power(double c, double shininess);

// 1 / (kc + kl·d + kq·d²). The denominator is kept >= the smallest normal double so
// that a light closer than ~1e-154 with only kq set gives a huge finite factor rather
// than inf (docs/model.md, "attenuation overflow").
double distance_attenuation(double kc, double kl, double kq, double d);

// cosθ^exponent when cosθ >= cos_cutoff (θ <= cutoff), else 0; cosθ = −L·axis.
// 0^0 = 1 as in highlight_power. cos_cutoff comes from spot_cos_cutoff.
double spot_factor(double cos_theta, double cos_cutoff, double exponent);

// cos(cutoff) with the exact value 0 at 90° (so a 90° cone is exactly the half-space).
double spot_cos_cutoff(double cutoff_deg);

// The three terms at one shading point; combined() is their sum.
struct AdsTerms {
  Rgb ambient{0.0};
  Rgb diffuse{0.0};
  Rgb specular{0.0};
  Rgb combined() const { return ambient + diffuse + specular; }
};

}  // namespace adsx
