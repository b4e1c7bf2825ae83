// Private to src/render: the body of shade_lanes.h for one instruction set, included by
// lanes_<isa>.cpp (see ray_lanes_impl.h: the same rules). The highlight power is
// unit_power.h's, with internal linkage; spot_factor, and highlight_power where it
// turns to std::pow, are out-of-line functions of shading/ads.cpp, built once for all.

#include "core/simd.h"
#include "render/shade_lanes.h"
#include "shading/ads.h"
#include "shading/unit_power.h"

#include <cfloat>
#include <cmath>

namespace adsx::ADSX_LANES_NAMESPACE {
namespace {

static_assert(shade_lanes_count % simd_width == 0);

using V3 = adsx::V3<vdouble>;
ADSX_SIMD_INLINE V3 scaled(vdouble s, const V3& a) { return {s * a.x, s * a.y, s * a.z}; }

// torus_normal for r <= R (no lemon).
ADSX_SIMD_INLINE V3 torus_normal_lanes(const Torus& torus, const V3& p) {
  const double R = torus.major_radius, r = torus.minor_radius;
  const vdouble rho = vsqrt(p.x * p.x + p.z * p.z);
  const V3 ring{p.x / rho, vdouble{} + 0.0, p.z / rho};
  const V3 from_near{p.x - R * ring.x, p.y - R * ring.y, p.z - R * ring.z};
  const vdouble len = vsqrt(dot(from_near, from_near));
  // The cusp normal where the ring direction or the tube vector is undefined.
  const vmask cusp = ~(vmask)(rho > 1e-300 * (R + r)) | ~(vmask)(len > 0.0);
  const vdouble cusp_y = select((vmask)(p.y < 0.0), vdouble{} - 1.0, vdouble{} + 1.0);
  return {select(cusp, vdouble{} + 0.0, from_near.x / len),
          select(cusp, cusp_y, from_near.y / len),
          select(cusp, vdouble{} + 0.0, from_near.z / len)};
}

// Transform::apply_normal (the transpose of object_from_world times (n, 0)), then
// glm::normalize.
ADSX_SIMD_INLINE V3 world_normal(const double* m_inv, const V3& n) {
  V3 w;
  vdouble* out[3] = {&w.x, &w.y, &w.z};
  for (int row = 0; row < 3; ++row)
    *out[row] = (m_inv[4 * row] * n.x + m_inv[4 * row + 1] * n.y) +
                (m_inv[4 * row + 2] * n.z + m_inv[4 * row + 3] * 0.0);
  return scaled(1.0 / vsqrt(dot(w, w)), w);
}

// unit_power.h's operations on lanes.
struct LanePowerOps {
  typedef unsigned long long Bits __attribute__((vector_size(8 * simd_width)));
  static ADSX_SIMD_INLINE Bits bits(vdouble x) { return (Bits)x; }
  static ADSX_SIMD_INLINE vdouble from_bits(Bits u) { return (vdouble)u; }
  static ADSX_SIMD_INLINE Bits bit_constant(unsigned long long u) { return Bits{} + u; }
  static ADSX_SIMD_INLINE vmask greater(vdouble a, double b) { return (vmask)(a > b); }
  static ADSX_SIMD_INLINE vdouble select(vmask m, vdouble a, vdouble b) { return adsx::select(m, a, b); }
};

// highlight_power in the lit lanes (0 in the others): its branches as lane masks; a
// lane it would hand to std::pow gets the scalar function itself.
ADSX_SIMD_INLINE vdouble highlight_power_lanes(vdouble c, double n, vmask lit) {
  const vmask zero = (vmask)(c == 0.0) & (vmask)(vdouble{} + n > 0.0);
  const vmask own = (vmask)(c >= DBL_MIN) & (vmask)(c <= 1.0) & (vmask)(vdouble{} + n >= 0.0);
  vdouble p;
  vmask computed;
  vmask below = vmask{};
  if (integer_exponent(n)) {
    p = unit_power_integer(select(own, c, vdouble{} + 1.0), static_cast<int>(n));
    computed = own;
  } else {
    const vdouble z = unit_power_exponent<vdouble, LanePowerOps>(select(own, c, vdouble{} + 1.0), n);
    below = own & (vmask)(z < unit_power_detail::z_floor);
    computed = own & (vmask)(z <= 0.0) & ~below;
    p = unit_power_exp<vdouble, LanePowerOps>(select(computed, z, vdouble{} + 0.0));
  }
  p = select(computed & ~(vmask)(p < 1e-300), p, vdouble{} + 0.0);
  const vmask by_pow = lit & ~(zero | below | computed);
  if (any(by_pow))
    for (int i = 0; i < simd_width; ++i)
      if (by_pow[i]) p[i] = highlight_power(c[i], n);
  return select(lit, p, vdouble{} + 0.0);
}

// The lane type of shading/ads_lanes.h and render/light_loop.h on vdouble; spot_factor
// runs lane by lane.
struct VectorLane {
  using D = vdouble;
  using M = vmask;
  template <class C>
  static ADSX_SIMD_INLINE M mask(C c) { return (vmask)c; }
  static ADSX_SIMD_INLINE bool any(M m) { return adsx::any(m); }
  static ADSX_SIMD_INLINE M both(M a, M b) { return a & b; }
  static ADSX_SIMD_INLINE M and_not(M a, M b) { return a & ~b; }
  static ADSX_SIMD_INLINE D select(M m, D a, D b) { return adsx::select(m, a, b); }
  static ADSX_SIMD_INLINE D sqrt(D x) { return vsqrt(x); }
  static ADSX_SIMD_INLINE D spot_factor(D cos_theta, double cos_cutoff, double exponent, M lit) {
    D f = D{} + 1.0;
    for (int i = 0; i < simd_width; ++i)
      if (lit[i]) f[i] = adsx::spot_factor(cos_theta[i], cos_cutoff, exponent);
    return f;
  }
  static ADSX_SIMD_INLINE D highlight_power(D c, double shininess, M lit) {
    return highlight_power_lanes(c, shininess, lit);
  }
};
using LightSight = light_loop::LightSight<VectorLane>;

// The hit point and facing normal of simd_width lanes (surface_vector).
struct Surface {
  V3 p, n, v;  // world point, shading normal, towards the eye
};

// The shadow rays of lanes first … first + simd_width − 1 into rays.
ADSX_SIMD_INLINE void put_shadow_rays(const Surface& at, const LightSight& sight, int first,
                                      LaneShadowRays& rays) {
  store(rays.p[0] + first, at.p.x);
  store(rays.p[1] + first, at.p.y);
  store(rays.p[2] + first, at.p.z);
  store(rays.n[0] + first, at.n.x);
  store(rays.n[1] + first, at.n.y);
  store(rays.n[2] + first, at.n.z);
  store(rays.l[0] + first, sight.l.x);
  store(rays.l[1] + first, sight.l.y);
  store(rays.l[2] + first, sight.l.z);
  store(rays.distance + first, sight.distance);
}

// The hit point and the shading normal (facing the viewer unless one-sided) of the
// lanes k … k + simd_width − 1; stores their depth and normal.
template <bool Rules>
ADSX_SIMD_INLINE Surface surface_vector(const LaneShading& s, const LaneHits& hits,
                                        LaneShaded& out, int k) {
  const V3 dir{load(hits.dir[0] + k), load(hits.dir[1] + k), load(hits.dir[2] + k)};
  const vdouble t = load(hits.t + k);
  // Ray::at, then PinholeCamera::depth_of.
  const V3 p{s.eye.x + t * dir.x, s.eye.y + t * dir.y, s.eye.z + t * dir.z};
  store(out.depth + k, (p.x - s.eye.x) * s.forward.x + (p.y - s.eye.y) * s.forward.y +
                           (p.z - s.eye.z) * s.forward.z);
  const V3 p_object{load(hits.p_object[0] + k), load(hits.p_object[1] + k), load(hits.p_object[2] + k)};
  V3 n = world_normal(s.object_from_world, torus_normal_lanes(s.torus, p_object));
  const V3 v{-dir.x, -dir.y, -dir.z};
  if (!Rules || !s.rules.one_sided) {
    const vmask away = (vmask)(dot(n, v) < 0.0);
    n = {select(away, -n.x, n.x), select(away, -n.y, n.y), select(away, -n.z, n.z)};
  }
  store(out.normal[0] + k, n.x);
  store(out.normal[1] + k, n.y);
  store(out.normal[2] + k, n.z);
  return {p, n, v};
}

// The shaded terms of the lanes k … k + simd_width − 1.
ADSX_SIMD_INLINE void store_terms(const V3& diffuse, const V3& specular, LaneShaded& out, int k) {
  store(out.diffuse[0] + k, diffuse.x);
  store(out.diffuse[1] + k, diffuse.y);
  store(out.diffuse[2] + k, diffuse.z);
  store(out.specular[0] + k, specular.x);
  store(out.specular[1] + k, specular.y);
  store(out.specular[2] + k, specular.z);
}

// The shadow rays of the lanes one light reaches, all parts at once (add_lights asks
// occluded after the spot factor); the lanes whose light is blocked leave sight.lit.
template <int Parts>
ADSX_SIMD_INLINE void cast_shadow_rays(const LaneShading& s, const Surface (&at)[Parts],
                                       LightSight (&sight)[Parts]) {
  unsigned reached = 0;
  for (int h = 0; h < Parts; ++h) reached |= lane_bits(sight[h].lit) << (h * simd_width);
  if (reached == 0) return;
  LaneShadowRays rays;
  for (int h = 0; h < Parts; ++h) put_shadow_rays(at[h], sight[h], h * simd_width, rays);
  const unsigned blocked = s.occluded(s.occlusion_context, reached, rays);
  for (int h = 0; h < Parts; ++h)
    for (int i = 0; i < simd_width; ++i)
      if (blocked & (1u << (h * simd_width + i))) sight[h].lit[i] = 0;
}

// shade_lanes in its two forms (light_loop.h): Rules = false for a scene without
// conventions, reading none of them.
template <bool Rules>
ADSX_SIMD_INLINE void shade_lanes_as(const LaneShading& s, const LaneHits& hits, LaneShaded& out) {
  // Each step for every vector before the next (the surfaces, then per light the
  // directions, then the terms): the steps' chains of dependent square roots and
  // divisions are short enough for the core to run the vectors' side by side, where one
  // vector's whole shading would fill its window.
  constexpr int parts = shade_lanes_count / simd_width;
  Surface at[parts];
  for (int h = 0; h < parts; ++h) at[h] = surface_vector<Rules>(s, hits, out, h * simd_width);
  const V3 zero{vdouble{} + 0.0, vdouble{} + 0.0, vdouble{} + 0.0};
  V3 diffuse[parts], specular[parts];
  for (int h = 0; h < parts; ++h) diffuse[h] = specular[h] = zero;
  // The highlight's view vector of a viewer at infinity: the camera's backward axis.
  const bool at_infinity = Rules && s.rules.viewer_at_infinity;
  const V3 backward{vdouble{} - s.forward.x, vdouble{} - s.forward.y, vdouble{} - s.forward.z};
  if (s.lights_needed)
    for (int i = 0; i < s.light_count; ++i) {
      using namespace light_loop;
      const ShadingLight& light = s.lights[i];
      LightSight sight[parts];
      for (int h = 0; h < parts; ++h)
        sight[h] = light_sight<VectorLane, Rules>(s.rules, light, at[h].p, at[h].n);
      // Every lane's factor first: with shadows, one light's shadow rays go out together.
      vdouble factor[parts];
      for (int h = 0; h < parts; ++h) factor[h] = light_factor(s.effects, light, sight[h]);
      if (s.occluded) cast_shadow_rays(s, at, sight);
      for (int h = 0; h < parts; ++h)
        add_light<VectorLane, Rules>(s.effects, s.rules, s.shininess, light, sight[h], factor[h], at[h].n,
                                     at_infinity ? backward : at[h].v, diffuse[h], specular[h]);
    }
  for (int h = 0; h < parts; ++h) store_terms(diffuse[h], specular[h], out, h * simd_width);
}

// The form that follows the scene's conventions, out of line: shade_lanes compiles the
// default form as it did before there were conventions.
[[gnu::noinline]] void shade_lanes_by_rules(const LaneShading& s, const LaneHits& hits, LaneShaded& out) {
  shade_lanes_as<true>(s, hits, out);
}

}  // namespace

void shade_lanes(const LaneShading& s, const LaneHits& hits, LaneShaded& out) {
  if (s.rules.any)
    shade_lanes_by_rules(s, hits, out);
  else
    shade_lanes_as<false>(s, hits, out);
}

}  // namespace adsx::ADSX_LANES_NAMESPACE
