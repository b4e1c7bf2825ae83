// The POV-Ray writer without running POV-Ray: exact numbers, the camera convention
// recomputed the way POV-Ray's Parse_Camera/CreateCameraRay do (POV-Ray 3.7.0.10),
// injection, expressibility, and the term mapping evaluated with POV-Ray's formulas.

#include "exporters/common/format.h"
#include "exporters/povray/mapping.h"
#include "exporters/povray/writer.h"
#include "povray_test_util.h"
#include "scene/camera.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <random>
#include <sstream>

namespace adsx {
namespace {

using test::basic_scene_json;
using test::numbers_after;
using test::scene_from_json;

// --- numbers ---------------------------------------------------------------------

TEST(FormatNumber, RoundTripsRandomDoubles) {
  std::mt19937_64 rng(20240611);
  std::uniform_int_distribution<std::uint64_t> bits;
  int tested = 0;
  while (tested < 20000) {
    const std::uint64_t b = bits(rng);
    double v;
    std::memcpy(&v, &b, sizeof v);
    if (!std::isfinite(v)) continue;
    const std::string text = format_number(v);
    const double back = std::strtod(text.c_str(), nullptr);
    ASSERT_EQ(std::memcmp(&back, &v, sizeof v), 0) << text;
    ++tested;
  }
}

TEST(FormatNumber, ShortestForms) {
  EXPECT_EQ(format_number(0.1), "0.1");
  EXPECT_EQ(format_number(-0.0), "-0");
  EXPECT_EQ(format_number(1e20), "1e+20");
  EXPECT_EQ(format_number(51.2), "51.2");
  EXPECT_EQ(format_vec3(Vec3(1, -0.5, 2)), "1, -0.5, 2");
  EXPECT_THROW(format_number(std::nan("")), InputError);
  EXPECT_THROW(format_number(HUGE_VAL), InputError);
}

TEST(CommentText, NoControlCharactersSurvive) {
  const std::string t = comment_text("a\nb\r\"c\"{#}\x01\xff");
  EXPECT_EQ(t, "a?b?\"c\"{#}??");
  EXPECT_EQ(comment_text(std::string(500, 'x'), 10).size(), 10u);
}

// --- camera ------------------------------------------------------------------------

Vec3 from_numbers(const std::vector<double>& v) {
  EXPECT_EQ(v.size(), 3u);
  return v.size() == 3 ? Vec3(v[0], v[1], v[2]) : Vec3(0.0);
}

// POV-Ray 3.7's perspective camera from the emitted keywords, as its parser and
// CreateCameraRay compute it: angle sets |D| = |R|/(2 tan(angle/2)); look_at keeps the lengths, rebuilds
// D̂ = normalize(look_at − location), R̂ = normalize(sky × D̂), Û = D̂ × R̂, and flips
// R when (up × direction)·right < 0 (user vectors). Pixel (i, j): u = (i+½)/W − ½,
// v = ½ − (j+½)/H, dir = normalize(D + uR + vU).
struct PovCamera {
  Vec3 location, d, r, u;
  int w, h;
  Vec3 ray(double px, double py) const {
    const double uu = px / w - 0.5, vv = 0.5 - py / h;
    return glm::normalize(d + uu * r + vv * u);
  }
};

PovCamera pov_camera_from_text(const std::string& pov, int w, int h) {
  const Vec3 right = from_numbers(numbers_after(pov, "right"));
  const Vec3 up = from_numbers(numbers_after(pov, "up"));
  const Vec3 direction = from_numbers(numbers_after(pov, "direction"));
  const Vec3 sky = from_numbers(numbers_after(pov, "sky"));
  const Vec3 location = from_numbers(numbers_after(pov, "location"));
  const Vec3 look_at = from_numbers(numbers_after(pov, "look_at"));
  const std::vector<double> angle = numbers_after(pov, "angle");
  EXPECT_EQ(angle.size(), 1u);
  const double len_r = glm::length(right), len_u = glm::length(up);
  const double len_d = len_r / std::tan(angle.at(0) * pi / 360.0) / 2.0;
  const double handedness = glm::dot(glm::cross(up, direction), right);
  const Vec3 dhat = glm::normalize(look_at - location);
  const Vec3 rhat = glm::normalize(glm::cross(sky, dhat));
  const Vec3 uhat = glm::cross(dhat, rhat);
  return {location, len_d * dhat, (handedness > 0 ? 1.0 : -1.0) * len_r * rhat, len_u * uhat, w, h};
}

double max_ray_difference(const Scene& scene, PovrayFault fault) {
  const PovrayFiles files = write_povray(scene, {fault});
  const PovCamera pov = pov_camera_from_text(files.pov, scene.image.width, scene.image.height);
  const PinholeCamera ours(scene.camera, scene.image.width, scene.image.height);
  EXPECT_EQ(pov.location, ours.eye);
  double worst = 0.0;
  const int w = scene.image.width, h = scene.image.height;
  const double pixels[][2] = {{0, 0}, {w - 1.0, 0}, {0, h - 1.0}, {w - 1.0, h - 1.0},
                              {w / 2.0, h / 3.0}, {w / 5.0, h * 0.8}};
  for (const auto& p : pixels) {
    const double px = p[0] + 0.5, py = p[1] + 0.5;  // pixel centres in both
    const Vec3 a = pov.ray(px, py), b = ours.ray_through(px, py).dir;
    worst = std::max(worst, glm::length(a - b));
  }
  return worst;
}

TEST(PovrayCamera, RaysEqualOursForSeveralAspectsAndViews) {
  const int sizes[][2] = {{64, 64}, {320, 200}, {90, 250}, {1, 7}, {1920, 1080}};
  const char* cameras[] = {
      R"("eye": [0.7, 1.5, 4], "target": [0.2, 0, 0], "up": [0, 1, 0], "fov_y_deg": 40)",
      R"("eye": [-3, -2, 1], "target": [1, 0.5, -2], "up": [0.3, 1, 0.2], "fov_y_deg": 100)",
      R"("eye": [0, 5, 0.01], "target": [0, 0, 0], "up": [0, 0, -1], "fov_y_deg": 10)",
      R"("eye": [2, 0, 0], "target": [0, 0, 0], "up": [0, 0, 1], "fov_y_deg": 170)"};
  for (const auto& size : sizes)
    for (const char* cam : cameras) {
      std::string json = basic_scene_json(size[0], size[1]);
      const std::size_t a = json.find("\"eye\""), b = json.find('}', a);
      json.replace(a, b - a, std::string(cam) + " ");
      const Scene scene = scene_from_json(json);
      EXPECT_LT(max_ray_difference(scene, PovrayFault::none), 1e-12) << size[0] << "x" << size[1] << " " << cam;
    }
}

TEST(PovrayCamera, NegativeControlsDiffer) {
  const Scene scene = scene_from_json(basic_scene_json(320, 200));
  EXPECT_GT(max_ray_difference(scene, PovrayFault::handedness_not_flipped), 1e-2);
  EXPECT_GT(max_ray_difference(scene, PovrayFault::fov_not_converted), 1e-2);
}

// --- geometry numbers ----------------------------------------------------------------

TEST(PovrayWriter, TorusMatrixReadsBackExactly) {
  const Scene scene = scene_from_json(basic_scene_json(32, 32));
  const PovrayFiles files = write_povray(scene);
  const std::vector<double> torus = numbers_after(files.pov, "1,");
  ASSERT_EQ(torus.size(), 1u);
  EXPECT_EQ(torus[0], scene.objects[0].minor_radius / scene.objects[0].major_radius);
  const std::vector<double> m = numbers_after(files.pov, "matrix");
  ASSERT_EQ(m.size(), 12u);
  const glm::dmat4& w = scene.objects[0].world_from_object.matrix();
  const double R = scene.objects[0].major_radius;
  // POV-Ray maps p to p·M (row vector): row k of M is the image of axis k.
  for (int col = 0; col < 4; ++col)
    for (int row = 0; row < 3; ++row)
      EXPECT_EQ(m[col * 3 + row], w[col][row] * (col < 3 ? R : 1.0)) << col << "," << row;
  // and a point transformed through the text equals our transform
  const Vec3 p(0.3, -0.2, 0.9);
  const Vec3 pov(p.x * m[0] + p.y * m[3] + p.z * m[6] + m[9], p.x * m[1] + p.y * m[4] + p.z * m[7] + m[10],
                 p.x * m[2] + p.y * m[5] + p.z * m[8] + m[11]);
  EXPECT_LT(glm::length(pov - scene.objects[0].world_from_object.apply_point(R * p)), 1e-15);
}

TEST(PovrayWriter, ShadowsOffMeansNoShadowOnEveryObject) {
  const Scene off = scene_from_json(basic_scene_json(32, 32));
  const Scene on = scene_from_json(basic_scene_json(
      32, 32, R"("effects": ["ambient", "diffuse", "specular", "shadows"],)"));
  EXPECT_NE(write_povray(off).pov.find("no_shadow"), std::string::npos);
  EXPECT_EQ(write_povray(on).pov.find("no_shadow"), std::string::npos);
}

TEST(PovrayWriter, IniSamplingOptions) {
  const Scene one = scene_from_json(basic_scene_json(32, 16));
  const std::string ini1 = write_povray(one).ini;
  EXPECT_NE(ini1.find("Antialias=Off"), std::string::npos);
  EXPECT_NE(ini1.find("Width=32\nHeight=16"), std::string::npos);
  EXPECT_NE(ini1.find("Output_File_Type=E\nOutput_Alpha=On"), std::string::npos);
  std::string json = basic_scene_json(32, 16);
  json.replace(json.find("\"height\": 16"), 12,
               R"("height": 16, "samples_per_pixel": 9, "sample_pattern": "grid+centre")");
  const std::string ini9 = write_povray(scene_from_json(json)).ini;
  EXPECT_NE(ini9.find("Antialias=On\nSampling_Method=1\nAntialias_Threshold=0.0\nAntialias_Depth=3\nJitter=Off"),
            std::string::npos);
}

// --- injection ---------------------------------------------------------------------

TEST(PovrayWriter, UserTextNeverBecomesCode) {
  Scene scene = scene_from_json(basic_scene_json(16, 16));
  scene.name = "evil\n#declare INJECTED = 1; } sphere { 0, 1 } \"#end\r#include \"x\"";
  scene.description = "more\n#debug \"x\"";
  scene.source_path = "/tmp/a\"b}\n#include \"c.inc\".json";
  scene.materials[0].name = "m\n#error \"boom\"";
  const std::string pov = write_povray(scene).pov;
  std::istringstream in(pov);
  std::string line;
  int comment_lines_with_name = 0;
  while (std::getline(in, line)) {
    if (line.find("INJECTED") != std::string::npos || line.find("boom") != std::string::npos ||
        line.find("c.inc") != std::string::npos) {
      EXPECT_EQ(line.rfind("//", 0), 0u) << line;
      ++comment_lines_with_name;
    }
    EXPECT_EQ(line.find('\r'), std::string::npos);
  }
  EXPECT_EQ(comment_lines_with_name, 1);  // only the scene name, in the header comment
  EXPECT_THROW(write_povray_files(write_povray(scene), "/tmp", "a\nInput_File_Name=x"), InputError);
}

// --- expressibility ------------------------------------------------------------------

// Per term: the components left out (each with a one-line reason naming `word`), the
// others exact; a scene with nothing left cannot be written.
TEST(PovrayExpressibility, Cases) {
  using C = Component;
  const auto check = [](const std::string& json, const std::vector<Component>& absent, const std::string& word) {
    const Scene scene = scene_from_json(json);
    const TermSupport x = povray_expressibility(scene);
    EXPECT_EQ(x.absent(), absent) << json << "\n" << x.first_problem().reason;
    for (Component c : all_components()) {
      if (x.renders(c)) {
        EXPECT_TRUE(x[c].exact()) << component_name(c) << ": " << x[c].reason;
        continue;
      }
      EXPECT_NE(x[c].reason.find(word), std::string::npos) << component_name(c) << ": " << x[c].reason;
      EXPECT_EQ(x[c].reason.find('\n'), std::string::npos);
    }
    if (!x.any()) {
      EXPECT_THROW(write_povray(scene), InputError);
      return;
    }
    const PovrayFiles files = write_povray(scene);
    for (Component c : absent)  // a left-out term is never rendered
      for (int term = 0; term < 4; ++term)
        if (povray_detail::term_component(static_cast<PovrayTerm>(term)) == c) {
          EXPECT_FALSE(files.has_term[term]);
        }
  };
  check(basic_scene_json(8, 8), {}, "");
  check(basic_scene_json(8, 8, "", R"({ "type": "positional", "position": [3, 4, 5],
      "attenuation": { "constant": 1, "linear": 0.1, "quadratic": 0.2 } })"),
        {C::diffuse, C::specular, C::combined}, "linear and quadratic");
  check(basic_scene_json(8, 8, "", R"({ "type": "positional", "position": [3, 4, 5],
      "attenuation": { "constant": 0.5, "linear": 0, "quadratic": 0.2 } })"), {}, "");
  check(basic_scene_json(8, 8, "", R"({ "type": "spot", "position": [3, 4, 5], "direction": [-3, -4, -5],
      "cutoff_deg": 20, "exponent": 4, "attenuation": { "constant": 2, "linear": 0.3, "quadratic": 0 } })"), {}, "");
  std::string grid = basic_scene_json(8, 8);
  grid.replace(grid.find("\"height\": 8"), 11, R"("height": 8, "samples_per_pixel": 4)");
  check(grid, all_components(), "grid");
  std::string zero_n = basic_scene_json(8, 8);
  zero_n.replace(zero_n.find("\"shininess\": 30"), 15, "\"shininess\": 0");
  check(zero_n, {C::specular, C::combined}, "shininess 0");
  check(basic_scene_json(8, 8, "", R"({ "type": "directional", "direction": [-1, -1, -1],
      "diffuse": [1, 0.5, 0.2], "specular": [1, 1, 1] },
      { "type": "directional", "direction": [1, -1, -1], "diffuse": [1, 1, 1], "specular": [1, 1, 1] })"),
        {C::combined}, "ratios");
  // the same ratio for every light is fine
  check(basic_scene_json(8, 8, "", R"({ "type": "directional", "direction": [-1, -1, -1],
      "diffuse": [1, 0.5, 0.2], "specular": [2, 1, 0.4] },
      { "type": "directional", "direction": [1, -1, -1], "diffuse": [0.5, 0.25, 0.1], "specular": [1, 0.5, 0.2] })"),
        {}, "");
}

