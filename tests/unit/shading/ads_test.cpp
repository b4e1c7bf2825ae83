// The ADS term functions against hand-computed values and the edge cases of
// docs/model.md.

#include "shading/ads.h"

#include <gtest/gtest.h>

#include <cfloat>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iomanip>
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

// highlight_power is adsx's own (shading/unit_power.h), not the C library's pow: held
// here to long double powl (64-bit mantissa) on 4·10^5 seeded (c, n) pairs over the
// whole domain: c log-uniform down to 1e-300, within 1e-17..1e-1 of 1, and uniform; n
// log-uniform over [1e-3, 1e6], and integers 1 … 1024, which go by repeated squaring.
// The bounds are unit_power.h's: relative error below 4e-16 · |n log c| + 4.5e-16 for
// exp(n · log c), and below (n + 1) · 2^-53 for the integer powers, wherever c^n is kept.
TEST(HighlightPower, MatchesLongDoublePowOverTheDomain) {
  std::mt19937_64 rng(20261215);
  std::uniform_real_distribution<double> unit01(0.0, 1.0);
  double worst_scaled[2] = {0.0, 0.0};  // the largest error / bound: exp-log, integer
  int kept[2] = {0, 0}, flushed = 0;
  for (int i = 0; i < 400000; ++i) {
    const int family = i % 4;
    const bool integer = family == 3;
    double c = 0.0;
    if (family == 0) c = std::pow(10.0, -300.0 * unit01(rng));
    if (family == 1 || (integer && i % 8 == 3)) c = 1.0 - std::pow(10.0, -1.0 - 16.0 * unit01(rng));
    if (family == 2 || (integer && i % 8 == 7)) c = unit01(rng);
    const double n = integer ? std::floor(1.0 + 1024.0 * unit01(rng))
                             : std::pow(10.0, -3.0 + 9.0 * unit01(rng));
    if (!(c > 0.0)) continue;
    const long double exact = powl(static_cast<long double>(c), static_cast<long double>(n));
    const double got = highlight_power(c, n);
    // Within 1e-12 of the flush threshold either answer is right.
    if (exact < 1e-300L * (1.0L - 1e-12L)) {
      ASSERT_EQ(got, 0.0) << "c=" << c << " n=" << n;
      ++flushed;
      continue;
    }
    if (exact < 1e-300L * (1.0L + 1e-12L)) continue;
    const double z = static_cast<double>(fabsl(n * logl(static_cast<long double>(c))));
    const double bound = integer ? (n + 1.0) * 0x1p-53 : 4e-16 * z + 4.5e-16;
    const double error = static_cast<double>(fabsl((got - exact) / exact));
    ASSERT_LE(error, bound) << std::setprecision(17) << "c=" << c << " n=" << n;
    worst_scaled[integer] = std::max(worst_scaled[integer], error / bound);
    ++kept[integer];
  }
  EXPECT_GT(kept[0], 200000);
  EXPECT_GT(kept[1], 50000);
  EXPECT_GT(flushed, 20000);
  std::printf("worst error: %.3f of the exp-log bound, %.3f of the integer bound\n",
              worst_scaled[0], worst_scaled[1]);
}

// Where the answer is exact by the model's own rules.
TEST(HighlightPower, ExactAnswers) {
  for (const double n : {0.0, 1e-3, 1.0, 40.0, 1e6, double(INFINITY)})
    EXPECT_EQ(highlight_power(1.0, n), 1.0) << n;
  for (const double c : {DBL_MIN, 1e-200, 0.25, 0.7, 1.0})
    EXPECT_EQ(highlight_power(c, 0.0), 1.0) << c;
  EXPECT_EQ(highlight_power(0.5, INFINITY), 0.0);
  // Integer exponents go by repeated squaring: exact wherever every product is.
  EXPECT_EQ(highlight_power(0.3, 1.0), 0.3);
  EXPECT_EQ(highlight_power(0.5, 40.0), std::ldexp(1.0, -40));
  EXPECT_EQ(highlight_power(0.75, 2.0), 0.5625);
  // Outside [DBL_MIN, 1] it is IEEE pow, then the flush.
  EXPECT_EQ(highlight_power(1e-310, 0.5), std::pow(1e-310, 0.5));
  EXPECT_EQ(highlight_power(1e-310, 2.0), 0.0);
  EXPECT_EQ(highlight_power(1.0 + 1e-15, 3.0), std::pow(1.0 + 1e-15, 3.0));
  EXPECT_TRUE(std::isnan(highlight_power(NAN, 2.0)));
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
