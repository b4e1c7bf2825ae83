// Tests that start Blender. Without blender on PATH they skip, unless
// ADSX_REQUIRE_RENDERERS=1 makes a missing renderer a failure. All scenes of a test go
// through one render_with_blender call, so the batch and crash-recovery machinery is
// exercised by every run and Blender starts as few times as possible.

#include "blender_test_util.h"

#include "exporters/blender/runner.h"
#include "exporters/common/process.h"
#include "scene/camera.h"
#include "render/renderer.h"
#include "scene/load.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>

namespace adsx {
namespace {

using testing::fresh_dir;
using testing::make_torus_scene;

bool require_blender() {
  if (!find_executable("blender").empty()) return true;
  const char* require = std::getenv("ADSX_REQUIRE_RENDERERS");
  if (require && std::string(require) == "1") {
    ADD_FAILURE() << "blender not found on PATH and ADSX_REQUIRE_RENDERERS=1";
    return false;
  }
  return false;
}

#define ADSX_NEED_BLENDER()                                                        \
  do {                                                                             \
    if (!require_blender()) {                                                      \
      if (!::testing::Test::HasFailure()) GTEST_SKIP() << "blender not found on PATH"; \
      return;                                                                      \
    }                                                                              \
  } while (0)

// Max |a − b| per canonical term over interior pixels: covered in both images, and so
// are all 8 neighbours (silhouette pixels may hit a different triangle on grazing rays).
struct Conformance {
  std::map<std::string, double> max_error;  // "ambient", "diffuse", "specular", "combined"
  int interior = 0;
  int coverage_mismatches = 0;
  double worst() const {
    double w = 0.0;
    for (const auto& [term, e] : max_error) w = std::max(w, e);
    return w;
  }
  // The check: enough interior pixels, each term within tolerance, and coverage that
  // differs only at a few grazing silhouette pixels.
  bool passes(double tolerance) const {
    return interior > 100 && worst() <= tolerance && coverage_mismatches <= 3;
  }
};

Conformance compare_interior(const Image& reference, const Image& blender) {
  Conformance c;
  const int a_ref = reference.channel_index("A"), a_bl = blender.channel_index("A");
  const auto covered = [&](int x, int y) {
    return reference.at(x, y, a_ref) == 1.0f && blender.at(x, y, a_bl) == 1.0f;
  };
  const std::map<std::string, std::vector<std::string>> terms = {
      {"combined", {"R", "G", "B"}},
      {"ambient", {"ambient.R", "ambient.G", "ambient.B"}},
      {"diffuse", {"diffuse.R", "diffuse.G", "diffuse.B"}},
      {"specular", {"specular.R", "specular.G", "specular.B"}}};
  for (const auto& [term, channels] : terms) c.max_error[term] = 0.0;
  for (int y = 0; y < reference.height; ++y)
    for (int x = 0; x < reference.width; ++x) {
      if ((reference.at(x, y, a_ref) > 0.0f) != (blender.at(x, y, a_bl) > 0.0f)) ++c.coverage_mismatches;
      bool interior = true;
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const int nx = x + dx, ny = y + dy;
          if (nx < 0 || ny < 0 || nx >= reference.width || ny >= reference.height || !covered(nx, ny))
            interior = false;
        }
      if (!interior) continue;
      ++c.interior;
      for (const auto& [term, channels] : terms)
        for (const std::string& ch : channels) {
          const double e = std::abs(static_cast<double>(reference.at(x, y, reference.channel_index(ch))) -
                                    blender.at(x, y, blender.channel_index(ch)));
          c.max_error[term] = std::max(c.max_error[term], e);
        }
    }
  return c;
}

// Per channel and term, the normative tolerance of the Blender shader-node mode: Cycles
// evaluates the node math in float32 at float32 hit points; a 64² render measured
// ≤ 3e-5, so 5e-5 leaves margin for other scenes without hiding a real error
// (a wrong axis, fov or sample position is 1e-2 or more).
constexpr double kShaderTolerance = 5e-5;

BlenderRequest request(Scene scene, BlenderFault fault = BlenderFault::none) {
  BlenderRequest r{std::move(scene), BlenderOptions{}};
  r.options.fault = fault;
  return r;
}

Scene blinn_scene() {
  Scene s = make_torus_scene(64, 48, 40, 20);
  s.name = "blinn";
  s.specular_model = SpecularModel::blinn_phong;
  s.materials[0].shininess = 60.0;
  s.lights[1].exponent = 0.0;  // spot with exponent 0: a hard cone, 0^0 never evaluated
  s.objects[0].world_from_object = make_world_from_object(Vec3(1.0, 0.8, 1.2), Vec3(25.0, 10.0, 0.0), Vec3(0.1, 0.0, 0.0));
  s.effects = derive_effects(s);
  return s;
}

// The golden shininess-5000 scene: c^n with n = 5000 amplifies float rounding of c.
Scene high_shininess_scene() {
  return load_scene(std::string(ADSX_SOURCE_DIR) + "/golden/scenes/shininess-5000.json");
}

// The golden far-camera scene, as a 96×48 mesh at 96²: 1.4e4 units away, the camera's
// float-rounded rotation used to shift the image by 0.03 px (blender.h, BlenderFrame).
Scene far_camera_scene() {
  Scene s = load_scene(std::string(ADSX_SOURCE_DIR) + "/golden/scenes/far-camera.json");
  s.image.width = s.image.height = 96;
  return s;
}

BlenderRequest physical_request(Scene scene) {
  BlenderRequest r{std::move(scene), BlenderOptions{}};
  r.options.mode = BlenderMode::physical;
  return r;
}

// Physical-mode numbers over covered pixels away from silhouettes, split by N·V: Cycles
// replaces the shading normal where the view grazes (ensure_valid_reflection, seen up
// to N·V ≈ 0.15), so those pixels are their own class.
struct PhysicalComparison {
  double diffuse_max = 0.0, diffuse_silhouette_max = 0.0;
  double specular_max = 0.0, specular_peak = 0.0;
  int interior = 0, silhouette = 0;
};

constexpr double kGrazingNdotV = 0.2;  // above the 0.15 where the normal swap was seen

PhysicalComparison compare_physical(const Scene& scene, const Image& blender) {
  RenderOptions ro;
  ro.extra_channels = true;  // the reference's world normal gives N·V per pixel
  const Image ref = render(scene, ro);
  const PinholeCamera camera(scene.camera, scene.image.width, scene.image.height);
  PhysicalComparison c;
  const int nx = ref.channel_index("N.X"), a_ref = ref.channel_index("A"), a_bl = blender.channel_index("A");
  for (int y = 1; y + 1 < ref.height; ++y)
    for (int x = 1; x + 1 < ref.width; ++x) {
      bool interior = true;
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx)
          interior = interior && ref.at(x + dx, y + dy, a_ref) == 1.0f && blender.at(x + dx, y + dy, a_bl) == 1.0f;
      if (!interior) continue;
      const Vec3 n(ref.at(x, y, nx), ref.at(x, y, nx + 1), ref.at(x, y, nx + 2));
      const double n_dot_v = -glm::dot(n, camera.ray_through(x + 0.5, y + 0.5).dir);
      const bool grazing = n_dot_v < kGrazingNdotV;
      (grazing ? c.silhouette : c.interior) += 1;
      for (int k = 0; k < 3; ++k) {
        const auto value = [&](const Image& img, const char* term) {
          return static_cast<double>(img.at(x, y, img.channel_index(std::string(term) + "." + "RGB"[k])));
        };
        const double d = std::abs(value(ref, "diffuse") - value(blender, "diffuse"));
        double& slot = grazing ? c.diffuse_silhouette_max : c.diffuse_max;
        slot = std::max(slot, d);
        if (!grazing) {
          c.specular_max = std::max(c.specular_max, std::abs(value(ref, "specular") - value(blender, "specular")));
          c.specular_peak = std::max(c.specular_peak, value(ref, "specular"));
        }
      }
    }
  return c;
}

