#include "render/renderer.h"

#include "core/error.h"
#include "core/stopwatch.h"
#include "geometry/mesh_accel.h"
#include "geometry/torus.h"
#include "geometry/torus_packet.h"
#include "scene/camera.h"
#include "render/depth_hint.h"
#include "render/ray_lanes.h"
#include "render/shade_lanes.h"
#include "shading/ads.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <cfloat>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <memory>
#include <thread>
#include <utility>
#include <vector>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace adsx {

namespace {

// ---------------------------------------------------------------------------------
// The scene, prepared once: transforms inverted, lights normalised, and every
// light × material colour product the kernel needs multiplied out.

struct PreparedObject {
  Transform world_from_object;
  Transform object_from_world;
  Torus torus;
  std::shared_ptr<const MeshAccel> mesh;  // null: the analytic torus
  int material = 0;
  double world_size = 0.0;  // bounding radius in world units, for offsets
  Vec3 world_centre{0.0};   // centre of the bounding sphere in world space
  // Squared radius of a world-space sphere that contains the object with a margin of
  // 1e-9 of its size: the torus touches its bounding sphere along the outer equator,
  // so the cull must never reject a ray that grazes the surface there.
  double cull_radius_squared = 0.0;
  // The cull sphere seen from the eye, for tile_misses_everything: the direction to its
  // centre and its angular radius; eye_near_cull when the eye is (nearly) inside it.
  Vec3 eye_to_centre{0.0};
  double cull_angle = 0.0;
  bool eye_near_cull = true;
};

struct PreparedLight {
  LightType type = LightType::directional;
  Vec3 to_light{0.0};    // directional: unit vector towards the light
  Vec3 position{0.0};    // positional and spot
  Vec3 spot_axis{0.0};   // unit, the direction the spot points
  double cos_cutoff = 0.0;
  double exponent = 0.0;
  Attenuation attenuation;
};

struct PreparedMaterial {
  Rgb ambient{0.0};                  // (global_ambient + Σ La) ⊙ Ka
  std::vector<Rgb> diffuse_by_light;   // Ld ⊙ Kd per light
  std::vector<Rgb> specular_by_light;  // Ls ⊙ Ks per light
  double shininess = 0.0;
  std::vector<LaneLight> lane_lights;  // the lights with these colours, for shade_lanes
};

struct Prepared {
  PinholeCamera camera;
  std::vector<PreparedObject> objects;
  std::vector<PreparedLight> lights;
  std::vector<PreparedMaterial> materials;
  std::vector<SampleOffset> offsets;
  HighlightModel highlight = HighlightModel::phong;
  bool extra_channels = false;
  TorusSolver solver = TorusSolver::robust;
  bool gouraud = false;
  bool coherent = true;  // neighbouring hits start the robust solver's coherent path
  TorusPacketFunction packet = nullptr;  // the coherent path, 16 samples at a time
  TorusOccludesPacketFunction occludes_packet = nullptr;  // shadow rays, 8 at a time
  bool skip_empty_tiles = true;
  bool lane_shading = true;
};

// An upper bound of |M v| / |v| for the linear part of m: the largest column length
// when the columns are orthogonal (every translate · rotate · scale), else the
// Frobenius norm. It sizes the world-space bounding sphere, so it must never be low.
double largest_stretch(const Transform& m) {
  const glm::dmat4& a = m.matrix();
  const Vec3 c0(a[0]), c1(a[1]), c2(a[2]);
  const double l0 = glm::length(c0), l1 = glm::length(c1), l2 = glm::length(c2);
  const double tolerance = 1e-12 * (l0 * l1 + l1 * l2 + l0 * l2);
  const bool orthogonal = std::fabs(glm::dot(c0, c1)) <= tolerance &&
                          std::fabs(glm::dot(c1, c2)) <= tolerance &&
                          std::fabs(glm::dot(c0, c2)) <= tolerance;
  return orthogonal ? std::max({l0, l1, l2}) * (1.0 + 1e-12)
                    : std::sqrt(l0 * l0 + l1 * l1 + l2 * l2);
}

Prepared prepare(const Scene& scene, const RenderOptions& options) {
  Prepared prep;
  prep.camera = PinholeCamera(scene.camera, scene.image.width, scene.image.height);
  const int spp = options.samples_per_pixel > 0 ? options.samples_per_pixel
                                                : scene.image.samples_per_pixel;
  prep.offsets = sample_offsets(spp, scene.image.sample_pattern);
  prep.highlight = scene.specular_model == SpecularModel::phong ? HighlightModel::phong
                                                                : HighlightModel::blinn_phong;
  prep.extra_channels = options.extra_channels;
  prep.solver = options.solver;
  prep.gouraud = scene.interpolation == Interpolation::gouraud;
  prep.coherent = options.coherent_primary_rays && options.solver == TorusSolver::robust;
  prep.skip_empty_tiles = options.skip_empty_tiles;
  prep.lane_shading = options.lane_shading;
  prep.packet = torus_packet_function(options.packet_variant);
  if (!prep.packet) prep.packet = &intersect_torus_near_packet;
  prep.occludes_packet = torus_occludes_packet_function(options.packet_variant);
  if (!prep.occludes_packet) prep.occludes_packet = &torus_occludes_packet;

  for (const TorusObject& obj : scene.objects) {
    PreparedObject p;
    p.world_from_object = obj.world_from_object;
    p.object_from_world = obj.world_from_object.inverse();
    p.torus = Torus{obj.major_radius, obj.minor_radius};
    if (obj.tessellation)
      p.mesh = std::make_shared<const MeshAccel>(make_torus_mesh(
          obj.major_radius, obj.minor_radius, obj.tessellation->rings, obj.tessellation->sides));
    p.material = obj.material;
    p.world_size = torus_bounding_radius(p.torus) * largest_stretch(p.world_from_object);
    p.world_centre = p.world_from_object.apply_point(Vec3(0.0));
    const double cull_radius = p.world_size * (1.0 + 1e-9);
    p.cull_radius_squared = cull_radius * cull_radius;
    p.eye_to_centre = p.world_centre - prep.camera.eye;
    const double distance = glm::length(p.eye_to_centre);
    const double radius = std::sqrt(p.cull_radius_squared);
    p.eye_near_cull = !(distance > radius * (1.0 + 1e-6));
    if (!p.eye_near_cull) p.cull_angle = std::asin(radius / distance);
    prep.objects.push_back(std::move(p));
  }

  Rgb ambient_light = scene.global_ambient;
  for (const Light& light : scene.lights) {
    ambient_light += light.ambient;
    PreparedLight p;
    p.type = light.type;
    if (light.type == LightType::directional) p.to_light = -glm::normalize(light.direction);
    p.position = light.position;
    if (light.type == LightType::spot) {
      p.spot_axis = glm::normalize(light.direction);
      p.cos_cutoff = spot_cos_cutoff(light.cutoff_deg);
      p.exponent = light.exponent;
    }
    p.attenuation = light.attenuation;
    prep.lights.push_back(p);
  }
  for (const Material& m : scene.materials) {
    PreparedMaterial p;
    p.ambient = mul(ambient_light, m.ambient);
    for (const Light& light : scene.lights) {
      p.diffuse_by_light.push_back(mul(light.diffuse, m.diffuse));
      p.specular_by_light.push_back(mul(light.specular, m.specular));
    }
    p.shininess = m.shininess;
    for (std::size_t i = 0; i < prep.lights.size(); ++i) {
      const PreparedLight& light = prep.lights[i];
      LaneLight lane;
      lane.directional = light.type == LightType::directional;
      lane.spot = light.type == LightType::spot;
      lane.to_light = light.to_light;
      lane.position = light.position;
      lane.spot_axis = light.spot_axis;
      lane.cos_cutoff = light.cos_cutoff;
      lane.exponent = light.exponent;
      lane.constant = light.attenuation.constant;
      lane.linear = light.attenuation.linear;
      lane.quadratic = light.attenuation.quadratic;
      lane.diffuse = p.diffuse_by_light[i];
      lane.specular = p.specular_by_light[i];
      p.lane_lights.push_back(lane);
    }
    prep.materials.push_back(std::move(p));
  }
  return prep;
}

// ---------------------------------------------------------------------------------
// Intersection: the cheap hit test, nearest object per camera sample.

struct SampleHit {
  int object = -1;  // -1: the sample missed everything
  double t = 0.0;   // world distance along the unit camera ray
  Vec3 p_object{0.0};
  MeshHit mesh_hit;
};

// True when the unit-direction ray cannot come within the object's cull sphere before
// `nearest`: a few multiplies instead of a transform and a solve.
bool culled(const PreparedObject& obj, const Ray& ray, double nearest) {
  const Vec3 oc = ray.origin - obj.world_centre;
  const double b = glm::dot(oc, ray.dir);
  const double c = glm::dot(oc, oc) - obj.cull_radius_squared;
  if (c <= 0.0) return false;  // the origin is inside the sphere
  const double disc = b * b - c;
  if (b >= 0.0 || disc < 0.0) return true;  // pointing away, or passing by
  if (nearest == infinity) return false;    // nothing nearer yet: no need for the entry
  return -b - std::sqrt(disc) > nearest;   // enters only behind a nearer hit
}

// The mesh object k, if the local ray hits it before `nearest`.
void intersect_mesh(const PreparedObject& obj, int k, const Ray& local, double& nearest,
                    SampleHit& hit) {
  if (auto h = obj.mesh->intersect(local, 0.0, nearest)) {
    nearest = h->t;
    hit.object = k;
    hit.mesh_hit = *h;
    hit.p_object = local.at(h->t);
  }
}

// `near` is a neighbouring sample's hit (or null): for the analytic torus it hit, its
// depth starts the coherent path of intersect_torus_near. Returns whether that path
// answered, for the statistics.
bool intersect_sample(const Prepared& prep, const Ray& ray, const SampleHit* near, SampleHit& hit) {
  hit.object = -1;
  bool coherent = false;
  double nearest = infinity;
  for (std::size_t k = 0; k < prep.objects.size(); ++k) {
    const PreparedObject& obj = prep.objects[k];
    if (culled(obj, ray, nearest)) continue;
    // The object-space ray keeps t: dir is transformed without renormalising.
    const Ray local = obj.object_from_world.apply(ray);
    if (obj.mesh) {
      intersect_mesh(obj, static_cast<int>(k), local, nearest, hit);
    } else {
      const bool hinted = prep.coherent && near && near->object == static_cast<int>(k);
      TorusSolveInfo info;
      const std::optional<double> t =
          hinted ? intersect_torus_near(obj.torus, local, 0.0, nearest, near->t, &info)
                 : intersect_torus(obj.torus, local, 0.0, nearest, prep.solver);
      coherent = coherent || info.used_hint;
      if (t) {
        nearest = *t;
        hit.object = static_cast<int>(k);
        hit.p_object = local.at(*t);
      }
    }
  }
  hit.t = nearest;
  return coherent;
}

// The answered samples a group takes its coherent-path starts from: for lane i,
// nearest[i · lane_stride], and `rows` - 1 more behind it, each row_stride further back.
struct Neighbours {
  const SampleHit* nearest;
  std::size_t lane_stride, row_stride;
  int rows;  // 1 to 3
};

// The coherent path's start for lane i (depth_hint.h): NaN when its nearest neighbour
// missed this object; a farther one that missed shortens the line.
double depth_hint(const Neighbours& from, int lane, int object) {
  const SampleHit* near = from.nearest + lane * from.lane_stride;
  double t[3];
  int count = 0;
  for (; count < from.rows; ++count) {
    const SampleHit& earlier = near[-static_cast<std::ptrdiff_t>(count * from.row_stride)];
    if (earlier.object != object) break;
    t[count] = earlier.t;
  }
  return continued_depth(t, count);
}

// Up to 16 camera samples at once (all from the eye), hinted from `from`: the answers
// of intersect_sample, bit for bit, with each analytic torus culled, moved to object
// space (ray_lanes.h) and solved as one SIMD packet (geometry/torus_packet.h). Only
// for the coherent path. Returns how many samples the coherent path answered.
int intersect_samples(const Prepared& prep, const Ray* rays, const Neighbours& from, int n,
                      SampleHit* hits) {
  double nearest[ray_lanes];
  double dir[3][ray_lanes];
  for (int i = 0; i < ray_lanes; ++i) {
    const Ray& ray = rays[i < n ? i : 0];  // spare lanes repeat a real ray
    for (int axis = 0; axis < 3; ++axis) dir[axis][i] = ray.dir[axis];
    nearest[i] = infinity;
    if (i < n) hits[i].object = -1;
  }
  const Vec3& eye = rays[0].origin;
  const unsigned lanes = (1u << n) - 1u;
  unsigned coherent = 0;
  for (std::size_t k = 0; k < prep.objects.size(); ++k) {
    const PreparedObject& obj = prep.objects[k];
    const int index = static_cast<int>(k);
    if (obj.mesh) {
      for (int i = 0; i < n; ++i)
        if (!culled(obj, rays[i], nearest[i]))
          intersect_mesh(obj, index, obj.object_from_world.apply(rays[i]), nearest[i], hits[i]);
      continue;
    }
    const Vec3 oc = eye - obj.world_centre;
    TorusRayPacket packet;  // every field is set below (zeroing it first cost ~2% of a render)
    packet.active = lanes & reaching_lanes(&oc.x, glm::dot(oc, oc) - obj.cull_radius_squared,
                                           dir, nearest);
    if (packet.active == 0) continue;
    apply_vector_lanes(obj.object_from_world.matrix(), dir, packet.dir);
    const Vec3 origin = obj.object_from_world.apply_point(eye);
    for (int i = 0; i < ray_lanes; ++i) {
      for (int axis = 0; axis < 3; ++axis) packet.origin[axis][i] = origin[axis];
      packet.t_max[i] = nearest[i];
      packet.t_hint[i] = depth_hint(from, i < n ? i : 0, index);
    }
    TorusPacketResult result;
    prep.packet(obj.torus, packet, 0.0, result);
    coherent |= result.coherent;
    for (int i = 0; i < n; ++i)
      if (result.hit & (1u << i)) {
        const double t = result.t[i];
        nearest[i] = t;
        hits[i].object = index;
        // Ray::at of the object-space ray.
        hits[i].p_object = Vec3(origin.x + t * packet.dir[0][i], origin.y + t * packet.dir[1][i],
                                origin.z + t * packet.dir[2][i]);
      }
  }
  for (int i = 0; i < n; ++i) hits[i].t = nearest[i];
  // The 16 bits counted in place: the baseline x86-64 build has no POPCNT, and
  // __builtin_popcount became a libgcc call.
  static_assert(torus_packet_lanes <= 16, "counts 16 bits");
  coherent = coherent - ((coherent >> 1) & 0x5555u);
  coherent = (coherent & 0x3333u) + ((coherent >> 2) & 0x3333u);
  coherent = (coherent + (coherent >> 4)) & 0x0F0Fu;
  return static_cast<int>((coherent + (coherent >> 8)) & 0x1Fu);
}

// The camera rays of one tile row, 16 at a time (ray_lanes.h): ray_through's bits.
void camera_row(const Prepared& prep, int x0, int x1, int y, Ray* rays) {
  const std::size_t spp = prep.offsets.size();
  const std::size_t count = static_cast<std::size_t>(x1 - x0) * spp;
  for (std::size_t j = 0; j < count; j += ray_lanes) {
    double px[ray_lanes], py[ray_lanes], dir[3][ray_lanes];
    for (int i = 0; i < ray_lanes; ++i) {
      const std::size_t sample = std::min(j + i, count - 1);  // spare lanes repeat one
      // One sample per pixel: no integer divisions by spp, two per lane otherwise.
      const std::size_t pixel = spp == 1 ? sample : sample / spp;
      const SampleOffset& o = prep.offsets[spp == 1 ? 0 : sample % spp];
      px[i] = x0 + static_cast<int>(pixel) + 0.5 + o.dx;
      py[i] = y + 0.5 + o.dy;
    }
    camera_directions(prep.camera, px, py, dir);
    for (std::size_t i = 0; i < ray_lanes && j + i < count; ++i)
      rays[j + i] = Ray{prep.camera.eye, Vec3(dir[0][i], dir[1][i], dir[2][i])};
  }
}

// ---------------------------------------------------------------------------------
// Shading: the full interaction and the ADS terms, specialised on the effect set.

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

unsigned kernel_flags(const Effects& e, HighlightModel highlight) {
  return (e.ambient ? k_ambient : 0u) | (e.diffuse ? k_diffuse : 0u) |
         (e.specular ? k_specular : 0u) | (e.attenuation ? k_attenuation : 0u) |
         (e.spot ? k_spot : 0u) | (e.shadows ? k_shadows : 0u) |
         (highlight == HighlightModel::blinn_phong ? k_blinn : 0u);
}

struct ShadedSample {
  AdsTerms terms;
  Vec3 normal{0.0};  // world, facing the viewer
  double depth = 0.0;
};

// Is the segment from p (on object `self`) towards the light blocked? The origin is
// pushed off the surface along the facing normal by more than the error of p, so the
// surface the point lies on is never found again at t ≈ 0 (no acne); anything farther
// than that offset blocks (no leaks).
bool occluded(const Prepared& prep, const Vec3& p, const Vec3& n, const Vec3& l,
              double t_max, double offset, std::int64_t& shadow_rays) {
  ++shadow_rays;
  const Ray ray{p + offset * n, l};
  for (const PreparedObject& obj : prep.objects) {
    const Ray local = obj.object_from_world.apply(ray);
    if (obj.mesh ? obj.mesh->occluded(local, 0.0, t_max)
                 : torus_occludes(obj.torus, local, 0.0, t_max))
      return true;
  }
  return false;
}

// The light loop of the model at one point p with facing normal n, seen from direction
// v; adds into terms.diffuse and terms.specular.
template <unsigned F>
void add_lights(const Prepared& prep, const PreparedMaterial& mat, const Vec3& p, const Vec3& n,
                const Vec3& v, double offset, AdsTerms& terms, std::int64_t& shadow_rays) {
  for (std::size_t i = 0; i < prep.lights.size(); ++i) {
    const PreparedLight& light = prep.lights[i];
    Vec3 l = light.to_light;
    double distance = infinity;
    double factor = 1.0;  // f = attenuation · spot · visibility
    if (light.type != LightType::directional) {
      const Vec3 to_light = light.position - p;
      distance = glm::length(to_light);
      if (!(distance > 0.0)) continue;  // light at the point: no direction, no light
      l = to_light / distance;
    }
    const double n_dot_l = glm::dot(n, l);
    if (!(n_dot_l > 0.0)) continue;
    if constexpr ((F & k_attenuation) != 0) {
      if (light.type != LightType::directional)
        factor = distance_attenuation(light.attenuation.constant, light.attenuation.linear,
                                      light.attenuation.quadratic, distance);
    }
    if constexpr ((F & k_spot) != 0) {
      if (light.type == LightType::spot) {
        factor *= spot_factor(-glm::dot(l, light.spot_axis), light.cos_cutoff, light.exponent);
        if (factor == 0.0) continue;
      }
    }
    if constexpr ((F & k_shadows) != 0) {
      if (occluded(prep, p, n, l, distance, offset, shadow_rays)) continue;
    }
    if constexpr ((F & k_diffuse) != 0) terms.diffuse += (factor * n_dot_l) * mat.diffuse_by_light[i];
    if constexpr ((F & k_specular) != 0) {
      constexpr HighlightModel model =
          (F & k_blinn) != 0 ? HighlightModel::blinn_phong : HighlightModel::phong;
      const double c = highlight_cosine(model, n, l, v);
      terms.specular += (factor * highlight_power(c, mat.shininess)) * mat.specular_by_light[i];
    }
  }
}

// Gouraud shading of a mesh hit: the light loop at the triangle's three vertices (each
// with its own vertex normal, facing the eye), interpolated with the hit's barycentrics.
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
    if (glm::dot(n, v) < 0.0) n = -n;
    AdsTerms at_vertex;
    add_lights<F>(prep, mat, p, n, v, offset, at_vertex, shadow_rays);
    terms.diffuse += weight[k] * at_vertex.diffuse;
    terms.specular += weight[k] * at_vertex.specular;
  }
}

