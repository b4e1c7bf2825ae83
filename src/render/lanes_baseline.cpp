// The render lanes (ray_lanes.h, shade_lanes.h) built for the build's baseline
// instruction set: 2 doubles per vector (SSE2 on x86-64). CMake compiles this file with
// that set's flags; lane_variants.cpp calls it on any CPU.
#define ADSX_LANES_NAMESPACE lanes_baseline
#define ADSX_SIMD_WIDTH 2
#include "render/ray_lanes_impl.h"
#include "render/shade_lanes_impl.h"