TEST(PovrayExpressibility, MaterialsNeedProportionalSpecular) {
  const std::string two = R"({ "adsx": 1, "name": "t", "image": { "width": 8, "height": 8 },
    "camera": { "eye": [0, 1, 5], "target": [0, 0, 0], "up": [0, 1, 0], "fov_y_deg": 40 },
    "lights": [ { "type": "positional", "position": [3, 4, 5] } ],
    "materials": { "a": { "ambient": [0.1, 0.1, 0.1], "diffuse": [0.5, 0.5, 0.5], "specular": [0.4, 0.2, 0.1], "shininess": 10 },
                   "b": { "ambient": [0.1, 0.1, 0.1], "diffuse": [0.5, 0.5, 0.5], "specular": SPEC, "shininess": 20 } },
    "objects": [ { "type": "torus", "major_radius": 1, "minor_radius": 0.3, "material": "a" },
                 { "type": "torus", "major_radius": 1, "minor_radius": 0.3, "material": "b",
                   "transform": { "translate": [2.5, 0, 0] } } ] })";
  auto with = [&](const std::string& spec) {
    std::string j = two;
    j.replace(j.find("SPEC"), 4, spec);
    return povray_expressibility(scene_from_json(j));
  };
  EXPECT_TRUE(with("[0.8, 0.4, 0.2]").absent().empty());
  // Highlights of another colour: the specular term (and so the combined image) cannot
  // be rendered; ambient and diffuse still can.
  const TermSupport x = with("[0.4, 0.4, 0.1]");
  EXPECT_EQ(x.absent(), (std::vector<Component>{Component::specular, Component::combined}));
  EXPECT_NE(x[Component::specular].reason.find("multiples"), std::string::npos);
  EXPECT_TRUE(x[Component::ambient].exact());
  EXPECT_TRUE(x[Component::diffuse].exact());
}

