// The model with mistakes (diagnosis/variant.h): the re-shading path against the
// renderer, each entry's definition on a point it can be checked at, conflicts.

#include "diagnosis/variant.h"

#include "core/error.h"
#include "diagnosis/scenes.h"
#include "render/renderer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <iterator>

namespace adsx {
namespace {

using testing::small_golden_scenes;

const Mistake& mistake(const char* id) {
  const Mistake* m = find_mistake(id);
  EXPECT_NE(m, nullptr) << id;
  return *m;
}

double max_difference(const Image& a, const Image& b, const std::string& channel_prefix = "") {
  double worst = 0.0;
  for (int c = 0; c < a.channel_count(); ++c) {
    if (a.channels[c].rfind(channel_prefix, 0) != 0) continue;
    const int k = b.channel_index(a.channels[c]);
    for (int y = 0; y < a.height; ++y)
      for (int x = 0; x < a.width; ++x) worst = std::max(worst, std::fabs(double(a.at(x, y, c)) - b.at(x, y, k)));
  }
  return worst;
}

double sum_of(const Image& image, const std::string& channel) {
  const int k = image.channel_index(channel);
  double sum = 0.0;
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) sum += image.at(x, y, k);
  return sum;
}

// The re-shading light loop with no switch on gives the renderer's terms, on every
// golden scene it can re-shade (all but those with shadows), mesh, Gouraud, spot,
// attenuation and multi-sample ones included.
TEST(VariantRenderer, ReshadingWithNoMistakeIsTheRenderersModel) {
  int checked = 0;
  for (const Scene& scene : small_golden_scenes(40)) {
    if (scene.effects.shadows) continue;
    MistakePlan plan = plan_mistakes(scene, {});
    plan.reshade = true;
    VariantRenderer renderer(scene);
    const Image reshaded = renderer.render(plan);
    const Image reference = render(scene);
    ASSERT_EQ(reshaded.channels.size(), reference.channels.size()) << scene.name;
    for (std::size_t i = 0; i < reference.pixels.size(); ++i) {
      const double a = reference.pixels[i], b = reshaded.pixels[i];
      ASSERT_LE(std::fabs(a - b), 1e-6 * (1.0 + std::fabs(a))) << scene.name << " value " << i;
    }
    ++checked;
  }
  EXPECT_GE(checked, 20);
}

// No mistakes at all: the reference renderer's own bits.
TEST(VariantRenderer, NoMistakeIsTheReferenceBitForBit) {
  const Scene scene = small_golden_scenes(32).front();
  const Image a = VariantRenderer(scene).render(std::vector<const Mistake*>{});
  const Image b = render(scene);
  EXPECT_EQ(max_difference(a, b), 0.0);
}

// Every entry changes at least one golden scene it applies to: none is a stub.
TEST(VariantRenderer, EveryEntryChangesSomeScene) {
  const std::vector<Scene> scenes = small_golden_scenes(32);
  for (const Mistake& m : mistake_catalogue()) {
    double biggest = 0.0;
    for (const Scene& scene : scenes) {
      if (!m.not_applicable(scene).empty()) continue;
      VariantRenderer renderer(scene);
      biggest = std::max(biggest, max_difference(renderer.render({&m}), render(scene)));
    }
    EXPECT_GT(biggest, 1e-3) << m.id << " changes no golden scene";
  }
}

Scene scene_named(const std::string& name, int size = 48) {
  for (const Scene& s : small_golden_scenes(size))
    if (s.name == name) return s;
  ADD_FAILURE() << "no golden scene " << name;
  return Scene{};
}

// sRGB twice: each colour value is the sRGB encoding of the reference's.
TEST(VariantRenderer, GammaTwiceEncodesEveryValue) {
  const Scene scene = scene_named("phong-positional");
  VariantRenderer renderer(scene);
  const Image ref = renderer.render(std::vector<const Mistake*>{});
  const Image twice = renderer.render({&mistake("gamma-twice")});
  const int r = ref.channel_index("R"), a = ref.channel_index("A");
  for (int y = 0; y < ref.height; ++y)
    for (int x = 0; x < ref.width; ++x) {
      const double v = ref.at(x, y, r);
      if (v > 0.01 && v < 1.0) {
        ASSERT_NEAR(twice.at(x, y, r), srgb_encode(v), 1e-6);
      }
      ASSERT_EQ(twice.at(x, y, a), ref.at(x, y, a));
    }
}

// Not renormalised: the interpolated normal is shorter than 1, so no pixel's diffuse
// grows, and the coarse mesh's total diffuse drops.
TEST(VariantRenderer, UnnormalisedNormalDimsTheDiffuse) {
  const Scene scene = scene_named("mesh-coarse");
  ASSERT_EQ(mistake("no-renormalise").not_applicable(scene), "");
  VariantRenderer renderer(scene);
  const Image ref = renderer.render(std::vector<const Mistake*>{});
  const Image dim = renderer.render({&mistake("no-renormalise")});
  EXPECT_LT(sum_of(dim, "diffuse.G"), 0.999 * sum_of(ref, "diffuse.G"));
}

// Ungated specular lights the unlit side: a backlit scene gains highlight energy.
TEST(VariantRenderer, UngatedSpecularAddsHighlightBehind) {
  const Scene scene = scene_named("backlit");
  VariantRenderer renderer(scene);
  EXPECT_GT(sum_of(renderer.render({&mistake("specular-not-gated")}), "specular.G"),
            sum_of(renderer.render(std::vector<const Mistake*>{}), "specular.G") + 1e-3);
}

// A light with distance attenuation d = 1 (after normalising): one constant factor.
TEST(VariantRenderer, AttenuationAfterNormaliseIsConstant) {
  Scene scene = scene_named("spot-attenuation");
  const MistakePlan plan = plan_mistakes(scene, {&mistake("attenuation-after-normalise")});
  for (std::size_t i = 0; i < scene.lights.size(); ++i) {
    const Attenuation& before = scene.lights[i].attenuation;
    const Attenuation& after = plan.scene.lights[i].attenuation;
    if (scene.lights[i].type == LightType::directional) continue;
    EXPECT_DOUBLE_EQ(after.constant, before.constant + before.linear + before.quadratic);
    EXPECT_EQ(after.linear, 0.0);
    EXPECT_EQ(after.quadratic, 0.0);
  }
}

TEST(VariantRenderer, ConflictingMistakesAreRefused) {
  const Scene scene = scene_named("phong-positional");
  EXPECT_THROW(plan_mistakes(scene, {&mistake("gamma-twice"), &mistake("gamma-never")}), InputError);
  EXPECT_THROW(plan_mistakes(scene, {&mistake("blinn-for-phong"), &mistake("phong-for-blinn")}), InputError);
  EXPECT_THROW(plan_mistakes(scene, {&mistake("no-attenuation"), &mistake("attenuation-reversed")}), InputError);
  EXPECT_THROW(plan_mistakes(scene, {&mistake("light-in-eye-space"), &mistake("lighting-in-object-space")}),
               InputError);
  EXPECT_NO_THROW(plan_mistakes(scene, {&mistake("specular-not-gated"), &mistake("gamma-twice")}));
}

TEST(Catalogue, HasTheDocumentedEntries) {
  EXPECT_GE(mistake_catalogue().size(), 18u);
  for (const Mistake& m : mistake_catalogue()) {
    EXPECT_EQ(find_mistake(m.id), &m);
    EXPECT_GT(std::string(m.title).size(), 10u) << m.id;
  }
  EXPECT_EQ(find_mistake("no-such-mistake"), nullptr);
}

}  // namespace
}  // namespace adsx

namespace adsx {
namespace {

// docs/mistakes.md describes every entry of the catalogue, by its id.
TEST(Catalogue, EveryEntryIsDocumented) {
  std::ifstream in(std::string(ADSX_SOURCE_DIR) + "/docs/mistakes.md");
  const std::string doc((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_FALSE(doc.empty());
  for (const Mistake& m : mistake_catalogue())
    EXPECT_NE(doc.find(std::string("| `") + m.id + "` |"), std::string::npos) << m.id << " is not in docs/mistakes.md";
}

}  // namespace
}  // namespace adsx
