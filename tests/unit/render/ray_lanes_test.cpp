// The 8-lane primary-ray set-up (render/ray_lanes.h) against the scalar code it must
// repeat bit for bit, on seeded random cameras, rays and transforms.

#include "core/transform.h"
#include "render/camera.h"
#include "render/ray_lanes.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>

namespace adsx {
namespace {

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

class Lanes : public ::testing::Test {
 protected:
  std::mt19937_64 rng{20261215};
  double uniform(double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng); }
  Vec3 vector(double scale) { return Vec3(uniform(-1, 1), uniform(-1, 1), uniform(-1, 1)) * scale; }
};

TEST_F(Lanes, CameraDirectionsAreRayThroughs) {
  int compared = 0;
  for (int n = 0; n < 2000; ++n) {
    PinholeCamera cam;
    cam.eye = vector(10.0);
    cam.target = vector(1.0);
    cam.up = Vec3(uniform(-0.2, 0.2), 1.0, uniform(-0.2, 0.2));
    cam.fov_y_deg = uniform(1.0, 150.0);
    cam.width = 1 + static_cast<int>(rng() % 2048);
    cam.height = 1 + static_cast<int>(rng() % 2048);
    cam.initialize();
    double px[ray_lanes], py[ray_lanes], dir[3][ray_lanes];
    for (int i = 0; i < ray_lanes; ++i) {
      px[i] = uniform(0.0, cam.width);
      py[i] = uniform(0.0, cam.height);
    }
    camera_directions(cam, px, py, dir);
    for (int i = 0; i < ray_lanes; ++i, ++compared) {
      const Ray ray = cam.ray_through(px[i], py[i]);
      for (int axis = 0; axis < 3; ++axis)
        ASSERT_TRUE(same_bits(dir[axis][i], ray.dir[axis])) << "camera " << n << " lane " << i;
    }
  }
  EXPECT_EQ(compared, 16000);
}

TEST_F(Lanes, DirectionTransformsAreApplyVector) {
  for (int n = 0; n < 2000; ++n) {
    const Transform m = make_world_from_object(Vec3(uniform(0.01, 100), uniform(0.01, 100), uniform(0.01, 100)),
                                               vector(180.0), vector(50.0));
    double in[3][ray_lanes], out[3][ray_lanes];
    for (int i = 0; i < ray_lanes; ++i)
      for (int axis = 0; axis < 3; ++axis) in[axis][i] = uniform(-1.0, 1.0);
    apply_vector_lanes(m.matrix(), in, out);
    for (int i = 0; i < ray_lanes; ++i) {
      const Vec3 expected = m.apply_vector(Vec3(in[0][i], in[1][i], in[2][i]));
      for (int axis = 0; axis < 3; ++axis)
        ASSERT_TRUE(same_bits(out[axis][i], expected[axis])) << "transform " << n << " lane " << i;
    }
  }
}

// The cull as renderer.cpp writes it for one ray: true when the ray cannot reach the
// sphere before `nearest`.
bool scalar_culled(const Vec3& oc, double c, const Vec3& dir, double nearest) {
  const double b = glm::dot(oc, dir);
  if (c <= 0.0) return false;
  const double disc = b * b - c;
  if (b >= 0.0 || disc < 0.0) return true;
  if (nearest == infinity) return false;
  return -b - std::sqrt(disc) > nearest;
}

TEST_F(Lanes, ReachingLanesAreTheScalarCull) {
  int reached = 0, culled = 0;
  for (int n = 0; n < 5000; ++n) {
    const Vec3 oc = vector(5.0);
    const double radius = uniform(0.1, 4.0);
    const double c = glm::dot(oc, oc) - radius * radius;
    double dir[3][ray_lanes], nearest[ray_lanes];
    for (int i = 0; i < ray_lanes; ++i) {
      // Mostly towards the centre, so that both answers are common.
      const Vec3 d = glm::normalize(-oc + vector(radius * 2.0));
      for (int axis = 0; axis < 3; ++axis) dir[axis][i] = d[axis];
      nearest[i] = rng() % 3 == 0 ? infinity : uniform(0.0, 10.0);
    }
    const unsigned bits = reaching_lanes(&oc.x, c, dir, nearest);
    for (int i = 0; i < ray_lanes; ++i) {
      const bool expected = !scalar_culled(oc, c, Vec3(dir[0][i], dir[1][i], dir[2][i]), nearest[i]);
      ASSERT_EQ(((bits >> i) & 1u) != 0, expected) << "case " << n << " lane " << i;
      (expected ? reached : culled) += 1;
    }
  }
  EXPECT_GT(reached, 5000);
  EXPECT_GT(culled, 5000);
}

}  // namespace
}  // namespace adsx
