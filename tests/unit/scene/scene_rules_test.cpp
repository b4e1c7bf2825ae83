// One test per rule of the format: a valid base scene with one change must produce a
// problem at exactly the expected JSON pointer, with the expected message.

#include "scene_test_util.h"

#include <random>

namespace adsx {
namespace {

using test::listing;
using test::names_pointer;
using test::problems_of;
using test::replaced;

const std::string base_scene = R"({
  "adsx": 1,
  "name": "rules-base",
  "description": "valid; every case below changes one thing",
  "image": { "width": 64, "height": 48, "samples_per_pixel": 4, "sample_pattern": "grid" },
  "camera": { "eye": [0, 1.5, 4], "target": [0, 0, 0], "up": [0, 1, 0], "fov_y_deg": 45 },
  "global_ambient": [0.2, 0.2, 0.2],
  "lights": [
    { "type": "directional", "direction": [-1, -1, -1], "ambient": [0, 0, 0] },
    { "type": "positional", "position": [3, 4, 5],
      "attenuation": { "constant": 1, "linear": 0.1, "quadratic": 0.01 } },
    { "type": "spot", "position": [0, 4, 0], "direction": [0, -2, 0], "cutoff_deg": 25, "exponent": 8 }
  ],
  "materials": {
    "mine": { "ambient": [0.1, 0.1, 0.1], "diffuse": [0.5, 0.4, 0.3], "specular": [1, 1, 1], "shininess": 32 }
  },
  "objects": [
    { "type": "torus", "major_radius": 1, "minor_radius": 0.4, "material": "mine",
      "transform": { "scale": [1, 2, 1], "rotate_deg": [30, 0, 0], "translate": [0, 0, 1] },
      "tessellation": { "rings": 48, "sides": 24 } },
    { "type": "torus", "major_radius": 0.5, "minor_radius": 0.5, "material": "gold" }
  ],
  "shading": { "specular": "phong" },
  "effects": ["ambient", "diffuse", "specular"]
})";

TEST(SceneRules, BaseSceneIsValid) {
  const auto problems = problems_of(base_scene);
  EXPECT_TRUE(problems.empty()) << listing(problems);
}

struct RuleCase {
  const char* label;
  const char* from;     // text in base_scene
  const char* to;       // its replacement
  const char* pointer;  // must be named
  const char* message;  // must appear in that problem's message
};

class SceneRule : public ::testing::TestWithParam<RuleCase> {};

TEST_P(SceneRule, NamesThePointer) {
  const RuleCase& c = GetParam();
  const auto problems = problems_of(replaced(base_scene, c.from, c.to));
  bool found = false;
  for (const SceneProblem& p : problems)
    found = found || (p.pointer == c.pointer && p.message.find(c.message) != std::string::npos);
  EXPECT_TRUE(found) << "expected " << c.pointer << ": ..." << c.message << "...\ngot:\n"
                     << listing(problems);
}

