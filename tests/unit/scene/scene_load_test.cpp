// Valid files load with the values written and the documented defaults; SceneError's
// formatting; file-level failures of load_scene.

#include "scene_test_util.h"

#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

namespace adsx {
namespace {

using test::scenes_dir;

void expect_vec(const Vec3& got, double x, double y, double z, double tolerance = 0.0) {
  EXPECT_NEAR(got.x, x, tolerance);
  EXPECT_NEAR(got.y, y, tolerance);
  EXPECT_NEAR(got.z, z, tolerance);
}

TEST(SceneLoad, EveryKeyIsRead) {
  const Scene s = load_scene(scenes_dir() + "/valid/gold-torus-phong.json");
  EXPECT_EQ(s.format_version, 1);
  EXPECT_EQ(s.name, "gold-torus-phong");
  EXPECT_EQ(s.description, "Every key of the format, with values different from the defaults.");
  EXPECT_EQ(s.source_path, scenes_dir() + "/valid/gold-torus-phong.json");
  EXPECT_EQ(s.image.width, 320);
  EXPECT_EQ(s.image.height, 200);
  EXPECT_EQ(s.image.samples_per_pixel, 4);
  EXPECT_EQ(s.image.sample_pattern, SamplePattern::grid_centre);
  expect_vec(s.camera.eye, 0, 1.5, 4);
  expect_vec(s.camera.target, 0, 0.25, 0);
  expect_vec(s.camera.up, 0, 1, 0);
  EXPECT_EQ(s.camera.fov_y_deg, 40.0);
  expect_vec(s.global_ambient, 0.2, 0.2, 0.2);
  EXPECT_EQ(s.specular_model, SpecularModel::blinn_phong);
  ASSERT_TRUE(s.effects_requested.has_value());
  EXPECT_EQ(*s.effects_requested, (std::vector<std::string>{"ambient", "diffuse", "specular", "shadows"}));
}

TEST(SceneLoad, LightsKeepValuesAndDefaults) {
  const Scene s = load_scene(scenes_dir() + "/valid/gold-torus-phong.json");
  ASSERT_EQ(s.lights.size(), 3u);
  const Light& sun = s.lights[0];
  EXPECT_EQ(sun.type, LightType::directional);
  expect_vec(sun.direction, -1, -1, -1);  // as written: the renderer normalises
  expect_vec(sun.ambient, 0.05, 0.05, 0.05);
  expect_vec(sun.diffuse, 0.8, 0.8, 0.8);
  const Light& bulb = s.lights[1];
  EXPECT_EQ(bulb.type, LightType::positional);
  expect_vec(bulb.position, 3, 4, 5);
  expect_vec(bulb.ambient, 0, 0, 0);   // default
  expect_vec(bulb.diffuse, 1, 1, 1);   // default
  expect_vec(bulb.specular, 1, 1, 1);  // default
  EXPECT_EQ(bulb.attenuation.constant, 1.0);
  EXPECT_EQ(bulb.attenuation.linear, 0.1);
  EXPECT_EQ(bulb.attenuation.quadratic, 0.01);
  const Light& spot = s.lights[2];
  EXPECT_EQ(spot.type, LightType::spot);
  expect_vec(spot.position, 0, 4, 0);
  expect_vec(spot.direction, 0, -1, 0);
  EXPECT_EQ(spot.cutoff_deg, 25.0);
  EXPECT_EQ(spot.exponent, 8.0);
  expect_vec(spot.diffuse, 0.5, 0.25, 0.125);
  EXPECT_TRUE(spot.attenuation.is_identity());  // default 1, 0, 0
}

TEST(SceneLoad, MaterialsInOrderOfFirstUseThenUnused) {
  const Scene s = load_scene(scenes_dir() + "/valid/gold-torus-phong.json");
  ASSERT_EQ(s.materials.size(), 3u);
  EXPECT_EQ(s.materials[0].name, "mine");
  EXPECT_EQ(s.materials[1].name, "gold");
  EXPECT_EQ(s.materials[2].name, "unused");
  ASSERT_EQ(s.objects.size(), 3u);
  EXPECT_EQ(s.objects[0].material, 0);
  EXPECT_EQ(s.objects[1].material, 1);
  EXPECT_EQ(s.objects[2].material, 0);
  expect_vec(s.materials[0].ambient, 0.1, 0.2, 0.3);
  expect_vec(s.materials[0].diffuse, 0.4, 0.5, 0.6);
  expect_vec(s.materials[0].specular, 0.7, 0.8, 0.9);
  EXPECT_EQ(s.materials[0].shininess, 32.0);
  EXPECT_EQ(s.materials[1].shininess, 51.2);  // gold: 0.4 of 128
}

TEST(SceneLoad, ObjectsAndTheirTransform) {
  const Scene s = load_scene(scenes_dir() + "/valid/gold-torus-phong.json");
  const TorusObject& a = s.objects[0];
  EXPECT_EQ(a.major_radius, 1.0);
  EXPECT_EQ(a.minor_radius, 0.4);
  ASSERT_TRUE(a.tessellation.has_value());
  EXPECT_EQ(a.tessellation->rings, 96);
  EXPECT_EQ(a.tessellation->sides, 48);
  expect_vec(a.transform.scale, 2, 1, 0.5);
  expect_vec(a.transform.rotate_deg, 30, 0, 90);
  expect_vec(a.transform.translate, 1, 2, 3);
  // translate · Rz(90) · Ry(0) · Rx(30) · scale(2, 1, 0.5), worked by hand:
  // x axis: (1,0,0) → (2,0,0) → Rx keeps it → Rz(90) gives (0,2,0) → + (1,2,3).
  expect_vec(a.world_from_object.apply_point(Vec3(1, 0, 0)), 1, 4, 3, 1e-12);
  // y axis: (0,1,0) → Rx(30) gives (0, cos30, sin30) → Rz(90) gives (-cos30, 0, sin30).
  expect_vec(a.world_from_object.apply_point(Vec3(0, 1, 0)), 1 - std::sqrt(3.0) / 2, 2, 3.5, 1e-12);
  // The horn torus (r > R) is legal; no tessellation means the analytic torus.
  EXPECT_EQ(s.objects[1].minor_radius, 0.6);
  EXPECT_FALSE(s.objects[1].tessellation.has_value());
  EXPECT_TRUE(s.objects[1].world_from_object.is_identity());
}

TEST(SceneLoad, MinimalFileGetsTheDefaults) {
  const Scene s = load_scene(scenes_dir() + "/valid/minimal.json");
  EXPECT_EQ(s.description, "");
  EXPECT_EQ(s.image.samples_per_pixel, 1);
  EXPECT_EQ(s.image.sample_pattern, SamplePattern::grid);
  expect_vec(s.global_ambient, 0, 0, 0);
  EXPECT_TRUE(s.lights.empty());
  EXPECT_EQ(s.specular_model, SpecularModel::phong);
  EXPECT_FALSE(s.effects_requested.has_value());
  ASSERT_EQ(s.objects.size(), 1u);
  expect_vec(s.objects[0].transform.scale, 1, 1, 1);
  expect_vec(s.objects[0].transform.rotate_deg, 0, 0, 0);
  expect_vec(s.objects[0].transform.translate, 0, 0, 0);
  EXPECT_TRUE(s.objects[0].world_from_object.is_identity());
  ASSERT_EQ(s.materials.size(), 1u);
  EXPECT_EQ(s.materials[0].name, "jade");
  expect_vec(s.materials[0].diffuse, 0.54, 0.89, 0.63);
}

TEST(SceneLoad, FileMaterialWinsOverClassicName) {
  const std::string text = R"({"adsx": 1, "name": "n", "image": {"width": 4, "height": 4},
    "camera": {"eye": [0, 0, 5], "target": [0, 0, 0], "up": [0, 1, 0], "fov_y_deg": 45},
    "materials": {"gold": {"ambient": [1, 0, 0], "diffuse": [0, 1, 0], "specular": [0, 0, 1], "shininess": 3}},
    "objects": [{"type": "torus", "major_radius": 1, "minor_radius": 0.3, "material": "gold"}]})";
  const Scene s = parse_scene(text, "t.json");
  ASSERT_EQ(s.materials.size(), 1u);
  expect_vec(s.materials[0].ambient, 1, 0, 0);
  EXPECT_EQ(s.materials[0].shininess, 3.0);
  EXPECT_EQ(s.source_path, "t.json");
}

