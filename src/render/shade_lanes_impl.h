// Private to src/render: the body of shade_lanes.h for one instruction set, included by
// lanes_<isa>.cpp (see ray_lanes_impl.h: the same rules). The highlight power is
// unit_power.h's, with internal linkage; spot_factor, and highlight_power where it
// turns to std::pow, are out-of-line functions of shading/ads.cpp, built once for all.

#include "render/lanes.h"
#include "render/shade_lanes.h"
#include "shading/ads.h"
#include "shading/unit_power.h"

#include <cfloat>
#include <cmath>

namespace adsx::ADSX_LANES_NAMESPACE {
namespace {

static_assert(shade_lanes_count % vector_lanes == 0);
typedef lane_mask mask;

struct V3 {
  lanes x, y, z;
};
ADSX_LANE_INLINE lanes dot(const V3& a, const V3& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
ADSX_LANE_INLINE V3 scaled(lanes s, const V3& a) { return {s * a.x, s * a.y, s * a.z}; }

// torus_normal for r <= R (no lemon).
ADSX_LANE_INLINE V3 torus_normal_lanes(const Torus& torus, const V3& p) {
  const double R = torus.major_radius, r = torus.minor_radius;
  const lanes rho = square_root(p.x * p.x + p.z * p.z);
  const V3 ring{p.x / rho, lanes{} + 0.0, p.z / rho};
  const V3 from_near{p.x - R * ring.x, p.y - R * ring.y, p.z - R * ring.z};
  const lanes len = square_root(dot(from_near, from_near));
  // The cusp normal where the ring direction or the tube vector is undefined.
  const mask cusp = ~(mask)(rho > 1e-300 * (R + r)) | ~(mask)(len > 0.0);
  const lanes cusp_y = select((mask)(p.y < 0.0), lanes{} - 1.0, lanes{} + 1.0);
  return {select(cusp, lanes{} + 0.0, from_near.x / len),
          select(cusp, cusp_y, from_near.y / len),
          select(cusp, lanes{} + 0.0, from_near.z / len)};
}

// Transform::apply_normal (the transpose of object_from_world times (n, 0)), then
// glm::normalize.
ADSX_LANE_INLINE V3 world_normal(const double* m_inv, const V3& n) {
  V3 w;
  lanes* out[3] = {&w.x, &w.y, &w.z};
  for (int row = 0; row < 3; ++row)
    *out[row] = (m_inv[4 * row] * n.x + m_inv[4 * row + 1] * n.y) +
                (m_inv[4 * row + 2] * n.z + m_inv[4 * row + 3] * 0.0);
  return scaled(1.0 / square_root(dot(w, w)), w);
}

// unit_power.h's operations on lanes.
struct LanePowerOps {
  typedef unsigned long long Bits __attribute__((vector_size(8 * vector_lanes)));
  static ADSX_LANE_INLINE Bits bits(lanes x) { return (Bits)x; }
  static ADSX_LANE_INLINE lanes from_bits(Bits u) { return (lanes)u; }
  static ADSX_LANE_INLINE Bits bit_constant(unsigned long long u) { return Bits{} + u; }
  static ADSX_LANE_INLINE mask greater(lanes a, double b) { return (mask)(a > b); }
  static ADSX_LANE_INLINE lanes select(mask m, lanes a, lanes b) { return adsx::select(m, a, b); }
};

// highlight_power in the lit lanes (0 in the others): its branches as lane masks; a
// lane it would hand to std::pow gets the scalar function itself.
ADSX_LANE_INLINE lanes highlight_power_lanes(lanes c, double n, mask lit) {
  const mask zero = (mask)(c == 0.0) & (mask)(lanes{} + n > 0.0);
  const mask own = (mask)(c >= DBL_MIN) & (mask)(c <= 1.0) & (mask)(lanes{} + n >= 0.0);
  lanes p;
  mask computed;
  mask below = mask{};
  if (integer_exponent(n)) {
    p = unit_power_integer(select(own, c, lanes{} + 1.0), static_cast<int>(n));
    computed = own;
  } else {
    const lanes z = unit_power_exponent<lanes, LanePowerOps>(select(own, c, lanes{} + 1.0), n);
    below = own & (mask)(z < unit_power_detail::z_floor);
    computed = own & (mask)(z <= 0.0) & ~below;
    p = unit_power_exp<lanes, LanePowerOps>(select(computed, z, lanes{} + 0.0));
  }
  p = select(computed & ~(mask)(p < 1e-300), p, lanes{} + 0.0);
  const mask by_pow = lit & ~(zero | below | computed);
  if (any(by_pow))
    for (int i = 0; i < vector_lanes; ++i)
      if (by_pow[i]) p[i] = highlight_power(c[i], n);
  return select(lit, p, lanes{} + 0.0);
}

// highlight_cosine: phong_cosine or blinn_cosine.
ADSX_LANE_INLINE lanes highlight_cosine_lanes(bool blinn, const V3& n, const V3& l, const V3& v) {
  lanes c;
  if (!blinn) {
    const lanes s = 2.0 * dot(n, l);
    const V3 r{s * n.x - l.x, s * n.y - l.y, s * n.z - l.z};
    c = dot(r, v);
  } else {
    const V3 h{l.x + v.x, l.y + v.y, l.z + v.z};
    const lanes length = square_root(dot(h, h));
    c = select((mask)(length > 0.0), dot(n, h) / length, lanes{} + 0.0);
  }
  // std::clamp(c, 0, 1): c < 0 ? 0 : (1 < c ? 1 : c).
  return select((mask)(c < 0.0), lanes{} + 0.0, select((mask)(1.0 < c), lanes{} + 1.0, c));
}

// The direction to one light from p, where it is lit (n · l > 0): the first part of
// add_lights' loop for one light.
struct LightSight {
  V3 l;
  lanes distance, n_dot_l;
  mask lit;
};
ADSX_LANE_INLINE LightSight light_sight(const LaneLight& light, const V3& p, const V3& n) {
  V3 l{lanes{} + light.to_light.x, lanes{} + light.to_light.y, lanes{} + light.to_light.z};
  lanes distance = lanes{} + INFINITY;
  mask lit = (mask)(lanes{} == 0.0);  // all lanes
  if (!light.directional) {
    const V3 to_light{light.position.x - p.x, light.position.y - p.y, light.position.z - p.z};
    distance = square_root(dot(to_light, to_light));
    lit &= (mask)(distance > 0.0);  // light at the point: no direction, no light
    l = {to_light.x / distance, to_light.y / distance, to_light.z / distance};
  }
  const lanes n_dot_l = dot(n, l);
  lit &= (mask)(n_dot_l > 0.0);
  return {l, distance, n_dot_l, lit};
}

// The hit point and facing normal of vector_lanes lanes (surface_vector).
struct Surface {
  V3 p, n, v;  // world point, facing normal, towards the eye
};

// The attenuation and spot factor of one light where it reaches (add_lights' loop
// after n · l); lanes where the spot factor is 0 leave sight.lit.
ADSX_LANE_INLINE lanes light_factor(const LaneShading& s, const LaneLight& light,
                                    LightSight& sight) {
  lanes factor = lanes{} + 1.0;
  if (!any(sight.lit)) return factor;
  if (s.attenuation && !light.directional) {
    const lanes distance = sight.distance;
    const lanes denominator = light.constant + light.linear * distance + light.quadratic * distance * distance;
    factor = 1.0 / select((mask)(denominator < DBL_MIN), lanes{} + DBL_MIN, denominator);
  }
  if (s.spot && light.spot) {
    const V3& l = sight.l;
    const lanes cos_theta = -dot(l, V3{lanes{} + light.spot_axis.x, lanes{} + light.spot_axis.y,
                                      lanes{} + light.spot_axis.z});
    for (int i = 0; i < vector_lanes; ++i)
      if (sight.lit[i]) factor[i] *= spot_factor(cos_theta[i], light.cos_cutoff, light.exponent);
    sight.lit &= ~(mask)(factor == 0.0);
  }
  return factor;
}

// The shadow rays of lanes first … first + vector_lanes − 1 into rays.
ADSX_LANE_INLINE void put_shadow_rays(const Surface& at, const LightSight& sight, int first,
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

// The terms of one light where it reaches; adds into diffuse and specular.
ADSX_LANE_INLINE void add_light_lanes(const LaneShading& s, const LaneLight& light,
                                      const LightSight& sight, lanes factor, const V3& n,
                                      const V3& v, V3& diffuse, V3& specular) {
  const mask lit = sight.lit;
  if (!any(lit)) return;
  if (s.diffuse) {
    const lanes k = factor * sight.n_dot_l;
    diffuse.x = select(lit, diffuse.x + k * light.diffuse.x, diffuse.x);
    diffuse.y = select(lit, diffuse.y + k * light.diffuse.y, diffuse.y);
    diffuse.z = select(lit, diffuse.z + k * light.diffuse.z, diffuse.z);
  }
  if (s.specular) {
    const lanes c = highlight_cosine_lanes(s.blinn, n, sight.l, v);
    const lanes k = factor * highlight_power_lanes(c, s.shininess, lit);
    specular.x = select(lit, specular.x + k * light.specular.x, specular.x);
    specular.y = select(lit, specular.y + k * light.specular.y, specular.y);
    specular.z = select(lit, specular.z + k * light.specular.z, specular.z);
  }
}

// The hit point and the facing normal of the lanes k … k + vector_lanes − 1; stores
// their depth and normal.
ADSX_LANE_INLINE Surface surface_vector(const LaneShading& s, const LaneHits& hits,
                                        LaneShaded& out, int k) {
  const V3 dir{load(hits.dir[0] + k), load(hits.dir[1] + k), load(hits.dir[2] + k)};
  const lanes t = load(hits.t + k);
  // Ray::at, then PinholeCamera::depth_of.
  const V3 p{s.eye.x + t * dir.x, s.eye.y + t * dir.y, s.eye.z + t * dir.z};
  store(out.depth + k, (p.x - s.eye.x) * s.forward.x + (p.y - s.eye.y) * s.forward.y +
                           (p.z - s.eye.z) * s.forward.z);
  const V3 p_object{load(hits.p_object[0] + k), load(hits.p_object[1] + k), load(hits.p_object[2] + k)};
  V3 n = world_normal(s.object_from_world, torus_normal_lanes(s.torus, p_object));
  const V3 v{-dir.x, -dir.y, -dir.z};
  const mask away = (mask)(dot(n, v) < 0.0);
  n = {select(away, -n.x, n.x), select(away, -n.y, n.y), select(away, -n.z, n.z)};
  store(out.normal[0] + k, n.x);
  store(out.normal[1] + k, n.y);
  store(out.normal[2] + k, n.z);
  return {p, n, v};
}

// The shaded terms of the lanes k … k + vector_lanes − 1.
ADSX_LANE_INLINE void store_terms(const V3& diffuse, const V3& specular, LaneShaded& out, int k) {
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
ADSX_LANE_INLINE void cast_shadow_rays(const LaneShading& s, const Surface (&at)[Parts],
                                       LightSight (&sight)[Parts]) {
  unsigned reached = 0;
  for (int h = 0; h < Parts; ++h) reached |= lane_bits(sight[h].lit) << (h * vector_lanes);
  if (reached == 0) return;
  LaneShadowRays rays;
  for (int h = 0; h < Parts; ++h) put_shadow_rays(at[h], sight[h], h * vector_lanes, rays);
  const unsigned blocked = s.occluded(s.occlusion_context, reached, rays);
  for (int h = 0; h < Parts; ++h)
    for (int i = 0; i < vector_lanes; ++i)
      if (blocked & (1u << (h * vector_lanes + i))) sight[h].lit[i] = 0;
}

}  // namespace

void shade_lanes(const LaneShading& s, const LaneHits& hits, LaneShaded& out) {
  // Each step for every vector before the next (the surfaces, then per light the
  // directions, then the terms): the steps' chains of dependent square roots and
  // divisions are short enough for the core to run the vectors' side by side, where one
  // vector's whole shading would fill its window.
  constexpr int parts = shade_lanes_count / vector_lanes;
  Surface at[parts];
  for (int h = 0; h < parts; ++h) at[h] = surface_vector(s, hits, out, h * vector_lanes);
  const V3 zero{lanes{} + 0.0, lanes{} + 0.0, lanes{} + 0.0};
  V3 diffuse[parts], specular[parts];
  for (int h = 0; h < parts; ++h) diffuse[h] = specular[h] = zero;
  if (s.lights_needed)
    for (int i = 0; i < s.light_count; ++i) {
      const LaneLight& light = s.lights[i];
      LightSight sight[parts];
      for (int h = 0; h < parts; ++h) sight[h] = light_sight(light, at[h].p, at[h].n);
      if (!s.occluded) {
        for (int h = 0; h < parts; ++h)
          add_light_lanes(s, light, sight[h], light_factor(s, light, sight[h]), at[h].n, at[h].v,
                          diffuse[h], specular[h]);
        continue;
      }
      // With shadows, every lane's factor first: one light's shadow rays go out together.
      lanes factor[parts];
      for (int h = 0; h < parts; ++h) factor[h] = light_factor(s, light, sight[h]);
      cast_shadow_rays(s, at, sight);
      for (int h = 0; h < parts; ++h)
        add_light_lanes(s, light, sight[h], factor[h], at[h].n, at[h].v, diffuse[h], specular[h]);
    }
  for (int h = 0; h < parts; ++h) store_terms(diffuse[h], specular[h], out, h * vector_lanes);
}

}  // namespace adsx::ADSX_LANES_NAMESPACE
