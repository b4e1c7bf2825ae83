// The reference renderer against independent computations: the camera ray, the hit
// and the normal found another way (bracketing the implicit torus in long double, the
// silhouette from the ray's distance to the ring circle), and the ADS formula evaluated
// by hand. Also determinism across thread counts and kernel specialisation.

#include "common/scratch.h"
#include "geometry/torus_mesh.h"
#include "geometry/torus_packet.h"
#include "scene/camera.h"
#include "render/renderer.h"
#include "render/tuning.h"
#include "scene/load.h"
#include "scene/write.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cfloat>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <string>
#include <vector>

namespace adsx {
namespace {

// Same size and the same bits in every channel of every pixel (NaN-safe, unlike ==).
bool same_bits(const Image& a, const Image& b) {
  return a.pixels.size() == b.pixels.size() &&
         std::memcmp(a.pixels.data(), b.pixels.data(), a.pixels.size() * sizeof(float)) == 0;
}

using LD = long double;

struct V3 {
  LD x = 0, y = 0, z = 0;
};
V3 operator+(V3 a, V3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
V3 operator-(V3 a, V3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
V3 operator*(LD s, V3 a) { return {s * a.x, s * a.y, s * a.z}; }
LD dot(V3 a, V3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
V3 cross(V3 a, V3 b) { return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }
V3 normalized(V3 a) { return (1.0L / std::sqrt(dot(a, a))) * a; }
V3 from(const Vec3& v) { return {v.x, v.y, v.z}; }

std::vector<std::string> golden_scene_paths() {
  std::vector<std::string> paths;
  for (const auto& e : std::filesystem::directory_iterator(ADSX_SOURCE_DIR "/golden/scenes"))
    if (e.path().extension() == ".json") paths.push_back(e.path().string());
  std::sort(paths.begin(), paths.end());
  return paths;
}

// The golden scenes whose objects are all analytic tori (no tessellation).
std::vector<std::string> analytic_golden_scene_paths() {
  std::vector<std::string> paths;
  for (const std::string& path : golden_scene_paths()) {
    const Scene scene = load_scene(path);
    if (std::none_of(scene.objects.begin(), scene.objects.end(),
                     [](const TorusObject& o) { return o.tessellation.has_value(); }))
      paths.push_back(path);
  }
  return paths;
}

// --- the independent camera: RTOW-style, written out again ------------------------

struct IndependentRay {
  V3 origin, dir;
};

IndependentRay camera_ray(const Scene& s, LD px, LD py) {
  const V3 eye = from(s.camera.eye);
  const V3 w = normalized(from(s.camera.target) - eye);  // forward
  const V3 u = normalized(cross(w, from(s.camera.up)));  // right
  const V3 v = cross(u, w);                               // up
  const LD h = std::tan(static_cast<LD>(s.camera.fov_y_deg) * 3.14159265358979323846L / 360.0L);
  const LD aspect = static_cast<LD>(s.image.width) / s.image.height;
  const LD x = (2.0L * px / s.image.width - 1.0L) * h * aspect;
  const LD y = (1.0L - 2.0L * py / s.image.height) * h;
  return {eye, normalized(w + x * u + y * v)};
}

// --- the independent object transform: undo translate, Rz, Ry, Rx, scale in turn ----

V3 rotate_about(V3 p, int axis, LD deg) {
  const LD a = deg * 3.14159265358979323846L / 180.0L, c = std::cos(a), s = std::sin(a);
  if (axis == 0) return {p.x, c * p.y - s * p.z, s * p.y + c * p.z};
  if (axis == 1) return {c * p.x + s * p.z, p.y, -s * p.x + c * p.z};
  return {c * p.x - s * p.y, s * p.x + c * p.y, p.z};
}

V3 object_from_world_point(const TorusObject& o, V3 p) {
  p = p - from(o.transform.translate);
  p = rotate_about(p, 2, -o.transform.rotate_deg.z);
  p = rotate_about(p, 1, -o.transform.rotate_deg.y);
  p = rotate_about(p, 0, -o.transform.rotate_deg.x);
  return {p.x / o.transform.scale.x, p.y / o.transform.scale.y, p.z / o.transform.scale.z};
}

V3 object_from_world_vector(const TorusObject& o, V3 d) {
  const V3 t = from(o.transform.translate);
  return object_from_world_point(o, d + t) - object_from_world_point(o, t);
}

V3 world_from_object_point(const TorusObject& o, V3 p) {
  p = {p.x * o.transform.scale.x, p.y * o.transform.scale.y, p.z * o.transform.scale.z};
  p = rotate_about(p, 0, o.transform.rotate_deg.x);
  p = rotate_about(p, 1, o.transform.rotate_deg.y);
  return rotate_about(p, 2, o.transform.rotate_deg.z) + from(o.transform.translate);
}

V3 world_from_object_normal(const TorusObject& o, V3 n) {
  // Inverse transpose of R·S is R·S⁻¹: scale by 1/s, then rotate x, y, z.
  n = {n.x / o.transform.scale.x, n.y / o.transform.scale.y, n.z / o.transform.scale.z};
  n = rotate_about(n, 0, o.transform.rotate_deg.x);
  n = rotate_about(n, 1, o.transform.rotate_deg.y);
  return rotate_about(n, 2, o.transform.rotate_deg.z);
}

// --- the independent hit: bracket the implicit function along the ray -----------

LD implicit_torus(const TorusObject& o, V3 p) {
  const LD R = o.major_radius, r = o.minor_radius;
  const LD k = dot(p, p) + R * R - r * r;
  return k * k - 4.0L * R * R * (p.x * p.x + p.z * p.z);
}

// The part of the ray inside the object's bounding sphere (object space, radius R + r),
// clipped to [t_min, t_max]; false when the ray misses the sphere.
bool bounding_chord(const TorusObject& o, V3 po, V3 pd, LD& t_min, LD& t_max) {
  const LD radius = 1.001L * (o.major_radius + o.minor_radius);
  const LD a = dot(pd, pd), b = dot(po, pd), c = dot(po, po) - radius * radius;
  const LD disc = b * b - a * c;
  if (disc < 0) return false;
  t_min = std::max(t_min, (-b - std::sqrt(disc)) / a);
  t_max = std::min(t_max, (-b + std::sqrt(disc)) / a);
  return t_min < t_max;
}

// First t in (t_min, t_max) where the ray enters or leaves the torus, by a fine scan
// of the bounding-sphere chord for a sign change and bisection in long double; -1 when
// there is none.
LD first_crossing(const TorusObject& o, V3 origin, V3 dir, LD t_min, LD t_max) {
  const V3 po = object_from_world_point(o, origin), pd = object_from_world_vector(o, dir);
  auto f = [&](LD t) { return implicit_torus(o, po + t * pd); };
  if (!bounding_chord(o, po, pd, t_min, t_max)) return -1;
  constexpr int steps = 20000;
  LD a = t_min, fa = f(a);
  for (int i = 1; i <= steps; ++i) {
    const LD b = t_min + (t_max - t_min) * i / steps, fb = f(b);
    if ((fa < 0) != (fb < 0)) {
      LD lo = a, hi = b;
      for (int k = 0; k < 200; ++k) {
        const LD mid = 0.5L * (lo + hi);
        if ((f(mid) < 0) == (fa < 0)) lo = mid; else hi = mid;
      }
      return 0.5L * (lo + hi);
    }
    a = b;
    fa = fb;
  }
  return -1;
}

// The ray's distance along which the objects could be hit at all.
LD scene_extent(const Scene& s) {
  LD extent = glm::length(s.camera.eye);
  for (const TorusObject& o : s.objects)
    extent = std::max<LD>(extent, glm::length(o.transform.translate) +
                                      (o.major_radius + o.minor_radius) *
                                          std::max({std::fabs(o.transform.scale.x),
                                                    std::fabs(o.transform.scale.y),
                                                    std::fabs(o.transform.scale.z)}));
  return 3.0L * extent;
}

// Mesh tori: the nearest triangle by brute force (Möller–Trumbore in long double) and
// the normalised barycentric mix of its vertex normals, in object space.
struct MeshCrossing {
  LD t = -1;
  V3 normal;
  V3 vertex[3], vertex_normal[3];  // the triangle's, in object space
  LD weight[3] = {0, 0, 0};        // the hit's barycentrics
};

MeshCrossing first_mesh_crossing(const TorusObject& o, V3 origin, V3 dir, LD t_max) {
  const TriangleMesh mesh = make_torus_mesh(o.major_radius, o.minor_radius,
                                            o.tessellation->rings, o.tessellation->sides);
  const V3 po = object_from_world_point(o, origin), pd = object_from_world_vector(o, dir);
  MeshCrossing best;
  for (const auto& tri : mesh.triangles) {
    const V3 v0 = from(mesh.positions[tri[0]]), v1 = from(mesh.positions[tri[1]]),
             v2 = from(mesh.positions[tri[2]]);
    const V3 e1 = v1 - v0, e2 = v2 - v0, pv = cross(pd, e2);
    const LD det = dot(e1, pv);
    if (det == 0) continue;
    const V3 tv = po - v0;
    const LD u = dot(tv, pv) / det;
    const V3 qv = cross(tv, e1);
    const LD v = dot(pd, qv) / det, t = dot(e2, qv) / det;
    if (u < 0 || v < 0 || u + v > 1 || t <= 0 || t >= t_max) continue;
    if (best.t > 0 && t >= best.t) continue;
    best.t = t;
    best.normal = normalized((1 - u - v) * from(mesh.normals[tri[0]]) + u * from(mesh.normals[tri[1]]) +
                             v * from(mesh.normals[tri[2]]));
    const LD w[3] = {1 - u - v, u, v};
    for (int i = 0; i < 3; ++i) {
      best.vertex[i] = from(mesh.positions[tri[i]]);
      best.vertex_normal[i] = from(mesh.normals[tri[i]]);
      best.weight[i] = w[i];
    }
  }
  return best;
}

struct IndependentShade {
  bool hit = false;
  bool well_conditioned = false;  // far from grazing views, terminators and cone edges
  V3 ambient, diffuse, specular;
};

// The light loop of the model at p (normal n facing the viewer, v towards the eye),
// added into out.diffuse and out.specular; clears `conditioned` near a terminator or a
// cone edge.
void add_lights_by_hand(const Scene& s, const Material& m, V3 p, V3 n, V3 v, LD far, IndependentShade& out,
                        bool& conditioned) {
  for (const Light& light : s.lights) {
    V3 l;
    LD d = far;
    if (light.type == LightType::directional) {
      l = normalized((-1.0L) * from(light.direction));
    } else {
      const V3 to_light = from(light.position) - p;
      d = std::sqrt(dot(to_light, to_light));
      l = (1.0L / d) * to_light;
    }
    const LD n_dot_l = dot(n, l);
    if (std::fabs(n_dot_l) < 0.05L) conditioned = false;
    if (n_dot_l <= 0) continue;
    LD f = 1;
    if (light.type != LightType::directional)
      f = 1.0L / (light.attenuation.constant + light.attenuation.linear * d +
                  light.attenuation.quadratic * d * d);
    if (light.type == LightType::spot) {
      const LD cos_theta = -dot(l, normalized(from(light.direction)));
      const LD cos_cut = std::cos(static_cast<LD>(light.cutoff_deg) * 3.14159265358979323846L / 180);
      if (std::fabs(cos_theta - cos_cut) < 1e-3L) conditioned = false;
      f *= cos_theta >= cos_cut ? std::pow(cos_theta, static_cast<LD>(light.exponent)) : 0.0L;
    }
    if (s.effects.shadows) {
      for (const TorusObject& blocker : s.objects)
        if (first_crossing(blocker, p + 1e-7L * n, l, 0.0L, d) > 0) f = 0;
    }
    if (s.effects.diffuse) {
      const V3 ld = from(light.diffuse), kd = from(m.diffuse);
      out.diffuse = out.diffuse + (f * n_dot_l) * V3{ld.x * kd.x, ld.y * kd.y, ld.z * kd.z};
    }
    if (s.effects.specular) {
      LD c;
      if (s.specular_model == SpecularModel::phong) {
        c = dot((2.0L * n_dot_l) * n - l, v);
      } else {
        c = dot(n, normalized(l + v));
      }
      c = std::clamp(c, 0.0L, 1.0L);
      const V3 ls = from(light.specular), ks = from(m.specular);
      out.specular = out.specular + (f * std::pow(c, static_cast<LD>(m.shininess))) *
                                        V3{ls.x * ks.x, ls.y * ks.y, ls.z * ks.z};
    }
  }
}

IndependentShade shade_by_hand(const Scene& s, LD px, LD py) {
  IndependentShade out;
  const IndependentRay ray = camera_ray(s, px, py);
  const LD far = scene_extent(s);
  int hit_object = -1;
  LD t_hit = far;
  MeshCrossing mesh;
  for (std::size_t k = 0; k < s.objects.size(); ++k) {
    if (s.objects[k].tessellation) {
      const MeshCrossing m = first_mesh_crossing(s.objects[k], ray.origin, ray.dir, t_hit);
      if (m.t > 0) {
        t_hit = m.t;
        hit_object = static_cast<int>(k);
        mesh = m;
      }
      continue;
    }
    const LD t = first_crossing(s.objects[k], ray.origin, ray.dir, 0.0L, t_hit);
    if (t > 0) {
      t_hit = t;
      hit_object = static_cast<int>(k);
    }
  }
  if (hit_object < 0) return out;
  out.hit = true;
  const TorusObject& o = s.objects[hit_object];
  const Material& m = s.materials[o.material];
  const V3 p = ray.origin + t_hit * ray.dir;
  // Normal: the gradient of the implicit function, in object space, then to world.
  const V3 q = object_from_world_point(o, p);
  const LD R = o.major_radius, r = o.minor_radius;
  const LD k = dot(q, q) + R * R - r * r;
  const V3 grad = o.tessellation ? mesh.normal
                                  : V3{4 * k * q.x - 8 * R * R * q.x, 4 * k * q.y,
                                       4 * k * q.z - 8 * R * R * q.z};
  V3 n = normalized(world_from_object_normal(o, grad));
  const V3 v = (-1.0L) * ray.dir;
  if (dot(n, v) < 0) n = (-1.0L) * n;
  bool conditioned = dot(n, v) > 0.05L;

  V3 ambient_light = from(s.global_ambient);
  for (const Light& light : s.lights) ambient_light = ambient_light + from(light.ambient);
  if (s.effects.ambient)
    out.ambient = {ambient_light.x * m.ambient.x, ambient_light.y * m.ambient.y,
                   ambient_light.z * m.ambient.z};
  if (s.interpolation == Interpolation::gouraud && o.tessellation) {
    // The light loop at the triangle's vertices (each normal facing the eye from its
    // vertex), mixed with the hit's barycentrics.
    for (int i = 0; i < 3; ++i) {
      const V3 pv = world_from_object_point(o, mesh.vertex[i]);
      const V3 vv = normalized(ray.origin - pv);
      V3 nv = normalized(world_from_object_normal(o, mesh.vertex_normal[i]));
      if (dot(nv, vv) < 0) nv = (-1.0L) * nv;
      IndependentShade at_vertex;
      add_lights_by_hand(s, m, pv, nv, vv, far, at_vertex, conditioned);
      out.diffuse = out.diffuse + mesh.weight[i] * at_vertex.diffuse;
      out.specular = out.specular + mesh.weight[i] * at_vertex.specular;
    }
  } else {
    add_lights_by_hand(s, m, p, n, v, far, out, conditioned);
  }
  out.well_conditioned = conditioned;
  return out;
}

bool close_relative(double value, LD expected, double rel) {
  return std::fabs(value - expected) <= rel * std::fabs(expected) + 1e-15L;
}

// Distance in float ULPs between a stored float and a long double rounded to float.
int float_ulps(float stored, LD expected) {
  const float e = static_cast<float>(expected);
  if (stored == e) return 0;
  std::int32_t a, b;
  std::memcpy(&a, &stored, 4);
  std::memcpy(&b, &e, 4);
  if ((a < 0) != (b < 0)) return stored == -e && stored == 0.0f ? 0 : 1 << 30;
  return std::abs(a - b);
}

class GoldenScene : public ::testing::TestWithParam<std::string> {};
// The golden scenes of analytic tori only, for the checks against the analytic surface.
class AnalyticGoldenScene : public ::testing::TestWithParam<std::string> {};

// At 16 well-conditioned covered pixels of every golden scene, each term equals the
// independent computation within 1e-9 relative in double and 1 float ULP in the image.
TEST_P(GoldenScene, TermsEqualIndependentComputation) {
  const Scene scene = load_scene(GetParam());
  RenderOptions options;
  options.samples_per_pixel = 1;
  const Image image = render(scene, options);
  const int a = image.channel_index("A");
  const char* terms[3] = {"ambient", "diffuse", "specular"};
  int checked = 0;
  for (int k = 0; checked < 16 && k < 4000; ++k) {
    // A fixed low-discrepancy walk over the image (golden-ratio steps).
    const int x = static_cast<int>(std::fmod(k * 0.6180339887498949, 1.0) * image.width);
    const int y = static_cast<int>(std::fmod(k * 0.7548776662466927, 1.0) * image.height);
    if (image.at(x, y, a) != 1.0f) continue;
    const IndependentShade expected = shade_by_hand(scene, x + 0.5L, y + 0.5L);
    ASSERT_TRUE(expected.hit) << "pixel (" << x << "," << y << ") covered but no independent hit";
    if (!expected.well_conditioned) continue;
    const SampleProbe probe = probe_sample(scene, x + 0.5, y + 0.5);
    ASSERT_TRUE(probe.hit);
    const Rgb got[3] = {probe.ambient, probe.diffuse, probe.specular};
    const V3 want[3] = {expected.ambient, expected.diffuse, expected.specular};
    for (int t = 0; t < 3; ++t) {
      const LD w[3] = {want[t].x, want[t].y, want[t].z};
      for (int c = 0; c < 3; ++c) {
        EXPECT_TRUE(close_relative(got[t][c], w[c], 1e-9))
            << terms[t] << " channel " << c << " at (" << x << "," << y << "): " << got[t][c]
            << " vs " << static_cast<double>(w[c]);
        const int channel = image.channel_index(std::string(terms[t]) + "." + "RGB"[c]);
        EXPECT_LE(float_ulps(image.at(x, y, channel), w[c]), 1)
            << terms[t] << " channel " << c << " at (" << x << "," << y << ")";
      }
    }
    ++checked;
  }
  EXPECT_EQ(checked, 16) << "not enough well-conditioned covered pixels";
}

// R, G, B are the sum of the terms to float rounding; every channel is finite.
// The scene file adsx writes for a user's renderer is the same scene: written, read
// back and written again it is the same text, and it renders the same bits.
TEST_P(GoldenScene, WrittenSceneIsTheSameScene) {
  const Scene scene = load_scene(GetParam());
  const std::string text = write_scene_json(scene);
  const Scene again = parse_scene(text, "written.json");
  EXPECT_EQ(write_scene_json(again), text);
  EXPECT_EQ(again.effects.to_string(), scene.effects.to_string());
  RenderOptions small;
  small.samples_per_pixel = 1;
  const Image a = render(scene, small), b = render(again, small);
  ASSERT_EQ(a.pixels.size(), b.pixels.size());
  EXPECT_EQ(std::memcmp(a.pixels.data(), b.pixels.data(), a.pixels.size() * sizeof(float)), 0);
}

TEST_P(GoldenScene, CombinedIsTheSumAndEverythingIsFinite) {
  const Scene scene = load_scene(GetParam());
  const Image image = render(scene);
  for (float v : image.pixels) ASSERT_TRUE(std::isfinite(v));
  const int comb = image.channel_index("R"), amb = image.channel_index("ambient.R"),
            dif = image.channel_index("diffuse.R"), spe = image.channel_index("specular.R");
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x)
      for (int c = 0; c < 3; ++c) {
        const double sum = static_cast<double>(image.at(x, y, amb + c)) + image.at(x, y, dif + c) +
                           image.at(x, y, spe + c);
        // Each term was rounded to float on its own: the sum differs from the rounded
        // double sum by at most three half-ULPs of the largest term.
        EXPECT_NEAR(image.at(x, y, comb + c), sum, 4.0 * FLT_EPSILON * std::max(1e-30, sum));
      }
}

// Coverage equals the analytic silhouette: the centre ray hits iff it passes within r
// of the ring circle (away from ambiguous, near-tangent rays).
LD ray_ring_distance(const TorusObject& o, V3 origin, V3 dir, LD far) {
  const V3 po = object_from_world_point(o, origin), pd = object_from_world_vector(o, dir);
  auto dist = [&](LD t) {
    const V3 p = po + t * pd;
    const LD rho = std::sqrt(p.x * p.x + p.z * p.z);
    return std::sqrt((rho - o.major_radius) * (rho - o.major_radius) + p.y * p.y);
  };
  LD t0 = 0, t1 = far;
  if (!bounding_chord(o, po, pd, t0, t1)) return 2 * (o.major_radius + o.minor_radius);
  constexpr int steps = 400;
  const LD step = (t1 - t0) / steps;
  LD best = dist(t0), best_t = t0;
  for (int i = 1; i <= steps; ++i) {
    const LD t = t0 + step * i, d = dist(t);
    if (d < best) { best = d; best_t = t; }
  }
  // Golden-section refinement around the best sample.
  LD lo = std::max<LD>(t0, best_t - step), hi = best_t + step;
  for (int k = 0; k < 100; ++k) {
    const LD m1 = lo + (hi - lo) * 0.381966L, m2 = lo + (hi - lo) * 0.618034L;
    if (dist(m1) < dist(m2)) hi = m2; else lo = m1;
  }
  return std::min(best, dist(0.5L * (lo + hi)));
}

TEST_P(AnalyticGoldenScene, CoverageMatchesAnalyticSilhouette) {
  Scene scene = load_scene(GetParam());
  scene.image.samples_per_pixel = 1;
  const Image image = render(scene);
  const int a = image.channel_index("A");
  const LD far = scene_extent(scene);
  int ambiguous = 0, checked = 0;
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) {
      const IndependentRay ray = camera_ray(scene, x + 0.5L, y + 0.5L);
      bool hit = false, unsure = false;
      for (const TorusObject& o : scene.objects) {
        const LD d = ray_ring_distance(o, ray.origin, ray.dir, far);
        if (std::fabs(d - o.minor_radius) < 1e-6L * o.minor_radius) unsure = true;
        if (d < o.minor_radius) hit = true;
      }
      if (unsure) { ++ambiguous; continue; }
      ++checked;
      ASSERT_EQ(image.at(x, y, a), hit ? 1.0f : 0.0f) << "pixel (" << x << "," << y << ")";
    }
  EXPECT_LT(ambiguous, checked / 1000 + 1);
}

// The ambient-only kernel: one constant colour on every covered pixel, 0 elsewhere.
TEST(Render, AmbientOnlySceneIsOneFlatColour) {
  const Scene scene = load_scene(ADSX_SOURCE_DIR "/golden/scenes/seed-flat-torus.json");
  ASSERT_TRUE(scene.effects.ambient);
  ASSERT_FALSE(scene.effects.diffuse || scene.effects.specular);
  const Image image = render(scene);
  const Material& m = scene.materials[0];
  const float expected[3] = {static_cast<float>(m.ambient.x * scene.global_ambient.x),
                             static_cast<float>(m.ambient.y * scene.global_ambient.y),
                             static_cast<float>(m.ambient.z * scene.global_ambient.z)};
  int covered = 0;
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) {
      const bool hit = image.at(x, y, image.channel_index("A")) == 1.0f;
      covered += hit;
      for (int c = 0; c < 3; ++c) {
        EXPECT_EQ(image.at(x, y, c), hit ? expected[c] : 0.0f);
        EXPECT_EQ(image.at(x, y, image.channel_index(std::string("diffuse.") + "RGB"[c])), 0.0f);
      }
    }
  EXPECT_GT(covered, image.width * image.height / 10);
}

// The same bits for every thread count and every run.
TEST(Render, BitIdenticalAcrossThreadCounts) {
  Scene scene = load_scene(ADSX_SOURCE_DIR "/golden/scenes/interlocked-shadows.json");
  scene.image.width = 97;  // not a multiple of the tile size
  scene.image.height = 61;
  RenderOptions one;
  one.threads = 1;
  const Image reference = render(scene, one);
  for (int threads : {2, 3, 7}) {
    RenderOptions o;
    o.threads = threads;
    const Image image = render(scene, o);
    ASSERT_EQ(image.pixels.size(), reference.pixels.size());
    EXPECT_TRUE(same_bits(image, reference))
        << threads << " threads";
  }
  const Image again = render(scene, one);
  EXPECT_TRUE(same_bits(again, reference));
}

// render() may take the pixels of the last image released (PixelBuffer::for_overwrite);
// then it stores every row itself, so nothing of the earlier image shows through. The
// earlier image here covers every pixel; the later one has empty tiles and uncovered
// rows, and must equal the same render into fresh zeros, with and without the extra
// channels and with 4 samples per pixel.
TEST(Render, ReusedPixelsNeverShowThrough) {
  Scene later = load_scene(ADSX_SOURCE_DIR "/golden/scenes/phong-positional.json");
  Scene earlier = load_scene(ADSX_SOURCE_DIR "/golden/scenes/camera-inside-tube.json");
  for (Scene* scene : {&later, &earlier}) {
    scene->image.width = 240;  // 240² · 13 floats: its own mapping (≥ 2 MiB), reusable
    scene->image.height = 200;
  }
  Scene other_size = later;
  other_size.image.width = 300;
  for (const char* mode : {"plain", "extra channels", "4 spp"}) {
    TunedRenderOptions options;
    options.extra_channels = std::string(mode) == "extra channels";
    if (std::string(mode) == "4 spp") options.samples_per_pixel = 4;
    render(other_size, options);  // leaves a spare of another size: the next is fresh
    RenderStats stats;
    const Image fresh = render(later, options, &stats);
    ASSERT_FALSE(stats.reused_pixels) << mode;
    {
      const Image full = render(earlier, options, &stats);
      ASSERT_EQ(stats.hits, stats.primary_rays) << mode << ": the earlier image covers everything";
    }
    const Image reused = render(later, options, &stats);
    ASSERT_TRUE(stats.reused_pixels) << mode;
    EXPECT_TRUE(same_bits(reused, fresh)) << mode;
  }
}

// The coherent path (intersect_torus_near from the neighbouring sample's hit) answers
// most primary hits of an analytic torus, and its image is the robust solver's to
// within one float ULP in every channel.
TEST_P(GoldenScene, CoherentPrimaryRaysAgreeWithTheRobustSolver) {
  const Scene scene = load_scene(GetParam());
  TunedRenderOptions coherent, robust;
  coherent.extra_channels = robust.extra_channels = true;  // the depth channel too
  robust.coherent_primary_rays = false;
  RenderStats with, without;
  const Image a = render(scene, coherent, &with);
  const Image b = render(scene, robust, &without);
  EXPECT_EQ(without.coherent_solves, 0);
  EXPECT_EQ(with.hits, without.hits);
  const auto is_mesh = [](const TorusObject& o) { return o.tessellation.has_value(); };
  if (std::none_of(scene.objects.begin(), scene.objects.end(), is_mesh)) {
    EXPECT_GT(with.coherent_solves, with.hits / 2) << "coherent path unused";
  }
  if (std::all_of(scene.objects.begin(), scene.objects.end(), is_mesh)) {
    EXPECT_EQ(with.coherent_solves, 0);
  }
  int differing = 0;
  for (std::size_t i = 0; i < a.pixels.size(); ++i) {
    if (a.pixels[i] == b.pixels[i]) continue;
    ++differing;
    EXPECT_LE(std::abs(a.pixels[i] - b.pixels[i]), 1.2e-7f * std::abs(b.pixels[i])) << "sample " << i;
  }
  std::printf("%s: %lld of %lld hits coherent, %d values differ by an ULP\n", scene.name.c_str(),
              static_cast<long long>(with.coherent_solves), static_cast<long long>(with.hits), differing);
}

// The packet variant is the CPU's business, never the image's: every variant this
// machine runs (geometry/torus_packet.h) gives the scalar variant's bits, with 2 threads
// and with 1.
TEST_P(GoldenScene, EveryPacketVariantRendersTheSameBits) {
  const Scene scene = load_scene(GetParam());
  TunedRenderOptions reference_options;
  reference_options.extra_channels = true;
  reference_options.packet_variant = "scalar";
  reference_options.threads = 1;
  const Image reference = render(scene, reference_options);
  for (const std::string& variant : torus_packet_variants()) {
    TunedRenderOptions options = reference_options;
    options.packet_variant = variant;
    options.threads = 2;
    const Image image = render(scene, options);
    EXPECT_TRUE(same_bits(image, reference)) << variant;
  }
}

// Shading 8 hits at a time in SIMD lanes gives the bits of shading them one by one, for
// the scene's own effects and with attenuation, spot cones and shadows forced on (both
// light paths of every light type, the shadow rays, and the extra channels' normals and
// depths).
TEST_P(GoldenScene, LaneShadingEqualsScalarShading) {
  const Scene scene = load_scene(GetParam());
  Effects everything = scene.effects;
  everything.attenuation = everything.spot = everything.shadows = true;
  for (const Effects& effects : {scene.effects, everything}) {
    TunedRenderOptions lanes, one_by_one;
    lanes.extra_channels = one_by_one.extra_channels = true;
    lanes.force_effects = one_by_one.force_effects = effects;
    one_by_one.lane_shading = false;
    RenderStats lane_stats, one_by_one_stats;
    const Image a = render(scene, lanes, &lane_stats);
    const Image b = render(scene, one_by_one, &one_by_one_stats);
    EXPECT_TRUE(same_bits(a, b))
        << effects.to_string();
    // The same shadow rays: none from the spare lanes of a batch.
    EXPECT_EQ(lane_stats.shadow_rays, one_by_one_stats.shadow_rays) << effects.to_string();
    if (effects.shadows && (effects.diffuse || effects.specular) && !scene.lights.empty()) {
      EXPECT_GT(lane_stats.shadow_rays, 0) << effects.to_string();
    }
  }
}

// probe_samples (8 samples shaded together, in lanes) against probe_sample (each
// alone) at `batches` × 8 seeded points of the image: the hit and every double of the
// normal and the terms must agree. Returns the hits compared; `highlights`, if given,
// counts those with a specular term.
int expect_lanes_match_alone(const Scene& scene, std::mt19937_64& rng, int batches,
                             int* highlights = nullptr) {
  std::uniform_real_distribution<double> x(0.0, scene.image.width), y(0.0, scene.image.height);
  const auto same = [](const Vec3& a, const Vec3& b) { return std::memcmp(&a, &b, sizeof a) == 0; };
  int compared = 0;
  for (int batch = 0; batch < batches; ++batch) {
    std::vector<double> px(8), py(8);
    for (int i = 0; i < 8; ++i) {
      px[i] = x(rng);
      py[i] = y(rng);
    }
    const std::vector<SampleProbe> together = probe_samples(scene, px, py);
    for (int i = 0; i < 8; ++i) {
      const SampleProbe alone = probe_sample(scene, px[i], py[i]);
      EXPECT_EQ(together[i].hit, alone.hit) << px[i] << " " << py[i];
      if (!alone.hit || !together[i].hit) continue;
      ++compared;
      if (highlights) *highlights += alone.specular[0] > 0.0;
      EXPECT_TRUE(same(together[i].normal, alone.normal)) << px[i] << " " << py[i];
      EXPECT_TRUE(same(together[i].ambient, alone.ambient)) << px[i] << " " << py[i];
      EXPECT_TRUE(same(together[i].diffuse, alone.diffuse)) << px[i] << " " << py[i];
      EXPECT_TRUE(same(together[i].specular, alone.specular)) << px[i] << " " << py[i];
    }
  }
  return compared;
}

// The lanes hold shade_sample's double-precision bits, not only the float image's.
TEST_P(GoldenScene, LaneShadingKeepsTheDoubleBits) {
  Scene scene = load_scene(GetParam());
  if (GetParam().find("two-lights") != std::string::npos) {
    // One scene also with attenuation on every light that has a position.
    scene.effects.attenuation = true;
    for (Light& light : scene.lights) light.attenuation = Attenuation{0.7, 0.31, 0.043};
  }
  std::mt19937_64 rng(7);
  EXPECT_GT(expect_lanes_match_alone(scene, rng, 64), 10);
}

// The lanes' highlight power (shading/unit_power.h on lanes) against highlight_power,
// at shininess values that take each of its paths: n = 0 (1 everywhere lit), tiny n,
// fractional ones, the integers 1 … 1024 (repeated squaring), and n so large that most
// powers fall under the 1e-300 flush.
TEST(Render, LanePowersKeepTheDoubleBitsAtEveryShininess) {
  Scene scene = load_scene(ADSX_SOURCE_DIR "/golden/scenes/phong-positional.json");
  std::mt19937_64 rng(11);
  int compared = 0, highlights = 0;
  for (const double shininess : {0.0, 1e-3, 0.5, 1.0, 7.0, 40.0, 333.3, 1024.0, 5000.0, 1e6}) {
    for (const SpecularModel model : {SpecularModel::phong, SpecularModel::blinn_phong}) {
      scene.materials[0].shininess = shininess;
      scene.specular_model = model;
      compared += expect_lanes_match_alone(scene, rng, 16, &highlights);
    }
  }
  EXPECT_GT(compared, 500);
  EXPECT_GT(highlights, 200);
}

// A tile no object's cull sphere can reach is left as the image starts; tracing it
// would change nothing. Most golden scenes have such tiles, so this is not vacuous.
TEST_P(GoldenScene, SkippingEmptyTilesChangesNothing) {
  const Scene scene = load_scene(GetParam());
  TunedRenderOptions skip, trace_all;
  skip.extra_channels = trace_all.extra_channels = true;
  trace_all.skip_empty_tiles = false;
  RenderStats skipped, traced;
  const Image a = render(scene, skip, &skipped);
  const Image b = render(scene, trace_all, &traced);
  EXPECT_EQ(traced.rays_in_empty_tiles, 0);
  EXPECT_EQ(skipped.primary_rays, traced.primary_rays);
  EXPECT_EQ(skipped.hits, traced.hits);
  EXPECT_TRUE(same_bits(a, b));
  std::printf("%s: %lld of %lld rays in empty tiles\n", scene.name.c_str(),
              static_cast<long long>(skipped.rays_in_empty_tiles),
              static_cast<long long>(skipped.primary_rays));
}

// An image of the ambient term alone asks the primary rays only whether they meet
// anything (any-hit packets, no root, no shading) when one ambient colour is shared:
// the same bits as solving every first root, at 1 and 4 samples per pixel. Where the
// objects' ambient colours differ, the first root decides and the full path runs.
TEST_P(GoldenScene, CoverageOnlyEqualsTheFirstRootPath) {
  Scene scene = load_scene(GetParam());
  Effects ambient_only;
  ambient_only.ambient = true;
  ambient_only.diffuse = ambient_only.specular = false;
  std::vector<Rgb> ambients;
  for (const TorusObject& obj : scene.objects) ambients.push_back(scene.materials[obj.material].ambient);
  const bool one_colour = std::all_of(ambients.begin(), ambients.end(),
                                      [&](const Rgb& a) { return a == ambients.front(); });
  for (const bool ambient : {true, false})
    for (const int spp : {1, 4}) {
      TunedRenderOptions coverage, first_root;
      coverage.force_effects = first_root.force_effects = ambient_only;
      coverage.force_effects->ambient = first_root.force_effects->ambient = ambient;
      coverage.samples_per_pixel = first_root.samples_per_pixel = spp;
      first_root.coverage_primary_rays = false;
      RenderStats with, without;
      const Image a = render(scene, coverage, &with);
      const Image b = render(scene, first_root, &without);
      const std::string what = std::to_string(spp) + " spp, ambient " + (ambient ? "on" : "off");
      if (one_colour || !ambient) {
        EXPECT_TRUE(with.coverage_only) << what;
      }
      EXPECT_FALSE(without.coverage_only) << what;
      if (with.coverage_only) {
        EXPECT_EQ(with.coherent_solves, 0) << what;
      }
      EXPECT_EQ(with.hits, without.hits) << what;
      EXPECT_GT(with.hits, 0) << what;
      EXPECT_TRUE(same_bits(a, b)) << what;
    }
}

// Two interlocked tori of different ambient colours: which one a ray meets first
// decides its value, so the coverage-only path must not run.
TEST(Render, AmbientColoursThatDifferNeedTheFirstRoot) {
  Scene scene = load_scene(ADSX_SOURCE_DIR "/golden/scenes/interlocked-shadows.json");
  ASSERT_EQ(scene.objects.size(), 2u);
  scene.materials.resize(2, scene.materials.front());
  scene.materials[0].ambient = Rgb(0.5, 0.0, 0.0);
  scene.materials[1].ambient = Rgb(0.0, 0.0, 0.5);
  scene.objects[0].material = 0;
  scene.objects[1].material = 1;
  scene.global_ambient = Rgb(1.0);
  Effects ambient_only;
  ambient_only.ambient = true;
  TunedRenderOptions options;
  options.force_effects = ambient_only;
  RenderStats stats;
  const Image image = render(scene, options, &stats);
  EXPECT_FALSE(stats.coverage_only);
  int red = 0, blue = 0;
  const int ch = image.channel_index("ambient.R");
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) {
      red += image.at(x, y, ch) > 0.0f;
      blue += image.at(x, y, ch + 2) > 0.0f;
    }
  EXPECT_GT(red, 100);
  EXPECT_GT(blue, 100);
  // The same scene with one colour takes the coverage-only path.
  scene.materials[1].ambient = scene.materials[0].ambient;
  render(scene, options, &stats);
  EXPECT_TRUE(stats.coverage_only);
}

// Precision::float32 solves the tori in float: close to the double image (coverage on
// all but a few silhouette pixels, terms to ~1e-3 on the pixels both cover), and not the
// same image where a lit term shows the float hit (so the knob really switches).
TEST_P(AnalyticGoldenScene, FloatPrecisionIsCloseToDoubleButNotTheSame) {
  const Scene scene = load_scene(GetParam());
  RenderOptions single;
  single.precision = Precision::float32;
  RenderStats stats;
  const Image d = render(scene);
  const Image f = render(scene, single, &stats);
  EXPECT_EQ(stats.coherent_solves, 0);
  const int a = d.channel_index("A");
  long covered = 0, coverage_differs = 0, compared = 0;
  double sum_error = 0.0;
  for (int y = 0; y < d.height; ++y)
    for (int x = 0; x < d.width; ++x) {
      const bool in_d = d.at(x, y, a) > 0.0f, in_f = f.at(x, y, a) > 0.0f;
      covered += in_d;
      if (d.at(x, y, a) != f.at(x, y, a)) ++coverage_differs;
      if (!(in_d && in_f) || d.at(x, y, a) != 1.0f || f.at(x, y, a) != 1.0f) continue;
      for (const char* c : {"R", "G", "B"}) {
        sum_error += std::abs(d.at(x, y, d.channel_index(c)) - f.at(x, y, f.channel_index(c)));
        ++compared;
      }
    }
  ASSERT_GT(covered, 0);
  EXPECT_LE(coverage_differs, std::max(4L, covered / 100)) << "of " << covered;
  EXPECT_LT(sum_error / std::max(1L, compared), 1e-3);
  if (scene.effects.diffuse || scene.effects.specular) {
    EXPECT_FALSE(same_bits(d, f));
  }
  std::printf("%s: float coverage differs on %ld of %ld pixels, mean |combined| error %.3g\n",
              scene.name.c_str(), coverage_differs, covered, sum_error / std::max(1L, compared));
}

TEST(Render, MostGoldenScenesHaveEmptyTiles) {
  int with_empty_tiles = 0, scenes = 0;
  for (const auto& entry : std::filesystem::directory_iterator(ADSX_SOURCE_DIR "/golden/scenes")) {
    RenderStats stats;
    render(load_scene(entry.path().string()), RenderOptions{}, &stats);
    ++scenes;
    with_empty_tiles += stats.rays_in_empty_tiles > 0;
  }
  EXPECT_GE(with_empty_tiles, scenes * 3 / 4) << "of " << scenes;
}

// Specialisation changes speed, never values: the kernel with every effect the content
// could use gives the same bits as the scene's specialised kernel.
TEST_P(GoldenScene, SpecialisedKernelEqualsGeneralKernel) {
  const Scene scene = load_scene(GetParam());
  // A narrowing "effects" list removes terms on purpose; then only attenuation and
  // spot are forced on.
  Effects general = scene.effects;
  general.attenuation = true;
  general.spot = true;
  if (!scene.effects_requested) general.ambient = general.diffuse = general.specular = true;
  TunedRenderOptions o;
  o.force_effects = general;
  const Image forced = render(scene, o);
  const Image specialised = render(scene);
  EXPECT_TRUE(same_bits(forced, specialised));
}

// Supersampling: a pixel is the mean of its samples at the documented offsets.
TEST(Render, GridSamplesAverageAtTheDocumentedOffsets) {
  Scene scene = load_scene(ADSX_SOURCE_DIR "/golden/scenes/phong-positional.json");
  scene.image.width = 48;
  scene.image.height = 48;
  for (SamplePattern pattern : {SamplePattern::grid, SamplePattern::grid_centre}) {
    scene.image.samples_per_pixel = 9;
    scene.image.sample_pattern = pattern;
    const Image image = render(scene);
    const std::vector<SampleOffset> offsets = sample_offsets(9, pattern);
    ASSERT_EQ(offsets.size(), pattern == SamplePattern::grid ? 9u : 10u);
    for (int y = 20; y < 28; ++y)
      for (int x = 4; x < 44; x += 3) {
        double diffuse = 0, coverage = 0;
        for (const SampleOffset& o : offsets) {
          const SampleProbe p = probe_sample(scene, x + 0.5 + o.dx, y + 0.5 + o.dy);
          diffuse += p.diffuse.x;
          coverage += p.hit;
        }
        EXPECT_EQ(image.at(x, y, image.channel_index("diffuse.R")),
                  static_cast<float>(diffuse / offsets.size()));
        EXPECT_EQ(image.at(x, y, image.channel_index("A")), static_cast<float>(coverage / offsets.size()));
      }
  }
}

TEST(Camera, PixelCentresMatchTheIndependentCamera) {
  const Scene scene = load_scene(ADSX_SOURCE_DIR "/golden/scenes/classic-materials.json");
  const PinholeCamera camera(scene.camera, scene.image.width, scene.image.height);
  for (double py : {0.5, 10.5, 127.5})
    for (double px : {0.5, 100.25, 255.5}) {
      const Ray r = camera.ray_through(px, py);
      const IndependentRay e = camera_ray(scene, px, py);
      EXPECT_NEAR(r.dir.x, static_cast<double>(e.dir.x), 1e-15);
      EXPECT_NEAR(r.dir.y, static_cast<double>(e.dir.y), 1e-15);
      EXPECT_NEAR(r.dir.z, static_cast<double>(e.dir.z), 1e-15);
    }
}

TEST(Camera, SampleOffsetsFollowTheFormula) {
  const std::vector<SampleOffset> g = sample_offsets(9, SamplePattern::grid);
  ASSERT_EQ(g.size(), 9u);
  EXPECT_DOUBLE_EQ(g[0].dx, -1.0 / 3.0);
  EXPECT_DOUBLE_EQ(g[0].dy, -1.0 / 3.0);
  EXPECT_DOUBLE_EQ(g[1].dx, 0.0);
  EXPECT_DOUBLE_EQ(g[5].dx, 1.0 / 3.0);
  EXPECT_DOUBLE_EQ(g[5].dy, 0.0);
  const std::vector<SampleOffset> c = sample_offsets(4, SamplePattern::grid_centre);
  ASSERT_EQ(c.size(), 5u);
  EXPECT_EQ(c[0].dx, 0.0);
  EXPECT_DOUBLE_EQ(c[1].dx, -0.25);
  EXPECT_DOUBLE_EQ(c[4].dy, 0.25);
}

std::string scene_test_name(const ::testing::TestParamInfo<std::string>& param_info) {
  std::string name = std::filesystem::path(param_info.param).stem().string();
  std::replace(name.begin(), name.end(), '-', '_');
  return name;
}

INSTANTIATE_TEST_SUITE_P(Golden, GoldenScene, ::testing::ValuesIn(golden_scene_paths()), scene_test_name);
INSTANTIATE_TEST_SUITE_P(Golden, AnalyticGoldenScene, ::testing::ValuesIn(analytic_golden_scene_paths()),
                         scene_test_name);

}  // namespace
}  // namespace adsx

