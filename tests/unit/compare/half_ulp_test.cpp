// Half-float rounding and ULP distances on chosen values, and against the compiler's
// _Float16 (IEEE round-to-nearest-even) on random floats.

#include "compare/compare.h"
#include "compare/half_ulp.h"
#include "synthetic.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>

namespace adsx {
namespace {

const float two_m24 = std::ldexp(1.0f, -24);  // smallest positive half subnormal
const float two_m14 = std::ldexp(1.0f, -14);  // smallest positive half normal

TEST(HalfUlp, KnownBitPatterns) {
  EXPECT_EQ(float_to_half_bits(1.0f), 0x3c00);
  EXPECT_EQ(float_to_half_bits(-2.0f), 0xc000);
  EXPECT_EQ(float_to_half_bits(65504.0f), 0x7bff);
  EXPECT_EQ(float_to_half_bits(65519.0f), 0x7bff);   // below the rounding midpoint
  EXPECT_EQ(float_to_half_bits(65520.0f), 0x7c00);   // the midpoint rounds (to even) to inf
  EXPECT_EQ(float_to_half_bits(two_m24), 0x0001);
  EXPECT_EQ(float_to_half_bits(two_m24 / 2), 0x0000);  // tie between 0 and 1: even is 0
  EXPECT_EQ(float_to_half_bits(two_m24 * 1.5f), 0x0002);  // tie between 1 and 2: even is 2
  EXPECT_EQ(float_to_half_bits(-0.0f), 0x8000);
  EXPECT_EQ(float_to_half_bits(two_m14), 0x0400);
}

TEST(HalfUlp, TiesRoundToEven) {
  // 1 + 2^-11 lies halfway between 1 (even mantissa) and 1 + 2^-10 (odd).
  EXPECT_EQ(float_to_half_bits(1.0f + std::ldexp(1.0f, -11)), 0x3c00);
  // 1 + 3*2^-11 lies halfway between 1 + 2^-10 (odd) and 1 + 2^-9 (even).
  EXPECT_EQ(float_to_half_bits(1.0f + 3 * std::ldexp(1.0f, -11)), 0x3c02);
}

TEST(HalfUlp, DistancesOnChosenValues) {
  EXPECT_EQ(half_ulp_distance(1.0f, 1.0f), 0);
  EXPECT_EQ(half_ulp_distance(1.0f, 1.0f + std::ldexp(1.0f, -10)), 1);
  EXPECT_EQ(half_ulp_distance(1.0f, 1.0f + std::ldexp(1.0f, -12)), 0);  // rounds onto 1
  EXPECT_EQ(half_ulp_distance(1.0f, 1.0f + 3 * std::ldexp(1.0f, -11)), 2);
  // Across the binade boundary below 1: the ULP halves, so 1 - 2^-11 is one place away.
  EXPECT_EQ(half_ulp_distance(1.0f, 1.0f - std::ldexp(1.0f, -11)), 1);
  // Zero and sign.
  EXPECT_EQ(half_ulp_distance(0.0f, -0.0f), 0);
  EXPECT_EQ(half_ulp_distance(0.0f, two_m24), 1);
  EXPECT_EQ(half_ulp_distance(-two_m24, two_m24), 2);
  EXPECT_EQ(half_ulp_distance(-1.0f, 1.0f), 2 * 0x3c00);
  // Subnormals and the normal boundary.
  EXPECT_EQ(half_ulp_distance(two_m14, two_m14 - two_m24), 1);
  EXPECT_EQ(half_ulp_distance(5 * two_m24, 2 * two_m24), 3);
  // Overflow: 65504 is the largest finite half, inf the next place.
  EXPECT_EQ(half_ulp_distance(65504.0f, INFINITY), 1);
  EXPECT_EQ(half_ulp_distance(std::nanf(""), 1.0f), half_ulp_nan);
}

TEST(HalfUlp, RoundTripOfEveryHalf) {
  for (unsigned bits = 0; bits < 0x10000u; ++bits) {
    if ((bits & 0x7c00u) == 0x7c00u && (bits & 0x3ffu)) continue;  // NaN
    const auto h = static_cast<std::uint16_t>(bits);
    ASSERT_EQ(float_to_half_bits(half_bits_to_float(h)), h) << std::hex << bits;
  }
}

#if defined(__FLT16_MAX__)
TEST(HalfUlp, MatchesCompilerFloat16OnRandomFloats) {
  std::mt19937 rng(20240601);
  std::uniform_int_distribution<std::uint32_t> any_bits;
  for (int i = 0; i < 200000; ++i) {
    // Mix arbitrary bit patterns with values in the half range, where rounding matters.
    std::uint32_t u = any_bits(rng);
    if (i % 2) u = (u & 0x807fffffu) | ((103u + (u >> 24) % 40u) << 23);  // exponents -24..15
    float f;
    std::memcpy(&f, &u, sizeof f);
    if (std::isnan(f)) continue;
    const _Float16 h = static_cast<_Float16>(f);
    std::uint16_t expected;
    std::memcpy(&expected, &h, sizeof expected);
    ASSERT_EQ(float_to_half_bits(f), expected) << std::hexfloat << f;
  }
}
#endif

TEST(HalfUlp, CompareReportsUlpHistogramWhenOneSideIsHalf) {
  Image a = test::constant_image(4, 4, 1.0f);
  Image b = a;
  const int c = b.channel_index("specular.B");
  b.from_half[static_cast<std::size_t>(c)] = true;  // as if read from a half file
  b.at(0, 0, c) = 1.0f + std::ldexp(1.0f, -10);      // 1 ULP
  b.at(1, 0, c) = 1.0f + std::ldexp(1.0f, -9);       // 2 ULPs
  b.at(2, 0, c) = 1.0f + std::ldexp(1.0f, -7);       // 8 ULPs
  a.at(3, 0, c) = 1.0f + std::ldexp(1.0f, -13);      // float side rounds onto 1: 0 ULPs
  const ComparisonResult r = compare_images(a, b, tolerance_preset("exact"));
  const ComponentResult& spec = *r.find(Component::specular);
  EXPECT_TRUE(spec.half);
  EXPECT_FALSE(r.find(Component::diffuse)->half);
  const UlpStats& u = spec.find("all")->ulp;
  ASSERT_TRUE(u.present);
  EXPECT_EQ(u.max, 8);
  EXPECT_EQ(u.x, 2);
  EXPECT_EQ(u.channel, "specular.B");
  EXPECT_EQ(u.histogram[0], 16 * 3 - 3);
  EXPECT_EQ(u.histogram[1], 1);
  EXPECT_EQ(u.histogram[2], 1);
  EXPECT_EQ(u.histogram[3], 1);
}

}  // namespace
}  // namespace adsx
