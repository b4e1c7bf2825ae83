// The backend interface and the registry: every backend is created by name, says what
// it can render per term, and delivers only the channels of those terms.

#include "backends/registry.h"
#include "core/error.h"
#include "render/renderer.h"
#include "scene/load.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>

namespace adsx {
namespace {

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(BackendRegistry, EveryEntryCreatesTheBackendOfItsName) {
  ASSERT_FALSE(backend_registry().empty());
  EXPECT_EQ(std::string(backend_registry().front().name), "reference");
  for (const BackendEntry& e : backend_registry()) {
    const std::unique_ptr<Backend> b = create_backend(e.name);
    EXPECT_EQ(b->name(), e.name);
    EXPECT_EQ(b->spec(), e.name);
    EXPECT_FALSE(b->renderer_name().empty());
    EXPECT_FALSE(std::string(e.summary).empty());
    EXPECT_EQ(backend_order(e.name), static_cast<std::size_t>(&e - backend_registry().data()));
  }
  EXPECT_EQ(create_backend("blender:physical")->spec(), "blender:physical");
  EXPECT_EQ(backend_file_stem("blender:physical"), "blender-physical");
}

TEST(BackendRegistry, UnknownNamesModesAndFaultsNameWhatWasExpected) {
  EXPECT_NE(error_of([] { create_backend("mitsuba", {}, "--backends"); })
                .find("--backends: unknown backend 'mitsuba' (expected one of reference, povray"),
            std::string::npos);
  EXPECT_NE(error_of([] { create_backend("povray:fast"); }).find("unknown mode 'fast'"), std::string::npos);
  EXPECT_NE(error_of([] { create_backend("povray:"); }).find("empty mode"), std::string::npos);
  BackendSettings s;
  s.fault = "no_such_fault";
  EXPECT_NE(error_of([&] { create_backend("blender", s); }).find("unknown fault 'no_such_fault'"), std::string::npos);
  EXPECT_NE(error_of([] { parse_backend_list("reference,reference", "--backends"); }).find("listed twice"),
            std::string::npos);
  EXPECT_NE(error_of([] { parse_backend_list(",", "--backends"); }).find("expected a comma-separated list"),
            std::string::npos);
  EXPECT_EQ(parse_backend_list("povray,reference", "x"), (std::vector<std::string>{"povray", "reference"}));
}

// A light type a backend was not taught (here a LightType value past the table, as a
// newly added type is to a backend nobody has taught yet) leaves the terms it lights
// out, with a reason naming it, instead of reaching the backend's writer as another type.
TEST(BackendRegistry, ALightTypeABackendDoesNotDrawLeavesItsLitTermsOut) {
  namespace fs = std::filesystem;
  std::vector<Scene> scenes;
  for (const auto& f : fs::directory_iterator(std::string(ADSX_SOURCE_DIR) + "/golden/scenes"))
    scenes.push_back(load_scene(f.path().string()));
  std::sort(scenes.begin(), scenes.end(), [](const Scene& a, const Scene& b) { return a.name < b.name; });
  for (const char* spec : {"povray", "povray:sturm", "blender", "blender:physical", "opengl", "opengl:fixed-function"}) {
    const std::unique_ptr<Backend> b = create_backend(spec);
    // A scene whose diffuse term this backend draws, so that the change is what removes it.
    const auto drawn = std::find_if(scenes.begin(), scenes.end(), [&](const Scene& s) {
      return !s.lights.empty() && b->expressibility(s).renders(Component::diffuse);
    });
    ASSERT_NE(drawn, scenes.end()) << spec;
    Scene untaught = *drawn;
    untaught.lights.back().type = static_cast<LightType>(3);
    const TermSupport before = b->expressibility(*drawn), after = b->expressibility(untaught);
    EXPECT_FALSE(after.renders(Component::diffuse)) << spec << " on " << drawn->name;
    EXPECT_NE(after[Component::diffuse].reason.find("does not draw a light of type unknown (3)"), std::string::npos)
        << spec << ": " << after[Component::diffuse].reason;
    EXPECT_EQ(after.renders(Component::ambient), before.renders(Component::ambient)) << spec;
    EXPECT_EQ(after.renders(Component::coverage), before.renders(Component::coverage)) << spec;
  }
}

TEST(TermSupport, AbsentTermsAndTheirChannels) {
  TermSupport t;
  EXPECT_TRUE(t.any());
  EXPECT_TRUE(t.absent().empty());
  t[Component::combined] = Expressibility::not_expressible("ratios");
  t[Component::specular] = Expressibility::not_expressible("colours");
  EXPECT_EQ(t.absent(), (std::vector<Component>{Component::specular, Component::combined}));
  EXPECT_EQ(t.first_problem().reason, "specular: colours");
  Image image(2, 1, canonical_channels());
  for (std::size_t i = 0; i < image.pixels.size(); ++i) image.pixels[i] = static_cast<float>(i);
  keep_rendered_terms(image, t);
  EXPECT_EQ(image.channels, (std::vector<std::string>{"A", "ambient.R", "ambient.G", "ambient.B", "diffuse.R",
                                                      "diffuse.G", "diffuse.B"}));
  // Pixel 1's A was value 13 + 3 (R G B A ...: 13 channels per pixel).
  EXPECT_EQ(image.at(1, 0, 0), 16.0f);
  EXPECT_EQ(image.at(1, 0, 1), 17.0f);
  EXPECT_FALSE(TermSupport::all(Expressibility::not_expressible("x")).any());
  TermSupport only_coverage = TermSupport::all(Expressibility::not_expressible("x"));
  only_coverage[Component::coverage] = Expressibility::exactly();
  EXPECT_FALSE(only_coverage.any()) << "coverage alone is no render";
}

TEST(ReferenceBackend, RendersTheSceneAsTheRendererDoes) {
  const Scene scene = load_scene(std::string(ADSX_SOURCE_DIR) + "/golden/scenes/blinn-phong.json");
  BackendSettings one;
  one.threads = 1;
  const std::unique_ptr<Backend> reference = create_backend("reference", one);
  EXPECT_EQ(reference->label(), "reference (1 thread)");
  const std::vector<BackendRun> runs = reference->render({scene}, "");
  ASSERT_EQ(runs.size(), 1u);
  ASSERT_EQ(runs[0].outcome, RunOutcome::ok) << runs[0].message;
  const Image expected = render(scene);
  ASSERT_EQ(runs[0].image.channels, expected.channels);
  EXPECT_TRUE(std::equal(expected.pixels.begin(), expected.pixels.end(), runs[0].image.pixels.begin()));
  EXPECT_TRUE(reference->accuracy_variants(scene).empty()) << "the study sweeps the reference's knobs itself";
}

}  // namespace
}  // namespace adsx
