// The Blender writer's data path: escaping (no scene text can become Python code),
// exact numbers, the job data against the generator and the scene, expressibility.

#include "blender_test_util.h"

#include "core/error.h"
#include "exporters/blender/blender.h"
#include "exporters/blender/script_value.h"
#include "geometry/torus_mesh.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>

namespace adsx {
namespace {

namespace fs = std::filesystem;
using testing::fresh_dir;
using testing::make_torus_scene;
using testing::run_python;

void write_text(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

std::string hex_bytes(const std::string& s) {
  static const char* digits = "0123456789abcdef";
  std::string out;
  for (unsigned char c : s) {
    out += digits[c >> 4];
    out += digits[c & 15];
  }
  return out;
}

// Names and paths a hostile or careless scene could carry.
std::vector<std::string> hostile_strings() {
  return {"plain",
          "quote\" and 'single'",
          "back\\slash\\",
          "triple \"\"\" quotes ''' here",
          "new\nline\r\nand\ttab",
          std::string("nul\0byte", 8),
          "\"); import os; os.system('touch PWNED') #",
          "\"\"\"+open('PWNED','w').write('x')+\"\"\"",
          "\\x41\\u0041\\N{BULLET}",
          "{}%s%d${HOME}",
          "umlaut \xc3\xbc euro \xe2\x82\xac emoji \xf0\x9f\x98\x80",
          "line separator \xe2\x80\xa8 here",
          "/tmp/dir with spaces/\"x\".exr"};
}

// Python prints the UTF-8 bytes of each string, as hex, one per line.
const char* kPrintStrings =
    "import ast,json,sys\n"
    "text=open(sys.argv[1],encoding='utf-8').read()\n"
    "v=json.loads(text) if sys.argv[1].endswith('.json') else ast.literal_eval(text)\n"
    "print('\\n'.join(s.encode('utf-8').hex() for s in v))\n";

void expect_round_trip(const std::string& path, const std::vector<std::string>& strings) {
  int status = 0;
  const std::string out = run_python(kPrintStrings, path, &status);
  if (status == -1) GTEST_SKIP() << "python3 not found on PATH";
  ASSERT_EQ(status, 0) << out;
  std::string expected;
  for (const auto& s : strings) expected += hex_bytes(s) + "\n";
  EXPECT_EQ(out, expected);
}

TEST(BlenderScriptValue, HostileStringsRoundTripThroughPythonLiteral) {
  std::vector<ScriptValue> items;
  for (const auto& s : hostile_strings()) items.push_back(ScriptValue::string(s));
  const std::string literal = ScriptValue::list(items).to_python();
  // Only printable ASCII is ever emitted, so no byte can end a literal or a line.
  for (unsigned char c : literal) EXPECT_TRUE(c >= 0x20 && c < 0x7f) << int(c);
  const std::string path = fresh_dir("literal") + "/strings.py";
  write_text(path, literal);
  expect_round_trip(path, hostile_strings());
}

TEST(BlenderScriptValue, HostileStringsRoundTripThroughJson) {
  std::vector<ScriptValue> items;
  for (const auto& s : hostile_strings()) items.push_back(ScriptValue::string(s));
  const std::string path = fresh_dir("json") + "/strings.json";
  write_text(path, ScriptValue::list(items).to_json());
  expect_round_trip(path, hostile_strings());
}

TEST(BlenderScriptValue, RejectsInvalidUtf8AndNonFiniteNumbers) {
  for (const std::string& bad : {std::string("\xff"), std::string("\xc3"), std::string("\xc0\xaf"),
                                std::string("\xed\xa0\x80")})  // bare, truncated, overlong, surrogate
    EXPECT_THROW(ScriptValue::string(bad).to_python(), InputError) << hex_bytes(bad);
  EXPECT_THROW(ScriptValue::number(std::nan("")).to_json(), InputError);
  EXPECT_THROW(ScriptValue::number(INFINITY).to_python(), InputError);
}

// Packed lists (mesh data) are written as the list of their values would be, and a
// non-finite entry is refused with its index in the key.
TEST(BlenderScriptValue, PackedListsAreWrittenAsLists) {
  const std::vector<double> values = {0.1, -3.0, 1e-300, 2.5e17};
  std::vector<ScriptValue> one_by_one;
  for (double v : values) one_by_one.push_back(ScriptValue::number(v));
  EXPECT_EQ(ScriptValue::numbers(values).to_json(), ScriptValue::list(one_by_one).to_json());
  EXPECT_EQ(ScriptValue::numbers(values).to_python(), "[0.1,-3.0,1e-300,2.5e+17]");
  EXPECT_EQ(ScriptValue::integers({4, -7, 0}).to_python(), "[4,-7,0]");
  EXPECT_EQ(ScriptValue::numbers(values).as_numbers(), values);
  EXPECT_THROW(ScriptValue::numbers(values).items().at(0), std::out_of_range);
  EXPECT_THROW(ScriptValue::integers({1}).as_numbers(), InputError);
  ScriptValue job = ScriptValue::dict();
  job.set("vertices", ScriptValue::numbers({1.0, 2.0, std::nan("")}));
  try {
    (void)job.to_json();
    ADD_FAILURE() << "a NaN vertex was written";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/vertices/2"), std::string::npos) << e.what();
  }
}

TEST(BlenderScriptValue, NumbersReadBackExactlyAndAsFloats) {
  std::mt19937_64 rng(20240611);
  std::uniform_int_distribution<std::uint32_t> bits;
  for (int i = 0; i < 5000; ++i) {
    std::uint32_t b = bits(rng);
    float f;
    std::memcpy(&f, &b, sizeof f);
    if (!std::isfinite(f)) continue;
    const std::string text = format_script_number(f, "test");
    EXPECT_EQ(std::strtod(text.c_str(), nullptr), static_cast<double>(f)) << text;
    EXPECT_NE(text.find_first_of(".e"), std::string::npos) << text;  // Python reads a float
  }
  EXPECT_EQ(format_script_number(3.0, "k"), "3.0");
  EXPECT_EQ(format_script_number(-0.0, "k"), "-0.0");
}

TEST(BlenderScript, IsValidPythonAndHostileTextStaysData) {
  Scene scene = make_torus_scene(8, 6, 8, 4);
  scene.name = hostile_strings()[7];
  scene.materials[0].name = hostile_strings()[6];
  const std::string dir = fresh_dir("script");
  BlenderJobPaths paths{dir + "/out \"\"\"'\n\\.exr", dir + "/status\"); os.system('x')"};
  const std::string script = blender_script({blender_job(scene, BlenderOptions{}, paths)});
  const std::string path = dir + "/script.py";
  write_text(path, script);
  int status = 0;
  std::string out = run_python("import ast,sys; ast.parse(open(sys.argv[1]).read())", path, &status);
  if (status == -1) GTEST_SKIP() << "python3 not found on PATH";
  ASSERT_EQ(status, 0) << out;
  // Execute the module (not main): an injection would create PWNED in the working
  // directory; the data must come back byte for byte.
  const std::string code =
      "import os,runpy,sys\n"
      "os.chdir(os.path.dirname(sys.argv[1]))\n"
      "m=runpy.run_path(sys.argv[1],run_name='adsx_test')\n"
      "j=m['JOBS'][0]\n"
      "print(j['output'].encode().hex()); print(j['status'].encode().hex())\n"
      "print(j['scene_name'].encode().hex()); print(j['materials'][0]['scene_name'].encode().hex())\n";
  out = run_python(code, path, &status);
  ASSERT_EQ(status, 0) << out;
  EXPECT_EQ(out, hex_bytes(paths.output_exr) + "\n" + hex_bytes(paths.status) + "\n" +
                     hex_bytes(scene.name) + "\n" + hex_bytes(scene.materials[0].name) + "\n");
  EXPECT_FALSE(fs::exists(dir + "/PWNED"));
}

TEST(BlenderScript, ScriptForSceneHasOneJobPerRender) {
  const Scene scene = make_torus_scene(8, 8, 0, 0);  // analytic: tessellated on the way
  const std::string dir = fresh_dir("for_scene");
  BlenderOptions physical;
  physical.mode = BlenderMode::physical;
  for (const BlenderOptions& options : {BlenderOptions{}, physical}) {
    const std::string path = dir + "/s.py";
    write_text(path, blender_script_for_scene(scene, options, dir + "/out.exr"));
    int status = 0;
    const std::string out = run_python(
        "import runpy,sys; j=runpy.run_path(sys.argv[1],run_name='t')['JOBS']; "
        "print(len(j), len(j[0]['objects'][0]['triangles'])//3, j[-1]['output'].endswith('.exr'))",
        path, &status);
    if (status == -1) GTEST_SKIP() << "python3 not found on PATH";
    ASSERT_EQ(status, 0) << out;
    const int renders = options.mode == BlenderMode::physical ? 3 : 1;  // one per light
    EXPECT_EQ(out, std::to_string(renders) + " " + std::to_string(2 * 96 * 48) + " True\n");
  }
}

TEST(BlenderScript, DriverSourceParsesAndNeverEvaluatesData) {
  const std::string& driver = blender_driver_source();
  EXPECT_EQ(driver.find("eval("), std::string::npos);
  EXPECT_EQ(driver.find("exec("), std::string::npos);
  const std::string path = fresh_dir("driver") + "/driver.py";
  write_text(path, driver);
  int status = 0;
  const std::string out = run_python("import ast,sys; ast.parse(open(sys.argv[1]).read())", path, &status);
  if (status == -1) GTEST_SKIP() << "python3 not found on PATH";
  EXPECT_EQ(status, 0) << out;
}

TEST(BlenderJob, MeshIsTheGeneratorsTrianglesInTheBlenderFrame) {
  const Scene scene = make_torus_scene(16, 16, 12, 6);
  const ScriptValue job = blender_job(scene, BlenderOptions{}, {"/o.exr", "/o.status"});
  const BlenderFrame frame = blender_frame(scene);
  const ScriptValue& object = job.at("objects").items().at(0);
  const TriangleMesh mesh = make_torus_mesh(1.0, 0.4, 12, 6);
  const auto& vertices = object.at("vertices").as_numbers();
  const auto& normals = object.at("normals").as_numbers();
  const auto& triangles = object.at("triangles").as_integers();
  ASSERT_EQ(vertices.size(), mesh.positions.size() * 3);
  ASSERT_EQ(triangles.size(), mesh.triangles.size() * 3);
  for (std::size_t i = 0; i < mesh.positions.size(); ++i) {
    const Vec3 p = frame.point(mesh.positions[i]);
    const Vec3 n = frame.vector(mesh.normals[i]);
    for (int k = 0; k < 3; ++k) {
      EXPECT_EQ(vertices[3 * i + k], p[k]);  // written exactly (round-trip text)
      EXPECT_EQ(normals[3 * i + k], n[k]);
    }
    // A rigid motion: lengths survive, and the frame undoes to the generator's vertex.
    EXPECT_NEAR(glm::length(frame.world_point(p) - mesh.positions[i]), 0.0, 1e-14);
  }
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
    for (int k = 0; k < 3; ++k) EXPECT_EQ(triangles[3 * t + k], mesh.triangles[t][k]);
}

TEST(BlenderJob, TransformedMeshAndLightsAreConvertedAsPointsAndDirections) {
  Scene scene = make_torus_scene(16, 16, 8, 4);
  scene.objects[0].world_from_object = make_world_from_object(Vec3(2.0, 1.0, 1.0), Vec3(30, 0, 10), Vec3(0.5, 0, 0));
  const ScriptValue job = blender_job(scene, BlenderOptions{}, {"/o.exr", "/o.status"});
  const TriangleMesh mesh = make_torus_mesh(1.0, 0.4, 8, 4);
  const BlenderFrame frame = blender_frame(scene);
  const auto& vertices = job.at("objects").items()[0].at("vertices").as_numbers();
  const Vec3 expected = frame.point(scene.objects[0].world_from_object.apply_point(mesh.positions[5]));
  for (int k = 0; k < 3; ++k) EXPECT_DOUBLE_EQ(vertices[15 + k], expected[k]);
  const auto& lights = job.at("lights").items();
  const Vec3 to_light = frame.vector(-glm::normalize(scene.lights[2].direction));
  for (int k = 0; k < 3; ++k) EXPECT_EQ(lights[2].at("to_light").as_numbers()[k], to_light[k]);
  const Vec3 pos = frame.point(scene.lights[0].position);
  for (int k = 0; k < 3; ++k) EXPECT_EQ(lights[0].at("position").as_numbers()[k], pos[k]);
  EXPECT_NEAR(lights[1].at("spot").at("cos_cutoff").as_number(), std::cos(radians(30.0)), 1e-15);
  // The ambient term is (global + Σ La) ⊙ Ka, computed once.
  const double ambient_r = (0.1 + 0.05) * 0.25;
  EXPECT_DOUBLE_EQ(job.at("materials").items()[0].at("ambient_term").as_numbers()[0], ambient_r);
}

TEST(BlenderJob, AnalyticTorusNeedsTessellationFirst) {
  const Scene analytic = make_torus_scene(8, 8, 0, 0);
  EXPECT_THROW(blender_job(analytic, BlenderOptions{}, {"/o.exr", "/o.status"}), InputError);
  BlenderOptions options;
  options.default_tessellation = {20, 10};
  const Scene t = tessellated_scene(analytic, options);
  ASSERT_TRUE(t.objects[0].tessellation);
  EXPECT_EQ(t.objects[0].tessellation->rings, 20);
  EXPECT_EQ(t.objects[0].tessellation->sides, 10);
  const Scene kept = tessellated_scene(make_torus_scene(8, 8, 7, 5), options);
  EXPECT_EQ(kept.objects[0].tessellation->rings, 7);
}

TEST(BlenderExpressibility, ShadowsAndPatternsInEachMode) {
  Scene scene = make_torus_scene(8, 8);
  BlenderOptions shader, physical;
  physical.mode = BlenderMode::physical;
  EXPECT_EQ(blender_expressibility(scene, shader).fidelity, Fidelity::exact);
  EXPECT_EQ(blender_expressibility(scene, physical).fidelity, Fidelity::approximate);
  EXPECT_NE(blender_expressibility(scene, physical).reason.find("Ashikhmin"), std::string::npos);
  scene.effects.shadows = true;
  const Expressibility shadows = blender_expressibility(scene, shader);
  EXPECT_EQ(shadows.fidelity, Fidelity::not_expressible);
  EXPECT_NE(shadows.reason.find("shadow"), std::string::npos);
  EXPECT_EQ(blender_expressibility(scene, physical).fidelity, Fidelity::approximate);
  scene.effects.shadows = false;
  scene.image.samples_per_pixel = 9;
  EXPECT_EQ(blender_expressibility(scene, shader).fidelity, Fidelity::exact);
  scene.image.sample_pattern = SamplePattern::grid_centre;
  EXPECT_EQ(blender_expressibility(scene, shader).fidelity, Fidelity::not_expressible);
  // A supersampled scene is rendered at n× resolution.
  scene.image.sample_pattern = SamplePattern::grid;
  const ScriptValue job = blender_job(scene, shader, {"/o.exr", "/o.status"});
  EXPECT_EQ(job.at("width").as_integer(), 24);
}

TEST(BlenderJob, RenderSettingsAndFaults) {
  const Scene scene = make_torus_scene(8, 8, 8, 4);
  BlenderOptions options;
  ScriptValue job = blender_job(scene, options, {"/o.exr", "/o.status"});
  EXPECT_EQ(job.at("render").at("samples").as_integer(), 1);
  EXPECT_FALSE(job.at("render").at("denoising").as_boolean());
  EXPECT_EQ(job.at("render").at("filter").as_string(), "GAUSSIAN");
  EXPECT_EQ(job.at("render").at("filter_width").as_number(), 0.01);
  EXPECT_EQ(job.at("camera").at("sensor_fit").as_string(), "VERTICAL");
  options.fault = BlenderFault::default_sampling;
  job = blender_job(scene, options, {"/o.exr", "/o.status"});
  EXPECT_GT(job.at("render").at("samples").as_integer(), 1);
  options.fault = BlenderFault::denoise;
  EXPECT_TRUE(blender_job(scene, options, {"/o.exr", "/o.status"}).at("render").at("denoising").as_boolean());
}

}  // namespace
}  // namespace adsx
