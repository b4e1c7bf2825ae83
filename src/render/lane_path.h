#pragma once
// The sample path in lanes, the same bits as sample_path.h: camera rays 16 at a time,
// the coherent path's packets of primary rays (intersect_samples), and the shading of up
// to 8 hits on one analytic torus at a time (shade_batch), their shadow rays cast as
// torus packets. Internal to src/render.

#include "render/ray_lanes.h"
#include "render/sample_path.h"
#include "render/shade_lanes.h"

#include <cstddef>
#include <cstdint>

namespace adsx::render_detail {

// The set bits of a 16-lane mask, counted in place: the baseline x86-64 build has no
// POPCNT, and __builtin_popcount became a libgcc call.
inline int count_lanes(unsigned bits) {
  static_assert(torus_packet_lanes <= 16, "counts 16 bits");
  bits = bits - ((bits >> 1) & 0x5555u);
  bits = (bits & 0x3333u) + ((bits >> 2) & 0x3333u);
  bits = (bits + (bits >> 4)) & 0x0F0Fu;
  return static_cast<int>((bits + (bits >> 8)) & 0x1Fu);
}

// The answered samples a group takes its coherent-path starts from: for lane i,
// nearest[i · lane_stride], and `rows` - 1 more behind it, each row_stride further back.
struct Neighbours {
  const SampleHit* nearest;
  std::size_t lane_stride, row_stride;
  int rows;  // 1 to 3
};

// Up to 16 camera samples at once (all from the eye), hinted from `from`: the answers
// of intersect_sample, bit for bit, with each analytic torus culled, moved to object
// space (ray_lanes.h) and solved as one SIMD packet (geometry/torus_packet.h). Only
// for the coherent path. Returns how many samples the coherent path answered.
int intersect_samples(const Prepared& prep, const Ray* rays, const Neighbours& from, int n,
                      SampleHit* hits);

// Up to n <= 16 camera samples at once, their directions in lanes (camera_lanes), asked
// only whether they meet an object (Prepared::coverage_only): each analytic torus's
// any-hit packet (torus_occludes_packet, t in (0, ∞)), each mesh's occluded(). Bit i is
// set when sample i is covered. The same hit set as intersect_sample's: a first root
// exists exactly when a root does, and a nearer object only shortens the search of the
// objects after it.
unsigned cover_samples(const Prepared& prep, const double dir[3][ray_lanes], int n);

// The unit directions of the camera samples first .. first + 15 of a tile row that
// starts at pixel x0 and holds `count` samples (spare lanes repeat the last).
void camera_lanes(const Prepared& prep, int x0, int y, std::size_t first, std::size_t count,
                  double dir[3][ray_lanes]);

// The camera rays of one tile row, 16 at a time (ray_lanes.h): ray_through's bits.
void camera_row(const Prepared& prep, int x0, int x1, int y, Ray* rays);

// The shadow rays of a batch in lanes: LaneShading::occluded for the hits `batch`
// indexes, each ray cast as occluded() casts it, the analytic tori's 8 at a time.
struct BatchShadows {
  const Prepared& prep;
  const PreparedObject& obj;
  const Ray* rays;
  const SampleHit* hits;
  const std::size_t* batch;
  int n;  // lanes from n on are spare: they cast nothing
  std::int64_t& shadow_rays;
};
static_assert(shade_lanes_count <= torus_packet_lanes, "a batch's shadow rays fit one packet");

// LaneShading::occluded for a BatchShadows context.
unsigned batch_occluded(void* context, unsigned lanes, const LaneShadowRays& in);

// shade_sample for up to 8 hits on one analytic torus (`batch` indexes them), in lanes
// (shade_lanes.h): the same bits.
template <unsigned F>
void shade_batch(const Prepared& prep, const Ray* rays, const SampleHit* hits,
                 const std::size_t* batch, int n, ShadedSample* shaded,
                 std::int64_t& shadow_rays) {
  const PreparedObject& obj = prep.objects[hits[batch[0]].object];
  const PreparedMaterial& mat = prep.materials[obj.material];
  LaneShading shading;
  shading.torus = obj.torus;
  shading.object_from_world = &obj.object_from_world.matrix()[0][0];
  shading.eye = prep.camera.eye;
  shading.forward = prep.camera.forward;
  shading.lights = mat.lights.data();
  shading.light_count = static_cast<int>(mat.lights.size());
  shading.shininess = mat.shininess;
  shading.effects = light_effects(F);
  shading.lights_needed = (F & (k_diffuse | k_specular)) != 0;
  shading.rules = prep.rules;
  BatchShadows shadows{prep, obj, rays, hits, batch, n, shadow_rays};
  if constexpr ((F & k_shadows) != 0) {
    shading.occluded = &batch_occluded;
    shading.occlusion_context = &shadows;
  }
  LaneHits in;
  for (int i = 0; i < shade_lanes_count; ++i) {
    const std::size_t k = batch[i < n ? i : 0];  // spare lanes repeat a real hit
    for (int axis = 0; axis < 3; ++axis) {
      in.dir[axis][i] = rays[k].dir[axis];
      in.p_object[axis][i] = hits[k].p_object[axis];
    }
    in.t[i] = hits[k].t;
  }
  LaneShaded out;
  shade_lanes(shading, in, out);
  for (int i = 0; i < n; ++i) {
    ShadedSample& s = shaded[batch[i]];
    s.terms = AdsTerms{};
    if constexpr ((F & k_ambient) != 0) s.terms.ambient = mat.ambient;
    s.terms.diffuse = Rgb(out.diffuse[0][i], out.diffuse[1][i], out.diffuse[2][i]);
    s.terms.specular = Rgb(out.specular[0][i], out.specular[1][i], out.specular[2][i]);
    s.normal = Vec3(out.normal[0][i], out.normal[1][i], out.normal[2][i]);
    s.depth = out.depth[i];
  }
}

// Shades every hit of a tile: runs of hits on one analytic torus 8 at a time in lanes,
// the rest (meshes, spindles) one by one.
template <unsigned F>
void shade_tile(const Prepared& prep, const Ray* rays, const SampleHit* hits, std::size_t count,
                ShadedSample* shaded, std::int64_t& shadow_rays) {
  const bool normals_needed = (F & (k_diffuse | k_specular)) != 0 || prep.extra_channels;
  const bool use_lanes = normals_needed && prep.lane_shading;
  std::size_t batch[shade_lanes_count];
  int n = 0;
  const auto flush = [&] {
    if (n > 0) shade_batch<F>(prep, rays, hits, batch, n, shaded, shadow_rays);
    n = 0;
  };
  for (std::size_t k = 0; k < count; ++k) {
    const int object = hits[k].object;
    if (object < 0) continue;
    const PreparedObject& obj = prep.objects[object];
    const bool in_lanes = use_lanes && !obj.mesh && obj.torus.minor_radius <= obj.torus.major_radius;
    if (!in_lanes) {
      shade_sample<F>(prep, rays[k], hits[k], shaded[k], shadow_rays);
      continue;
    }
    if (n > 0 && hits[batch[0]].object != object) flush();
    batch[n++] = k;
    if (n == shade_lanes_count) flush();
  }
  flush();
}

}  // namespace adsx::render_detail
