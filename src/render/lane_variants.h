#pragma once
// Private to src/render: the instruction-set variants of the render lanes (ray_lanes.h,
// shade_lanes.h). Each is lanes_<isa>.cpp built with its own flags; the functions of
// those headers call the widest this CPU runs, chosen once. Every variant gives the
// same bits (the lanes repeat the scalar code without FMA); the tests hold each to it.

#include "scene/camera.h"
#include "render/ray_lanes.h"
#include "render/shade_lanes.h"

#include <vector>

namespace adsx {

struct LaneVariant {
  const char* name;  // isa_name (core/isa.h): "avx512", "avx2" or "sse2"
  void (*camera_directions)(const PinholeCamera&, const double[ray_lanes], const double[ray_lanes],
                            double[3][ray_lanes]);
  unsigned (*reaching_lanes)(const double[3], double, const double[3][ray_lanes],
                             const double[ray_lanes]);
  // The matrix as 16 doubles, column by column (glm's layout).
  void (*apply_vector_lanes)(const double*, const double[3][ray_lanes], double[3][ray_lanes]);
  void (*apply_point_lanes)(const double*, const double[3][ray_lanes], double[3][ray_lanes]);
  void (*shade_lanes)(const LaneShading&, const LaneHits&, LaneShaded&);
};

// The variants this build and CPU can run, widest first.
std::vector<LaneVariant> lane_variants();

}  // namespace adsx