namespace adsx {
namespace {

// Image-level hard cases (docs/numerics.md): no speckles, terms within their analytic
// bounds, no shadow acne.

// A pixel the reference leaves uncovered while all four neighbours are covered is a
// root the solver lost (a speckle); the reverse is a false hit. Neither may occur.
TEST_P(GoldenScene, NoIsolatedCoverageSpeckles) {
  Scene scene = load_scene(GetParam());
  scene.image.samples_per_pixel = 1;
  const Image image = render(scene);
  const int a = image.channel_index("A");
  for (int y = 1; y + 1 < image.height; ++y)
    for (int x = 1; x + 1 < image.width; ++x) {
      const float c = image.at(x, y, a);
      const float n[4] = {image.at(x - 1, y, a), image.at(x + 1, y, a), image.at(x, y - 1, a),
                          image.at(x, y + 1, a)};
      const bool all_covered = n[0] == 1 && n[1] == 1 && n[2] == 1 && n[3] == 1;
      EXPECT_FALSE(c == 0.0f && all_covered) << "hole at (" << x << "," << y << ")";
    }
}

// 0 <= diffuse <= Σ_i max_f_i · Ld_i ⊙ Kd and 0 <= specular <= Σ_i max_f_i · Ls_i ⊙ Ks,
// where max_f_i = 1/kc bounds attenuation (d >= 0, kl, kq >= 0) and spot <= 1.
TEST_P(GoldenScene, TermsStayWithinAnalyticBounds) {
  const Scene scene = load_scene(GetParam());
  const Image image = render(scene);
  Rgb diffuse_bound(0.0), specular_bound(0.0);
  for (const Light& light : scene.lights) {
    const double max_f = light.type == LightType::directional ? 1.0 : 1.0 / light.attenuation.constant;
    for (const Material& m : scene.materials) {
      diffuse_bound = glm::max(diffuse_bound, max_f * mul(light.diffuse, m.diffuse));
      specular_bound = glm::max(specular_bound, max_f * mul(light.specular, m.specular));
    }
  }
  // Several lights add up.
  diffuse_bound *= static_cast<double>(std::max<std::size_t>(1, scene.lights.size()));
  specular_bound *= static_cast<double>(std::max<std::size_t>(1, scene.lights.size()));
  const int d = image.channel_index("diffuse.R"), s = image.channel_index("specular.R");
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x)
      for (int c = 0; c < 3; ++c) {
        const float dv = image.at(x, y, d + c), sv = image.at(x, y, s + c);
        ASSERT_GE(dv, 0.0f);
        ASSERT_GE(sv, 0.0f);
        ASSERT_LE(dv, static_cast<float>(diffuse_bound[c] * (1 + 1e-6))) << x << "," << y;
        ASSERT_LE(sv, static_cast<float>(specular_bound[c] * (1 + 1e-6))) << x << "," << y;
      }
}

// Shadow acne: a lit-facing point (N·L well above 0) that the renderer shadows must
// have a blocker found independently by marching towards the light; and a point it
// lights must have none.
TEST(Render, ShadowsMatchIndependentVisibility) {
  Scene scene = load_scene(ADSX_SOURCE_DIR "/golden/scenes/interlocked-shadows.json");
  scene.image.width = 64;
  scene.image.height = 64;
  ASSERT_TRUE(scene.effects.shadows);
  Scene unshadowed = scene;
  unshadowed.effects.shadows = false;
  const Image lit = render(unshadowed), shadowed = render(scene);
  const int d = lit.channel_index("diffuse.R");
  const Light& light = scene.lights.at(0);
  int shadow_pixels = 0, checked = 0;
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 64; ++x) {
      if (lit.at(x, y, lit.channel_index("A")) != 1.0f || lit.at(x, y, d) < 0.05f) continue;
      const SampleProbe p = probe_sample(unshadowed, x + 0.5, y + 0.5);
      const Vec3 to_light = light.position - p.point;
      const double n_dot_l = glm::dot(p.normal, glm::normalize(to_light));
      if (n_dot_l < 0.1) continue;  // near the terminator the marching is not reliable
      bool blocked = false;
      for (const TorusObject& o : scene.objects)
        if (first_crossing(o, from(p.point) + 1e-7L * from(p.normal), from(glm::normalize(to_light)),
                           0.0L, glm::length(to_light)) > 0)
          blocked = true;
      const bool renderer_shadowed = shadowed.at(x, y, d) < lit.at(x, y, d);
      EXPECT_EQ(renderer_shadowed, blocked) << "pixel (" << x << "," << y << ")";
      shadow_pixels += blocked;
      ++checked;
    }
  EXPECT_GT(shadow_pixels, 10);  // the scene really has shadows
  EXPECT_GT(checked, 500);
}

}  // namespace
}  // namespace adsx

