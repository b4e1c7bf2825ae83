// End to end through run_suite with the reference backend: the determinism check passes
// with every error 0, and a negative control (the backend's scene with its light moved)
// fails on exactly the components the light drives. Also: a crashing backend fails only
// its own unit, and a missing renderer is a skip.

#include "exporters/common/process.h"
#include "scene/scene.h"
#include "backends/registry.h"
#include "suite/suite.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace adsx {
namespace {

// Ambient plus Lambert, no specular: moving the light changes diffuse (and combined) only.
const char* const scene_text = R"({
  "adsx": 1,
  "name": "suite-control",
  "image": { "width": 48, "height": 48 },
  "camera": { "eye": [0, 1.5, 4], "target": [0, 0, 0], "up": [0, 1, 0], "fov_y_deg": 45 },
  "lights": [ { "type": "directional", "direction": [-1, -1, -1], "ambient": [0.2, 0.2, 0.2],
                "specular": [0, 0, 0] } ],
  "materials": { "clay": { "ambient": [0.5, 0.5, 0.5], "diffuse": [0.8, 0.5, 0.3],
                           "specular": [0, 0, 0], "shininess": 1 } },
  "objects": [ { "type": "torus", "major_radius": 1.0, "minor_radius": 0.4, "material": "clay",
                 "transform": { "rotate_deg": [30, 0, 0] } } ]
})";

class SuiteRun : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("adsx_suite_test_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
    std::ofstream(dir_ / "control.json") << scene_text;
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  SuiteCase make_case(const std::string& name, std::vector<BackendCase> backends) const {
    SuiteCase c;
    c.name = name;
    c.scene_path = (dir_ / "control.json").string();
    c.backends = std::move(backends);
    return c;
  }
  static BackendCase backend(const std::string& which, Expectation expected = {}) {
    BackendCase b;
    b.backend = which;
    b.tolerance_name = "exact";
    b.tolerances = tolerance_preset("exact");
    b.expected = std::move(expected);
    return b;
  }
  SuiteRunOptions options(const std::vector<std::string>& backends) const {
    SuiteRunOptions o;
    o.backends = suite_backends(backends);
    o.out_dir = (dir_ / "out").string();
    o.write_images = false;
    return o;
  }

  std::filesystem::path dir_;
};

void move_light(const std::string&, const std::string&, Scene& scene) {
  scene.lights.at(0).direction = Vec3(1.0, -1.0, -1.0);  // from the upper right instead
}

TEST_F(SuiteRun, UnmodifiedReferencePassesWithEveryErrorZero) {
  const SuiteResult result =
      run_suite({make_case("control", {backend("reference")})}, options({"reference"}));
  ASSERT_EQ(result.units.size(), 1u);
  const UnitResult& unit = result.units[0];
  ASSERT_EQ(unit.status, UnitStatus::compared) << unit.message;
  EXPECT_TRUE(unit.meets) << unit.judgement;
  ASSERT_TRUE(unit.record.has_value());
  ASSERT_EQ(unit.record->result.components.size(), all_components().size());
  for (const ComponentResult& c : unit.record->result.components) {
    EXPECT_EQ(c.verdict, Verdict::pass) << component_name(c.component);
    EXPECT_EQ(c.find("all")->max.error, 0.0) << component_name(c.component);
  }
  EXPECT_TRUE(result.all_met());
}

TEST_F(SuiteRun, MovedLightFailsOnDiffuseAndCombinedOnly) {
  SuiteRunOptions o = options({"reference"});
  o.edit_backend_scene = move_light;
  const SuiteResult result = run_suite({make_case("control", {backend("reference")})}, o);
  ASSERT_EQ(result.units.size(), 1u);
  const UnitResult& unit = result.units[0];
  ASSERT_EQ(unit.status, UnitStatus::compared) << unit.message;
  EXPECT_FALSE(unit.meets);
  EXPECT_FALSE(result.all_met());
  EXPECT_NE(unit.judgement.find("diffuse"), std::string::npos) << unit.judgement;
  const ComparisonResult& r = unit.record->result;
  EXPECT_EQ(r.find(Component::diffuse)->verdict, Verdict::fail);
  EXPECT_EQ(r.find(Component::combined)->verdict, Verdict::fail);
  EXPECT_EQ(r.find(Component::ambient)->verdict, Verdict::pass) << "ambient does not depend on direction";
  EXPECT_EQ(r.find(Component::specular)->verdict, Verdict::pass) << "no specular in the scene";
  EXPECT_EQ(r.find(Component::coverage)->verdict, Verdict::pass) << "the geometry did not move";
  EXPECT_GT(r.find(Component::diffuse)->find("all")->max.error, 0.01);

  // The same failure, declared a known disagreement on those components, meets.
  const SuiteResult known = run_suite(
      {make_case("control", {backend("reference",
                                     {ExpectedKind::known_disagreement, "light moved on purpose",
                                      {Component::diffuse, Component::combined}, {}, {}})})},
      o);
  EXPECT_TRUE(known.units.at(0).meets) << known.units.at(0).judgement;
}

