// The diagnosis (diagnosis/diagnose.h): B rendered with mistake X is named X and never
// another (the negative control of every entry), term gains, pairs, 8-bit images, and
// nothing claimed of a B that matches.

#include "diagnosis/diagnose.h"

#include "core/error.h"
#include "diagnosis/scenes.h"
#include "diagnosis/variant.h"
#include "render/renderer.h"
#include "common/scratch.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

namespace adsx {
namespace {

using testing::small_golden_scenes;

ToleranceSet float_tolerances() { return tolerance_preset("mesh"); }  // 1e-4 + 1e-4·|ref|

bool names(const Diagnosis& d, const std::vector<std::string>& ids) {
  if (d.outcome != DiagnosisOutcome::named || d.ranked.empty()) return false;
  std::vector<std::string> named = d.ranked.front().mistakes, want = ids;
  std::sort(named.begin(), named.end());
  std::sort(want.begin(), want.end());
  return named == want;
}

TEST(Diagnose, NothingToExplainWhenBMatches) {
  const Scene scene = small_golden_scenes(32).front();
  const Image ref = render(scene);
  const Diagnosis d = diagnose(scene, ref, ref, float_tolerances());
  EXPECT_EQ(d.outcome, DiagnosisOutcome::none);
  EXPECT_TRUE(d.ranked.empty());
  EXPECT_EQ(d.line, "diagnosis: B matches the reference");
}

// For every entry, on up to two golden scenes where it is visible: B rendered with it is
// named as it, or (where the scene cannot tell) offered beside another, never named as
// another entry. At least 90 % of the pairs are named outright.
TEST(Diagnose, EveryEntryIsNamedAndNoOtherIs) {
  const std::vector<Scene> scenes = small_golden_scenes(32);
  int pairs = 0, named = 0;
  std::map<std::string, int> seen;
  for (const Mistake& m : mistake_catalogue()) {
    for (const Scene& scene : scenes) {
      // sRGB never encoded shows in an 8-bit file only (its own test below).
      if (seen[m.id] >= 2 || !m.not_applicable(scene).empty()) continue;
      if (m.not_shown_by && m.not_shown_by(render(scene))) continue;
      VariantRenderer renderer(scene);
      const Image ref = renderer.render(std::vector<const Mistake*>{});
      const Image b = renderer.render({&m});
      const Diagnosis d = diagnose(scene, ref, b, float_tolerances());
      if (d.outcome == DiagnosisOutcome::none) continue;  // invisible on this scene
      ++seen[m.id];
      ++pairs;
      if (names(d, {m.id})) {
        ++named;
        continue;
      }
      EXPECT_NE(d.outcome, DiagnosisOutcome::named) << m.id << " on " << scene.name << " named as: " << d.line;
      if (d.outcome == DiagnosisOutcome::ambiguous) {
        EXPECT_NE(d.line.find(m.title), std::string::npos) << m.id << " on " << scene.name << ": " << d.line;
      } else {
        ADD_FAILURE() << m.id << " on " << scene.name << " unexplained: " << d.line;
      }
    }
    if (!(m.not_shown_by && m.not_shown_by(render(scenes.front())))) {
      EXPECT_GT(seen[m.id], 0) << m.id << " is visible on no golden scene";
    }
  }
  EXPECT_GE(named, 0.9 * pairs) << named << " of " << pairs << " named outright";
}

Image scaled_specular(const Image& ref, double k) {
  Image b = ref;
  for (int y = 0; y < b.height; ++y)
    for (int x = 0; x < b.width; ++x)
      for (int c = 0; c < 3; ++c) {
        const char* rgb[3] = {"R", "G", "B"};
        const int s = b.channel_index(std::string("specular.") + rgb[c]), r = b.channel_index(rgb[c]);
        const int a = b.channel_index(std::string("ambient.") + rgb[c]), d = b.channel_index(std::string("diffuse.") + rgb[c]);
        b.at(x, y, s) = static_cast<float>(k * ref.at(x, y, s));
        b.at(x, y, r) = b.at(x, y, a) + b.at(x, y, d) + b.at(x, y, s);
      }
  return b;
}

// A highlight at half strength is the correct model with a gain, not a mistake.
TEST(Diagnose, HalfSpecularIsATermGain) {
  Scene scene;
  for (const Scene& s : small_golden_scenes(48))
    if (s.name == "phong-positional") scene = s;
  const Image ref = render(scene);
  const Diagnosis d = diagnose(scene, ref, scaled_specular(ref, 0.5), float_tolerances());
  ASSERT_EQ(d.outcome, DiagnosisOutcome::named) << d.line;
  EXPECT_EQ(d.ranked.front().id, "gains");
  EXPECT_EQ(d.ranked.front().title, "specular term ×0.50");
}

// Two mistakes at once: both named.
// On the first golden scene where each of the two changes the image on its own.
void expect_pair_named(const char* first, const char* second) {
  const Mistake *x = find_mistake(first), *y = find_mistake(second);
  for (const Scene& scene : small_golden_scenes(48)) {
    if (!x->not_applicable(scene).empty() || !y->not_applicable(scene).empty()) continue;
    VariantRenderer renderer(scene);
    const Image ref = renderer.render(std::vector<const Mistake*>{});
    const Image b = renderer.render({x, y});
    const ToleranceSet t = float_tolerances();
    if (diagnose(scene, renderer.render({x}), b, t).outcome == DiagnosisOutcome::none ||
        diagnose(scene, renderer.render({y}), b, t).outcome == DiagnosisOutcome::none)
      continue;  // one of them does not show here
    const Diagnosis d = diagnose(scene, ref, b, t);
    EXPECT_TRUE(names(d, {first, second})) << scene.name << ": " << d.line;
    return;
  }
  ADD_FAILURE() << "no golden scene shows both " << first << " and " << second;
}

TEST(Diagnose, TwoMistakesAtOnceAreBothNamed) {
  expect_pair_named("specular-not-gated", "gamma-twice");
  expect_pair_named("reflect-sign", "no-attenuation");
  expect_pair_named("blinn-for-phong", "diffuse-not-clamped");
}

// A B no catalogued mistake made: said so, nothing named.
TEST(Diagnose, AnUnknownErrorIsNotNamed) {
  Scene scene;
  for (const Scene& s : small_golden_scenes(48))
    if (s.name == "phong-positional") scene = s;
  const Image ref = render(scene);
  Image b = ref;
  // A pattern no model makes: every other row's diffuse doubled.
  const int d = b.channel_index("diffuse.G"), g = b.channel_index("G");
  for (int y = 0; y < b.height; y += 2)
    for (int x = 0; x < b.width; ++x) {
      b.at(x, y, g) += b.at(x, y, d);
      b.at(x, y, d) *= 2.0f;
    }
  const Diagnosis out = diagnose(scene, ref, b, float_tolerances());
  EXPECT_EQ(out.outcome, DiagnosisOutcome::unexplained) << out.line;
  EXPECT_EQ(out.line.rfind("diagnosis: no known mistake explains B", 0), 0u) << out.line;
}

// A light moved by some transform no entry makes: not named, but the fit finds where it
// is and says so; a B whose light is where the scene has it gets no light fit.
TEST(Diagnose, AMovedLightIsFoundNotNamed) {
  Scene scene;
  for (const Scene& s : small_golden_scenes(64))
    if (s.name == "phong-positional") scene = s;
  ASSERT_EQ(scene.lights.size(), 1u);
  Scene moved = scene;
  const Vec3 p = scene.lights[0].position;
  moved.lights[0].position = Vec3(-p.z, p.y, p.x);  // a quarter turn about +y, the same distance
  const Image ref = render(scene);
  const Diagnosis d = diagnose(scene, ref, render(moved), float_tolerances());
  EXPECT_NE(d.outcome, DiagnosisOutcome::named) << d.line;
  const auto fit = std::find_if(d.ranked.begin(), d.ranked.end(), [](const Hypothesis& h) { return h.id == "light fit"; });
  ASSERT_NE(fit, d.ranked.end()) << d.line;
  char at[64];
  std::snprintf(at, sizeof at, "(%.2f, %.2f, %.2f)", -p.z, p.y, p.x);
  EXPECT_NE(fit->title.find(at), std::string::npos) << fit->title;
  EXPECT_NE(d.line.find(at), std::string::npos) << d.line;
  // The negative control: half the highlight, the light in place: no light fit said.
  const Diagnosis half = diagnose(scene, ref, scaled_specular(ref, 0.5), float_tolerances());
  EXPECT_EQ(half.line.find("the light at"), std::string::npos) << half.line;
}

// An 8-bit picture: judged in code values, decoded for the residuals.
TEST(Diagnose, EightBitPictureWithoutEncodingIsNamed) {
  Scene scene;
  for (const Scene& s : small_golden_scenes(48))
    if (s.name == "diffuse-directional") scene = s;
  VariantRenderer renderer(scene);
  const Image ref = renderer.render(std::vector<const Mistake*>{});
  const Image linear = renderer.render({find_mistake("gamma-never")});
  const std::string png = adsx::testing::scratch_path("gamma-never.png");
  // A writer that puts linear values into the file: what write_png_preview encodes is
  // the decoded value, so the file's codes are the linear ones.
  write_png_preview(linear, png);
  const Image b = read_comparable_image(png);
  DiagnoseOptions options;
  options.components = {Component::combined, Component::coverage};
  const Diagnosis d = diagnose(scene, ref, b, float_tolerances(), options);
  EXPECT_TRUE(names(d, {"gamma-never"})) << d.line;
}

}  // namespace
}  // namespace adsx
