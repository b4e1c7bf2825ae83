// The opengl backend on Mesa's llvmpipe: conformance with the reference's render of the
// same mesh, the negative controls, determinism, and broken GL environments as named
// outcomes. Skipped when adsx-gl cannot get a context, unless ADSX_REQUIRE_RENDERERS=1.

#include "common/renderers.h"
#include "backends/registry.h"
#include "compare/compare.h"
#include "gl_test_util.h"
#include "common/scratch.h"
#include "render/renderer.h"
#include "scene/load.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <cstring>
#include <filesystem>

#include <unistd.h>

namespace adsx {
namespace {

using gltest::control_json;

bool gl_available() {
  static const bool available = !create_backend("opengl")->version().empty();
  return available;
}

#define ADSX_NEED_GL() \
  ADSX_NEED_RENDERER(gl_available(), "adsx-gl cannot get an OpenGL 4.5 context", "libegl-mesa0, libgl1-mesa-dri?")

ToleranceSet opengl_float() { return gltest::raster_float_set("opengl-float", 0.05); }

BackendRun render_one(const Scene& scene, const std::string& spec, const BackendSettings& settings = {}) {
  const std::unique_ptr<Backend> b = create_backend(spec, settings);
  std::vector<BackendRun> runs = b->render({scene}, adsx::testing::fresh_dir("render-" + spec + settings.fault));
  return std::move(runs.at(0));
}

// The backend's image against the reference's render of the mesh it drew.
ComparisonResult against_reference(const Scene& scene, const BackendRun& run, const std::string& spec) {
  const Image reference = render(create_backend(spec)->reference_scene(scene));
  CompareOptions o;
  o.components.clear();
  for (Component c : all_components())
    if (run.terms.renders(c)) o.components.push_back(c);
  return compare_images(reference, run.image, opengl_float(), o);
}

void expect_conforms(const Scene& scene, const std::string& spec, const std::string& what) {
  const BackendRun run = render_one(scene, spec);
  ASSERT_EQ(run.outcome, RunOutcome::ok) << what << ": " << run.message;
  const ComparisonResult r = against_reference(scene, run, spec);
  for (const ComponentResult& c : r.components) {
    EXPECT_NE(c.verdict, Verdict::fail) << what << " " << component_name(c.component) << ": " << c.reason;
    const ClassMetrics* interior = c.find("interior");
    ASSERT_NE(interior, nullptr);
    EXPECT_GT(interior->pixels, 500) << what;
  }
  EXPECT_EQ(r.geometry.disagreements, 0) << what;
}

TEST(GlRender, TheControlSceneConformsPerPixelGouraudAndFixedFunction) {
  ADSX_NEED_GL();
  expect_conforms(gltest::scene(control_json()), "opengl", "per-pixel Phong");
  expect_conforms(gltest::scene(control_json(R"({ "specular": "blinn-phong" })")), "opengl", "per-pixel Blinn");
  expect_conforms(gltest::scene(control_json(R"({ "specular": "phong", "interpolation": "gouraud" })")), "opengl",
                  "Gouraud Phong");
  const Scene classic = gltest::scene(control_json(R"({ "specular": "blinn-phong", "interpolation": "gouraud" })"));
  expect_conforms(classic, "opengl", "Gouraud Blinn");
  expect_conforms(classic, "opengl:fixed-function", "fixed function");
  // Four samples: four passes, averaged (coverage becomes fractional at silhouettes).
  expect_conforms(gltest::scene(control_json(R"({ "specular": "phong" })", 48, 24,
                                             R"("effects": ["ambient", "diffuse", "specular"],)")),
                  "opengl", "one sample");
  Scene four = gltest::scene(control_json());
  four.image.samples_per_pixel = 4;
  expect_conforms(four, "opengl", "2x2 grid");
  four.image.samples_per_pixel = 9;
  four.image.sample_pattern = SamplePattern::grid_centre;
  expect_conforms(four, "opengl", "grid+centre");
}

Scene adopting(Scene scene, const nlohmann::json& conventions) {
  strict::Problems p;
  read_conventions(conventions, "", p, scene.conventions);
  EXPECT_TRUE(p.empty()) << conventions.dump();
  return scene;
}

Scene golden(const std::string& name) { return load_scene(ADSX_SOURCE_DIR "/golden/scenes/" + name + ".json"); }

// A scene's conventions (docs/model.md, "Conventions") are drawn by adsx's GLSL (each a
// #define) and, those of GL's initial state, by the fixed-function pipeline; both agree
// with the reference under the same tolerance as the default model. The scenes where
// they show: a light behind the torus, the camera inside the tube, a wide view.
TEST(GlRender, TheScenesConventionsAreDrawn) {
  ADSX_NEED_GL();
  const Scene phong = gltest::scene(control_json()), blinn = gltest::scene(control_json(R"({ "specular": "blinn-phong" })"));
  const Scene classic = gltest::scene(control_json(R"({ "specular": "blinn-phong", "interpolation": "gouraud" })"));
  for (const nlohmann::json& c : {nlohmann::json("textbook"), nlohmann::json("gl-fixed-function"),
                                  nlohmann::json("specular-times-ndotl")}) {
    expect_conforms(adopting(phong, c), "opengl", "per-pixel Phong, " + c.dump());
    expect_conforms(adopting(blinn, c), "opengl", "per-pixel Blinn, " + c.dump());
    expect_conforms(adopting(classic, c), "opengl", "Gouraud Blinn, " + c.dump());
  }
  for (const char* name : {"backlit", "diagnostic-inside-tube", "diagnostic-backlit-grazing"})
    expect_conforms(adopting(golden(name), "textbook"), "opengl", std::string(name) + ", textbook");
  expect_conforms(adopting(golden("diagnostic-offcentre-wide"), "gl-fixed-function"), "opengl",
                  "diagnostic-offcentre-wide, gl-fixed-function");
  // GL 1.x in its initial state: the viewer at infinity, the normals as given.
  expect_conforms(adopting(classic, "gl-fixed-function"), "opengl:fixed-function", "fixed function, gl-fixed-function");
  expect_conforms(adopting(classic, {"gl-fixed-function", "blinn-exponent-times-3"}), "opengl:fixed-function",
                  "fixed function, gl-fixed-function and the exponent x3");
  Scene inside = adopting(golden("diagnostic-inside-tube"), "gl-fixed-function");
  inside.specular_model = SpecularModel::blinn_phong;
  inside.interpolation = Interpolation::gouraud;
  expect_conforms(inside, "opengl:fixed-function", "fixed function inside the tube, gl-fixed-function");
  const nlohmann::json job = gltest::exported_job(adopting(classic, "gl-fixed-function"), "opengl:fixed-function", "ff-local");
  EXPECT_EQ(job["local_viewer"], false);
  // What GL 1.x cannot draw is named: its highlight is gated.
  const TermSupport t = create_backend("opengl:fixed-function")->expressibility(adopting(classic, "textbook"));
  EXPECT_EQ(t.absent(), (std::vector<Component>{Component::specular, Component::combined}));
  EXPECT_EQ(t[Component::specular].reason, "the scene's convention \"specular-not-gated\" (the highlight not gated on "
                                            "N·L > 0): fixed-function lighting cannot draw it");
}

// Each mistake a student makes must fail, by far more than the tolerance allows: at least
// 10x its 0.05 % of pixels, or errors at least 10x its 1e-4.
TEST(GlRender, NegativeControlsFailByAWideMargin) {
  ADSX_NEED_GL();
  struct Control {
    const char* fault;
    std::string shading;
    std::vector<Component> failing;
  };
  using C = Component;
  const std::vector<Control> controls = {
      {"no_renormalise", R"({ "specular": "phong" })", {C::diffuse, C::specular, C::combined}},
      {"half_pixel", R"({ "specular": "phong" })", {C::diffuse, C::specular, C::combined}},
      {"fov_horizontal", R"({ "specular": "phong" })", {C::diffuse, C::specular, C::combined}},
      {"phong_blinn_vector", R"({ "specular": "phong" })", {C::specular, C::combined}},
  };
  for (const Control& c : controls) {
    const Scene scene = gltest::scene(control_json(c.shading));
    BackendSettings s;
    s.fault = c.fault;
    const BackendRun run = render_one(scene, "opengl", s);
    ASSERT_EQ(run.outcome, RunOutcome::ok) << c.fault << ": " << run.message;
    const ComparisonResult r = against_reference(scene, run, "opengl");
    for (C component : c.failing) {
      const ComponentResult* x = r.find(component);
      ASSERT_NE(x, nullptr);
      EXPECT_EQ(x->verdict, Verdict::fail) << c.fault << " " << component_name(component);
      EXPECT_TRUE(x->judged.fail_percent >= 0.5 || x->judged.max.error >= 1e-3)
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

TEST(GlRender, BitIdenticalAcrossRunsAndThreadCounts) {
  ADSX_NEED_GL();
  Scene scene = gltest::scene(control_json());
  scene.image.samples_per_pixel = 4;
  const BackendRun first = render_one(scene, "opengl");
  ASSERT_EQ(first.outcome, RunOutcome::ok) << first.message;
  EXPECT_TRUE(same_bits(first.image, render_one(scene, "opengl").image)) << "a second run";
  for (int threads : {1, 2, 4}) {
    BackendSettings s;
    s.threads = threads;
    const BackendRun run = render_one(scene, "opengl", s);
    ASSERT_EQ(run.outcome, RunOutcome::ok) << run.message;
    EXPECT_TRUE(same_bits(first.image, run.image)) << "LP_NUM_THREADS=" << threads;
  }
}

// With llvmpipe: a run leaves its compiled programs in the shader cache (runner.h), and
// a second run, whose programs come from there, draws the same bits.
TEST(GlRender, ShaderCacheFillsAndKeepsTheBits) {
  ADSX_NEED_GL();
  namespace fs = std::filesystem;
  const std::string temp = adsx::testing::fresh_dir("cache-tmpdir");
  const adsx::testing::ScopedEnv tmpdir("TMPDIR", temp.c_str());
  const Scene scene = gltest::scene(control_json());
  const BackendRun cold = render_one(scene, "opengl");
  ASSERT_EQ(cold.outcome, RunOutcome::ok) << cold.message;
  int files = 0;
  for (const auto& entry : fs::recursive_directory_iterator(temp + "/adsx-mesa-shader-cache-" + std::to_string(::geteuid())))
    files += entry.is_regular_file();
  EXPECT_GT(files, 0);
  const BackendRun warm = render_one(scene, "opengl");
  ASSERT_EQ(warm.outcome, RunOutcome::ok) << warm.message;
  EXPECT_TRUE(same_bits(cold.image, warm.image));
}

TEST(GlRender, BrokenEnvironmentsAreNamedOutcomes) {
  ADSX_NEED_GL();
  const Scene scene = gltest::scene(control_json());
  struct Broken {
    const char* fault;
    RunOutcome outcome;
    const char* cause;
  };
  for (const Broken& b : {Broken{"library_missing", RunOutcome::renderer_missing, "libEGL.so.1"},
                          Broken{"context_refused", RunOutcome::renderer_missing, "eglCreateContext(OpenGL 9.5 core)"},
                          Broken{"shader_syntax_error", RunOutcome::crash, "fragment shader does not compile"}}) {
    BackendSettings s;
    s.fault = b.fault;
    const BackendRun run = render_one(scene, "opengl", s);
    EXPECT_EQ(run.outcome, b.outcome) << b.fault << ": " << run.message;
    EXPECT_NE(run.message.find(b.cause), std::string::npos) << b.fault << ": " << run.message;
    EXPECT_EQ(run.message.find('\n'), std::string::npos) << "one line";
  }
}

TEST(GlRender, ValuesAboveOneAreReadBackUnclamped) {
  ADSX_NEED_GL();
  std::string json = control_json();
  json.replace(json.find(R"("diffuse": [0.6, 0.7, 0.9])"), 26, R"("diffuse": [6.0, 7.0, 9.0])");
  const Scene scene = gltest::scene(json);
  const BackendRun run = render_one(scene, "opengl");
  ASSERT_EQ(run.outcome, RunOutcome::ok) << run.message;
  float brightest = 0.0f;
  const int b = run.image.channel_index("diffuse.B");
  for (int y = 0; y < run.image.height; ++y)
    for (int x = 0; x < run.image.width; ++x) brightest = std::max(brightest, run.image.at(x, y, b));
  EXPECT_GT(brightest, 1.5f);
  for (const ComponentResult& c : against_reference(scene, run, "opengl").components)
    EXPECT_NE(c.verdict, Verdict::fail) << component_name(c.component) << ": " << c.reason;
}

TEST(GlRender, TheVersionNamesMesaAndLlvmpipe) {
  ADSX_NEED_GL();
  const std::unique_ptr<Backend> b = create_backend("opengl");
  const std::string v = b->version();
  EXPECT_NE(v.find("llvmpipe"), std::string::npos) << v;
  EXPECT_NE(v.find("Mesa"), std::string::npos) << v;
  EXPECT_NE(b->machine_details().find("; "), std::string::npos) << b->machine_details();
  EXPECT_FALSE(b->reproducible_across_machines());
}

}  // namespace
}  // namespace adsx
