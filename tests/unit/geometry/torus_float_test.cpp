// The float torus hit test against the double robust solver: on ordinary rays it finds
// the same hits at float's accuracy; far from the torus it loses what float loses; a
// torus off by 0.1% in radius is told apart (the bounds below can fail).

#include "geometry/torus.h"
#include "geometry/torus_float.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

namespace adsx {
namespace {

struct Agreement {
  int rays = 0, both = 0, disagree = 0;
  double worst_relative_depth = 0.0;
  std::vector<double> depth_errors;  // |t_float − t_double| of the common hits
  double median_depth_error() {
    std::nth_element(depth_errors.begin(), depth_errors.begin() + depth_errors.size() / 2, depth_errors.end());
    return depth_errors.empty() ? 0.0 : depth_errors[depth_errors.size() / 2];
  }
};

// Seeded rays from a sphere of radius `distance` towards random points inside the
// bounding sphere of torus, solved in double (robust) and in float (torus_float.h, on
// the same ray rounded to float), against a float torus of the given radii.
Agreement compare(const Torus& torus, const Torus& float_torus, double distance, int rays, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal;
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  Agreement a;
  const double bound = torus.major_radius + torus.minor_radius;
  for (int i = 0; i < rays; ++i) {
    Vec3 from(normal(rng), normal(rng), normal(rng));
    from *= distance / glm::length(from);
    const Vec3 to(bound * unit(rng), torus.minor_radius * unit(rng), bound * unit(rng));
    const Ray ray{from, glm::normalize(to - from)};
    const RayF ray_f{glm::vec3(ray.origin), glm::vec3(ray.dir)};
    const std::optional<double> d = intersect_torus(torus, ray, 0.0, infinity);
    const std::optional<float> f = intersect_torus_float(float_torus, ray_f, 0.0f, INFINITY);
    ++a.rays;
    if (d.has_value() != f.has_value()) {
      ++a.disagree;
      continue;
    }
    if (!d) continue;
    ++a.both;
    a.worst_relative_depth = std::max(a.worst_relative_depth, std::abs(*f - *d) / *d);
    a.depth_errors.push_back(std::abs(*f - *d));
  }
  return a;
}

TEST(TorusFloat, OrdinaryRaysAgreeWithDoubleToFloatAccuracy) {
  const Torus torus{1.0, 0.4};
  const Agreement a = compare(torus, torus, 5.0, 20000, 11);
  std::printf("distance 5: %d rays, %d hits, %d disagree, worst relative depth %.3g\n", a.rays, a.both,
              a.disagree, a.worst_relative_depth);
  EXPECT_GT(a.both, 5000);
  EXPECT_LE(a.disagree, a.rays / 1000);  // grazing rays only
  EXPECT_LT(a.worst_relative_depth, 1e-4);
}

TEST(TorusFloat, FarFromTheTorusFloatLosesDepth) {
  const Torus torus{1.0, 0.4};
  Agreement near = compare(torus, torus, 5.0, 5000, 12);
  Agreement far = compare(torus, torus, 2000.0, 5000, 12);
  std::printf("median depth error: %.3g at distance 5, %.3g at distance 2000\n",
              near.median_depth_error(), far.median_depth_error());
  EXPECT_GT(far.both, 1000);
  // The depth error grows with the distance float must carry (ulp(2000) = 1.2e-4).
  EXPECT_GT(far.median_depth_error(), 30.0 * near.median_depth_error());
  EXPECT_LT(far.median_depth_error(), 2e-3);
}

// Negative control: against a torus 0.1% fatter, the same comparison fails its bounds.
TEST(TorusFloat, ATorusOffByATenthOfAPercentIsToldApart) {
  const Agreement a = compare(Torus{1.0, 0.4}, Torus{1.0, 0.4004}, 5.0, 20000, 11);
  EXPECT_TRUE(a.disagree > a.rays / 1000 || a.worst_relative_depth >= 1e-4)
      << a.disagree << " disagree, worst " << a.worst_relative_depth;
}

TEST(TorusFloat, MissesAndRangesAreRespected) {
  const Torus torus{1.0, 0.4};
  const RayF through_hole{{0.0f, 5.0f, 0.0f}, {0.0f, -1.0f, 0.0f}};
  EXPECT_FALSE(intersect_torus_float(torus, through_hole, 0.0f, INFINITY));
  const RayF at_tube{{1.0f, 5.0f, 0.0f}, {0.0f, -1.0f, 0.0f}};
  const std::optional<float> t = intersect_torus_float(torus, at_tube, 0.0f, INFINITY);
  ASSERT_TRUE(t);
  EXPECT_NEAR(*t, 4.6f, 1e-5f);
  EXPECT_FALSE(intersect_torus_float(torus, at_tube, 0.0f, 4.5f));      // before the tube
  const std::optional<float> exit = intersect_torus_float(torus, at_tube, 4.7f, INFINITY);
  ASSERT_TRUE(exit);
  EXPECT_NEAR(*exit, 5.4f, 1e-5f);                                       // its far side
  EXPECT_FALSE(intersect_torus_float(torus, RayF{{0, 0, 0}, {0, 0, 0}}, 0.0f, INFINITY));
}

}  // namespace
}  // namespace adsx
