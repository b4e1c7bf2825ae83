// The torus hit test in float (torus_float.h).

#include "geometry/torus_float.h"

#include "geometry/quartic_closed_form.h"

#include <algorithm>
#include <cmath>

namespace adsx {
namespace {

// Slack around the sphere bound's search interval (scaled units): ten float ulps of 1,
// so that rounding of the bound never cuts a root.
constexpr float bound_pad = 1e-6f;
// An unpolished closed-form root this far outside the interval (scaled units) is still
// polished before it is judged: float's closed form is good to ~1e-4 near double roots.
constexpr float range_margin = 1e-3f;
constexpr int newton_steps = 4;

struct FrameF {
  glm::vec3 pc{0.0f}, u{0.0f};  // closest point to the centre / S, unit direction
  float R = 0, r = 0;           // radii / S
  float t_c = 0, t_per_s = 0;   // ray parameter of pc; ray units per scaled unit
  float lo = 0, hi = 0;         // search interval in s
  float p = 0, q = 0, c0 = 0;   // s⁴ + p s² + q s + c0
};

// f at s in the factored form (tube) · (its mirror), as torus.cpp's geometric_f.
float geometric_f(const FrameF& fr, float s) {
  const glm::vec3 p = fr.pc + s * fr.u;
  const float rho = std::sqrt(p.x * p.x + p.z * p.z);
  const float y2 = p.y * p.y, r2 = fr.r * fr.r;
  const float a = rho - fr.R, b = rho + fr.R;
  return (a * a + y2 - r2) * (b * b + y2 - r2);
}

float poly_df(const FrameF& fr, float s) { return (4.0f * s * s + 2.0f * fr.p) * s + fr.q; }

bool make_frame(const Torus& torus, const RayF& ray, float t_min, float t_max, FrameF& fr) {
  const float R = static_cast<float>(torus.major_radius), r = static_cast<float>(torus.minor_radius);
  const float S = R + r;
  const glm::vec3& o = ray.origin;
  const glm::vec3& d = ray.dir;
  const float d2 = d.x * d.x + d.y * d.y + d.z * d.z;
  if (!(d2 > 0.0f) || !(S > 0.0f) || !(r >= 0.0f) || !(R >= 0.0f)) return false;
  fr.t_c = -(o.x * d.x + o.y * d.y + o.z * d.z) / d2;
  const float len = std::sqrt(d2), inv_S = 1.0f / S;
  fr.u = d / len;
  fr.pc = (o + fr.t_c * d) * inv_S;
  fr.R = R * inv_S;
  fr.r = r * inv_S;
  fr.t_per_s = S / len;
  const float m = fr.pc.x * fr.pc.x + fr.pc.y * fr.pc.y + fr.pc.z * fr.pc.z;
  const float h2 = (fr.R + fr.r) * (fr.R + fr.r) - m;
  if (!(h2 > -bound_pad)) return false;  // misses the bounding sphere; also NaN
  const float h = std::sqrt(std::max(h2, 0.0f));
  const float s_per_t = len * inv_S;
  fr.lo = std::max(-h - bound_pad, (t_min - fr.t_c) * s_per_t);
  fr.hi = std::min(h + bound_pad, (t_max - fr.t_c) * s_per_t);
  if (!(fr.lo < fr.hi)) return false;
  const float R2 = fr.R * fr.R, r2 = fr.r * fr.r;
  fr.p = 2.0f * (m - R2 - r2) + 4.0f * R2 * fr.u.y * fr.u.y;
  fr.q = 8.0f * R2 * fr.pc.y * fr.u.y;
  fr.c0 = geometric_f(fr, 0.0f);
  return true;
}

}  // namespace

std::optional<float> intersect_torus_float(const Torus& torus, const RayF& ray, float t_min,
                                           float t_max) {
  FrameF fr;
  if (!make_frame(torus, ray, t_min, t_max, fr)) return std::nullopt;
  const torus_detail::QuarticClosedForm<float> cf = torus_detail::quartic_closed_form(fr.p, fr.q, fr.c0);
  std::optional<float> first;
  for (int i = 0; i < cf.count; ++i) {
    float s = cf.roots[i];
    if (s < fr.lo - range_margin || s > fr.hi + range_margin) continue;
    for (int it = 0; it < newton_steps; ++it) {
      const float df = poly_df(fr, s);
      if (df == 0.0f) break;
      s -= geometric_f(fr, s) / df;
    }
    const float t = fr.t_c + s * fr.t_per_s;
    if (t > t_min && t < t_max && (!first || t < *first)) first = t;
  }
  return first;
}

}  // namespace adsx