const RuleCase rule_cases[] = {
    {"version_2", R"("adsx": 1)", R"("adsx": 2)", "/adsx", "unsupported format version 2"},
    {"version_string", R"("adsx": 1)", R"("adsx": "1")", "/adsx", "must be a number"},
    {"name_space", R"("rules-base")", R"("rules base")", "/name", "[A-Za-z0-9._-]+"},
    {"name_slash", R"("rules-base")", R"("../x")", "/name", "[A-Za-z0-9._-]+"},
    {"name_empty", R"("rules-base")", R"("")", "/name", "[A-Za-z0-9._-]+"},
    {"description_number", R"("valid; every case below changes one thing")", "7", "/description",
     "must be a string"},
    {"width_zero", R"("width": 64)", R"("width": 0)", "/image/width", "in [1, 16384], got 0"},
    {"width_over", R"("width": 64)", R"("width": 16385)", "/image/width", "in [1, 16384]"},
    {"width_fraction", R"("width": 64)", R"("width": 64.5)", "/image/width", "must be an integer, got 64.5"},
    {"height_negative", R"("height": 48)", R"("height": -48)", "/image/height", "got -48"},
    {"spp_three", R"("samples_per_pixel": 4)", R"("samples_per_pixel": 3)", "/image/samples_per_pixel",
     "perfect square"},
    {"spp_zero", R"("samples_per_pixel": 4)", R"("samples_per_pixel": 0)", "/image/samples_per_pixel",
     "in [1, 256]"},
    {"spp_17_squared", R"("samples_per_pixel": 4)", R"("samples_per_pixel": 289)",
     "/image/samples_per_pixel", "in [1, 256]"},
    {"pattern", R"("sample_pattern": "grid")", R"("sample_pattern": "random")", "/image/sample_pattern",
     R"(must be one of "grid", "grid+centre")"},
    {"eye_short", R"("eye": [0, 1.5, 4])", R"("eye": [0, 1.5])", "/camera/eye", "array of 3 numbers"},
    {"eye_null_component", R"("eye": [0, 1.5, 4])", R"("eye": [0, null, 4])", "/camera/eye/1",
     "must be a number, got null"},
    {"target_equals_eye", R"("target": [0, 0, 0])", R"("target": [0, 1.5, 4])", "/camera/target",
     "must differ from the eye"},
    {"up_zero", R"("up": [0, 1, 0])", R"("up": [0, 0, 0])", "/camera/up", "zero vector"},
    {"up_parallel", R"("up": [0, 1, 0])", R"("up": [0, -3, -8])", "/camera/up", "parallel"},
    {"up_length_overflows", R"("up": [0, 1, 0])", R"("up": [0, 1e300, 1e300])", "/camera/up",
     "under- or overflows"},
    {"view_length_overflows", R"("eye": [0, 1.5, 4])", R"("eye": [0, 1e200, 1e200])", "/camera/target",
     "under- or overflows"},
    {"up_antiparallel", R"("up": [0, 1, 0])", R"("up": [0, 1.5, 4])", "/camera/up", "parallel"},
    {"fov_zero", R"("fov_y_deg": 45)", R"("fov_y_deg": 0)", "/camera/fov_y_deg", "in (0, 180), got 0"},
    {"fov_180", R"("fov_y_deg": 45)", R"("fov_y_deg": 180)", "/camera/fov_y_deg", "in (0, 180)"},
    {"fov_bool", R"("fov_y_deg": 45)", R"("fov_y_deg": false)", "/camera/fov_y_deg", "boolean"},
    {"ambient_negative", R"("global_ambient": [0.2, 0.2, 0.2])", R"("global_ambient": [0.2, 0.2, -0.2])",
     "/global_ambient/2", "must be >= 0, got -0.2"},
    {"ambient_scalar", R"("global_ambient": [0.2, 0.2, 0.2])", R"("global_ambient": 0.2)",
     "/global_ambient", "array of 3 numbers"},
    {"lights_object", R"("lights": [)", R"("lights": {"a": 1}, "x": [)", "/lights", "must be an array"},
    {"light_type", R"("type": "directional")", R"("type": "sun")", "/lights/0/type", "must be one of"},
    {"light_type_missing", R"("type": "directional", )", "", "/lights/0/type", "required key is missing"},
    {"directional_zero", R"("direction": [-1, -1, -1])", R"("direction": [0, 0, 0])", "/lights/0/direction",
     "zero vector"},
    {"direction_underflows", R"("direction": [-1, -1, -1])", R"("direction": [1e-320, 0, 0])",
     "/lights/0/direction", "under- or overflows"},
    {"directional_missing_direction", R"("direction": [-1, -1, -1], )", "", "/lights/0/direction",
     "required key is missing"},
    {"directional_position", R"("ambient": [0, 0, 0] })", R"("ambient": [0, 0, 0], "position": [1, 1, 1] })",
     "/lights/0/position", "not allowed on a directional light"},
    {"directional_attenuation", R"("ambient": [0, 0, 0] })",
     R"("ambient": [0, 0, 0], "attenuation": {"constant": 1} })", "/lights/0/attenuation",
     "not allowed on a directional light"},
    {"light_colour_negative", R"("ambient": [0, 0, 0] })", R"("ambient": [0, -1, 0] })",
     "/lights/0/ambient/1", "must be >= 0"},
    {"positional_missing_position", R"("type": "positional", "position": [3, 4, 5],)",
     R"("type": "positional",)", "/lights/1/position", "required key is missing"},
    {"positional_cutoff", R"("position": [3, 4, 5],)", R"("position": [3, 4, 5], "cutoff_deg": 10,)",
     "/lights/1/cutoff_deg", "not allowed on a positional light (only spot lights have it)"},
    {"positional_direction", R"("position": [3, 4, 5],)", R"("position": [3, 4, 5], "direction": [1, 0, 0],)",
     "/lights/1/direction", "not allowed on a positional light"},
    {"attenuation_negative", R"("linear": 0.1)", R"("linear": -0.1)", "/lights/1/attenuation/linear",
     "must be >= 0, got -0.1"},
    {"attenuation_all_zero", R"("constant": 1, "linear": 0.1, "quadratic": 0.01)",
     R"("constant": 0, "linear": 0, "quadratic": 0)", "/lights/1/attenuation", "must not all be 0"},
    {"attenuation_typo", R"("quadratic": 0.01)", R"("quadratc": 0.01)", "/lights/1/attenuation/quadratc",
     R"(unknown key (did you mean "quadratic"?))"},
    {"spot_missing_direction", R"("direction": [0, -2, 0], )", "", "/lights/2/direction",
     "required key is missing"},
    {"spot_missing_cutoff", R"("cutoff_deg": 25, )", "", "/lights/2/cutoff_deg", "required key is missing"},
    {"cutoff_zero", R"("cutoff_deg": 25)", R"("cutoff_deg": 0)", "/lights/2/cutoff_deg", "in (0, 90], got 0"},
    {"cutoff_over", R"("cutoff_deg": 25)", R"("cutoff_deg": 90.001)", "/lights/2/cutoff_deg", "in (0, 90]"},
    {"exponent_negative", R"("exponent": 8)", R"("exponent": -8)", "/lights/2/exponent", "must be >= 0"},
    {"materials_array", R"("materials": {)", R"("materials": [], "m": {)", "/materials", "must be an object"},
    {"material_missing_ambient", R"("ambient": [0.1, 0.1, 0.1], )", "", "/materials/mine/ambient",
     "required key is missing"},
    {"material_shininess_negative", R"("shininess": 32)", R"("shininess": -1)", "/materials/mine/shininess",
     "must be >= 0, got -1"},
    {"material_unknown_key", R"("shininess": 32)", R"("shininess": 32, "emission": [1, 1, 1])",
     "/materials/mine/emission", "unknown key"},
    {"material_not_object", R"("mine": {)", R"("bad": 3, "mine": {)", "/materials/bad", "must be an object"},
    {"objects_empty", R"("objects": [)", R"("objects": [], "o": [)", "/objects", "at least one object"},
    {"object_type", R"("type": "torus", "major_radius": 1,)", R"("type": "sphere", "major_radius": 1,)",
     "/objects/0/type", R"(must be one of "torus")"},
    {"major_zero", R"("major_radius": 1,)", R"("major_radius": 0,)", "/objects/0/major_radius",
     "must be > 0, got 0"},
    {"minor_negative", R"("minor_radius": 0.4)", R"("minor_radius": -1)", "/objects/0/minor_radius",
     "must be > 0, got -1"},
    {"minor_string", R"("minor_radius": 0.4)", R"("minor_radius": "0.4")", "/objects/0/minor_radius",
     R"(must be a number, got a string ("0.4"))"},
    {"minor_radious", R"("minor_radius": 0.4)", R"("minor_radious": 0.4)", "/objects/0/minor_radious",
     R"(unknown key (did you mean "minor_radius"?))"},
    {"minor_radious_also_missing", R"("minor_radius": 0.4)", R"("minor_radious": 0.4)",
     "/objects/0/minor_radius", "required key is missing"},
    {"material_unknown", R"("material": "gold")", R"("material": "golld")", "/objects/1/material",
     R"(unknown material "golld": not in /materials and not a classic material (did you mean "gold"?))"},
    {"material_missing", R"(, "material": "gold")", "", "/objects/1/material", "required key is missing"},
    {"scale_zero", R"("scale": [1, 2, 1])", R"("scale": [1, 0, 1])", "/objects/0/transform/scale/1",
     "must not be 0"},
    {"scale_tiny", R"("scale": [1, 2, 1])", R"("scale": [1, 2, 1e-310])", "/objects/0/transform/scale/2",
     "reciprocal overflows"},
    {"rotate_string", R"("rotate_deg": [30, 0, 0])", R"("rotate_deg": ["30", 0, 0])",
     "/objects/0/transform/rotate_deg/0", "must be a number"},
    {"transform_typo", R"("translate": [0, 0, 1])", R"("translation": [0, 0, 1])",
     "/objects/0/transform/translation", R"(did you mean "translate"?)"},
    {"rings_two", R"("rings": 48)", R"("rings": 2)", "/objects/0/tessellation/rings", "in [3, 4096], got 2"},
    {"sides_huge", R"("sides": 24)", R"("sides": 4097)", "/objects/0/tessellation/sides", "in [3, 4096]"},
    {"sides_missing", R"(, "sides": 24)", "", "/objects/0/tessellation/sides", "required key is missing"},
    {"specular_model", R"("specular": "phong")", R"("specular": "blinn")", "/shading/specular",
     R"(did you mean "blinn-phong"?)"},
    {"effects_unknown", R"("effects": ["ambient", "diffuse", "specular"])",
     R"("effects": ["ambient", "diffuse", "specular", "fog"])", "/effects/3", "must be one of"},
    {"effects_duplicate", R"("effects": ["ambient", "diffuse", "specular"])",
     R"("effects": ["ambient", "diffuse", "diffuse"])", "/effects/2", R"("diffuse" is listed twice)"},
    {"effects_not_array", R"("effects": ["ambient", "diffuse", "specular"])", R"("effects": "ambient")",
     "/effects", "must be an array"},
    {"top_unknown", R"("adsx": 1,)", R"("adsx": 1, "camara": {},)", "/camara", R"(did you mean "camera"?)"},
    {"overflow_literal", R"("major_radius": 1,)", R"("major_radius": 1e400,)", "/objects/0/major_radius",
     "must be a finite number"},
    {"duplicate_key", R"("minor_radius": 0.4)", R"("minor_radius": 0.4, "minor_radius": 0.5)",
     "/objects/0/minor_radius", "duplicate key"},
    {"not_json", R"("adsx": 1,)", R"("adsx": 1,,)", "", "not valid JSON: parse error at line 2, column"},
};

