// continued_depth (render/depth_hint.h): the coherent path's start continues the depths
// of the samples above by the polynomial through them.

#include "render/depth_hint.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace adsx {
namespace {

// Depths a + b·k + c·k² at k = 3 (the sample) and k = 2, 1, 0 (the earlier ones). With
// small integers every operation is exact, so each degree's continuation is exact for
// polynomials of that degree and off by a known amount for higher ones.
struct Column {
  double a, b, c;
  double at(int k) const { return a + b * k + c * k * k; }
};

TEST(DepthHint, ContinuesPolynomialsOfItsDegreeExactly) {
  std::mt19937 rng(20261215);
  std::uniform_int_distribution<int> coefficient(-50, 50);
  for (int trial = 0; trial < 1000; ++trial) {
    const Column col{double(coefficient(rng) + 100), double(coefficient(rng)), double(coefficient(rng))};
    const double earlier[3] = {col.at(2), col.at(1), col.at(0)};
    EXPECT_EQ(continued_depth(earlier, 3), col.at(3));
    // The line through two misses the quadratic by its second difference, 2c.
    EXPECT_EQ(continued_depth(earlier, 2), col.at(3) - 2.0 * col.c);
    // The nearest depth alone misses it by the first difference.
    EXPECT_EQ(continued_depth(earlier, 1), col.at(2));
  }
}

TEST(DepthHint, NoEarlierSampleIsNoHint) {
  const double earlier[3] = {4.0, 3.0, 2.0};
  EXPECT_TRUE(std::isnan(continued_depth(earlier, 0)));
  // Only the first three count.
  EXPECT_EQ(continued_depth(earlier, 5), continued_depth(earlier, 3));
}

// A smooth depth (a unit sphere seen head-on, one pixel = 1e-3 of its radius): each
// degree more lands closer, by about the ratio of the pixel to the radius. Away from the
// centre, that is: there the depth's first difference vanishes.
TEST(DepthHint, HigherDegreesStartCloserOnSmoothDepths) {
  const auto depth = [](double y) { return 10.0 - std::sqrt(1.0 - y * y); };
  for (double y0 = -0.9; y0 < 0.9; y0 += 0.01) {
    if (std::abs(y0) < 0.3) continue;
    const double h = 1e-3, truth = depth(y0 + 3 * h);
    const double earlier[3] = {depth(y0 + 2 * h), depth(y0 + h), depth(y0)};
    const double e1 = std::abs(continued_depth(earlier, 1) - truth);
    const double e2 = std::abs(continued_depth(earlier, 2) - truth);
    const double e3 = std::abs(continued_depth(earlier, 3) - truth);
    EXPECT_LT(e2, 1e-2 * e1) << y0;
    EXPECT_LT(e3, 5e-2 * e2) << y0;  // the ratio grows towards the silhouette
  }
}

}  // namespace
}  // namespace adsx