// How far shadow rays start off the surface: 1e-9 of the object's size covers the
// solver's depth error with a wide margin; the second part covers rounding in p for far
// cameras, whose coordinates are large compared with the object.
double shadow_offset(const PreparedObject& obj, const Ray& ray, const SampleHit& hit) {
  return 1e-9 * obj.world_size + 64.0 * DBL_EPSILON * (glm::length(ray.origin) + hit.t);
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

  // The full interaction: object-space normal, to world, then facing the viewer.
  const Vec3 n_object = obj.mesh ? obj.mesh->shading_normal(hit.mesh_hit)
                                 : torus_normal(obj.torus, hit.p_object);
  Vec3 n = glm::normalize(obj.world_from_object.apply_normal(n_object));
  const Vec3 v = -ray.dir;
  if (glm::dot(n, v) < 0.0) n = -n;
  out.normal = n;
  if constexpr (!needs_lights) return;

  const double offset = shadow_offset(obj, ray, hit);
  if (prep.gouraud && obj.mesh)
    add_lights_gouraud<F>(prep, obj, mat, ray, hit.mesh_hit, offset, out.terms, shadow_rays);
  else
    add_lights<F>(prep, mat, ray.at(hit.t), n, v, offset, out.terms, shadow_rays);
}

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

unsigned batch_occluded(void* context, unsigned lanes, const LaneShadowRays& in) {
  BatchShadows& b = *static_cast<BatchShadows*>(context);
  lanes &= (1u << b.n) - 1u;
  if (lanes == 0) return 0;
  // The world rays (occluded()'s p + offset · n and l), 16 lanes as a torus packet has;
  // the lanes not cast repeat the first that is.
  double origin[3][ray_lanes], dir[3][ray_lanes], t_max[ray_lanes];
  for (unsigned bits = lanes; bits != 0; bits &= bits - 1) {
    const int i = __builtin_ctz(bits);
    const std::size_t k = b.batch[i];
    const double offset = shadow_offset(b.obj, b.rays[k], b.hits[k]);
    for (int axis = 0; axis < 3; ++axis) {
      origin[axis][i] = in.p[axis][i] + offset * in.n[axis][i];
      dir[axis][i] = in.l[axis][i];
    }
    t_max[i] = in.distance[i];
    ++b.shadow_rays;
  }
  const int first = __builtin_ctz(lanes);
  for (int i = 0; i < ray_lanes; ++i) {
    if (lanes & (1u << i)) continue;
    for (int axis = 0; axis < 3; ++axis) {
      origin[axis][i] = origin[axis][first];
      dir[axis][i] = dir[axis][first];
    }
    t_max[i] = t_max[first];
  }
  unsigned blocked = 0;
  for (const PreparedObject& obj : b.prep.objects) {
    const unsigned open = lanes & ~blocked;
    if (open == 0) break;
    if (obj.mesh) {
      for (unsigned bits = open; bits != 0; bits &= bits - 1) {
        const int i = __builtin_ctz(bits);
        const Ray world{Vec3(origin[0][i], origin[1][i], origin[2][i]),
                        Vec3(dir[0][i], dir[1][i], dir[2][i])};
        if (obj.mesh->occluded(obj.object_from_world.apply(world), 0.0, t_max[i])) blocked |= 1u << i;
      }
      continue;
    }
    TorusRayPacket packet;
    apply_point_lanes(obj.object_from_world.matrix(), origin, packet.origin);
    apply_vector_lanes(obj.object_from_world.matrix(), dir, packet.dir);
    std::copy(t_max, t_max + ray_lanes, packet.t_max);
    std::fill(packet.t_hint, packet.t_hint + ray_lanes, 0.0);  // not read
    packet.active = open;
    blocked |= b.prep.occludes_packet(obj.torus, packet, 0.0);
  }
  return blocked;
}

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
  shading.lights = mat.lane_lights.data();
  shading.light_count = static_cast<int>(mat.lane_lights.size());
  shading.shininess = mat.shininess;
  shading.diffuse = (F & k_diffuse) != 0;
  shading.specular = (F & k_specular) != 0;
  shading.attenuation = (F & k_attenuation) != 0;
  shading.spot = (F & k_spot) != 0;
  shading.blinn = (F & k_blinn) != 0;
  shading.lights_needed = (F & (k_diffuse | k_specular)) != 0;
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