class BlenderBatch : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    if (find_executable("blender").empty()) return;
    Scene phong = make_torus_scene(64, 64);
    Scene shininess_zero = make_torus_scene(48, 48, 24, 12);
    shininess_zero.materials[0].shininess = 0.0;
    shininess_zero.name = "shininess-zero";
    Scene supersampled = make_torus_scene(32, 32, 24, 12);
    supersampled.image.samples_per_pixel = 4;
    Scene shadows = make_torus_scene(16, 16, 8, 4);
    shadows.effects.shadows = true;
    requests_ = {request(phong),                                         // 0
                 request(blinn_scene()),                                 // 1
                 request(blinn_scene(), BlenderFault::wrong_axes),       // 2
                 request(blinn_scene(), BlenderFault::horizontal_fov),   // 3
                 request(phong, BlenderFault::default_sampling),         // 4
                 request(phong, BlenderFault::denoise),                  // 5
                 request(phong, BlenderFault::python_error),             // 6
                 request(phong, BlenderFault::crash_process),            // 7
                 request(shininess_zero),                                // 8: after the crash
                 request(shadows),                                       // 9
                 request(supersampled),                                  // 10
                 physical_request(make_torus_scene(64, 64)),             // 11
                 request(high_shininess_scene()),                        // 12
                 request(high_shininess_scene(), BlenderFault::plain_power),   // 13
                 request(far_camera_scene()),                                  // 14
                 request(far_camera_scene(), BlenderFault::rotated_camera)};   // 15
    BlenderRunOptions run;
    // 1 job = ~0.2 s; 60 s only catches a hang, and is far below CTest's limit.
    run.timeout_seconds = 60.0;
    run.work_dir = fresh_dir("batch \"quoted\" dir");  // a hostile path end to end
    results_ = render_with_blender(requests_, run);
  }

  const Image& reference(int k) {
    if (!references_.count(k)) references_[k] = render(results_[k].rendered_scene);
    return references_[k];
  }

  static std::vector<BlenderRequest> requests_;
  static std::vector<BlenderResult> results_;
  static std::map<int, Image> references_;
};

