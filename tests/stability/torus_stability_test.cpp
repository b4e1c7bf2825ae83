// The ray/torus solver against the __float128 oracle, one test per family of hard rays
// (docs/numerics.md, "Stability families"). Each test prints
//   family <name>: rays N, misses a, false b, wrong c, max |dt|/S e, fallback f%, hinted h (coherent k%)
// where the counts include the hinted queries of intersect_torus_near and the SIMD
// packet's answers to the same queries (check_hints), and requires 0 misses, 0 false hits, 0 wrong and every depth within 1e-9·S.
// A ray is compared on its whole root list in (t_min, t_max): a lost, invented or
// moved root anywhere counts. Rays are seeded (mt19937_64) and built with our own
// uniform mapping, so the corpus is the same on every platform.

#include "geometry/torus.h"
#include "geometry/torus_float.h"
#include "geometry/torus_packet.h"
#include "oracle.h"

#include <gtest/gtest.h>

#include <cmath>
#include <optional>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <cctype>
#include <string>
#include <vector>

namespace adsx {
namespace {

constexpr int rays_per_family = 100000;
// The acceptance bar of the solver: depth error at most 1e-9·(R + r).
constexpr double depth_tolerance = 1e-9;

class Rng {
 public:
  explicit Rng(uint64_t seed) : gen_(seed) {}
  double uniform() { return double(gen_() >> 11) * 0x1.0p-53; }  // [0, 1)
  double uniform(double a, double b) { return a + (b - a) * uniform(); }
  double log_uniform(double lo_exp10, double hi_exp10) {
    return std::pow(10.0, uniform(lo_exp10, hi_exp10));
  }
  double sign() { return (gen_() & 1) ? 1.0 : -1.0; }
  Vec3 unit_vector() {
    const double z = uniform(-1.0, 1.0), a = uniform(0.0, 2.0 * pi);
    const double s = std::sqrt(std::max(0.0, 1.0 - z * z));
    return Vec3(s * std::cos(a), z, s * std::sin(a));
  }