TEST(SceneError, LinesAndSummary) {
  const SceneError one("a.json", {{"/objects/0/minor_radius", "must be > 0, got -1"}});
  EXPECT_EQ(one.lines(), std::vector<std::string>{"a.json: /objects/0/minor_radius: must be > 0, got -1"});
  EXPECT_STREQ(one.what(), "a.json: /objects/0/minor_radius: must be > 0, got -1");
  const SceneError three("b.json", {{"/adsx", "x"}, {"", "y"}, {"/name", "z"}});
  EXPECT_EQ(three.lines(), (std::vector<std::string>{"b.json: /adsx: x", "b.json: y", "b.json: /name: z"}));
  EXPECT_STREQ(three.what(), "b.json: 3 problems, the first: /adsx: x");
  EXPECT_EQ(three.file(), "b.json");
  const InputError& as_input = three;  // the CLI maps InputError to exit code 3
  EXPECT_NE(std::string(as_input.what()).find("b.json"), std::string::npos);
}

TEST(SceneError, ProblemsComeFromTheFileInOrder) {
  try {
    load_scene(scenes_dir() + "/broken/many-problems.json");
    FAIL() << "loaded";
  } catch (const SceneError& e) {
    ASSERT_GE(e.lines().size(), 8u);
    EXPECT_EQ(e.lines()[0], scenes_dir() + "/broken/many-problems.json: /adsx: unsupported format version 3 "
                                           "(this adsx reads version 1)");
    EXPECT_NE(std::string(e.what()).find(std::to_string(e.problems().size()) + " problems"), std::string::npos);
  }
}

