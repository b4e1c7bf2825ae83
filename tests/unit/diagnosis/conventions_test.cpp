// The catalogue and a scene's conventions (scene/conventions.h): every entry is a
// convention or refused as one; an adopted entry is the scene's model, not a mistake;
// the re-shading follows the conventions as the renderer does and composes them with
// the mistakes; a renderer that follows the textbook fails adsx's default conventions
// and the diagnosis says the mistake is a convention, while under the textbook profile
// it passes and one more mistake is still named.

#include "core/error.h"
#include "diagnosis/diagnose.h"
#include "diagnosis/scenes.h"
#include "diagnosis/variant.h"
#include "render/renderer.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>

namespace adsx {
namespace {

using testing::small_golden_scenes;

Scene scene_named(const std::string& name, int size = 48) {
  for (const Scene& s : small_golden_scenes(size))
    if (s.name == name) return s;
  ADD_FAILURE() << "no golden scene " << name;
  return Scene{};
}

bool same_bits(const Image& a, const Image& b) {
  return a.pixels.size() == b.pixels.size() &&
         std::memcmp(a.pixels.data(), b.pixels.data(), a.pixels.size() * sizeof(float)) == 0;
}

Scene adopting(Scene scene, const char* conventions) {
  strict::Problems p;
  read_conventions(nlohmann::json(conventions), "", p, scene.conventions);
  EXPECT_TRUE(p.empty()) << conventions;
  return scene;
}

const Mistake& mistake(const char* id) {
  const Mistake* m = find_mistake(id);
  EXPECT_NE(m, nullptr) << id;
  return *m;
}

TEST(CatalogueConventions, EveryEntryIsAConventionOrRefusedOnce) {
  for (const Mistake& m : mistake_catalogue()) {
    const int refused = static_cast<int>(std::count_if(refused_conventions().begin(), refused_conventions().end(),
                                                       [&](const RefusedConvention& r) { return m.id == std::string(r.id); }));
    EXPECT_EQ((find_convention(m.id) ? 1 : 0) + refused, 1) << m.id;
  }
  for (const ConventionEntry& e : convention_entries()) {
    ASSERT_NE(find_mistake(e.id), nullptr) << e.id << " is no catalogue entry";
    // A convention is drawn by the renderer itself or by a switch composed with the
    // scene's: never an image transform.
    EXPECT_NE(find_mistake(e.id)->form, MistakeForm::image_transform) << e.id;
  }
  for (const RefusedConvention& r : refused_conventions()) EXPECT_NE(find_mistake(r.id), nullptr) << r.id;
}

// The re-shading light loop follows the scene's conventions as the renderer does.
TEST(CatalogueConventions, ReshadingFollowsTheConventionsAsTheRendererDoes) {
  int checked = 0;
  for (const char* conventions : {"textbook", "gl-fixed-function", "specular-times-ndotl"})
    for (const Scene& base : small_golden_scenes(32)) {
      if (base.effects.shadows) continue;
      const Scene scene = adopting(base, conventions);
      MistakePlan plan = plan_mistakes(scene, {});
      plan.reshade = true;
      const Image reshaded = VariantRenderer(scene).render(plan), reference = render(scene);
      ASSERT_EQ(reshaded.channels.size(), reference.channels.size());
      for (std::size_t i = 0; i < reference.pixels.size(); ++i) {
        const double a = reference.pixels[i], b = reshaded.pixels[i];
        ASSERT_LE(std::fabs(a - b), 1e-6 * (1.0 + std::fabs(a))) << scene.name << " " << conventions << " value " << i;
      }
      ++checked;
    }
  EXPECT_GE(checked, 60);
}

// A convention and the mistake of the same id are one rule: the scene that adopts the
// textbook, drawn with one more mistake, is the default scene drawn with all of them.
TEST(CatalogueConventions, MistakesComposeWithTheConventions) {
  const Scene scene = scene_named("diagnostic-inside-tube", 40);
  const Image on_textbook = VariantRenderer(adopting(scene, "textbook")).render({&mistake("diffuse-not-clamped")});
  const Image as_mistakes = VariantRenderer(scene).render(
      {&mistake("specular-not-gated"), &mistake("one-sided"), &mistake("diffuse-not-clamped")});
  EXPECT_TRUE(same_bits(on_textbook, as_mistakes));
  // The Blinn–Phong ×3, a scene edit: the mistake is the convention, rendered by the reference.
  const Scene blinn = scene_named("blinn-phong", 40);
  EXPECT_TRUE(same_bits(VariantRenderer(blinn).render({&mistake("blinn-exponent-times-3")}),
                        render(adopting(blinn, "blinn-exponent-times-3"))));
}

TEST(CatalogueConventions, AnAdoptedEntryIsNoMistake) {
  const Scene scene = adopting(scene_named("backlit", 32), "textbook");
  try {
    plan_mistakes(scene, {&mistake("one-sided")});
    FAIL() << "planned";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "\"one-sided\" is a convention the scene backlit adopts (its \"conventions\"), not a mistake");
  }
  const Image ref = render(scene);
  const Image b = VariantRenderer(scene).render({&mistake("diffuse-not-clamped")});
  const Diagnosis d = diagnose(scene, ref, b, tolerance_preset("mesh"));
  for (const char* id : {"specular-not-gated", "one-sided"})
    EXPECT_NE(std::find(d.not_applicable.begin(), d.not_applicable.end(),
                        std::string(id) + ": the scene adopts it as a convention"),
              d.not_applicable.end())
        << id;
  for (const Hypothesis& h : d.ranked)
    for (const std::string& id : h.mistakes) EXPECT_FALSE(scene.conventions.has(id)) << h.id;
}

// B: the reference under the textbook's conventions, i.e. a renderer that follows the
// book. Under adsx's default conventions it fails where they show, and the diagnosis
// names them, each a convention of the textbook (with the one-sided normal where a
// mesh's interpolated normals face away at the silhouette); under the textbook profile
// it matches.
TEST(DiagnoseConventions, TheTextbookFailsTheDefaultAsAConvention) {
  struct Case {
    const char* scene;
    const char* named;  // among the named
  };
  const ConventionProfile& textbook = convention_profiles().front();
  ASSERT_EQ(std::string(textbook.name), "textbook");
  for (const Case& c : {Case{"backlit", "specular-not-gated"}, Case{"diagnostic-backlit-grazing", "specular-not-gated"},
                        Case{"blinn-phong", "blinn-exponent-times-3"}}) {
    const Scene scene = scene_named(c.scene);
    const Scene adopted = adopting(scene, "textbook");
    const Image b = render(adopted);
    const Diagnosis d = diagnose(scene, render(scene), b, tolerance_preset("mesh"));
    ASSERT_EQ(d.outcome, DiagnosisOutcome::named) << c.scene << ": " << d.line;
    const std::vector<std::string>& named = d.ranked.front().mistakes;
    EXPECT_NE(std::find(named.begin(), named.end(), c.named), named.end()) << c.scene << ": " << d.line;
    for (const std::string& id : named)
      EXPECT_NE(std::find_if(textbook.ids.begin(), textbook.ids.end(), [&](const char* x) { return id == x; }),
                textbook.ids.end())
          << c.scene << ": " << d.line;
    EXPECT_NE(d.line.find(" of the \"textbook\" profile: a scene adopts "), std::string::npos) << d.line;
    EXPECT_NE(d.line.find(" with \"conventions\": \"textbook\", or alone with [\"" + std::string(named.front())),
              std::string::npos)
        << d.line;
    EXPECT_EQ(diagnose(adopted, render(adopted), b, tolerance_preset("mesh")).outcome, DiagnosisOutcome::none)
        << c.scene;
  }
}

// Inside the tube the outward normal faces away: the book's one-sided lighting is named,
// with its ungated highlight where that shows too, all of them the textbook's.
TEST(DiagnoseConventions, InsideTheTubeTheOneSidedNormalIsNamed) {
  const Scene scene = scene_named("diagnostic-inside-tube");
  const Image b = render(adopting(scene, "textbook"));
  const Diagnosis d = diagnose(scene, render(scene), b, tolerance_preset("mesh"));
  ASSERT_EQ(d.outcome, DiagnosisOutcome::named) << d.line;
  const std::vector<std::string>& named = d.ranked.front().mistakes;
  EXPECT_NE(std::find(named.begin(), named.end(), "one-sided"), named.end()) << d.line;
  for (const std::string& id : named) EXPECT_TRUE(id == "one-sided" || id == "specular-not-gated") << d.line;
  // One-sided lighting is also GL's: both profiles are named.
  EXPECT_NE(d.line.find(" is a convention of the \"textbook\" and \"gl-fixed-function\" profiles: a scene adopts it "
                        "with \"conventions\": \"textbook\" or \"gl-fixed-function\", or alone with [\"one-sided\"]"),
            std::string::npos)
      << d.line;
}

// The negative control: the book's conventions adopted, one more mistake is a mistake.
TEST(DiagnoseConventions, OneMoreMistakeIsNamedUnderTheProfile) {
  const Scene scene = adopting(scene_named("backlit"), "textbook");
  const Image ref = render(scene);
  const Image b = VariantRenderer(scene).render({&mistake("diffuse-not-clamped")});
  const Diagnosis d = diagnose(scene, ref, b, tolerance_preset("mesh"));
  ASSERT_EQ(d.outcome, DiagnosisOutcome::named) << d.line;
  EXPECT_EQ(d.ranked.front().mistakes, std::vector<std::string>{"diffuse-not-clamped"}) << d.line;
  EXPECT_EQ(d.line.find("convention"), std::string::npos) << d.line;
}

}  // namespace
}  // namespace adsx
