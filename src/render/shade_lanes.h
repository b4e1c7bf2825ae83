#pragma once
// Private to src/render: shade_sample of renderer.cpp for 8 hits on one analytic torus
// at once, in structure-of-arrays lanes. Every step repeats the scalar code it names
// (torus_normal, Transform::apply_normal, glm::normalize) operation for operation
// without FMA contraction, so each lane holds the scalar code's bits; the light loop is
// the scalar path's own source (light_loop.h, on VectorLane), highlight_power is
// shading/unit_power.h's algorithm on lanes, and spot_factor runs lane by lane. Shadow
// rays are the caller's (LaneShading::occluded), all lanes of a light at once. Tori with
// r > R (the spindle's lemon) stay scalar.
// Built for AVX-512, AVX2 and the baseline; the widest the CPU runs is used
// (lane_variants.h).

#include "core/vec.h"
#include "geometry/torus.h"
#include "render/light_loop.h"

namespace adsx {

constexpr int shade_lanes_count = 8;

// The shadow rays of one light, for shade_lanes_count lanes (set where the light
// reaches). Plain arrays, not Vec3: the lanes' translation units call no inline function
// shared with others.
struct LaneShadowRays {
  double p[3][shade_lanes_count];      // world hit point
  double n[3][shade_lanes_count];      // shading normal
  double l[3][shade_lanes_count];      // unit direction to the light
  double distance[shade_lanes_count];  // to the light; infinity for a directional light
};

struct LaneShading {
  Torus torus;                          // r <= R
  // Transform::matrix() of object_from_world, 16 doubles column by column (glm's
  // layout); its transpose turns object normals to world.
  const double* object_from_world = nullptr;
  Vec3 eye{0.0}, forward{0.0};          // the camera, for depth (and −forward, a viewer at infinity's V)
  const ShadingLight* lights = nullptr;
  int light_count = 0;
  double shininess = 0.0;
  LightEffects effects;
  bool lights_needed = false;  // diffuse or specular
  // The scene's conventions (the highlight's view vector of a viewer at infinity is
  // −forward); the lanes take their Rules = true forms only when some rule is set.
  LightRules rules;
  // Shadows (null: none). Asked once per light with the lanes it reaches (bit i: lane i
  // has n · l > 0 and a spot factor above 0) and their shadow rays; returns the lanes
  // among them where the light is blocked.
  unsigned (*occluded)(void* context, unsigned lanes, const LaneShadowRays& rays) = nullptr;
  void* occlusion_context = nullptr;
};

struct LaneHits {
  double dir[3][shade_lanes_count];       // unit world ray directions (rays from the eye)
  double t[shade_lanes_count];            // world hit distances
  double p_object[3][shade_lanes_count];  // object-space hit points
};

struct LaneShaded {
  double normal[3][shade_lanes_count];  // world, the shading normal (facing the viewer unless one-sided)
  double depth[shade_lanes_count];
  double diffuse[3][shade_lanes_count];
  double specular[3][shade_lanes_count];
};

// All 8 lanes are computed; the caller fills spare lanes with a real hit.
void shade_lanes(const LaneShading& shading, const LaneHits& hits, LaneShaded& out);

}  // namespace adsx
