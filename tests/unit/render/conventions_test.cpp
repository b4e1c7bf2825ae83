// The reference renderer under a scene's conventions (scene/conventions.h; docs/model.md,
// "Conventions"): the lanes keep the scalar path's bits and every thread count the same
// bits, shadows included; each convention changes the image where its definition says
// and nowhere else; the default conventions are the model itself.

#include "render/renderer.h"
#include "render/tuning.h"
#include "scene/load.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

namespace adsx {
namespace {

bool same_bits(const Image& a, const Image& b) {
  return a.pixels.size() == b.pixels.size() &&
         std::memcmp(a.pixels.data(), b.pixels.data(), a.pixels.size() * sizeof(float)) == 0;
}

Scene golden(const std::string& name) { return load_scene(ADSX_SOURCE_DIR "/golden/scenes/" + name + ".json"); }

std::vector<std::string> golden_names() {
  std::vector<std::string> names;
  for (const auto& e : std::filesystem::directory_iterator(ADSX_SOURCE_DIR "/golden/scenes"))
    if (e.path().extension() == ".json") names.push_back(e.path().stem().string());
  std::sort(names.begin(), names.end());
  return names;
}

// Every set of conventions a test draws with: the two profiles, each entry alone.
std::vector<Conventions> convention_sets() {
  std::vector<Conventions> sets(2);
  sets[0].specular_not_gated = sets[0].one_sided = sets[0].blinn_exponent_times_3 = true;  // textbook
  sets[1].viewer_at_infinity = sets[1].one_sided = true;                                  // gl-fixed-function
  for (const ConventionEntry& e : convention_entries()) {
    Conventions c;
    c.*(e.flag) = true;
    sets.push_back(c);
  }
  return sets;
}

Scene small(Scene s, int height) {
  const double aspect = static_cast<double>(s.image.width) / s.image.height;
  s.image.height = height;
  s.image.width = std::max(8, static_cast<int>(height * aspect + 0.5));
  return s;
}

// Lanes and the scalar path, and 1 and 3 threads, give the same bits under every set of
// conventions on every golden scene, with the scene's effects and with attenuation,
// spot cones and shadows forced on (shadow rays from points that face away from the
// light, for an ungated highlight; from unflipped normals, one-sided).
TEST(RenderConventions, LanesAndThreadsKeepTheBits) {
  for (const std::string& name : golden_names()) {
    const Scene base = small(golden(name), 40);
    for (const Conventions& c : convention_sets()) {
      Scene scene = base;
      scene.conventions = c;
      Effects everything = scene.effects;
      everything.attenuation = everything.spot = everything.shadows = true;
      for (const Effects& effects : {scene.effects, everything}) {
        TunedRenderOptions lanes, one_by_one;
        lanes.extra_channels = one_by_one.extra_channels = true;
        lanes.force_effects = one_by_one.force_effects = effects;
        lanes.threads = 1;
        one_by_one.threads = 3;
        one_by_one.lane_shading = false;
        RenderStats a_stats, b_stats;
        const Image a = render(scene, lanes, &a_stats), b = render(scene, one_by_one, &b_stats);
        EXPECT_TRUE(same_bits(a, b)) << name << " " << c.to_string() << " " << effects.to_string();
        EXPECT_EQ(a_stats.shadow_rays, b_stats.shadow_rays) << name << " " << c.to_string();
      }
    }
  }
}

// The mean |Δ| of a term between two renders.
double term_difference(const Image& a, const Image& b, const std::string& term) {
  double sum = 0.0;
  for (const char* c : {".R", ".G", ".B"}) {
    const int ka = a.channel_index(term + c), kb = b.channel_index(term + c);
    for (int y = 0; y < a.height; ++y)
      for (int x = 0; x < a.width; ++x) sum += std::fabs(double(a.at(x, y, ka)) - b.at(x, y, kb));
  }
  return sum / (3.0 * a.width * a.height);
}

Image render_with(Scene scene, const char* profile_or_id) {
  if (profile_or_id) {
    strict::Problems p;
    read_conventions(nlohmann::json(profile_or_id), "", p, scene.conventions);
    EXPECT_TRUE(p.empty());
  }
  return render(scene);
}

// Each convention shows where its definition says, in the terms it says.
TEST(RenderConventions, EachChangesWhatItSays) {
  // A light behind the torus: an ungated highlight appears on the dark side; diffuse
  // and ambient stay.
  const Scene backlit = small(golden("backlit"), 64);
  const Image ref = render(backlit), ungated = render_with(backlit, "specular-not-gated");
  EXPECT_GT(term_difference(ref, ungated, "specular"), 1e-3);
  EXPECT_EQ(term_difference(ref, ungated, "diffuse"), 0.0);
  EXPECT_EQ(term_difference(ref, ungated, "ambient"), 0.0);
  // Seen from outside, every first hit of the analytic torus faces the eye: one-sided
  // changes nothing there; from inside the tube it darkens the lit terms.
  const Scene outside = small(golden("phong-positional"), 64);
  EXPECT_TRUE(same_bits(render(outside), render_with(outside, "one-sided")));
  const Scene inside = small(golden("diagnostic-inside-tube"), 64);
  const Image inside_ref = render(inside), inside_one_sided = render_with(inside, "one-sided");
  EXPECT_GT(term_difference(inside_ref, inside_one_sided, "diffuse"), 1e-3);
  EXPECT_EQ(term_difference(inside_ref, inside_one_sided, "ambient"), 0.0);
  // The exponent tripled: a Blinn–Phong highlight changes, a Phong one does not.
  const Scene blinn = small(golden("blinn-phong"), 64), phong = small(golden("phong-positional"), 64);
  EXPECT_GT(term_difference(render(blinn), render_with(blinn, "blinn-exponent-times-3"), "specular"), 1e-4);
  EXPECT_TRUE(same_bits(render(phong), render_with(phong, "blinn-exponent-times-3")));
  // The viewer at infinity and the N·L factor move or dim the highlight only.
  for (const char* id : {"viewer-at-infinity", "specular-times-ndotl"}) {
    const Scene wide = small(golden("diagnostic-offcentre-wide"), 64);
    const Image a = render(wide), b = render_with(wide, id);
    EXPECT_GT(term_difference(a, b, "specular"), 1e-5) << id;
    EXPECT_EQ(term_difference(a, b, "diffuse"), 0.0) << id;
  }
}

// A profile is its entries: the scene that adopts "textbook" renders as the scene that
// lists them.
TEST(RenderConventions, AProfileIsItsEntries) {
  const Scene scene = small(golden("diagnostic-rotated-camera"), 48);
  Scene listed = scene;
  strict::Problems p;
  read_conventions(nlohmann::json({"one-sided", "blinn-exponent-times-3", "specular-not-gated"}), "", p,
                   listed.conventions);
  ASSERT_TRUE(p.empty());
  EXPECT_TRUE(same_bits(render_with(scene, "textbook"), render(listed)));
}

}  // namespace
}  // namespace adsx