// ---------------------------------------------------------------------------------
// Tiles: intersect every sample of the tile, shade the hits, then average into the
// image. Each phase is timed per tile.

constexpr int tile_size = 16;
// In a tile's first row the samples have no row above; a group of this many takes its
// hints from the answer just before it (render_tile).
constexpr std::size_t first_row_group = 8;

// Doubles become float32 once per channel; values beyond the float range saturate at
// the largest float so that the canonical image never holds inf (docs/model.md).
float to_float(double value) {
  // std::clamp(value, -FLT_MAX, FLT_MAX), NaN included: below = largest < value ?
  // largest : value, then -largest > below ? -largest : below. SSE2's min and max are
  // exactly these (GCC turns the ternaries into two branches).
  constexpr double largest = FLT_MAX;
#if defined(__SSE2__)
  const __m128d below = _mm_min_sd(_mm_set_sd(largest), _mm_set_sd(value));
  return static_cast<float>(_mm_cvtsd_f64(_mm_max_sd(_mm_set_sd(-largest), below)));
#else
  const double below = largest < value ? largest : value;
  return static_cast<float>(-largest > below ? -largest : below);
#endif
}

struct ThreadTotals {
  std::int64_t primary_rays = 0, hits = 0, shadow_rays = 0, coherent = 0, in_empty_tiles = 0;
  double intersect = 0.0, shade = 0.0, output = 0.0;
};

