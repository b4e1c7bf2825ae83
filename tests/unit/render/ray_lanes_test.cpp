// The 16-lane primary-ray set-up (render/ray_lanes.h) against the scalar code it must
// repeat bit for bit, on seeded random cameras, rays and transforms, in every
// instruction-set variant this CPU runs (render/lane_variants.h); and shade_lanes of
// every variant against the default one, which the render tests hold to the scalar
// shading.

#include "core/transform.h"
#include "scene/camera.h"
#include "render/lane_variants.h"
#include "render/ray_lanes.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>

namespace adsx {
namespace {

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

class Lanes : public ::testing::TestWithParam<LaneVariant> {
 protected:
  std::mt19937_64 rng{20261215};
  double uniform(double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng); }
  Vec3 vector(double scale) { return Vec3(uniform(-1, 1), uniform(-1, 1), uniform(-1, 1)) * scale; }
};

TEST_P(Lanes, CameraDirectionsAreRayThroughs) {
  int compared = 0;
  for (int n = 0; n < 2000; ++n) {
    PinholeCamera cam;
    cam.eye = vector(10.0);
    cam.target = vector(1.0);
    cam.up = Vec3(uniform(-0.2, 0.2), 1.0, uniform(-0.2, 0.2));
    cam.fov_y_deg = uniform(1.0, 150.0);
    // A quarter of the cameras have power-of-two sizes, which take a path of their own.
    cam.width = n % 4 == 0 ? 1 << (rng() % 13) : 1 + static_cast<int>(rng() % 2048);
    cam.height = n % 4 == 1 ? 1 << (rng() % 13) : 1 + static_cast<int>(rng() % 2048);
    cam.initialize();
    double px[ray_lanes], py[ray_lanes], dir[3][ray_lanes];
    for (int i = 0; i < ray_lanes; ++i) {
      px[i] = uniform(0.0, cam.width);
      py[i] = uniform(0.0, cam.height);
    }
    GetParam().camera_directions(cam, px, py, dir);
    for (int i = 0; i < ray_lanes; ++i, ++compared) {
      const Ray ray = cam.ray_through(px[i], py[i]);
      for (int axis = 0; axis < 3; ++axis)
        ASSERT_TRUE(same_bits(dir[axis][i], ray.dir[axis])) << "camera " << n << " lane " << i;
    }
  }
  EXPECT_EQ(compared, 2000 * ray_lanes);
}

TEST_P(Lanes, TransformsAreApplyVectorAndApplyPoint) {
  for (int n = 0; n < 2000; ++n) {
    const Transform m = make_world_from_object(Vec3(uniform(0.01, 100), uniform(0.01, 100), uniform(0.01, 100)),
                                               vector(180.0), vector(50.0));
    double in[3][ray_lanes], vectors[3][ray_lanes], points[3][ray_lanes];
    for (int i = 0; i < ray_lanes; ++i)
      for (int axis = 0; axis < 3; ++axis) in[axis][i] = uniform(-10.0, 10.0);
    GetParam().apply_vector_lanes(&m.matrix()[0][0], in, vectors);
    GetParam().apply_point_lanes(&m.matrix()[0][0], in, points);
    for (int i = 0; i < ray_lanes; ++i) {
      const Vec3 v(in[0][i], in[1][i], in[2][i]);
      const Vec3 expected_vector = m.apply_vector(v), expected_point = m.apply_point(v);
      for (int axis = 0; axis < 3; ++axis) {
        ASSERT_TRUE(same_bits(vectors[axis][i], expected_vector[axis])) << "transform " << n << " lane " << i;
        ASSERT_TRUE(same_bits(points[axis][i], expected_point[axis])) << "transform " << n << " lane " << i;
      }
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

TEST_P(Lanes, ReachingLanesAreTheScalarCull) {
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
    const unsigned bits = GetParam().reaching_lanes(&oc.x, c, dir, nearest);
    for (int i = 0; i < ray_lanes; ++i) {
      const bool expected = !scalar_culled(oc, c, Vec3(dir[0][i], dir[1][i], dir[2][i]), nearest[i]);
      ASSERT_EQ(((bits >> i) & 1u) != 0, expected) << "case " << n << " lane " << i;
      (expected ? reached : culled) += 1;
    }
  }
  EXPECT_GT(reached, 5000);
  EXPECT_GT(culled, 5000);
}

// Seeded hits on random tori under random lights of every kind, with every effect: each
// variant's normal, depth and terms have the default variant's bits.
TEST_P(Lanes, ShadingHasTheDefaultVariantsBits) {
  const LaneVariant reference = lane_variants().front();
  int lit = 0;
  for (int n = 0; n < 500; ++n) {
    ShadingLight lights[3];
    for (int k = 0; k < 3; ++k) {
      lights[k].directional = k == 0;
      lights[k].spot = k == 2;
      lights[k].to_light = glm::normalize(vector(1.0));
      lights[k].position = vector(6.0);
      lights[k].spot_axis = glm::normalize(-lights[k].position);
      lights[k].cos_cutoff = uniform(0.5, 0.99);
      lights[k].exponent = uniform(0.0, 20.0);
      lights[k].linear = uniform(0.0, 0.3);
      lights[k].quadratic = uniform(0.0, 0.1);
      lights[k].diffuse = Rgb(uniform(0, 1), uniform(0, 1), uniform(0, 1));
      lights[k].specular = Rgb(uniform(0, 1), uniform(0, 1), uniform(0, 1));
    }
    const Transform world_from_object = make_world_from_object(Vec3(uniform(0.5, 2.0)), vector(180.0), vector(1.0));
    const Transform object_from_world = world_from_object.inverse();
    LaneShading shading;
    shading.torus = Torus{1.0, uniform(0.05, 1.0)};
    shading.object_from_world = &object_from_world.matrix()[0][0];
    shading.eye = vector(8.0);
    shading.forward = glm::normalize(-shading.eye);
    shading.lights = lights;
    shading.light_count = 3;
    shading.shininess = uniform(0.0, 200.0);
    shading.effects.diffuse = shading.effects.specular = shading.lights_needed = true;
    shading.effects.attenuation = n % 2 == 0;
    shading.effects.spot = n % 3 != 0;
    shading.effects.blinn = n % 4 < 2;
    LaneHits hits;
    for (int i = 0; i < shade_lanes_count; ++i) {
      // A point on the tube, and the eye ray towards it.
      const double u = uniform(0.0, 6.283), v = uniform(0.0, 6.283);
      const double R = shading.torus.major_radius, r = shading.torus.minor_radius;
      const Vec3 p_object((R + r * std::cos(v)) * std::cos(u), r * std::sin(v), (R + r * std::cos(v)) * std::sin(u));
      const Vec3 to_point = world_from_object.apply_point(p_object) - shading.eye;
      const Vec3 dir = glm::normalize(to_point);
      for (int axis = 0; axis < 3; ++axis) {
        hits.dir[axis][i] = dir[axis];
        hits.p_object[axis][i] = p_object[axis];
      }
      hits.t[i] = glm::length(to_point);
    }
    LaneShaded expected, got;
    reference.shade_lanes(shading, hits, expected);
    GetParam().shade_lanes(shading, hits, got);
    ASSERT_EQ(std::memcmp(&expected, &got, sizeof got), 0) << GetParam().name << ", case " << n;
    for (int i = 0; i < shade_lanes_count; ++i) lit += got.diffuse[0][i] > 0.0 && got.specular[0][i] > 0.0;
  }
  EXPECT_GT(lit, 500);  // the light loop ran, not only its early exits
}

std::string variant_name(const ::testing::TestParamInfo<LaneVariant>& info) { return info.param.name; }

}  // namespace

void PrintTo(const LaneVariant& variant, std::ostream* out) { *out << variant.name; }

namespace {

INSTANTIATE_TEST_SUITE_P(Variants, Lanes, ::testing::ValuesIn(lane_variants()), variant_name);

}  // namespace
}  // namespace adsx