// --- the mapping evaluated with POV-Ray's formulas -------------------------------------

// POV-Ray 3.7 (its trace.cpp and point.cpp) at one surface point, per channel, in double:
// ambient P⊙A_f⊙A_g + Σ_i [P·k_d·(N·L) + k_h·c^n] ⊙ C_i · fade_i(d),
// fade = 2/(1+(d/fd)^p) when set. Compared with the model (docs/model.md) evaluated directly.
TEST(PovrayMapping, TermsEqualTheModelAtRandomPoints) {
  std::mt19937 rng(77);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  for (int trial = 0; trial < 200; ++trial) {
    const double kc = 0.25 + 2 * u01(rng), kl = trial % 3 == 1 ? u01(rng) : 0.0,
                 kq = trial % 3 == 2 ? u01(rng) : 0.0;
    const double q = 0.5 + u01(rng);  // one diffuse/specular ratio for every light
    std::ostringstream lights;
    lights.precision(17);
    for (int i = 0; i < 2; ++i) {
      const double s0 = u01(rng) + 0.1, s1 = u01(rng) + 0.1, s2 = u01(rng) + 0.1;
      lights << (i ? ", " : "") << R"({ "type": "positional", "position": [3, 4, )" << i + 2
             << R"(], "ambient": [)" << u01(rng) << ", 0.1, 0.2], \"specular\": [" << s0 << ", " << s1
             << ", " << s2 << "], \"diffuse\": [" << q * s0 << ", " << q * s1 << ", " << q * s2
             << R"(], "attenuation": { "constant": )" << kc << ", \"linear\": " << kl
             << ", \"quadratic\": " << kq << " } }";
    }
    const Scene scene = scene_from_json(basic_scene_json(8, 8, "", lights.str()));
    povray_detail::Mapping map;
    const TermSupport x = povray_detail::build_mapping(scene, map);
    ASSERT_TRUE(x.absent().empty()) << x.first_problem().reason;
    const Material& mat = scene.materials[0];
    for (int sample = 0; sample < 5; ++sample) {
      const double nl[2] = {u01(rng), u01(rng)}, c[2] = {u01(rng), u01(rng)},
                   d[2] = {0.1 + 5 * u01(rng), 0.1 + 5 * u01(rng)};
      Rgb model_amb = scene.global_ambient, model_dif(0.0), model_spec(0.0);
      for (int i = 0; i < 2; ++i) {
        const Light& l = scene.lights[i];
        const double att = 1.0 / (kc + kl * d[i] + kq * d[i] * d[i]);
        model_amb += l.ambient;
        model_dif += att * mul(l.diffuse, mat.diffuse) * nl[i];
        model_spec += att * mul(l.specular, mat.specular) * std::pow(c[i], mat.shininess);
      }
      model_amb = mul(model_amb, mat.ambient);
      auto pov = [&](int term, bool amb, bool dif, bool spec) {
        const povray_detail::TermSetup& t = map.terms[term];
        Rgb sum = amb ? mul(mul(t.pigment[0], t.finish_ambient[0]), t.ambient_light) : Rgb(0.0);
        for (int i = 0; i < 2; ++i) {
          const povray_detail::LightFade& f = map.fades[i];
          const double fade =
              f.fade_power > 0 ? 2.0 / (1.0 + std::pow(d[i] / f.fade_distance, f.fade_power)) : 1.0;
          const Rgb cl = t.light_colour[i] * fade;
          if (dif) sum += mul(t.pigment[0] * t.finish_diffuse[0] * nl[i], cl);
          if (spec) sum += t.finish_highlight[0] * std::pow(c[i], mat.shininess) * cl;
        }
        return sum;
      };
      const Rgb model_all = model_amb + model_dif + model_spec;
      const Rgb got[4] = {pov(0, true, true, true), pov(1, true, false, false),
                          pov(2, false, true, false), pov(3, false, false, true)};
      const Rgb want[4] = {model_all, model_amb, model_dif, model_spec};
      for (int term = 0; term < 4; ++term)
        for (int ch = 0; ch < 3; ++ch)
          ASSERT_NEAR(got[term][ch], want[term][ch], 1e-12 * (1 + std::abs(want[term][ch])))
              << "term " << term << " trial " << trial;
    }
  }
}

}  // namespace
}  // namespace adsx

namespace adsx {
namespace {

TEST(PovrayWriter, SturmIsWrittenOnlyWhenAsked) {
  const Scene scene = scene_from_json(basic_scene_json(16, 16));
  EXPECT_EQ(write_povray(scene).pov.find("sturm"), std::string::npos);
  PovrayWriterOptions options;
  options.sturm = true;
  const std::string pov = write_povray(scene, options).pov;
  const auto torus = pov.find("torus {");
  ASSERT_NE(torus, std::string::npos);
  const auto sturm = pov.find("  sturm\n", torus);
  ASSERT_NE(sturm, std::string::npos);
  EXPECT_LT(sturm, pov.find("texture", torus));  // inside the torus block
}

}  // namespace
}  // namespace adsx