 private:
  std::mt19937_64 gen_;
};

// With ADSX_STABILITY_DUMP=DIR, the first `dump_rays` rays of each family are written
// to DIR/<family>.rays in `adsx trace` format (R r ox oy oz dx dy dz tmin, %.17g) and the
// oracle's first root to DIR/<family>.oracle ("t" or "miss"), so tools/numerics_table.py
// can put POV-Ray's answers on the same rays next to ours (docs/numerics.md).
constexpr std::size_t dump_rays = 2000;
std::vector<std::string> dumped_rays, dumped_oracle;

void dump_ray(const Torus& torus, const Ray& ray, double t_min, const oracle::quad* roots, int n) {
  if (!std::getenv("ADSX_STABILITY_DUMP") || dumped_rays.size() >= dump_rays) return;
  char line[512];
  std::snprintf(line, sizeof line, "%.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g",
                torus.major_radius, torus.minor_radius, ray.origin.x, ray.origin.y, ray.origin.z,
                ray.dir.x, ray.dir.y, ray.dir.z, t_min);
  dumped_rays.push_back(line);
  if (n == 0) {
    dumped_oracle.push_back("miss");
  } else {
    std::snprintf(line, sizeof line, "%.17g", double(roots[0]));
    dumped_oracle.push_back(line);
  }
}

void flush_dump(const std::string& family) {
  const char* dir = std::getenv("ADSX_STABILITY_DUMP");
  if (!dir) return;
  std::string stem;
  for (char c : family) stem += std::isalnum(static_cast<unsigned char>(c)) || c == '.' ? c : '_';
  for (const char* ext : {".rays", ".oracle"}) {
    const std::vector<std::string>& lines = ext[1] == 'r' ? dumped_rays : dumped_oracle;
    if (FILE* f = std::fopen((std::string(dir) + "/" + stem + ext).c_str(), "w")) {
      for (const std::string& l : lines) std::fprintf(f, "%s\n", l.c_str());
      std::fclose(f);
    }
  }
  dumped_rays.clear();
  dumped_oracle.clear();
}

struct Stats {
  long rays = 0, misses = 0, false_hits = 0, wrong = 0, fallbacks = 0;
  long hinted = 0, hint_certified = 0;  // intersect_torus_near queries, coherent answers
  double max_error = 0.0;  // max |dt|·|dir| / S over matched roots
  // The float hit test (geometry/torus_float.h) on the ray rounded to float, measured,
  // not held: its first root against the oracle's, wrong beyond float_depth_tolerance.
  long float_misses = 0, float_false_hits = 0, float_wrong = 0;
};

// Float's depth bar (scaled units): float's root accuracy, ~1e-6·S, ten times over; the
// double bar (depth_tolerance, 1e-9) would count nearly every float root.
constexpr double float_depth_tolerance = 1e-5;

// The float hit test on the same ray, classified against the oracle's first root.
void check_float(const Torus& torus, const Ray& ray, double t_min, double t_max,
                 const oracle::quad* expected, int n_exp, Stats& st) {
  const RayF ray_f{glm::vec3(ray.origin), glm::vec3(ray.dir)};
  const std::optional<float> t =
      intersect_torus_float(torus, ray_f, static_cast<float>(t_min), static_cast<float>(t_max));
  if (n_exp > 0 && !t) ++st.float_misses;
  if (n_exp == 0 && t) ++st.float_false_hits;
  if (n_exp == 0 || !t) return;
  const double scale = std::sqrt(glm::dot(ray.dir, ray.dir)) / torus_bounding_radius(torus);
  if (!(double(oracle::qabs(oracle::quad(double(*t)) - expected[0])) * scale <= float_depth_tolerance))
    ++st.float_wrong;
}

// intersect_torus_near from several hints: the first root itself (what a neighbouring
// pixel gives), one slightly behind it, the last root, and the ray's closest approach
// to the centre (between the roots, where Newton may well find the second one). Each
// answer must be the oracle's first root: a wrong certificate shows up here.
void check_hints(const Torus& torus, const Ray& ray, double t_min, double t_max,
                 const oracle::quad* expected, int n_exp, const double* got, int n_got, Stats& st) {
  const double S = torus_bounding_radius(torus);
  const double len = std::sqrt(glm::dot(ray.dir, ray.dir));
  double hints[4];
  int n_hints = 0;
  hints[n_hints++] = -glm::dot(ray.origin, ray.dir) / (len * len);
  if (n_got > 0) {
    hints[n_hints++] = got[0];
    hints[n_hints++] = got[0] + 1e-3 * S / len;
    hints[n_hints++] = got[n_got - 1];
  }
  // The same queries through the SIMD packet, one hint per lane and the rest without
  // (NaN: the robust solver's answer, or the packet's own miss certificate). Each lane
  // must repeat the scalar answer bit for bit.
  // 8 lanes: the hints (at most 4), then unhinted ones; the others stay inactive.
  constexpr int lanes_used = 8;
  static_assert(lanes_used <= torus_packet_lanes);
  TorusRayPacket packet{};
  for (int lane = 0; lane < lanes_used; ++lane) {
    for (int axis = 0; axis < 3; ++axis) {
      packet.origin[axis][lane] = ray.origin[axis];
      packet.dir[axis][lane] = ray.dir[axis];
    }
    packet.t_max[lane] = t_max;
    packet.t_hint[lane] = lane < n_hints ? hints[lane] : std::nan("");
  }
  packet.active = (1u << lanes_used) - 1u;
  TorusPacketResult packet_result;
  intersect_torus_near_packet(torus, packet, t_min, packet_result);
  const std::optional<double> unhinted = intersect_torus(torus, ray, t_min, t_max);
  for (int lane = 0; lane < lanes_used; ++lane) {
    const std::optional<double> scalar =
        lane < n_hints ? intersect_torus_near(torus, ray, t_min, t_max, hints[lane]) : unhinted;
    const bool hit = (packet_result.hit >> lane) & 1u;
    if (hit != scalar.has_value() || (hit && !(packet_result.t[lane] == *scalar))) {
      ++st.wrong;
      if (std::getenv("ADSX_STABILITY_VERBOSE"))
        std::printf("  packet differs: o=(%a,%a,%a) d=(%a,%a,%a) lane %d\n", ray.origin.x,
                    ray.origin.y, ray.origin.z, ray.dir.x, ray.dir.y, ray.dir.z, lane);
    }
  }
  for (int i = 0; i < n_hints; ++i) {
    TorusSolveInfo info;
    const std::optional<double> t = intersect_torus_near(torus, ray, t_min, t_max, hints[i], &info);
    ++st.hinted;
    if (info.used_hint) ++st.hint_certified;
    if (n_exp > 0 && !t) ++st.misses;
    if (n_exp == 0 && t) ++st.false_hits;
    if (n_exp == 0 || !t) continue;
    const double err = double(oracle::qabs(oracle::quad(*t) - expected[0])) * len / S;
    st.max_error = std::max(st.max_error, err);
    if (!(err <= depth_tolerance)) {
      ++st.wrong;
      if (std::getenv("ADSX_STABILITY_VERBOSE"))
        std::printf("  hint wrong: o=(%a,%a,%a) d=(%a,%a,%a) hint %.17g got %.17g exp %.17g\n",
                    ray.origin.x, ray.origin.y, ray.origin.z, ray.dir.x, ray.dir.y, ray.dir.z,
                    hints[i], *t, double(expected[0]));
    }
  }
}

// Compares the solver with the oracle on one ray.
void check_ray(const Torus& torus, const Ray& ray, double t_min, double t_max, Stats& st) {
  const double S = torus_bounding_radius(torus);
  const double o[3] = {ray.origin.x, ray.origin.y, ray.origin.z};
  const double d[3] = {ray.dir.x, ray.dir.y, ray.dir.z};
  oracle::quad all[4], expected[4];
  const int n_all = oracle::torus_roots_quad(torus.major_radius, torus.minor_radius, o, d, all);
  int n_exp = 0;
  for (int i = 0; i < n_all; ++i)
    if (all[i] > t_min && all[i] < t_max) expected[n_exp++] = all[i];
  if (t_max == infinity) dump_ray(torus, ray, t_min, expected, n_exp);

  double got[4];
  TorusSolveInfo info;
  const int n_got = torus_roots(torus, ray, t_min, t_max, got, TorusSolver::robust, &info);
  ++st.rays;
  if (info.used_fallback) ++st.fallbacks;
  // The first-hit and any-hit queries take shorter paths; they must agree exactly.
  const std::optional<double> first = intersect_torus(torus, ray, t_min, t_max);
  const bool occluded = torus_occludes(torus, ray, t_min, t_max);
  if (first.has_value() != (n_got > 0) || (first && *first != got[0]) || occluded != (n_got > 0)) {
    ++st.wrong;
    return;
  }
  check_hints(torus, ray, t_min, t_max, expected, n_exp, got, n_got, st);
  check_float(torus, ray, t_min, t_max, expected, n_exp, st);
  if (n_exp > 0 && n_got == 0) {
    ++st.misses;
    return;
  }
  if (n_exp == 0 && n_got > 0) {
    ++st.false_hits;
    return;
  }
  if (n_exp == 0) return;
  const double scale = std::sqrt(glm::dot(ray.dir, ray.dir)) / S;
  bool ok = n_got == n_exp;
  const int n = std::min(n_got, n_exp);
  for (int i = 0; i < n; ++i) {
    const double err = double(oracle::qabs(oracle::quad(got[i]) - expected[i])) * scale;
    if ((i == 0 || n_got == n_exp) && err > st.max_error && std::getenv("ADSX_STABILITY_VERBOSE"))
      std::printf("  max: root %d/%d err %.3g o=(%a,%a,%a) d=(%a,%a,%a) fallback %d\n", i, n_got, err, o[0], o[1], o[2], d[0], d[1], d[2], int(info.used_fallback));
    if (i == 0 || n_got == n_exp) st.max_error = std::max(st.max_error, err);
    if (!(err <= depth_tolerance)) ok = false;
  }
  if (!ok) {
    ++st.wrong;
    if (std::getenv("ADSX_STABILITY_VERBOSE")) {
      std::printf("  wrong: o=(%a,%a,%a) d=(%a,%a,%a) got %d exp %d\n", o[0], o[1], o[2], d[0], d[1], d[2], n_got, n_exp);
      for (int i = 0; i < 4; ++i)
        std::printf("    %d: got %.17g exp %.17g\n", i, i < n_got ? got[i] : 0.0, i < n_exp ? double(expected[i]) : 0.0);
    }
  }
}

void report(const std::string& name, const Stats& st) {
  flush_dump(name);
  std::printf("family %s: rays %ld, misses %ld, false %ld, wrong %ld, max |dt|/S %.2e, fallback %.3f%%, "
              "hinted %ld (coherent %.1f%%)\n",
              name.c_str(), st.rays, st.misses, st.false_hits, st.wrong, st.max_error,
              100.0 * double(st.fallbacks) / double(std::max(st.rays, 1L)), st.hinted,
              100.0 * double(st.hint_certified) / double(std::max(st.hinted, 1L)));
  std::printf("float %s: rays %ld, misses %ld, false %ld, wrong %ld (|dt| > %.0e S)\n", name.c_str(), st.rays,
              st.float_misses, st.float_false_hits, st.float_wrong, float_depth_tolerance);
  EXPECT_EQ(st.misses, 0);
  EXPECT_EQ(st.false_hits, 0);
  EXPECT_EQ(st.wrong, 0);
  EXPECT_LE(st.max_error, depth_tolerance);
  EXPECT_GE(st.rays, rays_per_family);
}

// Point and outward normal of the parametric torus (θ around +y, φ around the tube).
void surface_point(const Torus& t, double theta, double phi, Vec3& p, Vec3& n) {
  const double R = t.major_radius, r = t.minor_radius;
  const double w = R + r * std::cos(phi);
  p = Vec3(w * std::cos(theta), r * std::sin(phi), -w * std::sin(theta));
  n = Vec3(std::cos(phi) * std::cos(theta), std::sin(phi), -std::cos(phi) * std::sin(theta));
}

void tangent_basis(const Vec3& n, Vec3& a, Vec3& b) {
  const Vec3 helper = std::abs(n.x) < 0.6 ? Vec3(1, 0, 0) : Vec3(0, 1, 0);
  a = glm::normalize(glm::cross(n, helper));
  b = glm::cross(n, a);
}

// A camera at distance `distance` in a random direction, looking at the centre, rays
// through a square of half-size 1.1·S at the centre; dir has a random length.
Ray camera_ray(const Torus& t, Rng& rng, const Vec3& eye) {
  const double S = torus_bounding_radius(t);
  Vec3 a, b;
  tangent_basis(glm::normalize(eye), a, b);
  const Vec3 target = rng.uniform(-1.1, 1.1) * S * a + rng.uniform(-1.1, 1.1) * S * b;
  return Ray{eye, (target - eye) * rng.log_uniform(-1.0, 1.0)};
}

// A ray aimed at a random surface point, jittered by up to `jitter`·r.
Ray aimed_ray(const Torus& t, Rng& rng, const Vec3& eye, double jitter) {
  Vec3 p, n;
  surface_point(t, rng.uniform(0, 2 * pi), rng.uniform(0, 2 * pi), p, n);
  const Vec3 target = p + jitter * t.minor_radius * rng.uniform() * rng.unit_vector();
  return Ray{eye, target - eye};
}

// A ray tangent to the surface at a random point, moved along the normal by
// ±10^[-9,-3]·r (inward rays graze through the tube, outward ones pass just outside).
Ray grazing_ray(const Torus& t, Rng& rng) {
  const double S = torus_bounding_radius(t);
  Vec3 p, n, a, b;
  surface_point(t, rng.uniform(0, 2 * pi), rng.uniform(0, 2 * pi), p, n);
  tangent_basis(n, a, b);
  const double angle = rng.uniform(0, 2 * pi);
  const Vec3 dir = std::cos(angle) * a + std::sin(angle) * b;
  const double offset = rng.sign() * rng.log_uniform(-9.0, -3.0) * t.minor_radius;
  const double len = rng.log_uniform(-1.0, 1.0);
  return Ray{p + offset * n - 3.0 * S * dir, dir * len};
}

Vec3 random_eye(const Torus& t, Rng& rng, double distance_in_S) {
  return distance_in_S * torus_bounding_radius(t) * rng.unit_vector();
}

void run_camera_mix(const std::string& name, const Torus& torus, uint64_t seed,
                    double grazing_fraction) {
  Rng rng(seed);
  Stats st;
  Vec3 eye = random_eye(torus, rng, 5.0);
  for (int i = 0; i < rays_per_family; ++i) {
    if (i % 1000 == 0) eye = random_eye(torus, rng, 5.0);
    const double pick = rng.uniform();
    Ray ray;
    if (pick < grazing_fraction) ray = grazing_ray(torus, rng);
    else if (pick < 0.5 * (1.0 + grazing_fraction)) ray = camera_ray(torus, rng, eye);
    else ray = aimed_ray(torus, rng, eye, 2.0);
    check_ray(torus, ray, 0.0, infinity, st);
  }
  report(name, st);
}

// The oracle itself on rays with known answers.
TEST(TorusOracle, RingPlaneAxisRays) {
  const double R = 1.0, r = 0.25;
  const double o[3] = {-3.0, 0.0, 0.0}, d[3] = {1.0, 0.0, 0.0};
  oracle::quad roots[4];
  ASSERT_EQ(oracle::torus_roots_quad(R, r, o, d, roots), 4);
  const double expected[4] = {3.0 - (R + r), 3.0 - (R - r), 3.0 + (R - r), 3.0 + (R + r)};
  for (int i = 0; i < 4; ++i) EXPECT_LT(double(oracle::qabs(roots[i] - expected[i])), 1e-28) << i;
  // Negative control: a ray above the tube misses.
  const double above[3] = {-3.0, 0.3, 0.0};
  EXPECT_EQ(oracle::torus_roots_quad(R, r, above, d, roots), 0);
}

TEST(TorusOracle, SpindleNearAxisRay) {
  // Spindle R = 1, r = 1.5: a vertical ray at distance 1e-6 from the axis crosses the
  // outer surface and the lemon near each cusp y = ±sqrt(r² − R²): the
  // surface; the exact crossings solve (ρ ∓ R)² + y² = r² at ρ = 1e-6.
  const double R = 1.0, r = 1.5, rho = 1e-6;
  const double o[3] = {rho, 5.0, 0.0}, d[3] = {0.0, -1.0, 0.0};
  oracle::quad roots[4];
  ASSERT_EQ(oracle::torus_roots_quad(R, r, o, d, roots), 4);
  const oracle::quad y_outer = sqrtq(oracle::quad(r) * r - (oracle::quad(rho) - R) * (oracle::quad(rho) - R));
  const oracle::quad y_lemon = sqrtq(oracle::quad(r) * r - (oracle::quad(rho) + R) * (oracle::quad(rho) + R));
  const oracle::quad expected[4] = {5 - y_outer, 5 - y_lemon, 5 + y_lemon, 5 + y_outer};
  for (int i = 0; i < 4; ++i) EXPECT_LT(double(oracle::qabs(roots[i] - expected[i])), 1e-28) << i;
}

TEST(TorusStability, CameraRays) { run_camera_mix("camera", Torus{1.0, 0.25}, 1, 0.0); }

TEST(TorusStability, Grazing) {
  Rng rng(2);
  Stats st;
  const Torus torus{1.0, 0.25};
  for (int i = 0; i < rays_per_family; ++i) check_ray(torus, grazing_ray(torus, rng), 0.0, infinity, st);
  report("grazing", st);
}

// Rays parallel to the axis: uniform over the disc, and grazing the inner and outer
// equators (tangent there) with offsets ±10^[-9,-3]·r.
TEST(TorusStability, AxisParallel) {
  Rng rng(3);
  Stats st;
  const Torus torus{1.0, 0.25};
  const double R = torus.major_radius, r = torus.minor_radius, S = R + r;
  for (int i = 0; i < rays_per_family; ++i) {
    const int kind = i % 4;
    double rho;
    if (kind == 0) rho = 1.05 * S * std::sqrt(rng.uniform());
    else if (kind == 1) rho = R - r + rng.sign() * rng.log_uniform(-9, -3) * r;
    else if (kind == 2) rho = R + r + rng.sign() * rng.log_uniform(-9, -3) * r;
    else rho = rng.uniform(0.0, R - r);  // through the hole
    const double a = rng.uniform(0, 2 * pi), side = rng.sign();
    const Ray ray{Vec3(rho * std::cos(a), 2.0 * side * S, rho * std::sin(a)),
                  Vec3(0.0, -side * rng.log_uniform(-1, 1), 0.0)};
    check_ray(torus, ray, 0.0, infinity, st);
  }
  report("axis-parallel", st);
}

TEST(TorusStability, ThinTorus1em2) { run_camera_mix("thin r/R=1e-2", Torus{1.0, 1e-2}, 41, 0.5); }
TEST(TorusStability, ThinTorus1em3) { run_camera_mix("thin r/R=1e-3", Torus{1.0, 1e-3}, 42, 0.5); }
TEST(TorusStability, ThinTorus1em4) { run_camera_mix("thin r/R=1e-4", Torus{1.0, 1e-4}, 43, 0.5); }

// Horn and spindle: camera views plus rays passing 10^[-9,-1]·S from a cusp, half of
// them parallel to the axis and half tilted by up to 45°.
void run_cusp_family(const std::string& name, const Torus& torus, uint64_t seed) {
  Rng rng(seed);
  Stats st;
  const double R = torus.major_radius, r = torus.minor_radius, S = R + r;
  const double cusp_y = std::sqrt(std::max(0.0, r * r - R * R));
  Vec3 eye = random_eye(torus, rng, 5.0);
  for (int i = 0; i < rays_per_family; ++i) {
    if (i % 1000 == 0) eye = random_eye(torus, rng, 5.0);
    Ray ray;
    const int kind = i % 4;
    if (kind == 0) {
      ray = camera_ray(torus, rng, eye);
    } else if (kind == 1) {
      ray = aimed_ray(torus, rng, eye, 2.0);
    } else {
      const Vec3 cusp(0.0, rng.sign() * cusp_y, 0.0);
      Vec3 dir(0.0, rng.sign(), 0.0);
      if (kind == 3) {
        const double tilt = rng.uniform(0.0, pi / 4), az = rng.uniform(0, 2 * pi);
        dir = Vec3(std::sin(tilt) * std::cos(az), std::cos(tilt) * dir.y, std::sin(tilt) * std::sin(az));
      }
      Vec3 a, b;
      tangent_basis(dir, a, b);
      const double az = rng.uniform(0, 2 * pi);
      const Vec3 through = cusp + rng.log_uniform(-9, -1) * S * (std::cos(az) * a + std::sin(az) * b);
      ray = Ray{through - 3.0 * S * dir, dir};
    }
    check_ray(torus, ray, 0.0, infinity, st);
  }
  report(name, st);
}

TEST(TorusStability, Horn) { run_cusp_family("horn r=R", Torus{1.0, 1.0}, 51); }
TEST(TorusStability, Spindle) { run_cusp_family("spindle r=1.5R", Torus{1.0, 1.5}, 52); }

// Cameras at 1e2..1e5·S aimed at random points of a ball of radius 1.1·S.
TEST(TorusStability, FarCamera) {
  Rng rng(6);
  Stats st;
  const Torus torus{1.0, 0.25};
  const double S = torus_bounding_radius(torus);
  Vec3 eye(0.0);
  for (int i = 0; i < rays_per_family; ++i) {
    const double distance = std::pow(10.0, 2 + (i % 4));
    if (i % 4000 < 4) eye = random_eye(torus, rng, distance);
    const Vec3 e = glm::normalize(eye) * distance * S;
    const Vec3 target = 1.1 * S * std::cbrt(rng.uniform()) * rng.unit_vector();
    check_ray(torus, Ray{e, target - e}, 0.0, infinity, st);
  }
  report("far camera 1e2..1e5 S", st);
}

TEST(TorusStability, TinyScale) { run_camera_mix("tiny R=1e-3", Torus{1e-3, 2.5e-4}, 71, 0.3); }
TEST(TorusStability, HugeScale) { run_camera_mix("huge R=1e4", Torus{1e4, 2.5e3}, 72, 0.3); }

// Rays in the ring plane tangent to a circle of radius R − r ± 10^[-9,-3]·r: the pair of
// roots at the inner wall is nearly double.
TEST(TorusStability, InnerEquatorTangent) {
  Rng rng(8);
  Stats st;
  const Torus torus{1.0, 0.25};
  const double R = torus.major_radius, r = torus.minor_radius, S = R + r;
  for (int i = 0; i < rays_per_family; ++i) {
    const double rho = R - r + rng.sign() * rng.log_uniform(-9, -3) * r;
    const double a = rng.uniform(0, 2 * pi);
    const Vec3 p(rho * std::cos(a), 0.0, rho * std::sin(a));
    const Vec3 dir = Vec3(-std::sin(a), 0.0, std::cos(a)) * rng.sign();
    check_ray(torus, Ray{p - 3.0 * S * dir, dir * rng.log_uniform(-1, 1)}, 0.0, infinity, st);
  }
  report("inner equator tangent", st);
}

// Shadow rays: origin = a surface point (rounded to double), N·d in [1e-6, 1]; the first
// root after t_min = 1e-9·S/|d| must be the real occluder, never the start point.
TEST(TorusStability, ShadowRays) {
  Rng rng(9);
  Stats st;
  const Torus tori[3] = {{1.0, 0.25}, {100.0, 25.0}, {1.0, 0.01}};
  for (int i = 0; i < rays_per_family; ++i) {
    const Torus& torus = tori[i % 3];
    Vec3 p, n, a, b;
    surface_point(torus, rng.uniform(0, 2 * pi), rng.uniform(0, 2 * pi), p, n);
    tangent_basis(n, a, b);
    const double cos_n = (i % 2) ? rng.uniform(1e-6, 1.0) : rng.log_uniform(-6, 0);
    const double az = rng.uniform(0, 2 * pi);
    const double sin_n = std::sqrt(std::max(0.0, 1.0 - cos_n * cos_n));
    const Vec3 dir = cos_n * n + sin_n * (std::cos(az) * a + std::sin(az) * b);
    const double len = rng.log_uniform(-1, 1);
    const double t_min = 1e-9 * torus_bounding_radius(torus) / len;
    check_ray(torus, Ray{p, dir * len}, t_min, infinity, st);
  }
  report("shadow rays", st);
}

// Origins inside the tube (a surface point moved inwards by up to the tube's diameter),
// random directions: the first root is where the ray leaves, f < 0 before it (the
// coherent path's second certificate, and a camera inside the tube).
TEST(TorusStability, InsideTheTube) {
  Rng rng(10);
  Stats st;
  const Torus tori[3] = {{1.0, 0.25}, {1.0, 1.0}, {1.0, 0.01}};
  for (int i = 0; i < rays_per_family; ++i) {
    const Torus& torus = tori[i % 3];
    Vec3 p, n;
    surface_point(torus, rng.uniform(0, 2 * pi), rng.uniform(0, 2 * pi), p, n);
    const Vec3 origin = p - rng.uniform(1e-6, 2.0) * torus.minor_radius * n;
    check_ray(torus, Ray{origin, rng.unit_vector() * rng.log_uniform(-1, 1)}, 0.0, infinity, st);
  }
  report("inside the tube", st);
}

}  // namespace
}  // namespace adsx