INSTANTIATE_TEST_SUITE_P(EachRule, SceneRule, ::testing::ValuesIn(rule_cases),
                         [](const ::testing::TestParamInfo<RuleCase>& param_info) { return param_info.param.label; });

TEST(SceneRules, EveryProblemInOneFileIsReported) {
  std::string text = replaced(base_scene, R"("width": 64)", R"("width": 0)");
  text = replaced(text, R"("fov_y_deg": 45)", R"("fov_y_deg": 200)");
  text = replaced(text, R"("cutoff_deg": 25)", R"("cutoff_deg": 0)");
  text = replaced(text, R"("minor_radius": 0.4)", R"("minor_radious": 0.4)");
  text = replaced(text, R"("material": "gold")", R"("material": "tin")");
  const auto problems = problems_of(text);
  for (const char* pointer : {"/image/width", "/camera/fov_y_deg", "/lights/2/cutoff_deg",
                              "/objects/0/minor_radious", "/objects/0/minor_radius", "/objects/1/material"})
    EXPECT_TRUE(names_pointer(problems, pointer)) << pointer << "\n" << listing(problems);
  EXPECT_EQ(problems.size(), 6u) << listing(problems);
}

TEST(SceneRules, IntegralFloatIsAnInteger) {
  const Scene s = parse_scene(replaced(base_scene, R"("width": 64)", R"("width": 64.0)"), "t.json");
  EXPECT_EQ(s.image.width, 64);
}