// Where each channel lies in a pixel of render()'s image: canonical_channels(), then
// canonical_optional_channels() (image/image.h); render() checks the names.
namespace channel {
constexpr int r = 0, a = 3, ambient = 4, diffuse = 7, specular = 10;  // .R of each triple
constexpr int normal = 13, depth = 16, id = 17;                        // the optional ones
constexpr int count = 13, count_extra = 18;
}  // namespace channel

// Angle between two vectors, accurate near 0 (acos of a dot product is not).
double angle_between(const Vec3& a, const Vec3& b) {
  return std::atan2(glm::length(glm::cross(a, b)), glm::dot(a, b));
}

// True when no camera ray through the raster rectangle [x0, x1] × [y0, y1] comes near
// any object's cull sphere, so that every sample would be culled: the tile keeps the
// zeros the image starts with. The rays form a pyramid, bounded by the cone around
// its centre ray through the farthest corner; a ray meets a sphere seen from outside
// only within the sphere's angular radius of its centre. 1e-6 rad covers the rounding
// of atan2 and of the directions (~1e-15) many times over.
bool tile_misses_everything(const Prepared& prep, int x0, int y0, int x1, int y1) {
  constexpr double angle_margin = 1e-6;
  const PinholeCamera& cam = prep.camera;
  const auto direction = [&](double px, double py) {
    const double ndc_x = px / cam.width * 2.0 - 1.0, ndc_y = 1.0 - py / cam.height * 2.0;
    return cam.forward + (ndc_x * cam.half_width) * cam.right + (ndc_y * cam.half_height) * cam.true_up;
  };
  const Vec3 axis = direction(0.5 * (x0 + x1), 0.5 * (y0 + y1));
  double cone = 0.0;
  for (const double px : {double(x0), double(x1)})
    for (const double py : {double(y0), double(y1)})
      cone = std::max(cone, angle_between(axis, direction(px, py)));
  for (const PreparedObject& obj : prep.objects) {
    if (obj.eye_near_cull) return false;
    if (!(angle_between(axis, obj.eye_to_centre) > cone + obj.cull_angle + angle_margin))
      return false;
  }
  return true;
}

