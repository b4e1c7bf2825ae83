#pragma once
// Private to src/render: 8 doubles as one GCC vector, for ray_lanes_impl.h and
// shade_lanes_impl.h. Operations on them are lane-wise IEEE operations, exactly as on
// scalars (no FMA contraction: -ffp-contract=off). Each instruction set is its own
// translation unit, lanes_<isa>.cpp, compiled with that set's flags and chosen at run
// time (lane_variants.h). GCC's target_clones, used before, left these vectors'
// comparisons as 8 scalar compares each: it gives a 64-byte vector type the layout of
// the file's base instruction set, not the clone's. Everything here has internal
// linkage, so each file has its own copy. The files are compiled with -fno-math-errno,
// so the lane-wise std::sqrt is a vector square root (which rounds as the scalar one),
// and -Wno-psabi (nothing here crosses a call).

#include <cmath>
#include <cstring>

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
ADSX_LANE_INLINE bool all(lane_mask m) {
  long long acc = -1;
  for (int i = 0; i < lane_count; ++i) acc &= m[i];
  return acc == -1;
}

}  // namespace
}  // namespace adsx
