// Pixel classes, masks, geometry findings and the 1-px position tolerance.

#include "compare/compare.h"
#include "synthetic.h"

#include <gtest/gtest.h>

#include <cmath>

namespace adsx {
namespace {

long count(const std::vector<std::uint8_t>& cls, int value) {
  long n = 0;
  for (std::uint8_t c : cls) n += c == value ? 1 : 0;
  return n;
}

TEST(PixelClasses, CoveredBoxHasHandCountedClasses) {
  // 16x16, box x, y in [4, 12) covered: 64 pixels, its 6x6 core interior.
  Image a = test::constant_image(16, 16, 0.5f, 0.0f);
  test::edit(a, "A", [](int x, int y, float) { return x >= 4 && x < 12 && y >= 4 && y < 12 ? 1.0f : 0.0f; });
  const auto cls = classify_pixels(a, a, {});
  EXPECT_EQ(count(cls, 1), 36);
  EXPECT_EQ(count(cls, 2), 28);
  EXPECT_EQ(count(cls, 0), 192);
  EXPECT_EQ(cls[5 * 16 + 5], 1);
  EXPECT_EQ(cls[4 * 16 + 4], 2);
}

TEST(PixelClasses, UnionOfTwoCoveragesIsEdge) {
  // A covers column 4 only, B covers column 5 only: both columns are edge.
  Image a = test::constant_image(10, 10, 0.5f, 0.0f), b = a;
  test::edit(a, "A", [](int x, int, float) { return x == 4 ? 1.0f : 0.0f; });
  test::edit(b, "A", [](int x, int, float) { return x == 5 ? 1.0f : 0.0f; });
  const auto cls = classify_pixels(a, b, {});
  EXPECT_EQ(count(cls, 2), 20);
  EXPECT_EQ(count(cls, 1), 0);
}

TEST(PixelClasses, AntialiasedTorusSplitsIntoInteriorEdgeBackground) {
  const test::TorusScene scene;
  const Image a = test::render_torus(scene);
  const auto cls = classify_pixels(a, a, {});
  const int ia = a.channel_index("A");
  long partial = 0;
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x) {
      const float cov = a.at(x, y, ia);
      const int c = cls[static_cast<std::size_t>(y) * a.width + x];
      const double rho = std::hypot(x + 0.5 - scene.centre_x, y + 0.5 - scene.centre_y);
      const double from_ring = std::fabs(rho - scene.major_radius);
      if (cov > 0.0f && cov < 1.0f) {
        ++partial;
        EXPECT_EQ(c, 2) << x << "," << y;  // partial coverage is always edge
      }
      if (from_ring < scene.minor_radius - 2.5) {
        EXPECT_EQ(c, 1) << x << "," << y;
      }
      if (from_ring > scene.minor_radius + 1.5) {
        EXPECT_EQ(c, 0) << x << "," << y;
      }
    }
  EXPECT_GT(partial, 100);  // both silhouettes (inner and outer) are anti-aliased
}

TEST(PixelClasses, MaskedPixelsFormTheirOwnUnjudgedClass) {
  Image a = test::constant_image(8, 8, 0.5f), b = a;
  b.at(2, 2, b.channel_index("diffuse.R")) = 0.9f;
  CompareOptions o;
  o.masks.push_back(PixelMask::from_pixels("shadow_tolerance", 8, 8, {{{2, 2}}, {{3, 3}}}));
  const ComparisonResult r = compare_images(a, b, tolerance_preset("exact"), o);
  const ComponentResult& d = *r.find(Component::diffuse);
  const ClassMetrics* masked = d.find("shadow_tolerance");
  ASSERT_NE(masked, nullptr);
  EXPECT_EQ(masked->pixels, 2);
  EXPECT_NEAR(masked->max.error, 0.4, 1e-6);
  EXPECT_EQ(d.judged.pixels, 62);
  EXPECT_EQ(d.verdict, Verdict::pass);  // the only error is in the mask
  // Without the mask the same images fail.
  EXPECT_EQ(compare_images(a, b, tolerance_preset("exact")).find(Component::diffuse)->verdict,
            Verdict::fail);
}

TEST(PixelClasses, PredicateMaskMatchesPixelListMask) {
  const auto from_list = PixelMask::from_pixels("m", 4, 4, {{{1, 2}}});
  const auto from_pred = PixelMask::from_predicate("m", 4, 4, [](int x, int y) { return x == 1 && y == 2; });
  EXPECT_EQ(from_list.inside, from_pred.inside);
}

ToleranceSet with_edges(EdgePolicy policy, bool geometry_position_tolerance) {
  ToleranceSet t = tolerance_preset("exact");
  for (Component c : all_components()) {
    t[c].hard_max = std::numeric_limits<double>::infinity();
    t[c].fail = 1e-3;
    t[c].edge = policy;
  }
  t.geometry.coverage_threshold = 0.1;
  t.geometry.position_tolerance = geometry_position_tolerance;
  return t;
}

TEST(PositionTolerance, OnePixelShiftedEdgePassesWithItFailsWithout) {
  const Image a = test::flat_disc(48, 48, 24.0, 24.0, 12.0, 0.6f);
  const Image b = test::flat_disc(48, 48, 25.0, 24.0, 12.0, 0.6f);  // 1 px to the right
  const ComparisonResult strict = compare_images(a, b, with_edges(EdgePolicy::strict, false));
  EXPECT_EQ(strict.verdict, Verdict::fail);
  EXPECT_EQ(strict.find(Component::diffuse)->verdict, Verdict::fail);
  EXPECT_GT(strict.geometry.disagreements, 0);
  const ComparisonResult tolerant =
      compare_images(a, b, with_edges(EdgePolicy::position_tolerance, true));
  EXPECT_EQ(tolerant.verdict, Verdict::pass) << tolerant.find(Component::diffuse)->reason;
  EXPECT_GT(tolerant.find(Component::diffuse)->position_tolerance_passes, 0);
  EXPECT_EQ(tolerant.geometry.disagreements, 0);
  EXPECT_EQ(tolerant.geometry.raw_disagreements, strict.geometry.raw_disagreements);
  // The interior is identical, so nothing is hidden there.
  EXPECT_EQ(tolerant.find(Component::diffuse)->find("interior")->max.error, 0.0);
}

TEST(PositionTolerance, ThreePixelShiftFailsEvenWithIt) {
  const Image a = test::flat_disc(48, 48, 24.0, 24.0, 12.0, 0.6f);
  const Image b = test::flat_disc(48, 48, 27.0, 24.0, 12.0, 0.6f);
  const ComparisonResult r = compare_images(a, b, with_edges(EdgePolicy::position_tolerance, true));
  EXPECT_EQ(r.verdict, Verdict::fail);
  EXPECT_GT(r.geometry.disagreements, 0);
}

TEST(PositionTolerance, IgnorePolicyReportsButDoesNotJudgeEdges) {
  const Image a = test::flat_disc(48, 48, 24.0, 24.0, 12.0, 0.6f);
  const Image b = test::flat_disc(48, 48, 25.0, 24.0, 12.0, 0.6f);
  const ComparisonResult r = compare_images(a, b, with_edges(EdgePolicy::ignore, true));
  const ComponentResult& d = *r.find(Component::diffuse);
  EXPECT_EQ(d.verdict, Verdict::pass);
  EXPECT_GT(d.edge_unjudged, 0);
  EXPECT_NEAR(d.find("edge")->max.error, 0.6, 1e-6);  // still reported
}

TEST(Geometry, DisagreementsAreCountedAndListedInScanOrder) {
  Image a = test::constant_image(8, 8, 0.5f), b = a;
  const int ia = b.channel_index("A");
  b.at(5, 1, ia) = 0.5f;
  b.at(2, 3, ia) = 0.0f;
  b.at(7, 7, ia) = 0.95f;  // within the threshold
  ToleranceSet t = with_edges(EdgePolicy::strict, false);
  t.geometry.coverage_threshold = 0.1;
  CompareOptions o;
  o.list_limit = 1;
  const ComparisonResult r = compare_images(a, b, t, o);
  EXPECT_EQ(r.geometry.disagreements, 2);
  ASSERT_EQ(r.geometry.listed.size(), 1u);
  EXPECT_EQ(r.geometry.listed[0].x, 5);
  EXPECT_EQ(r.geometry.listed[0].y, 1);
  EXPECT_EQ(r.find(Component::coverage)->decided_by, "geometry");
}

}  // namespace
}  // namespace adsx
