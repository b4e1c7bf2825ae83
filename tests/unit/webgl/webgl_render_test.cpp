// The webgl backend in headless Chromium (SwiftShader): conformance with the reference's
// render of the same mesh, the negative controls, determinism, and broken environments
// as named outcomes. Skipped without a browser whose WebGL 2 works, unless
// ADSX_REQUIRE_RENDERERS=1.

#include "common/renderers.h"
#include "backends/registry.h"
#include "compare/compare.h"
#include "common/scratch.h"
#include "gl_test_util.h"
#include "core/files.h"
#include "render/renderer.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <cstring>
#include <filesystem>

namespace adsx {
namespace {

using gltest::control_json;

bool webgl_available() {
  static const bool available = create_backend("webgl")->version().find("SwiftShader") != std::string::npos;
  return available;
}

#define ADSX_NEED_WEBGL() \
  ADSX_NEED_RENDERER(webgl_available(), "no headless Chromium with WebGL 2 on SwiftShader", "apt-get install chromium")

ToleranceSet webgl_float() { return gltest::raster_float_set("webgl-float", 0.3); }

std::vector<BackendRun> render_batch(const std::vector<Scene>& scenes, const BackendSettings& settings = {}) {
  const std::unique_ptr<Backend> b = create_backend("webgl", settings);
  return b->render(scenes, adsx::testing::fresh_dir("webgl-" + settings.fault));
}

ComparisonResult against_reference(const Scene& scene, const BackendRun& run) {
  const Image reference = render(create_backend("webgl")->reference_scene(scene));
  CompareOptions o;
  o.components.clear();
  for (Component c : all_components())
    if (run.terms.renders(c)) o.components.push_back(c);
  return compare_images(reference, run.image, webgl_float(), o);
}

void expect_conforms(const Scene& scene, const BackendRun& run, const std::string& what) {
  ASSERT_EQ(run.outcome, RunOutcome::ok) << what << ": " << run.message;
  const ComparisonResult r = against_reference(scene, run);
  for (const ComponentResult& c : r.components) {
    EXPECT_NE(c.verdict, Verdict::fail) << what << " " << component_name(c.component) << ": " << c.reason;
    const ClassMetrics* interior = c.find("interior");
    ASSERT_NE(interior, nullptr);
    EXPECT_GT(interior->pixels, 500) << what;
  }
  EXPECT_EQ(r.geometry.disagreements, 0) << what;
}

// Every variant in one batch: one launch.
TEST(WebglRender, TheControlSceneConformsPerPixelAndGouraudInOneLaunch) {
  ADSX_NEED_WEBGL();
  std::vector<std::pair<std::string, Scene>> cases = {
      {"per-pixel Phong", gltest::scene(control_json())},
      {"per-pixel Blinn", gltest::scene(control_json(R"({ "specular": "blinn-phong" })"))},
      {"Gouraud Phong", gltest::scene(control_json(R"({ "specular": "phong", "interpolation": "gouraud" })"))},
      {"Gouraud Blinn", gltest::scene(control_json(R"({ "specular": "blinn-phong", "interpolation": "gouraud" })"))},
      {"no attenuation, no spot", gltest::scene(control_json(R"({ "specular": "phong" })", 48, 24,
                                                             R"("effects": ["ambient", "diffuse", "specular"],)"))},
  };
  Scene four = gltest::scene(control_json());
  four.image.samples_per_pixel = 4;
  cases.emplace_back("2x2 grid", four);
  four.image.samples_per_pixel = 9;
  four.image.sample_pattern = SamplePattern::grid_centre;
  cases.emplace_back("grid+centre", four);
  std::vector<Scene> scenes;
  for (const auto& c : cases) scenes.push_back(c.second);
  const std::vector<BackendRun> runs = render_batch(scenes);
  ASSERT_EQ(runs.size(), cases.size());
  for (std::size_t i = 0; i < cases.size(); ++i) expect_conforms(cases[i].second, runs[i], cases[i].first);
}

// Each mistake a student makes must fail, by far more than the tolerance allows: at least
// 10x its 0.3 % of pixels (a correct render's outliers already reach 0.5 in value, so the
// largest error says nothing).
TEST(WebglRender, NegativeControlsFailByAWideMargin) {
  ADSX_NEED_WEBGL();
  using C = Component;
  struct Control {
    const char* fault;
    std::vector<Component> failing;
  };
  const Scene scene = gltest::scene(control_json());
  for (const Control& c : {Control{"no_renormalise", {C::diffuse, C::specular, C::combined}},
                           Control{"half_pixel", {C::diffuse, C::specular, C::combined}},
                           Control{"phong_blinn_vector", {C::specular, C::combined}}}) {
    BackendSettings s;
    s.fault = c.fault;
    const BackendRun run = render_batch({scene}, s).at(0);
    ASSERT_EQ(run.outcome, RunOutcome::ok) << c.fault << ": " << run.message;
    const ComparisonResult r = against_reference(scene, run);
    for (C component : c.failing) {
      const ComponentResult* x = r.find(component);
      ASSERT_NE(x, nullptr);
      EXPECT_EQ(x->verdict, Verdict::fail) << c.fault << " " << component_name(component);
      EXPECT_GE(x->judged.fail_percent, 3.0)
          << c.fault << " " << component_name(component) << ": " << x->judged.fail_percent << " % over, max "
          << x->judged.max.error;
    }
    if (std::string(c.fault) == "phong_blinn_vector") {
      EXPECT_NE(r.find(C::diffuse)->verdict, Verdict::fail) << "only the highlight is wrong";
    }
  }
}

bool same_bits(const Image& a, const Image& b) {
  return a.channels == b.channels && a.pixels.size() == b.pixels.size() &&
         std::memcmp(a.pixels.data(), b.pixels.data(), a.pixels.size() * sizeof(float)) == 0;
}

// Two launches give the same bits, and so do two pages of one launch; a scene's bits do
// not depend on its place in a batch.
TEST(WebglRender, BitIdenticalAcrossLaunchesAndBatchPositions) {
  ADSX_NEED_WEBGL();
  Scene scene = gltest::scene(control_json());
  scene.image.samples_per_pixel = 4;
  const Scene other = gltest::scene(control_json(R"({ "specular": "blinn-phong", "interpolation": "gouraud" })"));
  const std::vector<BackendRun> first = render_batch({scene});
  const std::vector<BackendRun> second = render_batch({other, scene});
  // The same browser under another path is another command line: a launch of its own.
  const std::string dir = adsx::testing::fresh_dir("webgl-another-launch");
  std::filesystem::create_symlink(find_executable("chromium"), dir + "/chromium");
  BackendSettings another;
  another.executable = dir + "/chromium";
  const std::vector<BackendRun> third = render_batch({other, scene}, another);
  ASSERT_EQ(first.at(0).outcome, RunOutcome::ok) << first[0].message;
  ASSERT_EQ(second.at(1).outcome, RunOutcome::ok) << second[1].message;
  ASSERT_EQ(third.at(1).outcome, RunOutcome::ok) << third[1].message;
  EXPECT_NE(first[0].command_lines, third[0].command_lines);
  EXPECT_TRUE(same_bits(first[0].image, second[1].image)) << "two pages of one browser";
  EXPECT_TRUE(same_bits(first[0].image, third[1].image)) << "two launches";
  EXPECT_TRUE(same_bits(second[0].image, third[0].image)) << "two launches";
}

TEST(WebglRender, BrokenPagesAndBrowsersAreNamedOutcomes) {
  ADSX_NEED_WEBGL();
  const Scene scene = gltest::scene(control_json());
  struct Broken {
    const char* fault;
    RunOutcome outcome;
    const char* cause;
  };
  for (const Broken& b : {Broken{"context_refused", RunOutcome::renderer_missing, "refused a WebGL 2 context"},
                          Broken{"shader_syntax_error", RunOutcome::invalid_input, "fragment shader does not compile: ERROR"},
                          Broken{"page_exception", RunOutcome::crash, "page exception: adsxNoSuchFunction is not defined"},
                          Broken{"hang", RunOutcome::timeout, "chromium timed out after"}}) {
    BackendSettings s;
    s.fault = b.fault;
    if (b.outcome == RunOutcome::timeout) s.timeout_seconds = 4.0;
    const BackendRun run = render_batch({scene}, s).at(0);
    EXPECT_EQ(run.outcome, b.outcome) << b.fault << ": " << run.message;
    EXPECT_NE(run.message.find(b.cause), std::string::npos) << b.fault << ": " << run.message;
    EXPECT_EQ(run.message.find('\n'), std::string::npos) << "one line";
  }
}

// A user's page that breaks the entry point's contract: a named outcome, one line.
TEST(WebglRender, AUserPageThatBreaksTheEntryPointIsNamed) {
  ADSX_NEED_WEBGL();
  const Scene scene = gltest::scene(control_json());
  struct Broken {
    const char* script;
    RunOutcome outcome;
    const char* cause;
  };
  for (const Broken& b :
       {Broken{"", RunOutcome::invalid_input, "the page defines no window.adsxRender(scene, mesh)"},
        Broken{"window.adsxRender = async () => new Float32Array(7);", RunOutcome::bad_output, "gave 7 values"},
        Broken{"window.adsxRender = async () => { throw new Error('no luck'); };", RunOutcome::crash,
               "page exception: no luck"}}) {
    const std::string dir = adsx::testing::fresh_dir("webgl-user-page");
    write_file_atomic(dir + "/index.html", std::string("<!doctype html><html><head></head><body><script>") + b.script +
                                               "</script></body></html>\n");
    BackendSettings s;
    s.page = dir + "/index.html";
    const BackendRun run = render_batch({scene}, s).at(0);
    EXPECT_EQ(run.outcome, b.outcome) << b.script << ": " << run.message;
    EXPECT_NE(run.message.find(b.cause), std::string::npos) << run.message;
    EXPECT_EQ(run.message.find('\n'), std::string::npos) << "one line";
  }
}

TEST(WebglRender, ValuesAboveOneAreReadBackUnclamped) {
  ADSX_NEED_WEBGL();
  std::string json = control_json();
  json.replace(json.find(R"("diffuse": [0.6, 0.7, 0.9])"), 26, R"("diffuse": [6.0, 7.0, 9.0])");
  const Scene scene = gltest::scene(json);
  const BackendRun run = render_batch({scene}).at(0);
  ASSERT_EQ(run.outcome, RunOutcome::ok) << run.message;
  float brightest = 0.0f;
  const int b = run.image.channel_index("diffuse.B");
  for (int y = 0; y < run.image.height; ++y)
    for (int x = 0; x < run.image.width; ++x) brightest = std::max(brightest, run.image.at(x, y, b));
  EXPECT_GT(brightest, 1.5f);
}

TEST(WebglRender, TheVersionNamesChromiumAndTheUnmaskedRenderer) {
  ADSX_NEED_WEBGL();
  const std::string v = create_backend("webgl")->version();
  EXPECT_NE(v.find("Chromium"), std::string::npos) << v;
  EXPECT_NE(v.find("ANGLE"), std::string::npos) << v;
  EXPECT_NE(v.find("WebGL 2.0"), std::string::npos) << v;
}

}  // namespace
}  // namespace adsx
