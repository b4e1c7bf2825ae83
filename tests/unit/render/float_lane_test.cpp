// Precision::float32's shading (render/float_lane.h) against the double lane.

#include "render/float_lane.h"

#include <gtest/gtest.h>

#include <array>

namespace adsx {
namespace {

// Precision::float32's light loop: every operation in float, a double operand rounded
// first; the terms close to double's (float's accuracy) and not the same bits.
TEST(FloatShading, TheLightLoopRunsInFloat) {
  using namespace light_loop;
  const F32 a(0.1), b(0.2);
  EXPECT_EQ((a + b).v, 0.1f + 0.2f);
  EXPECT_EQ((a * 3.0).v, 0.1f * 3.0f);
  EXPECT_NE(double(a + b), 0.1 + 0.2);
  EXPECT_EQ(FloatShadingLane::highlight_power(F32(0.5), 3.0, true).v, 0.125f);
  EXPECT_EQ(FloatShadingLane::highlight_power(F32(0.0), 10.0, true).v, 0.0f);
  EXPECT_EQ(FloatShadingLane::spot_factor(F32(0.5), 0.9, 2.0, true).v, 0.0f);  // outside the cone

  ShadingLight light;
  light.directional = false;
  light.position = Vec3(3.0, 4.0, 5.0);
  light.diffuse = Rgb(0.7, 0.5, 0.3);
  light.specular = Rgb(0.9, 0.9, 0.9);
  LightEffects effects;
  effects.diffuse = effects.specular = true;
  const Vec3 p(0.3, 0.2, 1.1), n = glm::normalize(Vec3(0.2, 0.5, 1.0)), v = glm::normalize(Vec3(0.1, 0.3, 1.0));
  const auto shade = [&](auto lane) {
    using L = decltype(lane);
    using D = typename L::D;
    const V3<D> p3{D(p.x), D(p.y), D(p.z)}, n3{D(n.x), D(n.y), D(n.z)}, v3e{D(v.x), D(v.y), D(v.z)};
    V3<D> diffuse{D(0.0), D(0.0), D(0.0)}, specular = diffuse;
    LightSight<L> sight = light_sight<L, false>(LightRules{}, light, p3, n3);
    const D factor = light_factor<L>(effects, light, sight);
    add_light<L, false>(effects, LightRules{}, 40.0, light, sight, factor, n3, v3e, diffuse, specular);
    return std::array<double, 2>{double(diffuse.x), double(specular.x)};
  };
  const std::array<double, 2> d = shade(ScalarShadingLane{}), f = shade(FloatShadingLane{});
  for (int k = 0; k < 2; ++k) {
    EXPECT_GT(d[k], 1e-3) << k;
    EXPECT_NEAR(f[k], d[k], 1e-5 * d[k]) << k;
    EXPECT_EQ(f[k], static_cast<double>(static_cast<float>(f[k]))) << k;  // a float's value
  }
  EXPECT_NE(f[0], d[0]);
}

}  // namespace
}  // namespace adsx
