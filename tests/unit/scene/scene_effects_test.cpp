// derive_effects (docs/model.md "Effects"), Effects::to_string and the classic materials.

#include "scene_test_util.h"

namespace adsx {
namespace {

Material material(Rgb ka, Rgb kd, Rgb ks) {
  Material m;
  m.name = "m";
  m.ambient = ka;
  m.diffuse = kd;
  m.specular = ks;
  m.shininess = 10;
  return m;
}

// One torus using material 0, one directional light with La = 0, Ld = Ls = 1.
Scene scene_with(const Material& m) {
  Scene s;
  s.materials = {m};
  s.objects.resize(1);
  s.lights.resize(1);
  return s;
}

const Rgb grey(0.5);
const Rgb black(0.0);

TEST(DeriveEffects, SeedFlatTorusIsAmbientOnly) {
  const Scene s = load_scene(test::scenes_dir() + "/valid/flat-torus.json");
  Effects expected;
  expected.ambient = true;
  EXPECT_EQ(s.effects, expected) << s.effects.to_string();
  EXPECT_EQ(s.effects.to_string(), "ambient");
}

TEST(DeriveEffects, FullContentWithoutAList) {
  Scene s = scene_with(material(grey, grey, grey));
  s.global_ambient = grey;
  const Effects e = derive_effects(s);
  EXPECT_TRUE(e.ambient && e.diffuse && e.specular);
  EXPECT_FALSE(e.attenuation || e.spot || e.shadows);
}

TEST(DeriveEffects, ZeroKsHasNoSpecular) {
  Scene s = scene_with(material(grey, grey, black));
  s.global_ambient = grey;
  EXPECT_FALSE(derive_effects(s).specular);
  s.materials[0].specular = Rgb(0, 0, 1e-3);  // negative control: one channel suffices
  EXPECT_TRUE(derive_effects(s).specular);
}

TEST(DeriveEffects, ZeroLsHasNoSpecular) {
  Scene s = scene_with(material(grey, grey, grey));
  s.lights[0].specular = black;
  EXPECT_FALSE(derive_effects(s).specular);
  EXPECT_TRUE(derive_effects(s).diffuse);
}

TEST(DeriveEffects, ChannelsMustMeet) {
  // A red light on a green material reflects nothing diffusely.
  Scene s = scene_with(material(black, Rgb(0, 1, 0), black));
  s.lights[0].diffuse = Rgb(1, 0, 0);
  EXPECT_FALSE(derive_effects(s).diffuse);
  s.materials[0].diffuse = Rgb(0.1, 1, 0);
  EXPECT_TRUE(derive_effects(s).diffuse);
}

TEST(DeriveEffects, AmbientFromGlobalOrFromLights) {
  Scene s = scene_with(material(grey, black, black));
  EXPECT_FALSE(derive_effects(s).ambient);  // global 0 and La 0
  s.lights[0].ambient = Rgb(0, 0, 0.1);
  EXPECT_TRUE(derive_effects(s).ambient);
  s.lights.clear();
  EXPECT_FALSE(derive_effects(s).ambient);
  s.global_ambient = Rgb(0.1, 0, 0);
  EXPECT_TRUE(derive_effects(s).ambient);
  s.materials[0].ambient = Rgb(0, 1, 1);  // only the red channel is lit
  EXPECT_FALSE(derive_effects(s).ambient);
}

TEST(DeriveEffects, NoLightsNoDiffuseOrSpecular) {
  Scene s = scene_with(material(grey, grey, grey));
  s.lights.clear();
  const Effects e = derive_effects(s);
  EXPECT_FALSE(e.diffuse || e.specular);
}

TEST(DeriveEffects, UnusedMaterialDoesNotCount) {
  Scene s = scene_with(material(black, grey, black));
  s.materials.push_back(material(grey, grey, grey));  // defined but no object uses it
  const Effects e = derive_effects(s);
  EXPECT_FALSE(e.specular);
  EXPECT_FALSE(e.ambient);
  s.objects.push_back(TorusObject{});
  s.objects.back().material = 1;
  EXPECT_TRUE(derive_effects(s).specular);
}

TEST(DeriveEffects, Attenuation) {
  Scene s = scene_with(material(grey, grey, grey));
  s.lights[0].type = LightType::positional;
  EXPECT_FALSE(derive_effects(s).attenuation);  // 1, 0, 0
  s.lights[0].attenuation.quadratic = 0.5;
  EXPECT_TRUE(derive_effects(s).attenuation);
  s.lights[0].attenuation = Attenuation{2.0, 0.0, 0.0};  // kc != 1 also attenuates
  EXPECT_TRUE(derive_effects(s).attenuation);
  s.lights[0].type = LightType::directional;  // directional lights never attenuate
  EXPECT_FALSE(derive_effects(s).attenuation);
}

TEST(DeriveEffects, Spot) {
  Scene s = scene_with(material(grey, grey, grey));
  EXPECT_FALSE(derive_effects(s).spot);
  s.lights.push_back(Light{});
  s.lights.back().type = LightType::spot;
  EXPECT_TRUE(derive_effects(s).spot);
}

TEST(DeriveEffects, ShadowsOnlyWhenAskedAndLit) {
  Scene s = scene_with(material(grey, grey, grey));
  EXPECT_FALSE(derive_effects(s).shadows);  // no list: off
  s.effects_requested = std::vector<std::string>{"diffuse", "shadows"};
  EXPECT_TRUE(derive_effects(s).shadows);
  s.lights.clear();
  EXPECT_FALSE(derive_effects(s).shadows);  // nothing to block
}

TEST(DeriveEffects, ListNarrowsTheTerms) {
  Scene s = scene_with(material(grey, grey, grey));
  s.global_ambient = grey;
  s.lights[0].type = LightType::spot;
  s.effects_requested = std::vector<std::string>{"diffuse"};
  const Effects e = derive_effects(s);
  EXPECT_FALSE(e.ambient);
  EXPECT_TRUE(e.diffuse);
  EXPECT_FALSE(e.specular);
  EXPECT_TRUE(e.spot);  // content, not narrowed by the list
  // A listed term the content lacks stays off.
  s.materials[0].specular = black;
  s.effects_requested = std::vector<std::string>{"specular"};
  EXPECT_EQ(derive_effects(s).to_string(), "spot");
  s.effects_requested = std::vector<std::string>{};
  EXPECT_EQ(derive_effects(s).to_string(), "spot");
}

TEST(EffectsToString, FixedOrder) {
  EXPECT_EQ(Effects{}.to_string(), "none");
  Effects e;
  e.shadows = true;
  e.ambient = true;
  e.attenuation = true;
  EXPECT_EQ(e.to_string(), "ambient+attenuation+shadows");
  e = Effects{true, true, true, true, true, true};
  EXPECT_EQ(e.to_string(), "ambient+diffuse+specular+attenuation+spot+shadows");
}

// Devernay, "OpenGL/VRML Materials" (from the OpenGL teapots demo); shininess is the
// table's fraction times 128.
TEST(ClassicMaterials, TableValues) {
  const auto gold = classic_material("gold");
  ASSERT_TRUE(gold);
  EXPECT_EQ(gold->ambient, Rgb(0.24725, 0.1995, 0.0745));
  EXPECT_EQ(gold->diffuse, Rgb(0.75164, 0.60648, 0.22648));
  EXPECT_EQ(gold->specular, Rgb(0.628281, 0.555802, 0.366065));
  EXPECT_DOUBLE_EQ(gold->shininess, 51.2);
  const auto pearl = classic_material("pearl");
  ASSERT_TRUE(pearl);
  EXPECT_EQ(pearl->diffuse, Rgb(1.0, 0.829, 0.829));
  EXPECT_DOUBLE_EQ(pearl->shininess, 11.264);
  const auto obsidian = classic_material("obsidian");
  ASSERT_TRUE(obsidian);
  EXPECT_EQ(obsidian->specular, Rgb(0.332741, 0.328634, 0.346435));
  EXPECT_DOUBLE_EQ(obsidian->shininess, 38.4);
  const auto copper = classic_material("copper");
  ASSERT_TRUE(copper);
  EXPECT_EQ(copper->ambient, Rgb(0.19125, 0.0735, 0.0225));
  EXPECT_DOUBLE_EQ(copper->shininess, 12.8);
  EXPECT_DOUBLE_EQ(classic_material("ruby")->shininess, 76.8);
  EXPECT_DOUBLE_EQ(classic_material("bronze")->shininess, 25.6);
}

TEST(ClassicMaterials, TenNamesEachResolving) {
  const std::vector<std::string> names = classic_material_names();
  EXPECT_EQ(names, (std::vector<std::string>{"gold", "silver", "bronze", "copper", "jade", "pearl", "ruby",
                                             "emerald", "chrome", "obsidian"}));
  for (const std::string& n : names) {
    const auto m = classic_material(n);
    ASSERT_TRUE(m) << n;
    EXPECT_EQ(m->name, n);
    EXPECT_GT(m->shininess, 0.0);
  }
  EXPECT_FALSE(classic_material("brass"));  // in Devernay's table, not in ours
  EXPECT_FALSE(classic_material("Gold"));
  EXPECT_FALSE(classic_material(""));
}

}  // namespace
}  // namespace adsx
