// The "conventions" key (docs/scene-format.md; scene/conventions.h): profiles, ids and
// their mixtures; every refusal names the file, the key and what is valid; the scene
// writer hands the entries on.

#include "scene/conventions.h"
#include "scene/load.h"
#include "scene/write.h"
#include "scene_test_util.h"

#include <gtest/gtest.h>

namespace adsx {
namespace {

using test::problems_of;

// A minimal valid scene with `conventions` as the key's value (nothing: no key).
std::string scene_with(const std::string& conventions, const std::string& shading = "phong") {
  std::string text = R"({ "adsx": 1, "name": "c", "image": { "width": 8, "height": 8 },
    "camera": { "eye": [0, 0, 4], "target": [0, 0, 0], "up": [0, 1, 0], "fov_y_deg": 45 },
    "lights": [ { "type": "positional", "position": [2, 3, 4] } ],
    "materials": { "m": { "ambient": [0.1, 0.1, 0.1], "diffuse": [0.5, 0.5, 0.5], "specular": [1, 1, 1], "shininess": 20 } },
    "objects": [ { "type": "torus", "major_radius": 1, "minor_radius": 0.4, "material": "m" } ],
    "shading": { "specular": ")" + shading + "\" }";
  if (!conventions.empty()) text += R"(, "conventions": )" + conventions;
  return text + " }";
}

Conventions read(const std::string& conventions, const std::string& shading = "phong") {
  return parse_scene(scene_with(conventions, shading), "c.json").conventions;
}

// The one problem of a text, as "pointer: message".
std::string problem(const std::string& conventions) {
  const std::vector<SceneProblem> p = problems_of(scene_with(conventions));
  if (p.size() != 1) return std::to_string(p.size()) + " problems";
  return p.front().pointer + ": " + p.front().message;
}

TEST(SceneConventions, NoneByDefault) {
  const Scene s = parse_scene(scene_with(""), "c.json");
  EXPECT_FALSE(s.conventions.any());
  EXPECT_EQ(s.conventions.to_string(), "default");
  EXPECT_FALSE(read("[]").any());
}

TEST(SceneConventions, ProfilesHoldTheirEntries) {
  const Conventions textbook = read(R"("textbook")");
  EXPECT_TRUE(textbook.specular_not_gated && textbook.one_sided && textbook.blinn_exponent_times_3);
  EXPECT_FALSE(textbook.viewer_at_infinity || textbook.specular_times_ndotl);
  EXPECT_EQ(textbook.to_string(), "textbook");
  EXPECT_EQ(textbook.ids(), (std::vector<std::string>{"specular-not-gated", "blinn-exponent-times-3", "one-sided"}));
  const Conventions gl = read(R"(["gl-fixed-function"])");
  EXPECT_TRUE(gl.viewer_at_infinity && gl.one_sided);
  EXPECT_FALSE(gl.specular_not_gated || gl.blinn_exponent_times_3 || gl.specular_times_ndotl);
  EXPECT_EQ(gl.to_string(), "gl-fixed-function");
  // The same entries written as ids are the profile.
  EXPECT_EQ(read(R"(["one-sided", "viewer-at-infinity"])").to_string(), "gl-fixed-function");
}

TEST(SceneConventions, IdsAndProfilesMix) {
  const Conventions c = read(R"(["gl-fixed-function", "specular-times-ndotl"])");
  EXPECT_TRUE(c.viewer_at_infinity && c.one_sided && c.specular_times_ndotl);
  EXPECT_EQ(c.to_string(), "specular-times-ndotl+viewer-at-infinity+one-sided");
  EXPECT_TRUE(c.has("one-sided"));
  EXPECT_FALSE(c.has("specular-not-gated"));
  EXPECT_FALSE(c.has("gamma-twice"));
  EXPECT_TRUE(read(R"("one-sided")").one_sided) << "one id alone, as a string";
}

TEST(SceneConventions, AnUnknownNameListsTheValidOnes) {
  const std::string p = problem(R"(["one-sided", "textbok"])");
  EXPECT_EQ(p.rfind("/conventions/1: unknown convention \"textbok\": must be a profile (textbook, gl-fixed-function) "
                    "or one of the conventions specular-not-gated, specular-times-ndotl, viewer-at-infinity, "
                    "blinn-exponent-times-3, one-sided",
                    0),
            0u)
      << p;
  EXPECT_NE(p.find("did you mean \"textbook\""), std::string::npos) << p;
  // The one-line summary names the file and the key.
  try {
    parse_scene(scene_with(R"("no-such")"), "scenes/x.json");
    FAIL() << "loaded";
  } catch (const SceneError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("scenes/x.json: /conventions: unknown convention \"no-such\": must be a profile", 0),
              0u)
        << e.what();
  }
}

TEST(SceneConventions, AMistakeThatIsNoModelSaysWhy) {
  const std::string p = problem(R"(["gamma-twice"])");
  EXPECT_EQ(p.rfind("/conventions/0: \"gamma-twice\" is a mistake of the catalogue that cannot be a convention: what a "
                    "writer does to the image file, not the lighting model (must be a profile",
                    0),
            0u)
      << p;
  EXPECT_NE(problem(R"("blinn-for-phong")").find("\"shading\": {\"specular\"}"), std::string::npos);
  EXPECT_NE(problem(R"("ambient-attenuated")").find("spot factor too"), std::string::npos);
}

TEST(SceneConventions, TwiceAndConflictingAreRefused) {
  EXPECT_EQ(problem(R"(["one-sided", "one-sided"])"), "/conventions/1: \"one-sided\" is adopted twice (directly already)");
  EXPECT_EQ(problem(R"(["textbook", "gl-fixed-function"])"),
            "/conventions/1: \"one-sided\" is adopted twice (through \"textbook\" already)");
  EXPECT_EQ(problem(R"(["specular-not-gated", "specular-times-ndotl"])").rfind(
                "/conventions: \"specular-times-ndotl\" and \"specular-not-gated\" cannot be adopted together", 0),
            0u);
  EXPECT_EQ(problem(R"(3)"), "/conventions: must be a profile name or an array of profile names and conventions, got 3");
  EXPECT_EQ(problem(R"([true])"), "/conventions/0: must be a string, got a boolean (true)");
}

// What adsx hands a user's renderer: the entries themselves, read back the same.
TEST(SceneConventions, WrittenAsTheirIds) {
  const Scene s = parse_scene(scene_with(R"("textbook")"), "c.json");
  const std::string text = write_scene_json(s);
  EXPECT_NE(text.find("\"conventions\": [\n    \"specular-not-gated\",\n    \"blinn-exponent-times-3\",\n    \"one-sided\"\n  ]"),
            std::string::npos)
      << text;
  EXPECT_EQ(parse_scene(text, "w.json").conventions, s.conventions);
  EXPECT_EQ(write_scene_json(parse_scene(scene_with(""), "c.json")).find("conventions"), std::string::npos)
      << "the default is not written";
  EXPECT_NE(s.content_hash, parse_scene(scene_with(""), "c.json").content_hash);
}

TEST(SceneConventions, TheBlinnExponentTripledOnlyForBlinnPhong) {
  const Scene blinn = parse_scene(scene_with(R"("textbook")", "blinn-phong"), "c.json");
  const Scene phong = parse_scene(scene_with(R"("textbook")"), "c.json");
  EXPECT_EQ(model_shininess(blinn, blinn.materials.front()), 60.0);
  EXPECT_EQ(model_shininess(phong, phong.materials.front()), 20.0);
  const Scene plain = parse_scene(scene_with("", "blinn-phong"), "c.json");
  EXPECT_EQ(model_shininess(plain, plain.materials.front()), 20.0);
}

TEST(SceneConventions, TheCommandLineForm) {
  EXPECT_EQ(conventions_value("textbook", "--conventions"), nlohmann::json("textbook"));
  EXPECT_EQ(conventions_value("gl-fixed-function,specular-times-ndotl", "--conventions"),
            nlohmann::json({"gl-fixed-function", "specular-times-ndotl"}));
  try {
    conventions_value("textbook,gamma-twice", "--conventions");
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("--conventions: \"gamma-twice\" is a mistake of the catalogue", 0), 0u)
        << e.what();
  }
  EXPECT_THROW(conventions_value("", "--conventions"), InputError);
}

// Each profile's entries are conventions, and every entry is in the order of the table.
TEST(SceneConventions, ProfilesNameOnlyConventions) {
  for (const ConventionProfile& p : convention_profiles()) {
    EXPECT_FALSE(p.ids.empty()) << p.name;
    for (const char* id : p.ids) EXPECT_NE(find_convention(id), nullptr) << p.name << ": " << id;
    EXPECT_NE(std::string(p.source), "") << p.name;
  }
  for (const ConventionEntry& e : convention_entries())
    for (const RefusedConvention& r : refused_conventions()) EXPECT_NE(std::string(e.id), r.id);
}

}  // namespace
}  // namespace adsx
