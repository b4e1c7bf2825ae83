// The mesh BVH: identical to brute force, watertight on shared edges and vertices, and
// close to the analytic torus it tessellates.

#include "geometry/mesh_accel.h"

#include "geometry/torus.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace adsx {
namespace {

double uniform(std::mt19937_64& gen) { return double(gen() >> 11) * 0x1.0p-53; }

Vec3 random_unit(std::mt19937_64& gen) {
  const double z = 2 * uniform(gen) - 1, a = 2 * pi * uniform(gen);
  const double s = std::sqrt(1 - z * z);
  return Vec3(s * std::cos(a), z, s * std::sin(a));
}

// Nearest hit by testing every triangle; ties go to the lower index.
std::optional<MeshHit> brute_force(const TriangleMesh& m, const Ray& ray, double t_min, double t_max) {
  std::optional<MeshHit> best;
  for (int k = 0; k < int(m.triangles.size()); ++k) {
    const auto& t = m.triangles[k];
    auto h = intersect_triangle(ray, m.positions[t[0]], m.positions[t[1]], m.positions[t[2]], t_min, t_max);
    if (h && (!best || h->t < best->t)) {
      best = h;
      best->triangle = k;
    }
  }
  return best;
}

TEST(MeshAccel, MatchesBruteForceOnRandomRays) {
  const TriangleMesh mesh = make_torus_mesh(1.0, 0.4, 40, 20);
  const MeshAccel accel(mesh);
  std::mt19937_64 gen(21);
  int hits = 0, misses = 0;
  for (int i = 0; i < 3000; ++i) {
    // Half from outside towards the torus, half from inside the bounding box anywhere.
    const Vec3 o = (i % 2) ? 4.0 * random_unit(gen) : 1.2 * random_unit(gen) * uniform(gen);
    const Vec3 target = 1.4 * random_unit(gen) * uniform(gen);
    const Ray ray{o, (target - o) * (0.5 + uniform(gen))};
    const auto expected = brute_force(mesh, ray, 0.0, infinity);
    const auto got = accel.intersect(ray, 0.0, infinity);
    ASSERT_EQ(expected.has_value(), got.has_value()) << i;
    EXPECT_EQ(accel.occluded(ray, 0.0, infinity), got.has_value());
    if (!got) {
      ++misses;
      continue;
    }
    ++hits;
    EXPECT_EQ(got->triangle, expected->triangle) << i;
    EXPECT_EQ(got->t, expected->t) << i;
    EXPECT_EQ(got->b1, expected->b1) << i;
    // t_max just below the hit excludes it from both.
    const double t_max = got->t * (1 - 1e-12);
    const auto cut = accel.intersect(ray, 0.0, t_max);
    const auto cut_bf = brute_force(mesh, ray, 0.0, t_max);
    ASSERT_EQ(cut.has_value(), cut_bf.has_value());
    if (cut) {
      EXPECT_EQ(cut->triangle, cut_bf->triangle);
    }
  }
  EXPECT_GT(hits, 500);
  EXPECT_GT(misses, 100);  // negative controls present
}

TEST(MeshAccel, WatertightOnSharedVerticesAndEdges) {
  const TriangleMesh mesh = make_torus_mesh(1.0, 0.25, 64, 32);
  const MeshAccel accel(mesh);
  std::mt19937_64 gen(22);
  long rays = 0, lost = 0;
  for (const auto& t : mesh.triangles) {
    const Vec3 targets[2] = {mesh.positions[t[0]],
                             0.5 * (mesh.positions[t[0]] + mesh.positions[t[1]])};  // exact in double
    for (const Vec3& target : targets) {
      // From the outer side, so the target is usually the first surface on the ray.
      const Vec3 eye = target + 2.0 * glm::normalize(mesh.normals[t[0]] + 0.7 * random_unit(gen));
      const Ray ray{eye, target - eye};  // reaches the target at t = 1
      const auto h = accel.intersect(ray, 0.0, 1.0 + 1e-9);
      ++rays;
      if (!h) ++lost;
    }
  }
  EXPECT_EQ(lost, 0) << "of " << rays;
}

TEST(MeshAccel, FineMeshAgreesWithAnalyticTorusWithinSagitta) {
  const double R = 1.0, r = 0.25;
  const int rings = 512, sides = 256;
  const MeshAccel accel(make_torus_mesh(R, r, rings, sides));
  const Torus torus{R, r};
  // Largest distance between the tessellation and the surface: the chord sagittas of
  // the outer parallel and of the tube circle, plus float rounding.
  const double sagitta = (R + r) * (1 - std::cos(pi / rings)) + r * (1 - std::cos(pi / sides)) + 1e-6;
  std::mt19937_64 gen(23);
  int compared = 0;
  for (int i = 0; i < 4000; ++i) {
    const Vec3 eye = 5.0 * random_unit(gen);
    const Vec3 target = 1.3 * random_unit(gen) * uniform(gen);
    const Ray ray{eye, glm::normalize(target - eye)};
    const auto mesh_hit = accel.intersect(ray, 0.0, infinity);
    const auto exact = intersect_torus(torus, ray, 0.0, infinity);
    if (!mesh_hit || !exact) continue;
    const double cos_in = -glm::dot(torus_normal(torus, ray.at(*exact)), ray.dir);
    if (cos_in < 0.3) continue;  // near silhouettes the depth difference is unbounded
    ++compared;
    EXPECT_LT(std::abs(mesh_hit->t - *exact), sagitta / cos_in + 1e-9) << i;
    const Vec3 n = accel.shading_normal(*mesh_hit);
    EXPECT_NEAR(glm::length(n), 1.0, 1e-12);
    EXPECT_GT(glm::dot(n, accel.geometric_normal(*mesh_hit)), 0.99);
  }
  EXPECT_GT(compared, 1000);
}

TEST(MeshAccel, ShadingNormalInterpolatesVertexNormals) {
  const TriangleMesh mesh = make_torus_mesh(1.0, 0.25, 8, 6);
  const MeshAccel accel(mesh);
  MeshHit h;
  h.triangle = 5;
  h.b0 = 1.0;
  EXPECT_EQ(accel.shading_normal(h), glm::normalize(mesh.normals[mesh.triangles[5][0]]));
  h.b0 = 0.5;
  h.b2 = 0.5;
  const Vec3 mid = glm::normalize(mesh.normals[mesh.triangles[5][0]] + mesh.normals[mesh.triangles[5][2]]);
  EXPECT_LT(glm::length(accel.shading_normal(h) - mid), 1e-15);
}

TEST(MeshAccel, EmptyMeshNeverHits) {
  const MeshAccel accel(TriangleMesh{});
  EXPECT_FALSE(accel.intersect(Ray{Vec3(0.0), Vec3(1, 0, 0)}, 0.0, infinity));
  EXPECT_FALSE(accel.occluded(Ray{Vec3(0.0), Vec3(1, 0, 0)}, 0.0, infinity));
}

}  // namespace
}  // namespace adsx