TEST(SceneRules, NegativeScaleIsAllowed) {
  const Scene s = parse_scene(replaced(base_scene, R"("scale": [1, 2, 1])", R"("scale": [-1, 2, 1])"), "t.json");
  EXPECT_EQ(s.objects[0].transform.scale.x, -1.0);
}

TEST(SceneRules, NearlyParallelUpIsAccepted) {
  // 1e-6 rad off the view direction is far above the 1e-9 sine threshold.
  const auto problems = problems_of(replaced(base_scene, R"("up": [0, 1, 0])", R"("up": [1e-6, -1.5, -4])"));
  EXPECT_TRUE(problems.empty()) << listing(problems);
}

TEST(SceneRules, DeepNestingIsAnErrorNotACrash) {
  const std::string deep = std::string(100000, '[') + std::string(100000, ']');
  const auto problems = problems_of(deep);
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_EQ(problems[0].pointer, "");
  EXPECT_NE(problems[0].message.find("one JSON object"), std::string::npos);
}

// Seeded: every proper prefix of a valid file (cut before its closing brace) is
// rejected with a SceneError, and never with any other exception.
TEST(SceneRules, TruncationsAreSceneErrors) {
  std::mt19937 rng(20240611);
  const std::size_t last_brace = base_scene.rfind('}');
  std::uniform_int_distribution<std::size_t> cut(0, last_brace - 1);
  for (int i = 0; i < 200; ++i) {
    const std::string prefix = base_scene.substr(0, cut(rng));
    EXPECT_THROW(parse_scene(prefix, "cut.json"), SceneError) << "length " << prefix.size();
  }
}

