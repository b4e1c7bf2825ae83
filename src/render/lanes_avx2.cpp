// The render lanes (ray_lanes.h, shade_lanes.h) built for AVX2: 4 doubles per vector (4
// vectors per 16 rays, 2 per 8 hits). CMake compiles this file with that set's flags;
// lane_variants.cpp calls it only on a CPU that has it.
#define ADSX_LANES_NAMESPACE lanes_avx2
#define ADSX_SIMD_WIDTH 4
#include "render/ray_lanes_impl.h"
#include "render/shade_lanes_impl.h"