std::string only_message(const std::string& path) {
  try {
    load_scene(path);
  } catch (const SceneError& e) {
    EXPECT_EQ(e.problems().size(), 1u);
    return e.problems().empty() ? "" : e.problems()[0].message;
  }
  ADD_FAILURE() << path << " loaded";
  return "";
}

TEST(SceneLoadFile, MissingFile) {
  EXPECT_EQ(only_message(scenes_dir() + "/no-such-scene.json"), "cannot read: no such file");
}

TEST(SceneLoadFile, DirectoryIsNotAFile) {
  EXPECT_EQ(only_message(scenes_dir() + "/valid"), "cannot read: it is a directory, not a scene file");
}

class TempDir : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("adsx-scene-test-" + std::to_string(::getpid()) + "-" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
  }
  std::filesystem::path dir_;
};

using SceneLoadTemp = TempDir;

TEST_F(SceneLoadTemp, FileOver64MiBIsRefused) {
  const std::string path = (dir_ / "huge.json").string();
  {
    std::ofstream out(path, std::ios::binary);
    out.seekp((std::streamoff{64} << 20));  // sparse: one byte past 64 MiB
    out.put(' ');
  }
  EXPECT_EQ(only_message(path), "is 64.0 MiB; scene files over 64 MiB are refused");
}

TEST_F(SceneLoadTemp, UnreadableFile) {
  const std::string path = (dir_ / "locked.json").string();
  std::ofstream(path) << "{}";
  ::chmod(path.c_str(), 0);
  if (std::ifstream(path).good()) GTEST_SKIP() << "running with rights that read mode-000 files";
  EXPECT_EQ(only_message(path), "cannot read: Permission denied");
}

}  // namespace
}  // namespace adsx

namespace adsx {
namespace {

TEST(SceneHash, IgnoresLayoutAndKeyOrderButNotValues) {
  const std::string a = R"({"adsx": 1, "name": "h", "image": {"width": 4, "height": 4},
    "camera": {"eye": [0, 0, 5], "target": [0, 0, 0], "up": [0, 1, 0], "fov_y_deg": 45},
    "objects": [{"type": "torus", "major_radius": 1, "minor_radius": 0.3, "material": "gold"}]})";
  const std::string reordered = R"({"name":"h","adsx":1,"objects":[{"material":"gold","type":"torus",
    "minor_radius":0.3,"major_radius":1}],"camera":{"up":[0,1,0],"eye":[0,0,5],"target":[0,0,0],
    "fov_y_deg":45},"image":{"height":4,"width":4}})";
  const std::string changed = test::replaced(a, "0.3", "0.30000000000000004");
  const std::string hash = parse_scene(a, "a.json").content_hash;
  EXPECT_EQ(hash.size(), 16u);
  EXPECT_EQ(parse_scene(reordered, "b.json").content_hash, hash);
  EXPECT_NE(parse_scene(changed, "c.json").content_hash, hash);
  EXPECT_EQ(parse_scene(a, "a.json").content_hash.find_first_not_of("0123456789abcdef"), std::string::npos);
}

}  // namespace
}  // namespace adsx
