// The opengl backend without a GL driver: the job it writes (eye-space mesh, the passes'
// projections, uniforms, the fixed-function lighting), its expressibility, the helper's
// output format, and the runner's outcomes with fake helpers.

#include "backends/registry.h"
#include "common/scratch.h"
#include "core/error.h"
#include "exporters/opengl/runner.h"
#include "gl_test_util.h"
#include "scene/camera.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <iterator>
#include <unistd.h>
#include <fstream>

namespace adsx {
namespace {

namespace fs = std::filesystem;
using gltest::control_json;
using gltest::exported_job;

std::array<double, 16> matrix_of(const nlohmann::json& pass) {
  std::array<double, 16> m{};
  for (int i = 0; i < 16; ++i) m[i] = pass["proj_matrix"][i].get<double>();
  return m;
}

// Where GL puts an eye-space point with this projection: window x, and y from the TOP
// (GL's window y counts from the bottom).
std::array<double, 2> window_of(const std::array<double, 16>& m, const Vec3& p, int w, int h) {
  double clip[4];
  for (int r = 0; r < 4; ++r) clip[r] = m[r] * p.x + m[4 + r] * p.y + m[8 + r] * p.z + m[12 + r];
  const double x = (clip[0] / clip[3] + 1.0) * 0.5 * w, y = (clip[1] / clip[3] + 1.0) * 0.5 * h;
  return {x, h - y};
}

Vec3 eye_space(const PinholeCamera& c, const Vec3& world) {
  const Vec3 d = world - c.eye;
  return Vec3(glm::dot(d, c.right), glm::dot(d, c.true_up), -glm::dot(d, c.forward));
}

// Every pass's projection puts a point of the reference's sample ray through
// (i + ½ + dx, j + ½ + dy) at GL's pixel centre (i + ½, j + ½); the faults move it.
TEST(GlJob, EachPassSamplesTheReferenceRayAtThePixelCentre) {
  Scene s = gltest::scene(control_json(R"({ "specular": "phong" })", 48, 24,
                                       R"("effects": ["ambient", "diffuse", "specular"],)"));
  s.image.samples_per_pixel = 4;
  const PinholeCamera camera(s.camera, s.image.width, s.image.height);
  const std::vector<SampleOffset> offsets = sample_offsets(4, SamplePattern::grid);
  const nlohmann::json job = exported_job(s, "opengl", "projection");
  ASSERT_EQ(job["passes"].size(), offsets.size());
  const int w = s.image.width, h = s.image.height;
  const auto worst = [&](const nlohmann::json& j) {
    double err = 0.0;
    for (std::size_t k = 0; k < offsets.size(); ++k) {
      const std::array<double, 16> m = matrix_of(j["passes"][k]);
      for (int i : {0, 13, w - 1})
        for (int jj : {0, 29, h - 1}) {
          const Ray ray = camera.ray_through(i + 0.5 + offsets[k].dx, jj + 0.5 + offsets[k].dy);
          for (double t : {0.7, 3.0, 40.0}) {
            const std::array<double, 2> win = window_of(m, eye_space(camera, ray.at(t)), w, h);
            err = std::max({err, std::fabs(win[0] - (i + 0.5)), std::fabs(win[1] - (jj + 0.5))});
          }
        }
    }
    return err;
  };
  EXPECT_LT(worst(job), 1e-4) << "pixels";
  BackendSettings half;
  half.fault = "half_pixel";
  EXPECT_NEAR(worst(exported_job(s, "opengl", "projection-half", half)), 0.5, 1e-3);
  BackendSettings fov;
  fov.fault = "fov_horizontal";
  EXPECT_GT(worst(exported_job(s, "opengl", "projection-fov", fov)), 5.0);
  // Reversed depth: 1 at the near plane, towards 0 far away, never clipped in between.
  const std::array<double, 16> m = matrix_of(job["passes"][0]);
  EXPECT_EQ(m[11], -1.0);
  EXPECT_GT(m[14], 0.0);
}

TEST(GlJob, TheMeshIsTheReferenceMeshInEyeSpace) {
  const Scene s = gltest::scene(control_json(R"({ "specular": "phong" })", 12, 6));
  const std::string dir = adsx::testing::fresh_dir("mesh");
  create_backend("opengl")->export_scene(s, dir);
  const gltest::ObjData obj = gltest::read_obj(dir + "/gl-control.obj");
  ASSERT_EQ(obj.v.size(), 12u * 6u);
  ASSERT_EQ(obj.vn.size(), 12u * 6u);
  EXPECT_EQ(obj.faces, 2 * 12 * 6);
  const PinholeCamera camera(s.camera, s.image.width, s.image.height);
  const TorusObject& o = s.objects[0];
  // Vertex 7: ring 1, side 1 (torus_mesh.h), through world_from_object and the view.
  const double theta = 2 * pi / 12, phi = 2 * pi / 6;
  const Vec3 p((1.0 + 0.4 * std::cos(phi)) * std::cos(theta), 0.4 * std::sin(phi),
               -(1.0 + 0.4 * std::cos(phi)) * std::sin(theta));
  const Vec3 want = eye_space(camera, o.world_from_object.apply_point(p));
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(obj.v[7][c], want[c], 4e-7 * (1.0 + std::fabs(want[c])));
  for (const Vec3& v : obj.v) EXPECT_LT(v.z, 0.0) << "in front of the eye";
}

TEST(GlJob, FixedFunctionNormalsAreUnitAndFaceTheEye) {
  const Scene s = gltest::scene(control_json(R"({ "specular": "blinn-phong", "interpolation": "gouraud" })", 24, 12));
  const std::string dir = adsx::testing::fresh_dir("ff-normals");
  create_backend("opengl:fixed-function")->export_scene(s, dir);
  const gltest::ObjData obj = gltest::read_obj(dir + "/gl-control.obj");
  int flipped = 0;
  for (std::size_t i = 0; i < obj.v.size(); ++i) {
    EXPECT_NEAR(glm::length(obj.vn[i]), 1.0, 1e-6);
    EXPECT_GE(glm::dot(obj.vn[i], -obj.v[i]), 0.0) << "vertex " << i;
  }
  // The GLSL job keeps the normals as they are: some face away (the far side).
  const std::string glsl = adsx::testing::fresh_dir("glsl-normals");
  create_backend("opengl")->export_scene(s, glsl);
  const gltest::ObjData raw = gltest::read_obj(glsl + "/gl-control.obj");
  for (std::size_t i = 0; i < raw.v.size(); ++i) flipped += glm::dot(raw.vn[i], -raw.v[i]) < 0.0;
  EXPECT_GT(flipped, 0);
  EXPECT_FALSE(fs::exists(dir + "/gl-control.vert")) << "fixed function runs no shader";
}

// The uniforms carry the model's quantities: ambient light folded into globalAmbient,
// unit light directions in eye space, the spot's cos(cutoff).
TEST(GlJob, UniformsCarryTheModel) {
  const Scene s = gltest::scene(control_json());
  const nlohmann::json job = exported_job(s, "opengl", "uniforms");
  std::map<std::string, std::vector<double>> u;
  for (const auto& x : job["uniforms"]) u[x["name"]] = x["value"].get<std::vector<double>>();
  EXPECT_NEAR(u["globalAmbient"][0], 0.1 + 0.05, 1e-7);
  EXPECT_EQ(u["light_count"][0], 2.0);
  EXPECT_EQ(u["lights[1].type"][0], static_cast<double>(LightType::spot));
  EXPECT_NEAR(u["lights[1].cos_cutoff"][0], std::cos(30 * pi / 180), 1e-7);
  const Vec3 axis(u["lights[1].direction"][0], u["lights[1].direction"][1], u["lights[1].direction"][2]);
  EXPECT_NEAR(glm::length(axis), 1.0, 1e-6);
  EXPECT_EQ(u["lights[0].ambient"], (std::vector<double>{0, 0, 0, 1})) << "ambient lives in globalAmbient";
  EXPECT_EQ(u["light.position"], u["lights[0].position"]) << "the textbook's single light is the first";
  EXPECT_EQ(job["objects"][0]["uniforms"][3]["name"], "material.shininess");
  EXPECT_EQ(job["objects"][0]["uniforms"][3]["value"][0], 40.0);
}

TEST(GlJob, ShadersFollowTheEffectSetAndTheFaults) {
  const std::string dir = adsx::testing::fresh_dir("shaders");
  const Scene diffuse_only = gltest::scene(control_json(R"({ "specular": "phong" })", 48, 24,
                                                        R"("effects": ["ambient", "diffuse"],)"));
  create_backend("opengl")->export_scene(diffuse_only, dir);
  std::ifstream in(dir + "/gl-control.frag");
  const std::string frag((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(frag.find("#define ADSX_DIFFUSE"), std::string::npos);
  EXPECT_EQ(frag.find("#define ADSX_SPECULAR"), std::string::npos);
  EXPECT_NE(frag.find("#define ADSX_ATTENUATION"), std::string::npos);
  EXPECT_EQ(frag.find("#define ADSX_GOURAUD"), std::string::npos);
  EXPECT_NE(frag.find("#define ADSX_LIGHTS 2"), std::string::npos);
}

TEST(GlExpressibility, ShadowsAndTheFixedFunctionLimits) {
  using C = Component;
  const auto absent = [](const std::string& spec, const std::string& json) {
    return create_backend(spec)->expressibility(gltest::scene(json)).absent();
  };
  const std::vector<Component> lit = {C::diffuse, C::specular, C::combined};
  EXPECT_TRUE(absent("opengl", control_json()).empty());
  EXPECT_EQ(absent("opengl", control_json(R"({ "specular": "phong" })", 48, 24,
                                          R"("effects": ["ambient", "diffuse", "specular", "shadows"],)")),
            lit);
  const std::string gouraud_blinn = R"({ "specular": "blinn-phong", "interpolation": "gouraud" })";
  EXPECT_TRUE(absent("opengl:fixed-function", control_json(gouraud_blinn)).empty());
  EXPECT_EQ(absent("opengl:fixed-function", control_json()), lit) << "per-pixel";
  EXPECT_EQ(absent("opengl:fixed-function", control_json(R"({ "specular": "phong", "interpolation": "gouraud" })")),
            (std::vector<Component>{C::specular, C::combined}));
  std::string shiny = control_json(gouraud_blinn);
  shiny.replace(shiny.find("\"shininess\": 40"), 15, "\"shininess\": 200");
  EXPECT_EQ(absent("opengl:fixed-function", shiny), (std::vector<Component>{C::specular, C::combined}));
  std::string tight = control_json(gouraud_blinn);
  tight.replace(tight.find("\"exponent\": 6"), 13, "\"exponent\": 129");
  EXPECT_EQ(absent("opengl:fixed-function", tight), lit);
  std::string nine = control_json(gouraud_blinn);
  std::string more;
  for (int i = 0; i < 8; ++i) more += R"(, { "type": "directional", "direction": [0, -1, 0] })";
  nine.insert(nine.find("] ,\n    \"materials\"") != std::string::npos ? nine.find("] ,\n    \"materials\"")
                                                                       : nine.find(" ],\n    \"materials\""),
              more);
  EXPECT_EQ(absent("opengl:fixed-function", nine), lit);
}

// --- the helper's output, read back ----------------------------------------------------

std::string output_bytes(std::uint32_t w, std::uint32_t h, std::uint32_t targets, const std::vector<float>& data) {
  std::string bytes = "ADSXGL01";
  const std::uint32_t header[3] = {w, h, targets};
  bytes.append(reinterpret_cast<const char*>(header), sizeof header);
  bytes.append(reinterpret_cast<const char*>(data.data()), data.size() * sizeof(float));
  return bytes;
}

TEST(GlOutput, RowsAreFlippedAndTargetsBecomeTheTerms) {
  const int w = 2, h = 3;
  std::vector<float> data(4 * w * h * 4, 0.0f);
  const auto at = [&](int target, int gl_row, int x, int c) -> float& {
    return data[((target * h + gl_row) * w + x) * 4 + c];
  };
  at(0, 0, 1, 0) = 0.5f;   // combined R, GL's bottom row: the image's last row
  at(0, 0, 1, 3) = 0.75f;  // its coverage
  at(2, 2, 0, 1) = 2.5f;   // diffuse G, GL's top row, above 1: not clamped
  const std::string path = adsx::testing::scratch_path("out.bin");
  std::ofstream(path, std::ios::binary) << output_bytes(w, h, 4, data);
  const Image image = read_gl_output(path, w, h);
  EXPECT_EQ(image.at(1, 2, image.channel_index("R")), 0.5f);
  EXPECT_EQ(image.at(1, 2, image.channel_index("A")), 0.75f);
  EXPECT_EQ(image.at(0, 0, image.channel_index("diffuse.G")), 2.5f);
  EXPECT_EQ(image.at(0, 0, image.channel_index("R")), 0.0f);
}

TEST(GlOutput, MalformedOutputsAreBadOutput) {
  const std::string path = adsx::testing::scratch_path("bad.bin");
  const std::vector<float> ok(4 * 2 * 2 * 4, 0.0f);
  const auto fails = [&](const std::string& bytes, const std::string& word) {
    std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
    try {
      read_gl_output(path, 2, 2);
    } catch (const ExternalError& e) {
      EXPECT_NE(std::string(e.what()).find(word), std::string::npos) << e.what();
      return;
    }
    ADD_FAILURE() << "no error for " << word;
  };
  fails("PNG", "not an adsx-gl output");
  fails(output_bytes(3, 2, 4, ok), "3x2, expected 2x2");
  fails(output_bytes(2, 2, 3, ok), "3 targets");
  fails(output_bytes(2, 2, 4, ok).substr(0, 40), "truncated");
  std::vector<float> nan = ok;
  nan[5] = std::nanf("");
  fails(output_bytes(2, 2, 4, nan), "not finite");
}

// --- the runner's outcomes, with fake helpers -------------------------------------------

// A helper that is a shell script: the manifest is $1; it writes each job's output and
// status (from the job's own values), and does `misbehave` on the job named there.
std::string fake_helper(const std::string& name, const std::string& misbehave) {
  const std::string dir = adsx::testing::fresh_dir("fake-" + name);
  const std::string path = dir + "/adsx-gl";
  // python3 writes the files the real helper writes; the job list is in the manifest.
  std::ofstream(path) << "#!/bin/sh\nexec python3 - \"$1\" <<'EOF'\n"
                         "import json, os, signal, struct, sys, time\n"
                         "m = json.load(open(sys.argv[1]))\n"
                         "for job in m['jobs']:\n"
                         "    j = json.load(open(job['job']))\n"
                         "    name = os.path.basename(os.path.dirname(job['job']))\n"
                      << misbehave
                      << "    w, h = j['width'], j['height']\n"
                         "    open(job['output'], 'wb').write(b'ADSXGL01' + struct.pack('<3I', w, h, 4) + "
                         "struct.pack('<%df' % (w * h * 16), *([0.25] * (w * h * 16))))\n"
                         "    json.dump({'outcome': 'ok', 'message': 'fake', 'seconds': {}}, open(job['status'], 'w'))\n"
                         "EOF\n";
  fs::permissions(path, fs::perms::owner_all);
  return path;
}

std::vector<BackendRun> render_three(const std::string& helper, double timeout = 30.0) {
  BackendSettings settings;
  settings.executable = helper;
  settings.timeout_seconds = timeout;
  const Scene s = gltest::scene(control_json(R"({ "specular": "phong" })", 6, 3));
  return create_backend("opengl", settings)->render({s, s, s}, adsx::testing::fresh_dir("three-" + fs::path(helper).parent_path().filename().string()));
}

TEST(GlRunner, ACrashCostsOnlyItsSceneAndTheRestRunInANewChild) {
  const std::vector<BackendRun> runs =
      render_three(fake_helper("crash", "    if name == '1': os.kill(os.getpid(), signal.SIGSEGV)\n"));
  ASSERT_EQ(runs.size(), 3u);
  EXPECT_EQ(runs[0].outcome, RunOutcome::ok) << runs[0].message;
  EXPECT_EQ(runs[1].outcome, RunOutcome::crash) << runs[1].message;
  EXPECT_NE(runs[1].message.find("signal 11"), std::string::npos) << runs[1].message;
  EXPECT_EQ(runs[2].outcome, RunOutcome::ok) << runs[2].message;
  EXPECT_EQ(runs[2].image.at(0, 0, runs[2].image.channel_index("R")), 0.25f);
}

TEST(GlRunner, AHangIsATimeoutAndTheRestStillRun) {
  const std::vector<BackendRun> runs =
      render_three(fake_helper("hang", "    if name == '0' and len(m['jobs']) == 3: time.sleep(600)\n"), 0.5);
  EXPECT_EQ(runs[0].outcome, RunOutcome::timeout) << runs[0].message;
  EXPECT_EQ(runs[1].outcome, RunOutcome::ok) << runs[1].message;
  EXPECT_EQ(runs[2].outcome, RunOutcome::ok) << runs[2].message;
}

TEST(GlRunner, ALoaderFailureOrAMissingHelperIsRendererMissing) {
  std::vector<BackendRun> runs = render_three(fake_helper(
      "loader", "    sys.stderr.write('adsx-gl: error while loading shared libraries: libEGL.so.1: cannot open "
                "shared object file: No such file or directory\\n'); sys.exit(127)\n"));
  for (const BackendRun& r : runs) {
    EXPECT_EQ(r.outcome, RunOutcome::renderer_missing);
    EXPECT_NE(r.message.find("libEGL.so.1: cannot open shared object file"), std::string::npos) << r.message;
  }
  runs = render_three("/nonexistent/adsx-gl");
  for (const BackendRun& r : runs) EXPECT_EQ(r.outcome, RunOutcome::renderer_missing) << r.message;
}

TEST(GlRunner, ExitingWithoutFinishingIsNamed) {
  const std::vector<BackendRun> runs = render_three(fake_helper("quit", "    if name == '2': sys.exit(0)\n"));
  EXPECT_EQ(runs[0].outcome, RunOutcome::ok);
  EXPECT_EQ(runs[2].outcome, RunOutcome::no_output) << runs[2].message;
}

// Mesa's shader cache (runner.h): this user's private folder under the temporary
// directory, kept between runs; a folder another user could write into is not used (Mesa
// runs the code it finds there), and the work directory's own cache is used instead.
TEST(GlRunner, ShaderCacheKeptBetweenRunsOnlyWhenPrivate) {
  const std::string temp = adsx::testing::fresh_dir("cache-tmpdir"), record = temp + "/seen.txt";
  const std::string helper = fake_helper(
      "cache", "    open('" + record + "', 'w').write(os.environ.get('MESA_SHADER_CACHE_DIR', ''))\n");
  const adsx::testing::ScopedEnv tmpdir("TMPDIR", temp.c_str());
  const auto seen = [&] {
    for (const BackendRun& r : render_three(helper)) EXPECT_EQ(r.outcome, RunOutcome::ok) << r.message;
    std::ifstream in(record);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  };
  const std::string cache = fs::absolute(temp + "/adsx-mesa-shader-cache-" + std::to_string(::geteuid())).string();
  EXPECT_EQ(seen(), cache);
  EXPECT_EQ(fs::status(cache).permissions() & fs::perms::all, fs::perms::owner_all);  // made 0700
  fs::permissions(cache, fs::perms::all);  // 0777: anyone could plant code there
  const std::string refused = seen();
  EXPECT_NE(refused, cache);
  EXPECT_EQ(fs::path(refused).filename(), "mesa-shader-cache") << refused;
  EXPECT_EQ(refused.find(temp + "/adsx-mesa"), std::string::npos) << refused;
}

// The accuracy study's settings of the rasteriser: passes, meshes, the other
// interpolation and the fixed-function pipeline, each changing one thing from the
// default; a user's shaders keep the one default setting.
TEST(GlAccuracy, VariantsChangeOneKnobEach) {
  const Scene base = gltest::scene(control_json(R"({ "specular": "phong" })", 12, 6));
  const std::vector<AccuracyVariant> variants = create_backend("opengl")->accuracy_variants(base);
  ASSERT_EQ(variants.size(), 9u);
  int defaults = 0;
  for (const AccuracyVariant& v : variants) {
    defaults += v.is_default;
    ASSERT_FALSE(v.scene.objects.empty());
    EXPECT_EQ(v.scene.image.samples_per_pixel, v.samples_per_pixel) << v.setting;
    EXPECT_EQ(v.scene.objects[0].tessellation.has_value(), true) << v.setting;
  }
  EXPECT_EQ(defaults, 1);
  const auto find = [&](const std::string& setting) -> const AccuracyVariant& {
    for (const AccuracyVariant& v : variants)
      if (v.setting == setting) return v;
    ADD_FAILURE() << "no setting " << setting;
    return variants.front();
  };
  EXPECT_TRUE(find("1 pass").is_default);
  EXPECT_EQ(find("1 pass").scene.objects[0].tessellation->rings, default_mesh_tessellation.rings);
  EXPECT_EQ(find("16 passes").samples_per_pixel, 16);
  EXPECT_EQ(find("mesh 24x12").scene.objects[0].tessellation->sides, 12);
  EXPECT_EQ(find("mesh 24x12").samples_per_pixel, 1);
  const Interpolation other = base.interpolation == Interpolation::gouraud ? Interpolation::per_pixel
                                                                          : Interpolation::gouraud;
  EXPECT_EQ(find(other == Interpolation::gouraud ? "gouraud" : "per-pixel").scene.interpolation, other);
  EXPECT_EQ(find("fixed function").mode, "fixed-function");
  EXPECT_EQ(find("1 pass").mode, "");
  // Each variant's backend takes its mode (the study creates one per variant).
  for (const AccuracyVariant& v : variants) {
    BackendSettings settings;
    settings.mode = v.mode;
    EXPECT_NO_THROW(create_backend("opengl", settings)) << v.setting;
  }
}

}  // namespace
}  // namespace adsx