namespace adsx {
namespace {

// The canonical EXR of a render is the same bytes on every run (no capture date).
TEST(Render, ExrFileIsByteIdenticalAcrossRuns) {
  Scene scene = load_scene(ADSX_SOURCE_DIR "/golden/scenes/blinn-phong.json");
  scene.image.width = 32;
  scene.image.height = 32;
  const std::string a = adsx::testing::scratch_path("bytes_a.exr"),
                    b = adsx::testing::scratch_path("bytes_b.exr");
  write_exr(render(scene), a);
  write_exr(render(scene), b);
  auto slurp = [](const std::string& p) {
    std::ifstream f(p, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(f), {});
  };
  const std::string bytes_a = slurp(a);
  EXPECT_GT(bytes_a.size(), 1000u);
  EXPECT_EQ(bytes_a, slurp(b));
}

}  // namespace
}  // namespace adsx

namespace adsx {
namespace {

// The renderer reads an object's placement from world_from_object alone (the bounding
// sphere that culls rays included): a scaled, rotated, translated torus given only as a
// matrix renders exactly like the same placement written as a transform.
TEST(Render, PlacementComesFromTheMatrixAlone) {
  Scene written = load_scene(ADSX_SOURCE_DIR "/golden/scenes/phong-positional.json");
  written.image.width = 64;
  written.image.height = 64;
  written.objects[0].transform = ObjectTransform{Vec3(1.2, 0.8, 1.5), Vec3(25, 10, 0), Vec3(0.3, -0.2, 0)};
  written.objects[0].world_from_object = make_world_from_object(
      written.objects[0].transform.scale, written.objects[0].transform.rotate_deg,
      written.objects[0].transform.translate);
  Scene matrix_only = written;
  matrix_only.objects[0].transform = ObjectTransform{};  // identity, as a test or API user may leave it
  const Image a = render(written), b = render(matrix_only);
  EXPECT_TRUE(same_bits(a, b));
  int covered = 0;
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 64; ++x) covered += a.at(x, y, a.channel_index("A")) == 1.0f;
  EXPECT_GT(covered, 64 * 64 / 5);  // the scaled torus fills much of the frame
}

}  // namespace
}  // namespace adsx