TEST_F(SuiteRun, CrashingBackendFailsOnlyItsUnit) {
  SuiteRunOptions o = options({"reference"});
  BackendSettings failing;
  failing.executable = "/bin/false";  // exits 1 for every render
  o.backends.push_back(create_backend("povray", failing));
  const SuiteResult result = run_suite(
      {make_case("a", {backend("reference"), backend("povray")}),
       make_case("b", {backend("reference"), backend("povray")})},
      o);
  ASSERT_EQ(result.units.size(), 4u);
  for (const UnitResult& unit : result.units) {
    if (unit.backend == "reference") {
      EXPECT_TRUE(unit.meets) << unit.case_name << ": " << unit.judgement;
    } else {
      EXPECT_EQ(unit.status, UnitStatus::run_failed) << unit.case_name << ": " << unit.outcome;
      EXPECT_FALSE(unit.meets);
    }
  }
  EXPECT_EQ(result.met(), 2);
}

TEST_F(SuiteRun, MissingRendererIsASkipUnlessRequired) {
  SuiteRunOptions o = options({});
  for (const char* name : {"povray", "blender"}) {
    BackendSettings missing;
    missing.executable = (dir_ / ("no-" + std::string(name))).string();
    o.backends.push_back(create_backend(name, missing));
  }
  const std::vector<SuiteCase> cases = {
      make_case("a", {backend("povray"), backend("blender")})};
  const SuiteResult skipped = run_suite(cases, o);
  ASSERT_EQ(skipped.units.size(), 2u);
  for (const UnitResult& unit : skipped.units)
    EXPECT_EQ(unit.status, UnitStatus::renderer_missing) << unit.backend << ": " << unit.message;
  EXPECT_TRUE(skipped.all_skipped());
  o.require_renderers = true;
  const SuiteResult required = run_suite(cases, o);
  EXPECT_FALSE(required.all_skipped());
  EXPECT_EQ(required.met(), 0);
}

TEST_F(SuiteRun, ReportsHoldEveryUnit) {
  SuiteRunOptions o = options({"reference"});
  o.edit_backend_scene = move_light;
  const SuiteResult result = run_suite({make_case("control", {backend("reference")})}, o);
  const std::string junit = suite_junit(result);
  EXPECT_NE(junit.find("classname=\"suite.reference\" name=\"control\""), std::string::npos);
  EXPECT_NE(junit.find("<failure"), std::string::npos);
  const std::string json = suite_results_json(result, "cmd");
  EXPECT_NE(json.find("\"meets\": false"), std::string::npos);
  const std::string html = suite_html(result, (dir_ / "index.html").string(), "cmd");
  EXPECT_NE(html.find("suite-matrix"), std::string::npos);
  const std::size_t body = html.find("<body>");
  ASSERT_NE(body, std::string::npos);
  EXPECT_EQ(html.find("<section id=\"suite-matrix\">"), body + 7) << "the matrix opens the page";
}

// An outside renderer that refuses the scene (docs/own-renderer.md, "Saying a scene is
// not expressible"): its unit is not expressible with the program's reason, so it meets
// "expect": "not expressible" and fails "expect": "pass".
TEST_F(SuiteRun, AnOutsideRendererThatRefusesIsNotExpressible) {
  const std::string file = (dir_ / "refuses.json").string();
  std::ofstream(file) << R"({ "adsx_backend": 1, "name": "refuses", "command": ["python3", ")" << ADSX_SOURCE_DIR
                      << R"(/tests/unit/command/data/refusing_renderer.py", "refuse", "{scene}", "{out}"],
                           "output": "pfm", "timeout_s": 20 })";
  const std::vector<SuiteCase> cases = {
      make_case("expected", {backend("refuses", {ExpectedKind::not_expressible, "it has no spot lights", {}, {}, {}})}),
      make_case("unexpected", {backend("refuses")})};
  const SuiteResult result = run_suite(cases, options({file}));
  ASSERT_EQ(result.units.size(), 2u);
  for (const UnitResult& unit : result.units) {
    EXPECT_EQ(unit.status, UnitStatus::not_expressible) << unit.case_name << ": " << unit.message;
    EXPECT_EQ(unit.outcome, "not expressible");
    EXPECT_EQ(unit.message, "this renderer has no spot lights");
  }
  EXPECT_TRUE(result.units[0].meets) << result.units[0].judgement;
  EXPECT_EQ(result.units[0].judgement, "not expressible, as expected: this renderer has no spot lights");
  EXPECT_FALSE(result.units[1].meets) << result.units[1].judgement;
  EXPECT_NE(result.units[1].judgement.find("expected pass but not expressible"), std::string::npos)
      << result.units[1].judgement;
}

// The same control through POV-Ray: the unmodified scene passes the half preset, the
// moved light fails it on diffuse. Skipped where POV-Ray is not installed.
TEST_F(SuiteRun, PovrayNegativeControl) {
  if (find_executable("povray").empty()) GTEST_SKIP() << "povray not on PATH";
  BackendCase povray = backend("povray");
  povray.tolerances = tolerance_preset("half");
  const std::vector<SuiteCase> cases = {make_case("control", {povray})};
  const SuiteResult good = run_suite(cases, options({"povray"}));
  ASSERT_EQ(good.units.size(), 1u);
  EXPECT_TRUE(good.units[0].meets) << good.units[0].judgement;

  SuiteRunOptions o = options({"povray"});
  o.edit_backend_scene = move_light;
  const SuiteResult bad = run_suite(cases, o);
  ASSERT_EQ(bad.units.size(), 1u);
  ASSERT_EQ(bad.units[0].status, UnitStatus::compared) << bad.units[0].message;
  EXPECT_FALSE(bad.units[0].meets);
  EXPECT_EQ(bad.units[0].record->result.find(Component::diffuse)->verdict, Verdict::fail);
  EXPECT_EQ(bad.units[0].record->result.find(Component::ambient)->verdict, Verdict::pass);
}

}  // namespace
}  // namespace adsx
