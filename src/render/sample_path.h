#pragma once
// The scalar sample path, one camera sample top to bottom: the cheap hit test (the
// nearest object, culled by bounding spheres, solved in object space), then the full
// interaction (the normal, to world, facing the viewer) and the light loop of
// docs/model.md, specialised at compile time on the effect set F (KernelFlag).
// lane_path.h is the same path in lanes and gives the same bits. Internal to src/render.

#include "render/float_lane.h"
#include "render/light_loop.h"
#include "geometry/torus_float.h"
#include "render/prepared.h"

#include <array>
#include <cfloat>
#include <cstdint>

namespace adsx::render_detail {

struct SampleHit {
  int object = -1;  // -1: the sample missed everything
  double t = 0.0;   // world distance along the unit camera ray
  Vec3 p_object{0.0};
  MeshHit mesh_hit;
};

// True when the unit-direction ray cannot come within the object's cull sphere before
// `nearest`: a few multiplies instead of a transform and a solve.
bool culled(const PreparedObject& obj, const Ray& ray, double nearest);

// The mesh object k, if the local ray hits it before `nearest`.
void intersect_mesh(const PreparedObject& obj, int k, const Ray& local, double& nearest,
                    SampleHit& hit);

// `near` is a neighbouring sample's hit (or null): for the analytic torus it hit, its
// depth starts the coherent path of intersect_torus_near. Returns whether that path
// answered, for the statistics.
bool intersect_sample(const Prepared& prep, const Ray& ray, const SampleHit* near, SampleHit& hit);

// Precision::float32: the world ray rounded to float and moved to the object's space in
// float (object_from_world_f).
RayF float_ray(const PreparedObject& obj, const Ray& world);

enum KernelFlag : unsigned {
  k_ambient = 1u << 0,
  k_diffuse = 1u << 1,
  k_specular = 1u << 2,
  k_attenuation = 1u << 3,
  k_spot = 1u << 4,
  k_shadows = 1u << 5,
  k_blinn = 1u << 6,
  k_flag_count = 7,
};

inline unsigned kernel_flags(const Effects& e, HighlightModel highlight) {
  return (e.ambient ? k_ambient : 0u) | (e.diffuse ? k_diffuse : 0u) |
         (e.specular ? k_specular : 0u) | (e.attenuation ? k_attenuation : 0u) |
         (e.spot ? k_spot : 0u) | (e.shadows ? k_shadows : 0u) |
         (highlight == HighlightModel::blinn_phong ? k_blinn : 0u);
}

struct ShadedSample {
  AdsTerms terms;
  Vec3 normal{0.0};  // world, the shading normal (facing the viewer unless one-sided)
  double depth = 0.0;
};

// Is the segment from p (on object `self`) towards the light blocked? The origin is
// pushed off the surface along the facing normal by more than the error of p, so the
// surface the point lies on is never found again at t ≈ 0 (no acne); anything farther
// than that offset blocks (no leaks).
bool occluded(const Prepared& prep, const Vec3& p, const Vec3& n, const Vec3& l,
              double t_max, double offset, std::int64_t& shadow_rays);

// How far shadow rays start off the surface: 1e-9 of the object's size covers the
// solver's depth error with a wide margin; the second part covers rounding in p for far
// cameras, whose coordinates are large compared with the object.
inline double shadow_offset(const PreparedObject& obj, const Ray& ray, const SampleHit& hit) {
  return 1e-9 * obj.world_size + 64.0 * DBL_EPSILON * (glm::length(ray.origin) + hit.t);
}

// The same for Precision::float32, at float's scale: the float solver's roots are good
// to ~1e-6 of the object's size (torus_float.h: no certificate polishes them further),
// 1e-5 covers that ten times; the float point's rounding is FLT_EPSILON-sized.
inline double float_shadow_offset(const PreparedObject& obj, const Ray& ray, const SampleHit& hit) {
  return 1e-5 * obj.world_size + 64.0 * FLT_EPSILON * (glm::length(ray.origin) + hit.t);
}

constexpr LightEffects light_effects(unsigned flags) {
  LightEffects e;
  e.diffuse = (flags & k_diffuse) != 0;
  e.specular = (flags & k_specular) != 0;
  e.attenuation = (flags & k_attenuation) != 0;
  e.spot = (flags & k_spot) != 0;
  e.blinn = (flags & k_blinn) != 0;
  return e;
}

// The light loop of the model (light_loop.h) at one point p with shading normal n (facing
// the viewer unless the scene is one-sided), seen from direction v (the highlight's
// view vector is the camera's backward axis instead for a viewer at infinity); adds into
// terms.diffuse and terms.specular.
// L: the double lane (ScalarShadingLane), or Precision::float32's (float_lane.h); Rules:
// whether the scene's conventions are followed (light_loop.h).
template <unsigned F, class L, bool Rules>
void add_lights_as(const Prepared& prep, const PreparedMaterial& mat, const Vec3& p, const Vec3& n, const Vec3& v,
                   double offset, AdsTerms& terms, std::int64_t& shadow_rays) {
  using namespace light_loop;
  using D = typename L::D;
  constexpr LightEffects effects = light_effects(F);
  const auto in = [](const Vec3& a) { return V3<D>{D(a.x), D(a.y), D(a.z)}; };
  const auto out = [](const V3<D>& a) { return Vec3(double(a.x), double(a.y), double(a.z)); };
  const V3<D> p3 = in(p), n3 = in(n);
  const V3<D> v3_highlight = in(Rules && prep.rules.viewer_at_infinity ? prep.backward : v);
  V3<D> diffuse = in(terms.diffuse), specular = in(terms.specular);
  for (const ShadingLight& light : mat.lights) {
    LightSight<L> sight = light_sight<L, Rules>(prep.rules, light, p3, n3);
    const D factor = light_factor<L>(effects, light, sight);
    if constexpr ((F & k_shadows) != 0) {
      if (sight.lit &&
          occluded(prep, p, n, out(sight.l), double(sight.distance), offset, shadow_rays))
        continue;
    }
    add_light<L, Rules>(effects, prep.rules, mat.shininess, light, sight, factor, n3, v3_highlight, diffuse,
                        specular);
  }
  terms.diffuse = out(diffuse);
  terms.specular = out(specular);
}

// The form that follows the scene's conventions, out of line, so that the default form
// is compiled into its caller as it was before there were conventions; one per effect
// set without the ambient bit, which the loop does not read.
template <unsigned F, class L>
[[gnu::noinline]] void add_lights_by_rules(const Prepared& prep, const PreparedMaterial& mat, const Vec3& p,
                                           const Vec3& n, const Vec3& v, double offset, AdsTerms& terms,
                                           std::int64_t& shadow_rays) {
  add_lights_as<F, L, true>(prep, mat, p, n, v, offset, terms, shadow_rays);
}

template <unsigned F, class L = light_loop::ScalarShadingLane>
void add_lights(const Prepared& prep, const PreparedMaterial& mat, const Vec3& p, const Vec3& n,
                const Vec3& v, double offset, AdsTerms& terms, std::int64_t& shadow_rays) {
  if (prep.rules.any)
    add_lights_by_rules<F & ~k_ambient, L>(prep, mat, p, n, v, offset, terms, shadow_rays);
  else
    add_lights_as<F, L, false>(prep, mat, p, n, v, offset, terms, shadow_rays);
}

// Gouraud shading of a mesh hit: the light loop at the triangle's three vertices (each
// with its own vertex normal, facing the eye unless one-sided), interpolated with the
// hit's barycentrics.
template <unsigned F>
void add_lights_gouraud(const Prepared& prep, const PreparedObject& obj,
                        const PreparedMaterial& mat, const Ray& ray, const MeshHit& hit,
                        double offset, AdsTerms& terms, std::int64_t& shadow_rays) {
  const TriangleMesh& mesh = obj.mesh->mesh();
  const std::array<int, 3>& tri = mesh.triangles[hit.triangle];
  const double weight[3] = {hit.b0, hit.b1, hit.b2};
  for (int k = 0; k < 3; ++k) {
    const Vec3 p = obj.world_from_object.apply_point(mesh.positions[tri[k]]);
    Vec3 n = glm::normalize(obj.world_from_object.apply_normal(mesh.normals[tri[k]]));
    const Vec3 v = glm::normalize(ray.origin - p);
    if (glm::dot(n, v) < 0.0 && !prep.rules.one_sided) n = -n;
    AdsTerms at_vertex;
    add_lights<F>(prep, mat, p, n, v, offset, at_vertex, shadow_rays);
    terms.diffuse += weight[k] * at_vertex.diffuse;
    terms.specular += weight[k] * at_vertex.specular;
  }
}

template <unsigned F>
void shade_sample(const Prepared& prep, const Ray& ray, const SampleHit& hit, ShadedSample& out,
                  std::int64_t& shadow_rays) {
  constexpr bool needs_lights = (F & (k_diffuse | k_specular)) != 0;
  const PreparedObject& obj = prep.objects[hit.object];
  const PreparedMaterial& mat = prep.materials[obj.material];
  out.terms = AdsTerms{};
  if constexpr ((F & k_ambient) != 0) out.terms.ambient = mat.ambient;
  out.depth = prep.camera.depth_of(ray.at(hit.t));
  if (!needs_lights && !prep.extra_channels) return;

  // The full interaction: object-space normal, to world, then facing the viewer (unless
  // the scene is one-sided).
  const Vec3 n_object = obj.mesh ? obj.mesh->shading_normal(hit.mesh_hit)
                                 : torus_normal(obj.torus, hit.p_object);
  Vec3 n = glm::normalize(obj.world_from_object.apply_normal(n_object));
  const Vec3 v = -ray.dir;
  if (glm::dot(n, v) < 0.0 && !prep.rules.one_sided) n = -n;
  out.normal = n;
  if constexpr (!needs_lights) return;

  const double offset = prep.float32 && !obj.mesh ? float_shadow_offset(obj, ray, hit)
                                                  : shadow_offset(obj, ray, hit);
  if (prep.gouraud && obj.mesh)
    add_lights_gouraud<F>(prep, obj, mat, ray, hit.mesh_hit, offset, out.terms, shadow_rays);
  else if (prep.float32 && !obj.mesh)  // the light loop in float from the float hit
    add_lights<F, light_loop::FloatShadingLane>(prep, mat, ray.at(hit.t), n, v, offset, out.terms,
                                                shadow_rays);
  else
    add_lights<F>(prep, mat, ray.at(hit.t), n, v, offset, out.terms, shadow_rays);
}

}  // namespace adsx::render_detail