namespace adsx {
namespace {

// docs/model.md, "light exactly at P": the light adds nothing to diffuse and specular,
// its La still counts in ambient. The hit point of a pixel is recomputed bit for bit, so
// a light placed at the probed point sits exactly there.
TEST(Render, LightExactlyAtTheShadedPointAddsOnlyAmbient) {
  Scene scene = load_scene(ADSX_SOURCE_DIR "/golden/scenes/phong-positional.json");
  const SampleProbe before = probe_sample(scene, 128.5, 100.5);
  ASSERT_TRUE(before.hit);
  ASSERT_GT(before.diffuse.x, 0.0);
  scene.lights[0].position = before.point;
  scene.lights[0].ambient = Rgb(0.25, 0.5, 1.0);
  const SampleProbe at = probe_sample(scene, 128.5, 100.5);
  ASSERT_TRUE(at.hit);
  ASSERT_EQ(at.point, before.point);
  EXPECT_EQ(at.diffuse, Rgb(0.0));
  EXPECT_EQ(at.specular, Rgb(0.0));
  const Material& m = scene.materials[scene.objects[at.object].material];
  EXPECT_EQ(at.ambient, mul(scene.global_ambient + scene.lights[0].ambient, m.ambient));
}

// docs/model.md, "N·L = ±1e-17": the gate is N·L > 0, applied literally. A directional
// light almost in the tangent plane gives diffuse = (N·L)·Ld⊙Kd when N·L comes out
// positive and exactly 0 otherwise, finite either way.
TEST(Render, GrazingLightFollowsTheStrictGate) {
  Scene scene = load_scene(ADSX_SOURCE_DIR "/golden/scenes/diffuse-directional.json");
  const SampleProbe p = probe_sample(scene, 128.5, 90.5);
  ASSERT_TRUE(p.hit);
  const Vec3 n = p.normal;
  const Vec3 tangent = glm::normalize(glm::cross(n, std::fabs(n.x) < 0.6 ? Vec3(1, 0, 0) : Vec3(0, 1, 0)));
  int positive = 0, not_positive = 0;
  for (double eps : {1e-17, -1e-17, 1e-16, -1e-16, 0.0, 3e-17}) {
    scene.lights[0].direction = -(tangent + eps * n);
    const Vec3 l = -glm::normalize(scene.lights[0].direction);  // as the renderer forms it
    const double n_dot_l = glm::dot(n, l);
    const SampleProbe g = probe_sample(scene, 128.5, 90.5);
    const Material& m = scene.materials[scene.objects[g.object].material];
    const Rgb expected = n_dot_l > 0.0 ? n_dot_l * mul(scene.lights[0].diffuse, m.diffuse) : Rgb(0.0);
    EXPECT_EQ(g.diffuse, expected) << "eps " << eps << ", N.L " << n_dot_l;
    EXPECT_TRUE(is_finite(g.diffuse));
    (n_dot_l > 0.0 ? positive : not_positive)++;
  }
  EXPECT_GT(positive, 0);      // both sides of the gate were exercised
  EXPECT_GT(not_positive, 0);
}

// docs/model.md: a double beyond the float range is stored as ±FLT_MAX, never as inf.
// A light of 1e200 on a diffuse colour of 1e10 gives terms of ~1e210: every lit pixel's
// diffuse and combined channels are exactly FLT_MAX, while the ambient term keeps its
// ordinary value.
TEST(Render, TermsBeyondTheFloatRangeSaturate) {
  Scene scene = load_scene(ADSX_SOURCE_DIR "/golden/scenes/diffuse-directional.json");
  scene.image.width = 48;
  scene.image.height = 48;
  scene.lights[0].diffuse = Rgb(1e200);
  scene.materials[0].diffuse = Rgb(1e10);
  const Image image = render(scene);
  int saturated = 0;
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) {
      for (int c = 0; c < image.channel_count(); ++c) ASSERT_TRUE(std::isfinite(image.at(x, y, c)));
      const float diffuse = image.at(x, y, image.channel_index("diffuse.R"));
      if (diffuse == 0.0f) continue;
      if (saturated == 0) {  // the double the float comes from is indeed out of range
        const SampleProbe probe = probe_sample(scene, x + 0.5, y + 0.5);
        ASSERT_TRUE(probe.hit);
        EXPECT_GT(probe.diffuse.x, static_cast<double>(FLT_MAX));
      }
      EXPECT_EQ(diffuse, FLT_MAX);
      EXPECT_EQ(image.at(x, y, image.channel_index("R")), FLT_MAX);
      EXPECT_LT(image.at(x, y, image.channel_index("ambient.R")), 1.0f);
      ++saturated;
    }
  EXPECT_GT(saturated, 48 * 48 / 10);
}

}  // namespace
}  // namespace adsx
