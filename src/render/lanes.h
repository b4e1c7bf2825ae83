#pragma once
// Private to src/render: 8 doubles as one GCC vector, for ray_lanes.cpp and
// shade_lanes.cpp. Operations on them are lane-wise IEEE operations, exactly as on
// scalars (no FMA contraction: -ffp-contract=off). Functions marked ADSX_LANE_CLONES
// get AVX-512, AVX2 and baseline copies that GCC picks from at load time; the helpers
// here are always inlined, so each copy has them in its own instruction set (an
// out-of-line helper would be the baseline one for all copies). Files that include this
// are compiled with -fno-math-errno, so the lane-wise std::sqrt is a vector square
// root (which rounds as the scalar one), and -Wno-psabi (nothing here crosses a call).

#include <cmath>
#include <cstring>

#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
#define ADSX_LANE_CLONES __attribute__((target_clones("avx512f", "avx2", "default")))
#else
#define ADSX_LANE_CLONES
#endif
#define ADSX_LANE_INLINE __attribute__((always_inline)) inline

namespace adsx {
namespace {

constexpr int lane_count = 8;
typedef double lanes __attribute__((vector_size(8 * lane_count)));
typedef long long lane_mask __attribute__((vector_size(8 * lane_count)));

ADSX_LANE_INLINE lanes load(const double* p) {
  lanes v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
ADSX_LANE_INLINE void store(double* p, lanes v) { std::memcpy(p, &v, sizeof v); }
ADSX_LANE_INLINE lanes square_root(lanes v) {
  for (int i = 0; i < lane_count; ++i) v[i] = std::sqrt(v[i]);
  return v;
}
ADSX_LANE_INLINE lanes select(lane_mask m, lanes a, lanes b) {
  return (lanes)(((lane_mask)a & m) | ((lane_mask)b & ~m));
}
ADSX_LANE_INLINE bool any(lane_mask m) {
  long long acc = 0;
  for (int i = 0; i < lane_count; ++i) acc |= m[i];
  return acc != 0;
}

}  // namespace
}  // namespace adsx