// Copies n floats to dst; where dst is 16-byte aligned and n a multiple of 4, with
// streaming stores. Those do not first read the lines they write, and the core runs on
// while the lines drain to memory: the canonical image (~54 MB at 1024²) is far larger
// than the caches, and writing it with ordinary stores cost ~1 ms more of a 25 ms
// render (docs/performance.md). Streaming stores are weakly ordered; each render thread
// fences when it is done (store_fence).
void store_floats(float* dst, const float* src, std::size_t n) {
#if defined(__SSE2__)
  if (reinterpret_cast<std::uintptr_t>(dst) % 16 == 0 && n % 4 == 0) {
    for (std::size_t k = 0; k < n; k += 4) _mm_stream_ps(dst + k, _mm_loadu_ps(src + k));
    return;
  }
#endif
  std::memcpy(dst, src, n * sizeof(float));
}

void store_fence() {
#if defined(__SSE2__)
  _mm_sfence();
#endif
}

// The optional channels of a pixel, from its first covered sample.
void extra_channels(const SampleHit& hit, const ShadedSample& shaded, float* pixel) {
  for (int c = 0; c < 3; ++c) pixel[channel::normal + c] = static_cast<float>(shaded.normal[c]);
  pixel[channel::depth] = static_cast<float>(shaded.depth);
  pixel[channel::id] = static_cast<float>(hit.object + 1);
}