std::vector<BlenderRequest> BlenderBatch::requests_;
std::vector<BlenderResult> BlenderBatch::results_;
std::map<int, Image> BlenderBatch::references_;

TEST_F(BlenderBatch, CanonicalImageHasTheChannelsAndCoverage) {
  ADSX_NEED_BLENDER();
  const BlenderResult& r = results_[0];
  ASSERT_EQ(r.outcome, RunOutcome::ok) << r.message;
  EXPECT_EQ(r.blender_version.rfind("Blender ", 0), 0u) << r.blender_version;
  EXPECT_EQ(r.image.width, 64);
  EXPECT_EQ(r.image.height, 64);
  for (const std::string& c : canonical_channels()) EXPECT_TRUE(r.image.has_channel(c)) << c;
  const int a = r.image.channel_index("A");
  int covered = 0;
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 64; ++x) {
      const float alpha = r.image.at(x, y, a);
      EXPECT_TRUE(alpha == 0.0f || alpha == 1.0f);  // 1 spp: coverage is 0 or 1
      covered += alpha == 1.0f;
    }
  EXPECT_GT(covered, 64 * 64 / 8);
  EXPECT_LT(covered, 64 * 64 * 7 / 8);
}

TEST_F(BlenderBatch, ShaderNodeModeMatchesTheReferenceMesh) {
  ADSX_NEED_BLENDER();
  for (int k : {0, 1, 8, 10, 12, 14}) {
    ASSERT_EQ(results_[k].outcome, RunOutcome::ok) << k << ": " << results_[k].message;
    const Conformance c = compare_interior(reference(k), results_[k].image);
    EXPECT_GT(c.interior, 100) << k;
    std::cout << "request " << k << ": " << c.interior << " interior px, coverage mismatches "
              << c.coverage_mismatches;
    for (const auto& [term, error] : c.max_error) std::cout << ", " << term << " " << error;
    std::cout << "\n";
    for (const auto& [term, error] : c.max_error)
      EXPECT_LE(error, kShaderTolerance) << "request " << k << " term " << term;
    EXPECT_LE(c.coverage_mismatches, 3) << k;  // grazing silhouette rays only
  }
}

TEST_F(BlenderBatch, NegativeControlsFailTheCheck) {
  ADSX_NEED_BLENDER();
  // 13: highlights as POWER(c, n) in float, what the driver did before highlight_power.
  // 15: the far camera with a rotated (float-rounded) camera matrix, as before BlenderFrame.
  for (int k : {2, 3, 4, 13, 15}) {
    ASSERT_EQ(results_[k].outcome, RunOutcome::ok) << k << ": " << results_[k].message;
    const Conformance c = compare_interior(reference(k), results_[k].image);
    std::cout << "fault request " << k << ": worst " << c.worst() << ", coverage mismatches "
              << c.coverage_mismatches << "\n";
    EXPECT_FALSE(c.passes(kShaderTolerance)) << "fault request " << k << " passed the check";
  }
  // Denoising on this build raises in render(): the job fails, the check cannot pass.
  EXPECT_EQ(results_[5].outcome, RunOutcome::crash);
  EXPECT_NE(results_[5].message.find("Python exception"), std::string::npos) << results_[5].message;
}

