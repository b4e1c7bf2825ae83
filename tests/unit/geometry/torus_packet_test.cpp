// The SIMD torus packet against the scalar query it must reproduce bit for bit
// (geometry/torus_packet.h), on seeded camera-like ray fans over several tori.

#include "geometry/torus.h"
#include "geometry/torus_packet.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>
#include <string>
#include <vector>

namespace adsx {
namespace {

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

struct Case {
  Torus torus;
  double eye_distance;  // in units of R + r
  const char* name;
};

const Case cases[] = {
    {{1.0, 0.4}, 3.0, "plain"},       {{1.0, 1e-3}, 2.0, "thin"},
    {{1.0, 1.0}, 3.0, "horn"},        {{1.0, 1.5}, 3.0, "spindle"},
    {{1e-6, 4e-7}, 3.0, "tiny"},      {{1e6, 4e5}, 3.0, "huge"},
    {{1.0, 0.4}, 1e4, "far camera"},  {{1.0, 0.4}, 0.6, "eye inside the sphere"},
};

// One packet: 16 rays of a small fan from one eye, the neighbouring fan's hits as hints
// (some lanes without, some with a hint far off), a random t_max and active mask.
struct Fan {
  TorusRayPacket packet;
  std::vector<Ray> rays;
};

Fan make_fan(const Case& c, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const double S = c.torus.major_radius + c.torus.minor_radius;
  Vec3 eye(unit(rng), unit(rng), unit(rng));
  eye = glm::normalize(eye) * (c.eye_distance * S);
  // Aimed near the ring, so that thin tubes are hit too; neighbours 1/100 of r apart.
  const double R = c.torus.major_radius, r = c.torus.minor_radius;
  const double angle = 3.14159 * unit(rng);
  const Vec3 aim = Vec3(R * std::cos(angle), 0.0, R * std::sin(angle)) +
                   Vec3(unit(rng), unit(rng), unit(rng)) * r;
  const Vec3 step = Vec3(unit(rng), unit(rng), unit(rng)) * (1e-2 * r);
  const Vec3 row_step = Vec3(unit(rng), unit(rng), unit(rng)) * (1e-2 * r);
  Fan fan;
  fan.packet.active = static_cast<unsigned>(rng() & 0xFFFFu) | 0x8001u;
  for (int lane = 0; lane < torus_packet_lanes; ++lane) {
    const Vec3 target = aim + static_cast<double>(lane) * step;
    const Vec3 dir = glm::normalize(target - eye);
    const Ray ray{eye, dir};
    fan.rays.push_back(ray);
    // The hint: the hit of the ray one "row" over, as the renderer passes it.
    const Ray neighbour{eye, glm::normalize(target - row_step - eye)};
    const auto near_hit = intersect_torus(c.torus, neighbour, 0.0, infinity);
    double hint = near_hit ? *near_hit : std::nan("");
    const std::uint64_t pick = rng() % 8;
    if (pick == 0) hint = std::nan("");
    if (pick == 1 && near_hit) hint = *near_hit * 1.5;  // a later root or none
    for (int axis = 0; axis < 3; ++axis) {
      fan.packet.origin[axis][lane] = ray.origin[axis];
      fan.packet.dir[axis][lane] = ray.dir[axis];
    }
    fan.packet.t_hint[lane] = hint;
    fan.packet.t_max[lane] = rng() % 6 == 0 ? c.eye_distance * S : infinity;
  }
  return fan;
}

TEST(TorusPacket, TheScalarVariantAndAtLeastOneSimdVariantRunHere) {
  const std::vector<std::string> variants = torus_packet_variants();
  ASSERT_GE(variants.size(), 2u);
  EXPECT_EQ(variants.back(), "scalar");
  for (const std::string& v : variants) EXPECT_NE(torus_packet_function(v), nullptr) << v;
  EXPECT_EQ(torus_packet_function("no-such-isa"), nullptr);
}

// Every variant, every lane: the same hit, the same bits of t and the same coherent
// flag as intersect_torus_near. The coherent path must answer most hits, or the test
// would only compare the scalar fallback with itself.
TEST(TorusPacket, EveryVariantAnswersBitForBitAsTheScalarQuery) {
  for (const std::string& variant : torus_packet_variants()) {
    const TorusPacketFunction packet_fn = torus_packet_function(variant);
    for (const Case& c : cases) {
      std::mt19937_64 rng(20261215);
      int hits = 0, coherent = 0, lanes = 0, mismatches = 0;
      for (int n = 0; n < 3000; ++n) {
        const Fan fan = make_fan(c, rng);
        TorusPacketResult result;
        packet_fn(c.torus, fan.packet, 0.0, result);
        for (int lane = 0; lane < torus_packet_lanes; ++lane) {
          const unsigned bit = 1u << lane;
          if (!(fan.packet.active & bit)) continue;
          ++lanes;
          TorusSolveInfo info;
          const auto expected = intersect_torus_near(c.torus, fan.rays[lane], 0.0,
                                                     fan.packet.t_max[lane],
                                                     fan.packet.t_hint[lane], &info);
          const bool hit = (result.hit & bit) != 0;
          const bool ok = hit == expected.has_value() &&
                          (!hit || same_bits(result.t[lane], *expected)) &&
                          ((result.coherent & bit) != 0) == info.used_hint;
          if (!ok && ++mismatches <= 3)
            ADD_FAILURE() << variant << ", " << c.name << ", packet " << n << " lane " << lane
                          << ": packet " << (hit ? result.t[lane] : -1.0) << " scalar "
                          << (expected ? *expected : -1.0);
          hits += hit;
          coherent += (result.coherent & bit) != 0;
        }
      }
      EXPECT_EQ(mismatches, 0) << variant << ", " << c.name;
      EXPECT_GT(hits, lanes / 10) << variant << ", " << c.name;
      EXPECT_GT(coherent, hits / 2) << variant << ", " << c.name;
    }
  }
}

// Inactive lanes are never written, whatever they hold.
TEST(TorusPacket, InactiveLanesAreLeftAlone) {
  std::mt19937_64 rng(7);
  Fan fan = make_fan(cases[0], rng);
  fan.packet.active = 0x0Fu;
  for (const std::string& variant : torus_packet_variants()) {
    TorusPacketResult result;
    for (double& t : result.t) t = -7.0;
    torus_packet_function(variant)(cases[0].torus, fan.packet, 0.0, result);
    EXPECT_EQ(result.hit & ~0x0Fu, 0u) << variant;
    for (int lane = 4; lane < torus_packet_lanes; ++lane) EXPECT_EQ(result.t[lane], -7.0) << variant;
  }
}

// A packet of shadow rays as the renderer casts them: from 1e-9·S off random surface
// points towards lights (positional: t_max at the light; directional: infinity), a
// quarter of them grazing (the light direction nearly in the tangent plane), a quarter
// (drawn apart) ending right at their first root, a random active mask. The hints are
// NaN-free garbage: the any-hit query must not read them.
TorusRayPacket shadow_packet(const Torus& torus, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0), angle(0.0, 6.283185307179586);
  const double R = torus.major_radius, r = torus.minor_radius, S = R + r;
  TorusRayPacket packet;
  packet.active = static_cast<unsigned>(rng() & 0xFFFFu) | 0x0101u;
  for (int lane = 0; lane < torus_packet_lanes; ++lane) {
    const double theta = angle(rng), phi = angle(rng);
    const double w = R + r * std::cos(phi);
    const Vec3 p(w * std::cos(theta), r * std::sin(phi), -w * std::sin(theta));
    const Vec3 n = torus_normal(torus, p);
    Vec3 l = glm::normalize(Vec3(unit(rng), unit(rng), unit(rng)));
    if (glm::dot(l, n) < 0.0) l = -l;
    if (rng() % 4 == 0) l = glm::normalize(l - glm::dot(l, n) * n + 1e-3 * unit(rng) * n);
    const Vec3 origin = p + 1e-9 * S * n;
    for (int axis = 0; axis < 3; ++axis) {
      packet.origin[axis][lane] = origin[axis];
      packet.dir[axis][lane] = l[axis];
    }
    packet.t_max[lane] = rng() % 2 == 0 ? (1.5 + 2.0 * (unit(rng) + 1.0)) * S : infinity;
    // A quarter end 1e-15·S … 1e-3·S before or after their first root, if any: the
    // light just behind or just in front of the blocking surface.
    double roots[4];
    if (rng() % 4 == 0 && torus_roots(torus, Ray{origin, l}, 0.0, infinity, roots) > 0)
      packet.t_max[lane] = roots[0] + unit(rng) * S * std::pow(10.0, -15.0 + 6.0 * (unit(rng) + 1.0));
    packet.t_hint[lane] = 0.1 * S;
  }
  return packet;
}

// Every variant's any-hit query gives torus_occludes's answer for every active lane and
// sets no other bit; both answers must be common, or the test would compare little.
TEST(TorusPacket, EveryVariantOccludesAsTheScalarQuery) {
  for (const std::string& variant : torus_packet_variants()) {
    const TorusOccludesPacketFunction occludes = torus_occludes_packet_function(variant);
    ASSERT_NE(occludes, nullptr) << variant;
    for (const Case& c : cases) {
      std::mt19937_64 rng(20261217);
      int lanes = 0, blocked = 0, mismatches = 0;
      for (int n = 0; n < 1000; ++n) {
        const TorusRayPacket packet = shadow_packet(c.torus, rng);
        const unsigned answer = occludes(c.torus, packet, 0.0);
        EXPECT_EQ(answer & ~packet.active, 0u) << variant << ", " << c.name;
        for (int lane = 0; lane < torus_packet_lanes; ++lane) {
          const unsigned bit = 1u << lane;
          if (!(packet.active & bit)) continue;
          const Ray ray{Vec3(packet.origin[0][lane], packet.origin[1][lane], packet.origin[2][lane]),
                        Vec3(packet.dir[0][lane], packet.dir[1][lane], packet.dir[2][lane])};
          const bool expected = torus_occludes(c.torus, ray, 0.0, packet.t_max[lane]);
          if (((answer & bit) != 0) != expected && ++mismatches <= 3)
            ADD_FAILURE() << variant << ", " << c.name << ", packet " << n << " lane " << lane
                          << ": scalar " << expected;
          ++lanes;
          blocked += expected;
        }
      }
      EXPECT_EQ(mismatches, 0) << variant << ", " << c.name;
      EXPECT_GT(blocked, lanes / 50) << variant << ", " << c.name;
      EXPECT_LT(blocked, lanes - lanes / 20) << variant << ", " << c.name;
    }
  }
  EXPECT_EQ(torus_occludes_packet_function("no-such-isa"), nullptr);
}

}  // namespace
}  // namespace adsx
