// The render lanes (ray_lanes.h, shade_lanes.h) built for AVX-512: 8 doubles per vector.
// CMake compiles this file with that set's flags; lane_variants.cpp calls it only on a CPU
// that has it.
#define ADSX_LANES_NAMESPACE lanes_avx512
#define ADSX_SIMD_WIDTH 8
#include "render/ray_lanes_impl.h"
#include "render/shade_lanes_impl.h"