// Seeded: a random byte changed to a random printable character gives either a valid
// scene or a SceneError: nothing else escapes the reader.
TEST(SceneRules, ByteMutationsNeverEscapeAsOtherErrors) {
  std::mt19937 rng(7);
  std::uniform_int_distribution<std::size_t> where(0, base_scene.size() - 1);
  std::uniform_int_distribution<int> printable(32, 126);
  int rejected = 0, accepted = 0;
  for (int i = 0; i < 500; ++i) {
    std::string text = base_scene;
    text[where(rng)] = static_cast<char>(printable(rng));
    try {
      parse_scene(text, "mutated.json");
      ++accepted;
    } catch (const SceneError&) {
      ++rejected;
    } catch (const std::exception& e) {
      ADD_FAILURE() << "escaped: " << e.what() << "\n" << text;
    }
  }
  // Both outcomes occur, so both paths were exercised.
  EXPECT_GT(rejected, 0);
  EXPECT_GT(accepted, 0);
}

}  // namespace
}  // namespace adsx

namespace adsx {
namespace {

TEST(SceneMessages, EveryProblemStaysOnOneLine) {
  // A key and a value holding newlines (JSON escapes) must not break a line.
  std::string text = replaced(base_scene, R"("adsx": 1,)", R"("adsx": 1, "bad\nkey": 0,)");
  text = replaced(text, R"("sample_pattern": "grid")", R"("sample_pattern": "grid\nx")");
  try {
    parse_scene(text, "t.json");
    FAIL() << "loaded";
  } catch (const SceneError& e) {
    ASSERT_EQ(e.lines().size(), 2u) << listing(e.problems());
    for (const std::string& line : e.lines()) EXPECT_EQ(line.find('\n'), std::string::npos) << line;
    EXPECT_TRUE(names_pointer(e.problems(), "/bad\\u000akey")) << listing(e.problems());
  }
}

TEST(SceneMessages, LongStringsAreClipped) {
  const std::string long_name(500, 'x');
  const auto problems = problems_of(replaced(base_scene, R"("rules-base")", "\"" + long_name + " \""));
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_LT(problems[0].message.size(), 150u) << problems[0].message;
  EXPECT_NE(problems[0].message.find("xxx...\""), std::string::npos) << problems[0].message;
}

}  // namespace
}  // namespace adsx