TEST_F(BlenderBatch, FailuresStayWithTheirScene) {
  ADSX_NEED_BLENDER();
  EXPECT_EQ(results_[6].outcome, RunOutcome::crash);
  EXPECT_NE(results_[6].message.find("fault injected: python_error"), std::string::npos) << results_[6].message;
  EXPECT_EQ(results_[7].outcome, RunOutcome::crash);
  EXPECT_NE(results_[7].message.find("signal 9"), std::string::npos) << results_[7].message;
  // Jobs after the hard crash ran in a second Blender process.
  EXPECT_EQ(results_[6].process_index, 0);
  EXPECT_EQ(results_[8].outcome, RunOutcome::ok) << results_[8].message;
  EXPECT_EQ(results_[8].process_index, 1);
  EXPECT_EQ(results_[9].outcome, RunOutcome::not_expressible);
  EXPECT_NE(results_[9].message.find("shadow"), std::string::npos);
}

TEST_F(BlenderBatch, PhysicalModeDiffuseMatchesAwayFromSilhouettes) {
  ADSX_NEED_BLENDER();
  const BlenderResult& r = results_[11];
  ASSERT_EQ(r.outcome, RunOutcome::ok) << r.message;
  EXPECT_EQ(r.expressibility.fidelity, Fidelity::approximate);
  const PhysicalComparison c = compare_physical(r.rendered_scene, r.image);
  std::cout << "physical: " << c.interior << " interior px (N.V >= " << kGrazingNdotV << "), "
            << c.silhouette << " grazing px; diffuse max " << c.diffuse_max << ", grazing diffuse max "
            << c.diffuse_silhouette_max << "; specular (approximation) max " << c.specular_max
            << " of peak " << c.specular_peak << "\n";
  EXPECT_GT(c.interior, 100);
  // Same tolerance reason as the shader mode: float32 shading at float32 hit points.
  EXPECT_LE(c.diffuse_max, kShaderTolerance);
}

TEST(BlenderRunner, MissingExecutableAndTimeout) {
  BlenderRunOptions run;
  run.executable = "adsx-no-such-blender";
  run.work_dir = fresh_dir("missing");
  const auto missing = render_with_blender({make_torus_scene(8, 8, 8, 4)}, BlenderOptions{}, run);
  ASSERT_EQ(missing.size(), 1u);
  EXPECT_EQ(missing[0].outcome, RunOutcome::renderer_missing);
  ADSX_NEED_BLENDER();
  run.executable = "blender";
  run.timeout_seconds = 0.05;  // far below Blender's ~1.3 s start-up
  run.work_dir = fresh_dir("timeout");
  const auto late = render_with_blender({make_torus_scene(8, 8, 8, 4)}, BlenderOptions{}, run);
  EXPECT_EQ(late[0].outcome, RunOutcome::timeout) << late[0].message;
}

// A shell script at `path` standing in for Blender: it answers --version as 3.4.1 and
// runs `body` for a batch.
void write_stand_in_blender(const std::string& path, const std::string& body) {
  {
    std::ofstream script(path);
    script << "#!/bin/sh\n"
              "if [ \"$1\" = --version ]; then echo 'Blender 3.4.1'; exit 0; fi\n"
           << body;
  }
  std::filesystem::permissions(path, std::filesystem::perms::owner_all);
}

// Blender removes its session directory (blender_XXXXXX in its temporary directory)
// only when it exits normally. The runner gives each process a temporary directory of
// its own in work_dir and removes it after the process, so a Blender killed mid-batch
// leaves nothing in /tmp. A stand-in that records $TMPDIR, makes such a directory and
// kills itself; it needs no Blender.
TEST(BlenderRunner, KilledBlenderLeavesNoTemporaryDirectory) {
  namespace fs = std::filesystem;
  const std::string dir = fresh_dir("killed");
  const std::string record = dir + "/tmpdir.txt", stand_in = dir + "/stand-in-blender";
  write_stand_in_blender(stand_in, "printf '%s' \"$TMPDIR\" > '" + record + "'\n"
                                   "mkdir \"$TMPDIR/blender_stand_in\" || exit 3\n"
                                   "kill -9 $$\n");
  BlenderRunOptions run;
  run.executable = stand_in;
  run.work_dir = dir + "/work";
  const auto killed = render_with_blender({make_torus_scene(8, 8, 8, 4)}, BlenderOptions{}, run);
  ASSERT_EQ(killed.size(), 1u);
  EXPECT_EQ(killed[0].outcome, RunOutcome::crash) << killed[0].message;
  EXPECT_NE(killed[0].message.find("signal 9"), std::string::npos) << killed[0].message;
  std::ifstream in(record);
  std::string seen;
  std::getline(in, seen);
  const std::string work = fs::absolute(run.work_dir).lexically_normal().string();
  ASSERT_EQ(seen.rfind(work + "/", 0), 0u) << "TMPDIR was " << seen;
  EXPECT_FALSE(fs::exists(seen)) << seen << " is left behind";
}