#if defined(__SSE2__)
// The 13 floats of a pixel that its one sample covers, from the sample's terms in
// memory, two doubles at a time: the same sums as write_tile_rows' loop (0 + each term,
// then (ambient + diffuse) + specular), with to_float's clamp and rounding
// (MINPD, MAXPD and CVTPD2PS decide and round per value as their scalar forms).
void one_sample_pixel(const AdsTerms& terms, float* pixel) {
  static_assert(sizeof(AdsTerms) == 9 * sizeof(double), "ambient, diffuse, specular: 9 doubles");
  const double* term = &terms.ambient[0];
  const __m128d zero = _mm_setzero_pd(), high = _mm_set1_pd(FLT_MAX), low = _mm_set1_pd(-FLT_MAX);
  const auto to_floats = [&](__m128d v) { return _mm_cvtpd_ps(_mm_max_pd(low, _mm_min_pd(high, v))); };
  const auto pair = [&](int k) { return _mm_add_pd(zero, _mm_loadu_pd(term + k)); };
  const auto single = [&](int k) { return _mm_add_sd(zero, _mm_load_sd(term + k)); };
  for (int k = 0; k < 8; k += 2)
    _mm_storel_pi(reinterpret_cast<__m64*>(pixel + channel::ambient + k), to_floats(pair(k)));
  pixel[channel::ambient + 8] = _mm_cvtss_f32(to_floats(single(8)));
  const __m128d combined01 = _mm_add_pd(_mm_add_pd(pair(0), pair(3)), pair(6));
  const __m128d combined2 = _mm_add_sd(_mm_add_sd(single(2), single(5)), single(8));
  _mm_storel_pi(reinterpret_cast<__m64*>(pixel + channel::r), to_floats(combined01));
  pixel[channel::r + 2] = _mm_cvtss_f32(to_floats(combined2));
  pixel[channel::a] = 1.0f;
}
#endif

// The image render() writes into, and whether its pixels start as zeros (else they hold
// an earlier image's values: PixelBuffer::for_overwrite).
struct Target {
  Image& image;
  bool zeroed;
};

// Zeros into the tile's rows of the image; for a target that does not start as zeros.
void store_zero_rows(int x0, int y0, int x1, int y1, Image& image) {
  alignas(64) static const float zeros[tile_size * channel::count_extra] = {};
  const std::size_t row_floats = static_cast<std::size_t>(x1 - x0) * image.channels.size();
  for (int y = y0; y < y1; ++y) store_floats(&image.at(x0, y, 0), zeros, row_floats);
}

// Averages each pixel's samples into the image, a tile row at a time: the row is built
// on the stack, then stored whole. Rows that no sample covers are stored only when the
// image does not start as zeros. OneSample: spp is 1, the same sums with the loop
// unrolled away.
template <bool OneSample>
void write_tile_rows(const Prepared& prep, const SampleHit* hits, const ShadedSample* shaded,
                     int x0, int y0, int x1, int y1, const Target& target) {
  const std::size_t spp = OneSample ? 1 : prep.offsets.size();
  const double inv_spp = OneSample ? 1.0 : 1.0 / static_cast<double>(spp);
  const bool extra = prep.extra_channels;
  const std::size_t stride = extra ? channel::count_extra : channel::count;
  const std::size_t row_floats = static_cast<std::size_t>(x1 - x0) * stride;
  alignas(64) float row[tile_size * channel::count_extra];
  std::size_t s = 0;
  for (int y = y0; y < y1; ++y) {
    std::fill(row, row + row_floats, 0.0f);
    bool any_covered = false;
    for (float* pixel = row; pixel < row + row_floats; pixel += stride) {
#if defined(__SSE2__)
      if constexpr (OneSample) {
        const std::size_t sample = s++;
        if (hits[sample].object < 0) continue;
        any_covered = true;
        one_sample_pixel(shaded[sample].terms, pixel);
        if (extra) extra_channels(hits[sample], shaded[sample], pixel);
        continue;
      }
#endif
      AdsTerms sum;
      int covered = 0;
      std::size_t first = 0;  // the first covered sample
      for (std::size_t k = 0; k < spp; ++k, ++s) {
        if (hits[s].object < 0) continue;
        if (covered++ == 0) first = s;
        sum.ambient += shaded[s].terms.ambient;
        sum.diffuse += shaded[s].terms.diffuse;
        sum.specular += shaded[s].terms.specular;
      }
      if (covered == 0) continue;
      any_covered = true;
      const Rgb ambient = sum.ambient * inv_spp, diffuse = sum.diffuse * inv_spp,
                specular = sum.specular * inv_spp;
      const Rgb combined = ambient + diffuse + specular;
      for (int c = 0; c < 3; ++c) {
        pixel[channel::r + c] = to_float(combined[c]);
        pixel[channel::ambient + c] = to_float(ambient[c]);
        pixel[channel::diffuse + c] = to_float(diffuse[c]);
        pixel[channel::specular + c] = to_float(specular[c]);
      }
      pixel[channel::a] = static_cast<float>(covered * inv_spp);
      if (extra) extra_channels(hits[first], shaded[first], pixel);
    }
    if (any_covered || !target.zeroed) store_floats(&target.image.at(x0, y, 0), row, row_floats);
  }
}

