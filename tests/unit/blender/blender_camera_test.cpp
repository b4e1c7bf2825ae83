// Blender's camera ray, reproduced from the emitted job data (matrix_world, angle,
// sensor fit) the way Cycles builds it, against our camera's rays (scene/camera.h).

#include "blender_test_util.h"

#include "exporters/blender/blender.h"
#include "scene/camera.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace adsx {
namespace {

using testing::make_torus_scene;

// Cycles' perspective camera for pixel (i, j) of a W×H image, in adsx world axes:
// NDC of the pixel centre scaled by tan(angle/2) on the fitted axis (VERTICAL: y, the
// other scaled by the aspect), direction (x, y, −1) in camera space, then matrix_world,
// then back from the Blender frame.
Ray blender_ray(const ScriptValue& job, const BlenderFrame& frame, int i, int j) {
  const ScriptValue& cam = job.at("camera");
  const double w = static_cast<double>(job.at("width").as_integer());
  const double h = static_cast<double>(job.at("height").as_integer());
  const double t = std::tan(cam.at("fov").as_number() / 2.0);
  const bool vertical = cam.at("sensor_fit").as_string() == "VERTICAL";
  const double sx = vertical ? t * w / h : t;
  const double sy = vertical ? t : t * h / w;
  const double ndc_x = (i + 0.5) / w * 2.0 - 1.0;
  const double ndc_y = 1.0 - (j + 0.5) / h * 2.0;
  const Vec3 d_cam(ndc_x * sx, ndc_y * sy, -1.0);
  const auto& m = cam.at("matrix_world").as_numbers();
  Vec3 d, o;
  for (int r = 0; r < 3; ++r) {
    d[r] = m[r * 4 + 0] * d_cam.x + m[r * 4 + 1] * d_cam.y +
           m[r * 4 + 2] * d_cam.z;
    o[r] = m[r * 4 + 3];
  }
  return Ray{frame.world_point(o), glm::normalize(frame.world_vector(d))};
}

// Largest difference between Blender's and our ray directions/origins over a pixel sample.
double max_ray_difference(const Scene& scene, const BlenderOptions& options) {
  const ScriptValue job = blender_job(scene, options, {"/o.exr", "/o.status"});
  const BlenderFrame frame = blender_frame(scene);
  const PinholeCamera ours(scene.camera, scene.image.width, scene.image.height);
  double worst = 0.0;
  const int w = scene.image.width, h = scene.image.height;
  for (int j : {0, 1, h / 3, h / 2, h - 1})
    for (int i : {0, w / 4, w / 2, w - 2, w - 1}) {
      const Ray a = blender_ray(job, frame, i, j);
      const Ray b = ours.ray_through(i + 0.5, j + 0.5);
      worst = std::max({worst, glm::length(a.dir - b.dir), glm::length(a.origin - b.origin)});
    }
  return worst;
}

TEST(BlenderCamera, RaysMatchOurCameraForRandomCameras) {
  std::mt19937_64 rng(77);
  std::uniform_real_distribution<double> u(-5.0, 5.0), fov(5.0, 150.0);
  std::uniform_int_distribution<int> size(1, 400);
  for (int k = 0; k < 200; ++k) {
    Scene scene = make_torus_scene(size(rng), size(rng), 8, 4);
    scene.camera.eye = Vec3(u(rng), u(rng), u(rng));
    scene.camera.target = Vec3(u(rng), u(rng), u(rng)) * 0.2;
    scene.camera.up = glm::normalize(Vec3(u(rng), u(rng), u(rng)));
    scene.camera.fov_y_deg = fov(rng);
    if (glm::length(glm::cross(glm::normalize(scene.camera.target - scene.camera.eye), scene.camera.up)) < 0.1)
      continue;  // nearly parallel up: valid, but a poorly conditioned basis for both
    // 1e-12: both sides are the same double formulas in a different order; only
    // rounding (~1e-15 per operation, amplified by tan near 150°) separates them. The
    // moved torus moves the frame's pivot.
    scene.objects[0].world_from_object = make_world_from_object(Vec3(1.0), Vec3(0.0), Vec3(u(rng), u(rng), u(rng)));
    EXPECT_LT(max_ray_difference(scene, BlenderOptions{}), 1e-12) << "camera " << k;
  }
}

TEST(BlenderCamera, MatrixIsExactInFloatAndTheObjectsAreNearTheOrigin) {
  Scene scene = make_torus_scene(64, 48, 8, 4);
  scene.camera.eye = Vec3(0.0, 5250.0, 13000.0);  // golden far-camera
  scene.objects[0].world_from_object = make_world_from_object(Vec3(1.0), Vec3(0.0), Vec3(0.3, -0.2, 0.1));
  const ScriptValue job = blender_job(scene, BlenderOptions{}, {"/o.exr", "/o.status"});
  const auto& m = job.at("camera").at("matrix_world").as_numbers();
  // The identity rotation: Blender's float Euler angles store it exactly.
  const double expected[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
  for (int k = 0; k < 16; ++k) {
    const double v = m[static_cast<std::size_t>(k)];
    if (k == 11) {
      EXPECT_NEAR(v, glm::length(scene.camera.eye - Vec3(0.3, -0.2, 0.1)), 0.02);
      EXPECT_EQ(static_cast<double>(static_cast<float>(v)), v);
    } else {
      EXPECT_EQ(v, expected[k]) << "entry " << k;
    }
  }
  // The torus centre is at depth 0 up to d's rounding to float (half an ulp of 1.4e4 is
  // 4.9e-4), off the view axis by no more than it is off the target.
  const BlenderFrame frame = blender_frame(scene);
  const Vec3 centre = frame.point(Vec3(0.3, -0.2, 0.1));
  EXPECT_LE(std::abs(centre.z), 4.9e-4);
  EXPECT_LT(glm::length(centre), glm::length(Vec3(0.3, -0.2, 0.1)) + 1e-3);
}

TEST(BlenderCamera, NegativeControlsChangeTheRays) {
  Scene scene = make_torus_scene(64, 48, 8, 4);
  BlenderOptions wrong_axes, horizontal;
  wrong_axes.fault = BlenderFault::wrong_axes;
  horizontal.fault = BlenderFault::horizontal_fov;
  EXPECT_GT(max_ray_difference(scene, wrong_axes), 0.1);
  EXPECT_GT(max_ray_difference(scene, horizontal), 1e-3);
}

TEST(BlenderCamera, ClipPlanesNeverCutTheTorus) {
  Scene scene = make_torus_scene(16, 16, 24, 12);
  const ScriptValue job = blender_job(scene, BlenderOptions{}, {"/o.exr", "/o.status"});
  const PinholeCamera cam(scene.camera, 16, 16);
  double nearest = 1e300, farthest = 0.0;
  const BlenderFrame frame = blender_frame(scene);
  const auto& v = job.at("objects").items()[0].at("vertices").as_numbers();
  for (std::size_t i = 0; i < v.size(); i += 3) {
    const Vec3 p = frame.world_point(Vec3(v[i], v[i + 1], v[i + 2]));
    nearest = std::min(nearest, cam.depth_of(p));
    farthest = std::max(farthest, cam.depth_of(p));
  }
  EXPECT_LT(job.at("camera").at("clip_start").as_number(), nearest);
  EXPECT_GT(job.at("camera").at("clip_end").as_number(), farthest);
  // A camera inside the tube sees vertices behind it: the smallest clip Blender allows.
  scene.camera.eye = Vec3(1.0, 0.0, 0.0);
  scene.camera.target = Vec3(1.0, 0.0, -1.0);
  const ScriptValue inside = blender_job(scene, BlenderOptions{}, {"/o.exr", "/o.status"});
  EXPECT_EQ(inside.at("camera").at("clip_start").as_number(), 1e-6);
}

}  // namespace
}  // namespace adsx
