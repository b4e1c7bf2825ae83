// The highlight check (suite/diagnose.h): it runs only for a specular (or combined)
// term failing on interior pixels, names a form and exponent only when the fit explains
// B's highlight and is told from the other form, and otherwise says no model explains
// B. Each case has its negative control.

#include "compare/compare.h"
#include "render/renderer.h"
#include "scene/load.h"
#include "suite/diagnose.h"

#include "common/pictures.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

namespace adsx {
namespace {

Scene scene_named(const std::string& name, int size = 128) {
  Scene s = load_scene(std::string(ADSX_SOURCE_DIR) + "/golden/scenes/" + name + ".json");
  s.image.width = s.image.height = size;
  return s;
}

// The scene with another highlight form and every material at exponent n.
Scene with_highlight(Scene s, SpecularModel model, double n) {
  s.specular_model = model;
  for (Material& m : s.materials) m.shininess = n;
  return s;
}

using testing::combined_only;

// B's specular term replaced by f(x, y, channel k, old), and the combined made again.
template <class F>
Image edit_specular(const Image& a, F f) {
  Image b = a;
  const char* rgb[3] = {"R", "G", "B"};
  for (int k = 0; k < 3; ++k) {
    const int s = b.channel_index(std::string("specular.") + rgb[k]), c = b.channel_index(rgb[k]);
    const int am = b.channel_index(std::string("ambient.") + rgb[k]), di = b.channel_index(std::string("diffuse.") + rgb[k]);
    for (int y = 0; y < b.height; ++y)
      for (int x = 0; x < b.width; ++x) {
        b.at(x, y, s) = f(x, y, k, a.at(x, y, s));
        b.at(x, y, c) = b.at(x, y, am) + b.at(x, y, di) + b.at(x, y, s);
      }
  }
  return b;
}

// Compares the components B has, as adsx compare does.
ComparisonResult compare_present(const Image& a, const Image& b) {
  CompareOptions o;
  o.components = components_in(b);
  return compare_images(a, b, tolerance_preset("exact"), o);
}

double exponent_in(const std::string& line) {
  const std::size_t at = line.find("n ≈ ");
  return at == std::string::npos ? -1.0 : std::atof(line.c_str() + at + std::string("n ≈ ").size());
}

TEST(HighlightCheck, TheReferenceWithItselfIsExplainedByTheScenesOwnHighlight) {
  const Scene scene = scene_named("phong-positional");
  const Image a = render(scene);
  // A pass is not diagnosed at all.
  const ComparisonResult same = compare_images(a, a, tolerance_preset("exact"));
  std::string why;
  EXPECT_FALSE(highlight_check_applies(same, &why));
  EXPECT_EQ(why, "the specular term does not fail");
  // Asked anyway, the fit finds the scene's own form and exponent, not Blinn–Phong n ≈ 138.
  const HighlightCheck h = check_highlight(scene, a, a, same.attribution);
  ASSERT_TRUE(h.checked) << h.line;
  EXPECT_TRUE(h.explained) << h.line;
  EXPECT_EQ(h.line.rfind("highlight: Phong with n ≈ 40 (strength ×1.00, residual ", 0), 0u) << h.line;
  EXPECT_LT(h.phong.residual, 1e-5) << h.line;
  EXPECT_GT(h.blinn.residual, highlight_form_ratio * h.phong.residual) << h.line;
}

// Negative control of the form: a Blinn–Phong highlight at n = 77 on the Phong scene is
// named Blinn–Phong with its exponent within 5 %, from its specular channels and from
// its combined image alone.
TEST(HighlightCheck, ABlinnHighlightOnAPhongSceneIsNamedWithItsExponent) {
  const Scene scene = scene_named("phong-positional");
  const Image a = render(scene);
  const Image b = render(with_highlight(scene, SpecularModel::blinn_phong, 77.0));
  const ComparisonResult r = compare_present(a, b);
  ASSERT_TRUE(highlight_check_applies(r));
  for (const Image& shown : {b, combined_only(b)}) {
    const HighlightCheck h = check_highlight(scene, a, shown, r.attribution);
    EXPECT_TRUE(h.explained) << h.line;
    EXPECT_TRUE(h.blinn_fits_better) << h.line;
    EXPECT_EQ(h.line.rfind("highlight: looks like Blinn–Phong with n ≈ ", 0), 0u) << h.line;
    EXPECT_NEAR(exponent_in(h.line), 77.0, 0.05 * 77.0) << h.line;
    EXPECT_NE(h.line.find("the scene asks for Phong with n = 40"), std::string::npos) << h.line;
  }
}

// On a Blinn–Phong scene: a half-strength highlight is its own form and exponent at
// strength ×0.50; a Blinn–Phong highlight of another exponent is named with it.
TEST(HighlightCheck, OnABlinnSceneTheStrengthAndTheExponentAreRight) {
  const Scene scene = scene_named("blinn-phong");
  const Image a = render(scene);
  const Image half = edit_specular(a, [](int, int, int, float v) { return 0.5f * v; });
  const HighlightCheck h = check_highlight(scene, a, half, {});
  EXPECT_TRUE(h.explained) << h.line;
  EXPECT_EQ(h.line.rfind("highlight: Blinn–Phong with n ≈ 40 (strength ×0.50, residual ", 0), 0u) << h.line;
  const Image sharper = render(with_highlight(scene, SpecularModel::blinn_phong, 77.0));
  const HighlightCheck s = check_highlight(scene, a, sharper, {});
  EXPECT_TRUE(s.explained && s.blinn_fits_better) << s.line;
  EXPECT_NEAR(exponent_in(s.line), 77.0, 0.05 * 77.0) << s.line;
}

// A scene that adopts blinn-exponent-times-3 (shininess 40: the model's exponent is
// 120): the check's exponents are the exponents themselves. The reference is named at
// n ≈ 120; a renderer that forgot the ×3 at n ≈ 40, against the scene's 120.
TEST(HighlightCheck, OnAnExponentTimes3SceneTheExponentsAreTheModels) {
  Scene scene = scene_named("blinn-phong");
  scene.conventions.blinn_exponent_times_3 = true;
  const Image a = render(scene);
  const HighlightCheck own = check_highlight(scene, a, a, {});
  EXPECT_TRUE(own.explained) << own.line;
  EXPECT_EQ(own.line.rfind("highlight: Blinn–Phong with n ≈ 120 (strength ×1.00, ", 0), 0u) << own.line;
  Scene forgot = scene;
  forgot.conventions.blinn_exponent_times_3 = false;
  const HighlightCheck h = check_highlight(scene, a, render(forgot), {});
  EXPECT_TRUE(h.explained && h.blinn_fits_better) << h.line;
  EXPECT_NEAR(exponent_in(h.line), 40.0, 0.05 * 40.0) << h.line;
  EXPECT_NE(h.line.find("the scene asks for Blinn–Phong with n = 120 (its shininess × 3"), std::string::npos) << h.line;
}

// With the light at the eye, Phong at n and Blinn–Phong at 4n are nearly the same
// highlight (R·V = cos 2θ, N·H = cos θ): under B's 8-bit-like rounding both explain it
// alike, and the check says the form cannot be told. Negative control: the same rounding
// with the light elsewhere tells the forms apart.
TEST(HighlightCheck, WhenBothFormsExplainBTheFormCannotBeTold) {
  Scene scene = with_highlight(scene_named("phong-positional", 256), SpecularModel::phong, 100.0);
  const auto rounded = [](const Image& a) {
    return edit_specular(a, [](int, int, int, float v) { return std::round(v * 255.0f) / 255.0f; });
  };
  const Image apart = render(scene);
  const HighlightCheck told = check_highlight(scene, apart, rounded(apart), {});
  EXPECT_TRUE(told.explained) << told.line;
  EXPECT_EQ(told.line.rfind("highlight: Phong with n ≈ 100 (strength ×1.00, ", 0), 0u) << told.line;
  scene.lights[0].position = scene.camera.eye;
  const Image a = render(scene);
  const HighlightCheck h = check_highlight(scene, a, rounded(a), {});
  EXPECT_FALSE(h.explained) << h.line;
  EXPECT_LT(h.phong.residual, highlight_explained_residual) << h.line;
  EXPECT_LT(h.blinn.residual, highlight_explained_residual) << h.line;
  EXPECT_EQ(h.line.rfind("highlight: the form cannot be told: Phong n ≈ 100 and Blinn–Phong n ≈ ", 0), 0u) << h.line;
}

// A highlight of the wrong shape — the right one moved 5 pixels, or cut flat at half its
// peak — is explained by no model: the line says so and names no form as B's.
TEST(HighlightCheck, AHighlightOfTheWrongShapeIsExplainedByNoModel) {
  const Scene scene = scene_named("phong-positional");
  const Image a = render(scene);
  const int sr = a.channel_index("specular.R");
  const Image moved = edit_specular(a, [&](int x, int y, int k, float) {
    return x >= 5 ? a.at(x - 5, y, sr + k) : 0.0f;
  });
  float peak = 0.0f;
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x) peak = std::max(peak, a.at(x, y, sr));
  const Image flat = edit_specular(a, [&](int, int, int, float v) { return std::min(v, 0.5f * peak); });
  for (const Image& b : {moved, flat}) {
    const HighlightCheck h = check_highlight(scene, a, b, {});
    EXPECT_FALSE(h.explained) << h.line;
    EXPECT_EQ(h.line.rfind("highlight: no highlight model explains B (best: ", 0), 0u) << h.line;
    EXPECT_NE(h.line.find(" of the highlight)"), std::string::npos) << h.line;
    EXPECT_EQ(h.line.find("looks like"), std::string::npos) << h.line;
  }
  // No highlight at all is said as such, not fitted.
  const Image none = edit_specular(a, [](int, int, int, float) { return 0.0f; });
  const HighlightCheck h = check_highlight(scene, a, none, {});
  EXPECT_FALSE(h.checked) << h.line;
  EXPECT_EQ(h.line.rfind("highlight: B has none (its RMS is 0.00 % of the reference's)", 0), 0u) << h.line;
  // An 8-bit B clamped everywhere leaves nothing to fit, and says so.
  Image clamped = combined_only(a);
  clamped.quantisation = "linear8";
  for (float& v : clamped.pixels) v = 1.0f;
  const HighlightCheck c = check_highlight(scene, a, clamped, {});
  EXPECT_EQ(c.line, "highlight: not checked: 0 usable interior pixels (unclamped, finite), fewer than 16");
}

// A specular failure confined to silhouette pixels gets no highlight check; one on
// interior pixels does (the negative control).
TEST(HighlightCheck, RunsOnlyForFailuresOnInteriorPixels) {
  const Scene scene = scene_named("phong-positional");
  const Image a = render(scene);
  const std::vector<std::uint8_t> classes = classify_pixels(a, a, {});
  const Image silhouette = edit_specular(a, [&](int x, int y, int, float v) {
    return classes[static_cast<std::size_t>(y) * a.width + x] == 2 ? v + 0.1f : v;
  });
  const ComparisonResult edge = compare_images(a, silhouette, tolerance_preset("exact"));
  ASSERT_EQ(edge.find(Component::specular)->verdict, Verdict::fail);
  std::string why;
  EXPECT_FALSE(highlight_check_applies(edge, &why));
  EXPECT_EQ(why, "the specular term fails on no interior pixel");
  EXPECT_NE(edge.find(Component::specular)->reason.find("failing pixels are silhouette pixels"), std::string::npos)
      << edge.find(Component::specular)->reason;
  const Image inside = edit_specular(a, [](int, int, int, float v) { return 0.5f * v; });
  EXPECT_TRUE(highlight_check_applies(compare_images(a, inside, tolerance_preset("exact"))));
  // Without specular channels the combined term decides.
  EXPECT_TRUE(highlight_check_applies(compare_present(a, combined_only(inside))));
  EXPECT_FALSE(highlight_check_applies(compare_present(a, combined_only(a))));
}

}  // namespace
}  // namespace adsx