template <unsigned F>
void render_tile(const Prepared& prep, int x0, int y0, const Target& target,
                 std::vector<SampleHit>& hits, std::vector<ShadedSample>& shaded,
                 std::vector<Ray>& rays, ThreadTotals& totals) {
  const int x1 = std::min(x0 + tile_size, target.image.width);
  const int y1 = std::min(y0 + tile_size, target.image.height);
  const std::size_t spp = prep.offsets.size();
  const std::size_t count = static_cast<std::size_t>(x1 - x0) * (y1 - y0) * spp;
  if (prep.skip_empty_tiles && tile_misses_everything(prep, x0, y0, x1, y1)) {
    totals.primary_rays += static_cast<std::int64_t>(count);
    totals.in_empty_tiles += static_cast<std::int64_t>(count);
    if (!target.zeroed) store_zero_rows(x0, y0, x1, y1, target.image);
    return;
  }
  hits.resize(count);
  shaded.resize(count);
  rays.resize(count);

  auto start = Clock::now();
  // A sample's neighbours are the ones above it in the tile, up to three. In the tile's
  // first row the first sample has none and the others share the sample just before
  // their group (first_row_group). All lie inside the tile, so the answers do not depend
  // on the thread count.
  // Without the coherent path (another solver, or switched off) there are no hints.
  const std::size_t row = static_cast<std::size_t>(x1 - x0) * spp;
  std::size_t s = 0;
  for (int y = y0; y < y1; ++y) {
    const std::size_t row_start = s;
    camera_row(prep, x0, x1, y, &rays[s]);
    s += row;
    if (!prep.coherent) {
      for (std::size_t j = row_start; j < s; ++j) intersect_sample(prep, rays[j], nullptr, hits[j]);
    } else {
      std::size_t j = row_start;
      if (y == y0) {
        totals.coherent += intersect_sample(prep, rays[j], nullptr, hits[j]);
        ++j;
      }
      const std::size_t group = y == y0 ? first_row_group : torus_packet_lanes;
      for (; j < s; j += group) {
        const int n = static_cast<int>(std::min(group, s - j));
        const Neighbours from = y == y0 ? Neighbours{&hits[j - 1], 0, 0, 1}
                                        : Neighbours{&hits[j - row], 1, row, std::min(y - y0, 3)};
        totals.coherent += intersect_samples(prep, &rays[j], from, n, &hits[j]);
      }
    }
    for (std::size_t j = row_start; j < s; ++j) totals.hits += hits[j].object >= 0;
  }
  totals.primary_rays += static_cast<std::int64_t>(count);
  totals.intersect += seconds_since(start);

  start = Clock::now();
  shade_tile<F>(prep, rays.data(), hits.data(), count, shaded.data(), totals.shadow_rays);
  totals.shade += seconds_since(start);

  start = Clock::now();
  if (spp == 1)
    write_tile_rows<true>(prep, hits.data(), shaded.data(), x0, y0, x1, y1, target);
  else
    write_tile_rows<false>(prep, hits.data(), shaded.data(), x0, y0, x1, y1, target);
  totals.output += seconds_since(start);
}

using TileFunction = void (*)(const Prepared&, int, int, const Target&,
                              std::vector<SampleHit>&, std::vector<ShadedSample>&,
                              std::vector<Ray>&, ThreadTotals&);

template <std::size_t... I>
constexpr auto make_kernel_table(std::index_sequence<I...>) {
  return std::array<TileFunction, sizeof...(I)>{&render_tile<static_cast<unsigned>(I)>...};
}

TileFunction select_kernel(unsigned flags) {
  static constexpr auto table = make_kernel_table(std::make_index_sequence<1u << k_flag_count>{});
  return table[flags];
}

std::vector<std::string> output_channels(bool extra) {
  std::vector<std::string> names = canonical_channels();
  if (extra)
    for (const std::string& n : canonical_optional_channels()) names.push_back(n);
  return names;
}

using ShadeFunction = void (*)(const Prepared&, const Ray&, const SampleHit&, ShadedSample&,
                              std::int64_t&);

template <std::size_t... I>
constexpr auto make_shade_table(std::index_sequence<I...>) {
  return std::array<ShadeFunction, sizeof...(I)>{&shade_sample<static_cast<unsigned>(I)>...};
}

using ShadeTileFunction = void (*)(const Prepared&, const Ray*, const SampleHit*, std::size_t,
                                   ShadedSample*, std::int64_t&);

template <std::size_t... I>
constexpr auto make_shade_tile_table(std::index_sequence<I...>) {
  return std::array<ShadeTileFunction, sizeof...(I)>{&shade_tile<static_cast<unsigned>(I)>...};
}

}  // namespace

