// Bad input files: each is a one-line InputError naming the file, never a comparison.
// Also the tolerance files and presets.

#include "compare/compare.h"
#include "core/error.h"
#include "synthetic.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace adsx {
namespace {

namespace fs = std::filesystem;

class InputFiles : public ::testing::Test {
 protected:
  fs::path dir;
  void SetUp() override {
    dir = fs::temp_directory_path() / ("adsx_cmp_in_" + std::to_string(::getpid()));
    fs::create_directories(dir);
    write_exr(test::constant_image(8, 8, 0.5f), path("good.exr"));
  }
  void TearDown() override { fs::remove_all(dir); }
  std::string path(const std::string& name) const { return (dir / name).string(); }

  // The InputError message of comparing good.exr with `other`; fails the test if none.
  std::string error_against(const std::string& other) const {
    try {
      compare_files(path("good.exr"), other, tolerance_preset("exact"));
    } catch (const InputError& e) {
      const std::string msg = e.what();
      EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
      return msg;
    }
    ADD_FAILURE() << "no InputError for " << other;
    return "";
  }
};

TEST_F(InputFiles, MissingFile) {
  const std::string msg = error_against(path("nope.exr"));
  EXPECT_NE(msg.find("nope.exr"), std::string::npos) << msg;
}

TEST_F(InputFiles, NotAnExr) {
  std::ofstream(path("text.exr")) << "this is not an image\n";
  EXPECT_NE(error_against(path("text.exr")).find("text.exr"), std::string::npos);
}

TEST_F(InputFiles, TruncatedExr) {
  write_exr(test::render_torus({}), path("full.exr"), ExrCompression::none);
  const auto size = fs::file_size(path("full.exr"));
  fs::copy_file(path("full.exr"), path("cut.exr"));
  fs::resize_file(path("cut.exr"), size / 2);
  try {
    compare_files(path("full.exr"), path("cut.exr"), tolerance_preset("exact"));
    FAIL() << "a truncated EXR was compared";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("cut.exr"), std::string::npos) << e.what();
  }
}

TEST_F(InputFiles, DifferentSizes) {
  write_exr(test::constant_image(8, 7, 0.5f), path("small.exr"));
  EXPECT_NE(error_against(path("small.exr")).find("sizes differ"), std::string::npos);
}

TEST_F(InputFiles, MissingChannels) {
  Image rgba(8, 8, {"R", "G", "B", "A"});
  write_exr(rgba, path("rgba.exr"));
  const std::string msg = error_against(path("rgba.exr"));
  EXPECT_NE(msg.find("rgba.exr: missing channel ambient.R"), std::string::npos) << msg;
}

TEST(Tolerances, PresetsAreOrderedByStrictness) {
  const ToleranceSet exact = tolerance_preset("exact"), fl = tolerance_preset("float"),
                     half = tolerance_preset("half"), mesh = tolerance_preset("mesh"),
                     cross = tolerance_preset("cross");
  const Component c = Component::diffuse;
  EXPECT_EQ(exact[c].fail, 0.0);
  EXPECT_EQ(exact[c].fail_relative, 0.0);
  EXPECT_LT(fl[c].fail_relative, half[c].fail_relative);
  EXPECT_LT(half[c].fail_relative, 1.0 / 1024 + 1e-12);  // one half ULP at most
  EXPECT_EQ(half[c].ulp_max.value_or(-1), 1);
  EXPECT_LT(mesh[c].fail, cross[c].fail);
  EXPECT_EQ(cross[c].edge, EdgePolicy::ignore);
}

TEST(Tolerances, UnknownPresetListsThePresets) {
  try {
    load_tolerances("exactly");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("exact, float, half, mesh, cross"), std::string::npos)
        << e.what();
  }
}

TEST(Tolerances, JsonOverridesBaseThenDefaultThenComponents) {
  const ToleranceSet t = parse_tolerances(R"({
      "name": "t", "base": "half",
      "components": {"specular": {"fail": 0.5, "edge": "ignore", "hard_max": null}},
      "default": {"fail": 0.1, "ulp_max": 3},
      "geometry": {"max_pixels": 7}})", "t.json");
  EXPECT_EQ(t.name, "t");
  EXPECT_EQ(t[Component::diffuse].fail, 0.1);
  EXPECT_EQ(t[Component::specular].fail, 0.5);  // components win over default
  EXPECT_EQ(t[Component::specular].edge, EdgePolicy::ignore);
  EXPECT_EQ(t[Component::diffuse].edge, EdgePolicy::position_tolerance);  // from the base
  EXPECT_EQ(t[Component::ambient].ulp_max.value_or(-1), 3);
  EXPECT_EQ(t.geometry.max_pixels, 7);
  EXPECT_DOUBLE_EQ(t.geometry.coverage_threshold, tolerance_preset("half").geometry.coverage_threshold);
}

TEST(Tolerances, JsonRoundTrip) {
  const ToleranceSet t = tolerance_preset("cross");
  const ToleranceSet back = parse_tolerances(tolerances_to_json(t), "x.json");
  for (Component c : all_components()) {
    EXPECT_EQ(back[c].fail, t[c].fail);
    EXPECT_EQ(back[c].fail_percent, t[c].fail_percent);
    EXPECT_EQ(back[c].hard_max, t[c].hard_max);
    EXPECT_EQ(back[c].edge, t[c].edge);
  }
  EXPECT_TRUE(std::isinf(parse_tolerances(tolerances_to_json(tolerance_preset("mesh")), "m")
                             [Component::ambient].hard_max));
}

TEST(Tolerances, BadFilesNameTheKey) {
  auto message = [](const std::string& text) {
    try {
      parse_tolerances(text, "t.json");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(message(R"({"components": {"diffuse": {"fial": 1}}})"),
            "t.json: /components/diffuse/fial: unknown key (did you mean \"fail\"?)");
  EXPECT_EQ(message(R"({"geometry": {"max_pixel": 3}})"),
            "t.json: /geometry/max_pixel: unknown key (did you mean \"max_pixels\"?)");
  EXPECT_EQ(message(R"({"defualt": {}})"), "t.json: /defualt: unknown key (did you mean \"default\"?)");
  EXPECT_EQ(message(R"({"zzz": {}})"), "t.json: /zzz: unknown key");
  EXPECT_EQ(message(R"({"default": {"fail": "big"}})"), "t.json: /default/fail: expected a number");
  EXPECT_EQ(message(R"({"default": {"fail": -1}})"), "t.json: /default/fail: must be >= 0");
  EXPECT_NE(message(R"({"components": {"glossy": {}}})").find("unknown component"), std::string::npos);
  EXPECT_NE(message("{").find("not valid JSON"), std::string::npos);
  EXPECT_EQ(message(R"({"default": {"edge": "fuzzy"}})"),
            "t.json: /default/edge: expected \"strict\", \"ignore\" or \"position_tolerance\"");
}

// nlohmann keeps the last of two equal keys: a file that says "fail" twice must not
// quietly judge with the second.
TEST(Tolerances, ADuplicateKeyIsRefusedWithItsPointer) {
  try {
    parse_tolerances(R"({"components": {"diffuse": {"fail": 0.1, "fail": 0.5}}})", "t.json");
    FAIL() << "accepted a duplicate key";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "t.json: /components/diffuse/fail: duplicate key (only the last one would be used)")
        << e.what();
  }
}

}  // namespace
}  // namespace adsx
