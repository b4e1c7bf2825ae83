#pragma once
// Private to src/render: shade_sample of renderer.cpp for 8 hits on one analytic torus
// at once, in structure-of-arrays lanes. Every step repeats the scalar code it names
// (torus_normal, Transform::apply_normal, glm::normalize, the light loop, the ADS
// functions of shading/ads.h) operation for operation without FMA contraction, so each
// lane holds the scalar code's bits; highlight_power is shading/unit_power.h's algorithm
// on lanes, and spot_factor runs lane by lane, as do shadow rays (through the caller's
// `occluded`). Tori with r > R (the spindle's lemon) stay scalar.
// Built for AVX-512, AVX2 and the baseline; the widest the CPU runs is used
// (lane_variants.h).

#include "core/vec.h"
#include "geometry/torus.h"

namespace adsx {

constexpr int shade_lanes_count = 8;

// One light with its colours already multiplied by the material's (renderer.cpp's
// PreparedLight and PreparedMaterial).
struct LaneLight {
  bool directional = true;
  bool spot = false;
  Vec3 to_light{0.0};   // directional: unit vector towards the light
  Vec3 position{0.0};
  Vec3 spot_axis{0.0};
  double cos_cutoff = 0.0, exponent = 0.0;
  double constant = 1.0, linear = 0.0, quadratic = 0.0;  // attenuation
  Rgb diffuse{0.0};   // Ld ⊙ Kd
  Rgb specular{0.0};  // Ls ⊙ Ks
};

struct LaneShading {
  Torus torus;                          // r <= R
  // Transform::matrix() of object_from_world, 16 doubles column by column (glm's
  // layout); its transpose turns object normals to world.
  const double* object_from_world = nullptr;
  Vec3 eye{0.0}, forward{0.0};          // the camera, for depth
  const LaneLight* lights = nullptr;
  int light_count = 0;
  double shininess = 0.0;
  bool diffuse = false, specular = false, attenuation = false, spot = false, blinn = false;
  bool lights_needed = false;  // diffuse or specular
  // Shadows (null: none). Asked, in lane order, for every lane a light reaches (n · l > 0
  // and a spot factor above 0) with the lane's world point, facing normal, unit
  // direction to the light and its distance (infinity for a directional light); true
  // when the light is blocked there. lane is 0 … shade_lanes_count − 1. Plain arrays,
  // not Vec3: the lanes' translation units call no inline function shared with others.
  bool (*occluded)(void* context, int lane, const double p[3], const double n[3],
                   const double l[3], double distance) = nullptr;
  void* occlusion_context = nullptr;
};

struct LaneHits {
  double dir[3][shade_lanes_count];       // unit world ray directions (rays from the eye)
  double t[shade_lanes_count];            // world hit distances
  double p_object[3][shade_lanes_count];  // object-space hit points
};

struct LaneShaded {
  double normal[3][shade_lanes_count];  // world, facing the viewer
  double depth[shade_lanes_count];
  double diffuse[3][shade_lanes_count];
  double specular[3][shade_lanes_count];
};

// All 8 lanes are computed; the caller fills spare lanes with a real hit.
void shade_lanes(const LaneShading& shading, const LaneHits& hits, LaneShaded& out);

}  // namespace adsx