// Bytecode (runner.h): with a private cache, Blender gets --python-use-system-env, the
// cache as PYTHONPYCACHEPREFIX, the user site off, and none of the caller's PYTHON*
// variables; a cache another user could write into is not used at all. A stand-in
// records what it was given; it needs no Blender.
TEST(BlenderRunner, BytecodeCacheOnlyWhenPrivate) {
  namespace fs = std::filesystem;
  const std::string dir = fresh_dir("bytecode");
  const std::string record = dir + "/seen.txt", stand_in = dir + "/stand-in-blender";
  write_stand_in_blender(stand_in, "{ echo \"$*\"; echo \"prefix=$PYTHONPYCACHEPREFIX\";"
                                   " echo \"nousersite=$PYTHONNOUSERSITE\"; echo \"path=$PYTHONPATH\"; } > '" +
                                       record + "'\nexit 3\n");
  const adsx::testing::ScopedEnv python_path("PYTHONPATH", "/somewhere/else");
  const auto seen = [&](const std::string& cache) {
    BlenderRunOptions run;
    run.executable = stand_in;
    run.work_dir = dir + "/work";
    run.bytecode_cache = cache;
    render_with_blender({make_torus_scene(8, 8, 8, 4)}, BlenderOptions{}, run);
    std::ifstream in(record);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  };
  const std::string cache = dir + "/cache";
  const std::string used = seen(cache);
  EXPECT_NE(used.find("--python-use-system-env"), std::string::npos) << used;
  EXPECT_NE(used.find("prefix=" + fs::absolute(cache).string() + "\n"), std::string::npos) << used;
  EXPECT_NE(used.find("nousersite=1\n"), std::string::npos) << used;
  EXPECT_NE(used.find("path=\n"), std::string::npos) << used;
  EXPECT_EQ(fs::status(cache).permissions() & fs::perms::all, fs::perms::owner_all);  // made 0700
  fs::permissions(cache, fs::perms::all);  // 0777: anyone could plant bytecode there
  const std::string refused = seen(cache);
  EXPECT_EQ(refused.find("--python-use-system-env"), std::string::npos) << refused;
  EXPECT_NE(refused.find("prefix=\n"), std::string::npos) << refused;
  EXPECT_NE(refused.find("path=/somewhere/else\n"), std::string::npos) << refused;  // left as it was
  const std::string none = seen("");
  EXPECT_EQ(none.find("--python-use-system-env"), std::string::npos) << none;
}

// With real Blender: the first run leaves bpy's modules compiled in the cache, and a
// second run with that cache renders the same bits.
TEST(BlenderRunner, BytecodeCacheFillsAndKeepsTheImage) {
  ADSX_NEED_BLENDER();
  namespace fs = std::filesystem;
  const std::string dir = fresh_dir("bytecode-real");
  BlenderRunOptions run;
  run.bytecode_cache = dir + "/cache";
  run.work_dir = dir + "/first";
  const auto first = render_with_blender({make_torus_scene(16, 16, 8, 4)}, BlenderOptions{}, run);
  ASSERT_EQ(first[0].outcome, RunOutcome::ok) << first[0].message;
  int bpy_modules = 0;
  for (const auto& entry : fs::recursive_directory_iterator(run.bytecode_cache))
    if (entry.path().extension() == ".pyc" && entry.path().string().find("/bpy/") != std::string::npos) ++bpy_modules;
  EXPECT_GT(bpy_modules, 0);
  run.work_dir = dir + "/second";
  const auto second = render_with_blender({make_torus_scene(16, 16, 8, 4)}, BlenderOptions{}, run);
  ASSERT_EQ(second[0].outcome, RunOutcome::ok) << second[0].message;
  for (std::size_t k = 0; k < first[0].image.pixels.size(); ++k)
    ASSERT_EQ(first[0].image.pixels[k], second[0].image.pixels[k]) << "value " << k;
}

}  // namespace
}  // namespace adsx
