#pragma once
// Private to src/render: the native SIMD vector of doubles as a GCC vector, for
// ray_lanes_impl.h and shade_lanes_impl.h. Operations on them are lane-wise IEEE
// operations, exactly as on scalars (no FMA contraction: -ffp-contract=off). Each
// instruction set is its own translation unit, lanes_<isa>.cpp, compiled with that set's
// flags, which defines ADSX_LANE_WIDTH (doubles per vector: 8 for AVX-512, 4 for AVX2, 2
// for the baseline) and is chosen at run time (lane_variants.h). The public functions
// take 16 rays (ray_lanes.h) or 8 hits (shade_lanes.h) and run over them one native
// vector at a time, each step for every vector before the next where chains are long.
// A vector wider than the instruction set's (8 doubles under AVX2, as both this file and
// target_clones once used) leaves its comparisons as scalar compares and spills its
// masks (GCC 12): the AVX2 shading ran at half speed. Everything here has internal
// linkage, so each file has its own copy. The files are compiled with -fno-math-errno,
// so the lane-wise std::sqrt is a vector square root (which rounds as the scalar one).

#include <cmath>
#include <cstring>

#if defined(__SSE2__)
#include <immintrin.h>
#endif

#define ADSX_LANE_INLINE __attribute__((always_inline)) inline

namespace adsx {
namespace {

#ifndef ADSX_LANE_WIDTH
#error "lanes_<isa>.cpp defines ADSX_LANE_WIDTH"
#endif
constexpr int vector_lanes = ADSX_LANE_WIDTH;
typedef double lanes __attribute__((vector_size(8 * vector_lanes)));
typedef long long lane_mask __attribute__((vector_size(8 * vector_lanes)));

ADSX_LANE_INLINE lanes load(const double* p) {
  lanes v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
ADSX_LANE_INLINE void store(double* p, lanes v) { std::memcpy(p, &v, sizeof v); }
ADSX_LANE_INLINE lanes square_root(lanes v) {
  for (int i = 0; i < vector_lanes; ++i) v[i] = std::sqrt(v[i]);
  return v;
}
ADSX_LANE_INLINE lanes select(lane_mask m, lanes a, lanes b) {
  return (lanes)(((lane_mask)a & m) | ((lane_mask)b & ~m));
}
// Bit i set where lane i of m is set (all ones; masks are 0 or all ones), by the
// instruction set's mask move rather than lane extractions.
ADSX_LANE_INLINE unsigned lane_bits(lane_mask m) {
#if ADSX_LANE_WIDTH == 8 && defined(__AVX512F__)
  return _mm512_cmplt_epi64_mask((__m512i)m, _mm512_setzero_si512());
#elif ADSX_LANE_WIDTH == 4 && defined(__AVX__)
  return static_cast<unsigned>(_mm256_movemask_pd((__m256d)m));
#elif ADSX_LANE_WIDTH == 2 && defined(__SSE2__)
  return static_cast<unsigned>(_mm_movemask_pd((__m128d)m));
#else
  unsigned bits = 0;
  for (int i = 0; i < vector_lanes; ++i) bits |= static_cast<unsigned>(m[i] & 1) << i;
  return bits;
#endif
}
ADSX_LANE_INLINE bool any(lane_mask m) { return lane_bits(m) != 0; }
ADSX_LANE_INLINE bool all(lane_mask m) { return lane_bits(m) == (1u << vector_lanes) - 1u; }

}  // namespace
}  // namespace adsx
