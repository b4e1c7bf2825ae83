// The analytic torus: known roots, re-intersection from the surface, normals. The hard
// ray families against a quad-precision oracle live in tests/stability/.

#include "geometry/torus.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <optional>
#include <random>

namespace adsx {
namespace {

double uniform(std::mt19937_64& gen) { return double(gen() >> 11) * 0x1.0p-53; }

Vec3 surface_point(const Torus& t, double theta, double phi) {
  const double w = t.major_radius + t.minor_radius * std::cos(phi);
  return Vec3(w * std::cos(theta), t.minor_radius * std::sin(phi), -w * std::sin(theta));
}

// Gradient of the expanded implicit form f = (|p|² + R² − r²)² − 4R²(x² + z²).
Vec3 gradient(const Torus& t, const Vec3& p) {
  const double R = t.major_radius, r = t.minor_radius;
  const double k = glm::dot(p, p) + R * R - r * r;
  return 4.0 * k * p - 8.0 * R * R * Vec3(p.x, 0.0, p.z);
}

TEST(Torus, RingPlaneRayHasFourKnownRoots) {
  const Torus torus{1.0, 0.25};
  const Ray ray{Vec3(-3.0, 0.0, 0.0), Vec3(2.0, 0.0, 0.0)};  // |dir| = 2: t halves
  double roots[4];
  ASSERT_EQ(torus_roots(torus, ray, 0.0, infinity, roots), 4);
  const double expected[4] = {1.75, 2.25, 3.75, 4.25};  // x = ∓(R ± r) from x = −3
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(roots[i], expected[i] / 2.0, 1e-15) << i;
  // t_min and t_max cut the list.
  ASSERT_EQ(torus_roots(torus, ray, 1.0, 2.0, roots), 2);
  EXPECT_NEAR(roots[0], 1.125, 1e-15);
  EXPECT_NEAR(roots[1], 1.875, 1e-15);
  EXPECT_NEAR(*intersect_torus(torus, ray, 1.0, 2.0), 1.125, 1e-15);
}

// The coherent query: whatever the hint (the true first root, a later root, a point
// between roots, useless or non-finite values), the answer is the first root in range.
// A hint near the first root takes the coherent path, and so does one before the search
// interval, which starts Newton at the interval's entry: here that is the sphere
// |p| = R + r, on which the first root lies.
TEST(Torus, NearQueryAnswersTheFirstRootForAnyHint) {
  const Torus torus{1.0, 0.25};
  const Ray ray{Vec3(-3.0, 0.0, 0.0), Vec3(2.0, 0.0, 0.0)};  // roots 0.875, 1.125, 1.875, 2.125
  const double hints[] = {0.875, 0.8751, 1.125, 1.5, 2.125, 0.0, -5.0, 1e300,
                          infinity, -infinity, std::nan("")};
  for (double hint : hints) {
    TorusSolveInfo info;
    const std::optional<double> t = intersect_torus_near(torus, ray, 0.0, infinity, hint, &info);
    ASSERT_TRUE(t) << "hint " << hint;
    EXPECT_NEAR(*t, 0.875, 1e-15) << "hint " << hint;
    const bool good = hint == 0.875 || hint == 0.8751 || hint <= 0.0;  // to the first root
    const bool bad = hint >= 1.0 || std::isnan(hint);  // to a later root, or no hint
    if (good || bad) {
      EXPECT_EQ(info.used_hint, good) << "hint " << hint;
    }
  }
  // t_min cuts the first root off: the second is the answer, from its own hint too.
  EXPECT_NEAR(*intersect_torus_near(torus, ray, 1.0, infinity, 1.125), 1.125, 1e-15);
  EXPECT_NEAR(*intersect_torus_near(torus, ray, 1.0, infinity, 0.875), 1.125, 1e-15);
  // A miss stays a miss, and a camera inside the tube leaves it (g > 0 certificate).
  EXPECT_FALSE(intersect_torus_near(torus, Ray{Vec3(-3.0, 0.5, 0.0), Vec3(1.0, 0.0, 0.0)}, 0.0, infinity, 3.0));
  TorusSolveInfo inside;
  const Ray from_tube{Vec3(1.0, 0.0, 0.0), Vec3(0.0, 1.0, 0.0)};
  EXPECT_NEAR(*intersect_torus_near(torus, from_tube, 0.0, infinity, 0.25, &inside), 0.25, 1e-15);
  EXPECT_TRUE(inside.used_hint);
}

TEST(Torus, VerticalRaysKnownAnswers) {
  const Torus torus{1.0, 0.25};
  double roots[4];
  // Through the top and bottom of the tube at ρ = R.
  ASSERT_EQ(torus_roots(torus, Ray{Vec3(0.0, 2.0, 1.0), Vec3(0, -1, 0)}, 0.0, infinity, roots), 2);
  EXPECT_NEAR(roots[0], 1.75, 1e-15);
  EXPECT_NEAR(roots[1], 2.25, 1e-15);
  // Negative controls: along the axis through the hole, and outside the ring.
  EXPECT_EQ(torus_roots(torus, Ray{Vec3(0.0, 2.0, 0.0), Vec3(0, -1, 0)}, 0.0, infinity, roots), 0);
  EXPECT_FALSE(torus_occludes(torus, Ray{Vec3(1.3, 2.0, 0.0), Vec3(0, -1, 0)}, 0.0, infinity));
  EXPECT_TRUE(torus_occludes(torus, Ray{Vec3(1.2, 2.0, 0.0), Vec3(0, -1, 0)}, 0.0, infinity));
}

TEST(Torus, SpindleAxisRaysCrossLemonAndApple) {
  // R = 1, r = 1.5: a vertical ray at ρ crosses (ρ − R)² + y² = r² (outer) and
  // (ρ + R)² + y² = r² (the inner lemon), twice each.
  const Torus torus{1.0, 1.5};
  for (double rho : {0.3, 1e-3, 1e-7}) {
    double roots[4];
    ASSERT_EQ(torus_roots(torus, Ray{Vec3(rho, 3.0, 0.0), Vec3(0, -1, 0)}, 0.0, infinity, roots), 4) << rho;
    const double y_out = std::sqrt(2.25 - (rho - 1) * (rho - 1));
    const double y_in = std::sqrt(2.25 - (rho + 1) * (rho + 1));
    const double expected[4] = {3 - y_out, 3 - y_in, 3 + y_in, 3 + y_out};
    for (int i = 0; i < 4; ++i) EXPECT_NEAR(roots[i], expected[i], 1e-13) << rho << " " << i;
  }
}

TEST(Torus, HornTorusRayThroughCuspRegion) {
  // Horn R = r = 1: a vertical ray at small ρ enters near y = −√(2ρ − ρ²) and leaves at
  // +√(2ρ − ρ²), where (ρ − 1)² + y² = 1.
  const Torus torus{1.0, 1.0};
  const double rho = 1e-6;
  double roots[4];
  ASSERT_EQ(torus_roots(torus, Ray{Vec3(0.0, 3.0, rho), Vec3(0, -1, 0)}, 0.0, infinity, roots), 2);
  const double y = std::sqrt(2 * rho - rho * rho);
  EXPECT_NEAR(roots[0], 3 - y, 1e-14);
  EXPECT_NEAR(roots[1], 3 + y, 1e-14);
}

// pbrt-style re-intersection: rays leaving a surface point outward never hit the surface
// again near their start on the convex (outer) half; anywhere, a reported hit is on the
// surface and no root lies below t_min.
// A random point of the surface (θ and φ uniform), its outward normal, and a random
// direction on the normal's side (not of unit length).
struct SurfaceSample {
  double phi;  // around the tube: cos φ > 0 on the outer, convex side
  Vec3 p, n, above;
};
SurfaceSample random_surface_sample(const Torus& torus, std::mt19937_64& gen) {
  const double theta = 2 * pi * uniform(gen), phi = 2 * pi * uniform(gen);
  SurfaceSample s;
  s.phi = phi;
  s.p = surface_point(torus, theta, phi);
  s.n = torus_normal(torus, s.p);
  s.above = 2.0 * Vec3(uniform(gen), uniform(gen), uniform(gen)) - 1.0;
  if (glm::dot(s.above, s.n) < 0) s.above = -s.above;
  return s;
}

TEST(Torus, RaysLeavingTheSurfaceDoNotSelfIntersect) {
  std::mt19937_64 gen(11);
  for (const Torus torus : {Torus{1.0, 0.25}, Torus{1.0, 0.01}, Torus{100.0, 25.0}}) {
    const double S = torus_bounding_radius(torus);
    for (int i = 0; i < 20000; ++i) {
      const SurfaceSample sample = random_surface_sample(torus, gen);
      const Vec3 p = sample.p, n = sample.n, d = sample.above;
      if (glm::dot(d, n) < 1e-3 * glm::length(d)) continue;
      const double t_min = 1e-9 * S / glm::length(d);
      double roots[4];
      const int count = torus_roots(torus, Ray{p, d}, t_min, infinity, roots);
      const bool convex = std::cos(sample.phi) > 0.05;
      if (convex && count > 0) {
        // The convex patch curves away: any hit is far, on another part of the torus.
        EXPECT_GT(roots[0] * glm::length(d), 1e-2 * torus.minor_radius) << i;
      }
      for (int k = 0; k < count; ++k) {
        const Vec3 q = p + roots[k] * d;
        const double rho = std::sqrt(q.x * q.x + q.z * q.z);
        EXPECT_NEAR(std::hypot(rho - torus.major_radius, q.y), torus.minor_radius, 1e-12 * S);
      }
    }
  }
}

// The tori of the certificate tests: plain, thin, horn and a large scale.
const Torus certificate_tori[] = {{1.0, 0.25}, {1.0, 0.01}, {1.0, 1.0}, {100.0, 25.0}};

// A random unit tangent at a surface point of normal n; false (draw again) when the
// random vector was too close to n.
bool random_tangent(const Vec3& n, std::mt19937_64& gen, Vec3& tangent) {
  tangent = glm::cross(n, 2.0 * Vec3(uniform(gen), uniform(gen), uniform(gen)) - 1.0);
  if (!(glm::length(tangent) > 1e-3)) return false;
  tangent = glm::normalize(tangent);
  return true;
}

// The any-hit query settles most shadow rays by the miss certificate. A certified miss
// must never hide a root the robust solver finds: shadow rays as the renderer casts
// them (from 1e-9·S off the surface, towards positional and directional lights) and
// rays grazing the tube from outside at 1e-14·S … 1e-2·S, which pass closest to the
// surface where the certificate's margin is tightest.
TEST(Torus, MissCertificateNeverHidesARoot) {
  std::mt19937_64 gen(23);
  for (const Torus& torus : certificate_tori) {
    const double S = torus_bounding_radius(torus);
    int shadow_misses = 0, shadow_certified = 0, grazing_hits = 0, grazing_certified = 0;
    for (int i = 0; i < 20000; ++i) {
      // A shadow ray: a light in a random direction, n · l > 0, positional (t_max at the
      // light) or directional.
      const SurfaceSample sample = random_surface_sample(torus, gen);
      const Vec3 p = sample.p, n = sample.n, l = sample.above;
      const bool positional = i % 2 == 0;
      const double t_max = positional ? (1.5 + 4.0 * uniform(gen)) * S : infinity;
      const Ray shadow{p + 1e-9 * S * n, glm::normalize(l)};
      double roots[4];
      const int count = torus_roots(torus, shadow, 0.0, t_max, roots);
      const bool certified = torus_miss_certified(torus, shadow, 0.0, t_max);
      EXPECT_FALSE(certified && count > 0) << "shadow ray " << i << " has " << count << " roots";
      EXPECT_EQ(torus_occludes(torus, shadow, 0.0, t_max), count > 0) << i;
      shadow_misses += count == 0;
      shadow_certified += certified;
      // A ray tangent to the surface at p, moved outward by h: it misses the tube near p
      // by h, or (on the inner, saddle-shaped side) crosses it close by.
      Vec3 tangent;
      if (!random_tangent(n, gen, tangent)) continue;
      const double h = S * std::pow(10.0, -14.0 + 12.0 * uniform(gen));
      const Ray grazing{p + h * n - 3.0 * S * tangent, tangent};
      const int grazing_count = torus_roots(torus, grazing, 0.0, infinity, roots);
      const bool grazing_miss = torus_miss_certified(torus, grazing, 0.0, infinity);
      EXPECT_FALSE(grazing_miss && grazing_count > 0) << "grazing ray " << i << ", h/S " << h / S;
      EXPECT_EQ(torus_occludes(torus, grazing, 0.0, infinity), grazing_count > 0) << i;
      grazing_hits += grazing_count > 0;
      grazing_certified += grazing_miss;
    }
    // The certificate is what makes the query fast: it must settle most unblocked
    // shadow rays, and both kinds of grazing ray must occur.
    EXPECT_GT(shadow_certified, 0.8 * shadow_misses) << S;
    EXPECT_GT(grazing_hits, 500) << S;
    EXPECT_GT(grazing_certified, 1000) << S;
    std::printf("R %g r %g: shadow misses %d, certified %d; grazing hits %d, certified misses %d\n",
                torus.major_radius, torus.minor_radius, shadow_misses, shadow_certified,
                grazing_hits, grazing_certified);
  }
}

// The any-hit query settles most blocked shadow rays by the hit certificate. A
// certified hit must be a root the robust solver finds in (t_min, t_max): blocked
// shadow rays as the renderer casts them; rays tangent to the tube 1e-14·S … 1e-2·S
// inside it, which cross it that shallowly (the inward twin of the grazing rays
// above); and those rays again, ended 1e-15·S … 1e-3·S before or after their first
// root, where the certificate's guard at t_max decides.
TEST(Torus, HitCertificateNeverInventsARoot) {
  std::mt19937_64 gen(29);
  for (const Torus& torus : certificate_tori) {
    const double S = torus_bounding_radius(torus);
    int shadow_blocked = 0, shadow_certified = 0, shallow_hits = 0, shallow_certified = 0;
    int ended_hits = 0, ended_misses = 0;
    const auto check = [&](const Ray& ray, double t_max, const char* kind, int i) {
      double roots[4];
      const int count = torus_roots(torus, ray, 0.0, t_max, roots);
      const bool certified = torus_hit_certified(torus, ray, 0.0, t_max);
      EXPECT_FALSE(certified && count == 0) << kind << " ray " << i << " has no root";
      EXPECT_EQ(torus_occludes(torus, ray, 0.0, t_max), count > 0) << kind << " ray " << i;
      return std::make_pair(count > 0 ? roots[0] : -1.0, certified);
    };
    for (int i = 0; i < 20000; ++i) {
      const SurfaceSample sample = random_surface_sample(torus, gen);
      const Vec3 p = sample.p, n = sample.n;
      const double t_max = i % 2 == 0 ? (1.5 + 4.0 * uniform(gen)) * S : infinity;
      const auto shadow = check(Ray{p + 1e-9 * S * n, glm::normalize(sample.above)}, t_max,
                                "shadow", i);
      shadow_blocked += shadow.first > 0.0;
      shadow_certified += shadow.second;
      Vec3 tangent;
      if (!random_tangent(n, gen, tangent)) continue;
      const double h = S * std::pow(10.0, -14.0 + 12.0 * uniform(gen));
      const Ray shallow{p - h * n - 3.0 * S * tangent, tangent};
      const auto crossing = check(shallow, infinity, "shallow", i);
      shallow_hits += crossing.first > 0.0;
      shallow_certified += crossing.second;
      if (!(crossing.first > 0.0)) continue;
      const double gap = S * std::pow(10.0, -15.0 + 12.0 * uniform(gen));
      const bool past = i % 2 == 0;
      const auto ended = check(shallow, crossing.first + (past ? gap : -gap), "ended", i);
      ended_hits += ended.first > 0.0;
      ended_misses += !past && ended.first < 0.0;
    }
    // The certificate must settle most blocked shadow rays (its 17 points sample a tube
    // of r/S = 0.01 less often: about half there), and every kind of ray must occur:
    // shallow crossings, and segments ending on either side of their root.
    const bool thin = torus.minor_radius < 0.1 * S;
    EXPECT_GT(shadow_certified, (thin ? 0.3 : 0.95) * shadow_blocked) << S;
    EXPECT_GT(shadow_blocked, thin ? 50 : 1000) << S;
    EXPECT_GT(shallow_certified, 1000) << S;
    EXPECT_GT(shallow_hits, shallow_certified + 1000) << S;
    EXPECT_GT(ended_hits, 1000) << S;
    EXPECT_GT(ended_misses, 1000) << S;
    std::printf("R %g r %g: shadow blocked %d, certified %d; shallow hits %d, certified %d; "
                "ended before the root %d, after %d\n",
                torus.major_radius, torus.minor_radius, shadow_blocked, shadow_certified,
                shallow_hits, shallow_certified, ended_misses, ended_hits);
  }
}

TEST(Torus, NormalIsTheNormalisedGradient) {
  std::mt19937_64 gen(12);
  for (const Torus torus : {Torus{1.0, 0.25}, Torus{1.0, 1.0}, Torus{1.0, 1.5}, Torus{3.0, 0.5}}) {
    for (int i = 0; i < 5000; ++i) {
      const Vec3 p = surface_point(torus, 2 * pi * uniform(gen), 2 * pi * uniform(gen));
      if (std::sqrt(p.x * p.x + p.z * p.z) < 1e-3) continue;  // cusps: tested below
      const Vec3 g = gradient(torus, p);
      const Vec3 n = torus_normal(torus, p);
      EXPECT_NEAR(glm::length(n), 1.0, 1e-15);
      EXPECT_LT(glm::length(n - glm::normalize(g)), 1e-9) << torus.minor_radius << " " << i;
    }
  }
}

TEST(Torus, NormalStaysAccurateOnThinTori) {
  // Against the parametric normal (cos φ cos θ, sin φ, −cos φ sin θ): from p − R·ring
  // direction the error is ~1e-16·S/r, where the expanded gradient would lose ~S²/r².
  std::mt19937_64 gen(13);
  const Torus torus{1.0, 1e-4};
  for (int i = 0; i < 5000; ++i) {
    const double theta = 2 * pi * uniform(gen), phi = 2 * pi * uniform(gen);
    const Vec3 expected(std::cos(phi) * std::cos(theta), std::sin(phi), -std::cos(phi) * std::sin(theta));
    EXPECT_LT(glm::length(torus_normal(torus, surface_point(torus, theta, phi)) - expected), 1e-10);
  }
}

TEST(Torus, NormalOnTheAxisPointsAwayFromTheRingPlane) {
  const Torus spindle{1.0, 1.5};
  const double yc = std::sqrt(1.5 * 1.5 - 1.0);
  EXPECT_EQ(torus_normal(spindle, Vec3(0.0, yc, 0.0)), Vec3(0.0, 1.0, 0.0));
  EXPECT_EQ(torus_normal(spindle, Vec3(0.0, -yc, 0.0)), Vec3(0.0, -1.0, 0.0));
  EXPECT_EQ(torus_normal(Torus{1.0, 1.0}, Vec3(0.0)), Vec3(0.0, 1.0, 0.0));
}

TEST(Torus, SpindleLemonNormalIsTheGradientDirection) {
  // On the inner lemon, (ρ + R)² + y² = r²: grad f points into the lemon (towards the
  // far ring point), which the normalised gradient must reproduce.
  const Torus spindle{1.0, 1.5};
  const double y = 0.5, rho = std::sqrt(2.25 - y * y) - 1.0;  // on the lemon
  const Vec3 p(rho, y, 0.0);
  EXPECT_LT(glm::length(torus_normal(spindle, p) - glm::normalize(gradient(spindle, p))), 1e-12);
}

TEST(Torus, SolverVariantsAgreeOnEasyRays) {
  std::mt19937_64 gen(14);
  const Torus torus{1.0, 0.25};
  int hits = 0;
  for (int i = 0; i < 2000; ++i) {
    const Vec3 target(2.4 * uniform(gen) - 1.2, 0.6 * uniform(gen) - 0.3, 2.4 * uniform(gen) - 1.2);
    const Ray ray{Vec3(0.5, 3.0, 5.0), target - Vec3(0.5, 3.0, 5.0)};
    const auto robust = intersect_torus(torus, ray, 0.0, infinity, TorusSolver::robust);
    for (TorusSolver v : {TorusSolver::closed_form, TorusSolver::closed_form_newton}) {
      const auto other = intersect_torus(torus, ray, 0.0, infinity, v);
      ASSERT_EQ(robust.has_value(), other.has_value()) << i;
      if (robust) {
        EXPECT_NEAR(*robust, *other, 1e-8);
      }
    }
    hits += robust.has_value();
  }
  EXPECT_GT(hits, 200);  // the set is not trivially all misses
}

TEST(Torus, DegenerateRaysMissWithoutCrashing) {
  const Torus torus{1.0, 0.25};
  double roots[4];
  EXPECT_EQ(torus_roots(torus, Ray{Vec3(-3, 0, 0), Vec3(0.0)}, 0.0, infinity, roots), 0);
  EXPECT_EQ(torus_roots(torus, Ray{Vec3(NAN, 0, 0), Vec3(1, 0, 0)}, 0.0, infinity, roots), 0);
  EXPECT_EQ(torus_roots(Torus{0.0, 0.0}, Ray{Vec3(-3, 0, 0), Vec3(1, 0, 0)}, 0.0, infinity, roots), 0);
}

}  // namespace
}  // namespace adsx
