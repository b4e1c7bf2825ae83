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

#if defined(__SSE2__)
#include <immintrin.h>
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
// Bit i set where lane i of m is set (all ones; masks are 0 or all ones), with the
// instruction set's mask moves: a lane-by-lane loop becomes 8 lane extractions.
ADSX_LANE_INLINE unsigned lane_bits(lane_mask m) {
#if defined(__AVX512F__)
  return _mm512_cmplt_epi64_mask((__m512i)m, _mm512_setzero_si512());
#elif defined(__AVX__)
  __m256d half[2];
  std::memcpy(half, &m, sizeof half);
  return static_cast<unsigned>(_mm256_movemask_pd(half[0]) | (_mm256_movemask_pd(half[1]) << 4));
#elif defined(__SSE2__)
  __m128d quarter[4];
  std::memcpy(quarter, &m, sizeof quarter);
  unsigned bits = 0;
  for (int q = 0; q < 4; ++q) bits |= static_cast<unsigned>(_mm_movemask_pd(quarter[q])) << (2 * q);
  return bits;
#else
  unsigned bits = 0;
  for (int i = 0; i < lane_count; ++i) bits |= static_cast<unsigned>(m[i] & 1) << i;
  return bits;
#endif
}
ADSX_LANE_INLINE bool any(lane_mask m) { return lane_bits(m) != 0; }
ADSX_LANE_INLINE bool all(lane_mask m) { return lane_bits(m) == (1u << lane_count) - 1u; }

}  // namespace
}  // namespace adsx
