// The ADS term functions against hand-computed values and the edge cases of
// docs/model.md.

#include "shading/ads.h"

#include <gtest/gtest.h>

#include <cfloat>
#include <cmath>
#include <random>

namespace adsx {
namespace {

Vec3 unit(double x, double y, double z) { return glm::normalize(Vec3(x, y, z)); }

TEST(Phong, MirrorDirectionGivesOne) {
  // N = +y, L at 45° in the xy-plane: R is L mirrored about N.
  const Vec3 n(0, 1, 0), l = unit(1, 1, 0), v = unit(-1, 1, 0);
  EXPECT_NEAR(phong_cosine(n, l, v), 1.0, 1e-15);
}

TEST(Phong, HandComputedCosine) {
  // N = +z, L = (0, 0.6, 0.8): R = 2·0.8·N − L = (0, −0.6, 0.8); V = (0, 0, 1): R·V = 0.8.
  EXPECT_NEAR(phong_cosine(Vec3(0, 0, 1), Vec3(0, 0.6, 0.8), Vec3(0, 0, 1)), 0.8, 1e-15);
  // V = (0, 0.6, 0.8): R·V = −0.36 + 0.64 = 0.28.
  EXPECT_NEAR(phong_cosine(Vec3(0, 0, 1), Vec3(0, 0.6, 0.8), Vec3(0, 0.6, 0.8)), 0.28, 1e-15);
  // V = (0, −0.8, 0.6)... R·V = 0.48 + 0.48 = 0.96.
  EXPECT_NEAR(phong_cosine(Vec3(0, 0, 1), Vec3(0, 0.6, 0.8), Vec3(0, -0.8, 0.6)), 0.96, 1e-15);
}

TEST(Phong, NegativeCosineIsZero) {
  // V on the light's side beyond the normal: R·V < 0.
  EXPECT_EQ(phong_cosine(Vec3(0, 0, 1), Vec3(0, 0.6, 0.8), Vec3(0, 1, 0)), 0.0);
}

TEST(Blinn, HandComputedCosine) {
  // L = (0, 0.6, 0.8), V = (0, −0.6, 0.8): H ∝ (0, 0, 1.6), N·H = 1.
  EXPECT_NEAR(blinn_cosine(Vec3(0, 0, 1), Vec3(0, 0.6, 0.8), Vec3(0, -0.6, 0.8)), 1.0, 1e-15);
  // L = (0, 0, 1), V = (0, 1, 0): H = (0, 1, 1)/√2, N·H = 1/√2.
  EXPECT_NEAR(blinn_cosine(Vec3(0, 0, 1), Vec3(0, 0, 1), Vec3(0, 1, 0)), std::sqrt(0.5), 1e-15);
}

TEST(Blinn, OppositeLightAndViewGivesZero) {
  EXPECT_EQ(blinn_cosine(Vec3(1, 0, 0), Vec3(0, 0, 1), Vec3(0, 0, -1)), 0.0);
}

TEST(Blinn, AgreesWithPhongAtTheMirrorDirection) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < 1000; ++i) {
    const Vec3 n = glm::normalize(Vec3(u(rng), u(rng), u(rng)));
    Vec3 l = glm::normalize(Vec3(u(rng), u(rng), u(rng)));
    if (glm::dot(n, l) <= 0.05) continue;
    const Vec3 v = (2.0 * glm::dot(n, l)) * n - l;  // the mirror direction
    EXPECT_NEAR(phong_cosine(n, l, v), 1.0, 1e-12);
    EXPECT_NEAR(blinn_cosine(n, l, v), 1.0, 1e-12);
  }
}

TEST(HighlightPower, ZeroToTheZeroIsOne) {
  EXPECT_EQ(highlight_power(0.0, 0.0), 1.0);
  EXPECT_EQ(highlight_power(0.3, 0.0), 1.0);
}

TEST(HighlightPower, OrdinaryValues) {
  EXPECT_DOUBLE_EQ(highlight_power(0.5, 3.0), 0.125);
  EXPECT_DOUBLE_EQ(highlight_power(0.9, 1e-3), std::exp(1e-3 * std::log(0.9)));
  EXPECT_EQ(highlight_power(0.0, 1e-3), 0.0);
  EXPECT_EQ(highlight_power(1.0, 1e6), 1.0);
}

TEST(HighlightPower, HugeShininessUnderflowsToExactZero) {
  EXPECT_EQ(highlight_power(0.99, 1e6), 0.0);  // 0.99^1e6 ≈ 1e-4365
  // Just below the cutoff: 0.5^1000 ≈ 9.3e-302 < 1e-300.
  EXPECT_EQ(highlight_power(0.5, 1000.0), 0.0);
  // Above it: 0.5^990 ≈ 9.6e-299.
  EXPECT_GT(highlight_power(0.5, 990.0), 0.0);
}

TEST(Attenuation, Formula) {
  EXPECT_DOUBLE_EQ(distance_attenuation(1, 0, 0, 7.0), 1.0);
  EXPECT_DOUBLE_EQ(distance_attenuation(1, 0.5, 0.25, 2.0), 1.0 / 3.0);
  EXPECT_DOUBLE_EQ(distance_attenuation(0, 0, 1, 4.0), 1.0 / 16.0);
}

TEST(Attenuation, OverflowStaysFinite) {
  const double a = distance_attenuation(0.0, 0.0, 1.0, 1e-200);  // d² underflows to 0
  EXPECT_TRUE(std::isfinite(a));
  EXPECT_DOUBLE_EQ(a, 1.0 / DBL_MIN);
  EXPECT_TRUE(std::isfinite(distance_attenuation(0.0, 1.0, 0.0, 0.0)));
}

TEST(Spot, InsideOnTheEdgeAndOutside) {
  const double cos_cut = spot_cos_cutoff(25.0);
  EXPECT_DOUBLE_EQ(cos_cut, std::cos(25.0 * pi / 180.0));
  EXPECT_DOUBLE_EQ(spot_factor(1.0, cos_cut, 8.0), 1.0);
  EXPECT_DOUBLE_EQ(spot_factor(0.95, cos_cut, 8.0), std::pow(0.95, 8.0));
  EXPECT_DOUBLE_EQ(spot_factor(cos_cut, cos_cut, 2.0), cos_cut * cos_cut);  // edge is inside
  EXPECT_EQ(spot_factor(std::nextafter(cos_cut, 0.0), cos_cut, 2.0), 0.0);
  EXPECT_EQ(spot_factor(-0.5, cos_cut, 0.0), 0.0);
}

TEST(Spot, NinetyDegreeConeIsTheHalfSpace) {
  EXPECT_EQ(spot_cos_cutoff(90.0), 0.0);
  EXPECT_EQ(spot_factor(0.0, 0.0, 0.0), 1.0);  // 0^0 = 1 on the boundary plane
  EXPECT_EQ(spot_factor(0.0, 0.0, 2.0), 0.0);
  EXPECT_EQ(spot_factor(-1e-17, 0.0, 0.0), 0.0);
}

TEST(AdsTerms, CombinedIsTheSum) {
  AdsTerms t{Rgb(0.1, 0.2, 0.3), Rgb(0.01, 0.02, 0.03), Rgb(1, 2, 3)};
  EXPECT_EQ(t.combined(), Rgb(0.1 + 0.01 + 1, 0.2 + 0.02 + 2, 0.3 + 0.03 + 3));
}

}  // namespace
}  // namespace adsx