SampleProbe probe_sample(const Scene& scene, double px, double py) {
  static constexpr auto table = make_shade_table(std::make_index_sequence<1u << k_flag_count>{});
  RenderOptions options;
  options.extra_channels = true;
  const Prepared prep = prepare(scene, options);
  const Ray ray = prep.camera.ray_through(px, py);
  SampleHit hit;
  intersect_sample(prep, ray, nullptr, hit);
  SampleProbe probe;
  if (hit.object < 0) return probe;
  ShadedSample shaded;
  std::int64_t shadow_rays = 0;
  table[kernel_flags(scene.effects, prep.highlight)](prep, ray, hit, shaded, shadow_rays);
  probe.hit = true;
  probe.object = hit.object;
  probe.t = hit.t;
  probe.point = ray.at(hit.t);
  probe.normal = shaded.normal;
  probe.ambient = shaded.terms.ambient;
  probe.diffuse = shaded.terms.diffuse;
  probe.specular = shaded.terms.specular;
  return probe;
}

std::vector<SampleProbe> probe_samples(const Scene& scene, const std::vector<double>& px,
                                       const std::vector<double>& py) {
  static constexpr auto table = make_shade_tile_table(std::make_index_sequence<1u << k_flag_count>{});
  RenderOptions options;
  options.extra_channels = true;
  const Prepared prep = prepare(scene, options);
  const std::size_t n = std::min(px.size(), py.size());
  std::vector<Ray> rays(n);
  std::vector<SampleHit> hits(n);
  std::vector<ShadedSample> shaded(n);
  for (std::size_t i = 0; i < n; ++i) {
    rays[i] = prep.camera.ray_through(px[i], py[i]);
    intersect_sample(prep, rays[i], nullptr, hits[i]);
  }
  std::int64_t shadow_rays = 0;
  table[kernel_flags(scene.effects, prep.highlight)](prep, rays.data(), hits.data(), n,
                                                      shaded.data(), shadow_rays);
  std::vector<SampleProbe> probes(n);
  for (std::size_t i = 0; i < n; ++i) {
    if (hits[i].object < 0) continue;
    SampleProbe& probe = probes[i];
    probe.hit = true;
    probe.object = hits[i].object;
    probe.t = hits[i].t;
    probe.point = rays[i].at(hits[i].t);
    probe.normal = shaded[i].normal;
    probe.ambient = shaded[i].terms.ambient;
    probe.diffuse = shaded[i].terms.diffuse;
    probe.specular = shaded[i].terms.specular;
  }
  return probes;
}

Image render(const Scene& scene, const RenderOptions& options, RenderStats* stats) {
  const auto start = Clock::now();
  if (scene.objects.empty() || scene.image.width <= 0 || scene.image.height <= 0)
    throw InputError(scene.name + ": nothing to render");
  const Prepared prep = prepare(scene, options);
  const Effects effects = options.force_effects.value_or(scene.effects);
  const TileFunction kernel = select_kernel(kernel_flags(effects, prep.highlight));
  const double setup_seconds = seconds_since(start);

  // Pixels from the last image released, when it had this size: every tile then stores
  // every row, and the kernel zeroes no fresh pages (docs/performance.md).
  std::vector<std::string> channels = output_channels(options.extra_channels);
  const std::size_t floats =
      static_cast<std::size_t>(scene.image.width) * scene.image.height * channels.size();
  bool zeroed = true;
  Image image(scene.image.width, scene.image.height, std::move(channels),
              options.reuse_released_pixels ? PixelBuffer::for_overwrite(floats, &zeroed)
                                            : PixelBuffer(floats));
  const Target target{image, zeroed};
  const bool layout_holds =
      image.channel_count() == (options.extra_channels ? channel::count_extra : channel::count) &&
      image.channel_index("R") == channel::r && image.channel_index("A") == channel::a &&
      image.channel_index("ambient.R") == channel::ambient &&
      image.channel_index("diffuse.R") == channel::diffuse &&
      image.channel_index("specular.R") == channel::specular &&
      (!options.extra_channels ||
       (image.channel_index("N.X") == channel::normal && image.channel_index("Z") == channel::depth &&
        image.channel_index("id") == channel::id));
  if (!layout_holds) throw std::logic_error("render: the canonical channels moved; update `channel`");

  const int tiles_x = (image.width + tile_size - 1) / tile_size;
  const int tiles_y = (image.height + tile_size - 1) / tile_size;
  const int tile_count = tiles_x * tiles_y;
  int threads = options.threads > 0 ? options.threads
                                    : static_cast<int>(std::thread::hardware_concurrency());
  threads = std::clamp(threads, 1, std::max(1, tile_count));

  std::atomic<int> next_tile{0};
  std::vector<ThreadTotals> totals(threads);
  auto worker = [&](int index) {
    std::vector<SampleHit> hits;
    std::vector<ShadedSample> shaded;
    std::vector<Ray> rays;
    for (int tile = next_tile++; tile < tile_count; tile = next_tile++)
      kernel(prep, (tile % tiles_x) * tile_size, (tile / tiles_x) * tile_size, target, hits,
             shaded, rays, totals[index]);
    store_fence();  // this thread's streaming stores into the image, before the join
  };
  std::vector<std::thread> pool;
  for (int i = 1; i < threads; ++i) pool.emplace_back(worker, i);
  worker(0);
  for (std::thread& t : pool) t.join();

  if (stats) {
    *stats = RenderStats{};
    stats->effects = effects;
    stats->threads = threads;
    stats->reused_pixels = !zeroed;
    for (const ThreadTotals& t : totals) {
      stats->primary_rays += t.primary_rays;
      stats->hits += t.hits;
      stats->shadow_rays += t.shadow_rays;
      stats->coherent_solves += t.coherent;
      stats->rays_in_empty_tiles += t.in_empty_tiles;
      stats->seconds_intersect += t.intersect / threads;
      stats->seconds_shade += t.shade / threads;
      stats->seconds_output += t.output / threads;
    }
    stats->seconds_setup = setup_seconds;
    stats->seconds_total = seconds_since(start);
  }
  return image;
}

}  // namespace adsx
