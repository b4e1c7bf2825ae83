#pragma once
// The one SIMD vocabulary of adsx, for the translation units built once per instruction
// set (geometry's torus packets, torus_packet_<isa>.cpp; render's lanes, lanes_<isa>.cpp):
// - vdouble: a native vector of simd_width doubles as a GCC vector (8 under AVX-512, 4
//   under AVX2, 2 under SSE2 or a portable baseline); vmask: its lane mask, per lane 0
//   or all ones. A comparison of vdoubles gives a signed 64-bit lane vector whose exact
//   type differs between compilers: ADSX_CMP casts it to vmask.
// - Operations are lane-wise IEEE operations, exactly as on scalars (no FMA contraction:
//   -ffp-contract=off), so a packet repeats the scalar code's bits.
// - The including file defines ADSX_SIMD_WIDTH and is compiled with its instruction
//   set's flags. Everything here has internal linkage, so each such file keeps its own
//   copy with its own instructions: an inline function shared between them could be
//   emitted with a wider set and chosen by the linker for all. core/isa.h lists the sets
//   and says which this CPU runs.
// A vector wider than the instruction set's (8 doubles under AVX2) leaves comparisons
// as scalar compares and spills the masks (GCC 12): hence one native width per file.

#include <cmath>
#include <cstring>

#if defined(__SSE2__)
#include <immintrin.h>
#endif

#ifndef ADSX_SIMD_WIDTH
#error "the including file defines ADSX_SIMD_WIDTH (doubles per vector)"
#endif

#define ADSX_SIMD_INLINE __attribute__((always_inline)) inline
#define ADSX_CMP(expr) ((vmask)(expr))

namespace adsx {
namespace {

constexpr int simd_width = ADSX_SIMD_WIDTH;
typedef double vdouble __attribute__((vector_size(8 * simd_width)));
typedef long long vmask __attribute__((vector_size(8 * simd_width)));

ADSX_SIMD_INLINE vdouble splat(double x) { return vdouble{} + x; }
ADSX_SIMD_INLINE vdouble load(const double* p) {
  vdouble v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
ADSX_SIMD_INLINE void store(double* p, vdouble v) { std::memcpy(p, &v, sizeof v); }
ADSX_SIMD_INLINE vdouble select(vmask m, vdouble a, vdouble b) {
  return (vdouble)(((vmask)a & m) | ((vmask)b & ~m));
}
ADSX_SIMD_INLINE vdouble vabs(vdouble x) { return (vdouble)((vmask)x & (vmask{} + 0x7fffffffffffffffLL)); }
// std::max and std::min exactly: max(a, b) = a < b ? b : a, min(a, b) = b < a ? b : a.
ADSX_SIMD_INLINE vdouble vmax(vdouble a, vdouble b) { return select(ADSX_CMP(a < b), b, a); }
ADSX_SIMD_INLINE vdouble vmin(vdouble a, vdouble b) { return select(ADSX_CMP(b < a), b, a); }

// Bit i set where lane i of m is set, by the instruction set's mask move rather than
// lane extractions.
ADSX_SIMD_INLINE unsigned lane_bits(vmask m) {
#if ADSX_SIMD_WIDTH == 8 && defined(__AVX512F__)
  return _mm512_cmplt_epi64_mask((__m512i)m, _mm512_setzero_si512());
#elif ADSX_SIMD_WIDTH == 4 && defined(__AVX__)
  return static_cast<unsigned>(_mm256_movemask_pd((__m256d)m));
#elif ADSX_SIMD_WIDTH == 2 && defined(__SSE2__)
  return static_cast<unsigned>(_mm_movemask_pd((__m128d)m));
#else
  unsigned bits = 0;
  for (int i = 0; i < simd_width; ++i) bits |= static_cast<unsigned>(m[i] & 1) << i;
  return bits;
#endif
}
ADSX_SIMD_INLINE bool any(vmask m) { return lane_bits(m) != 0; }
ADSX_SIMD_INLINE bool all(vmask m) { return lane_bits(m) == (1u << simd_width) - 1u; }
// The lanes whose bit is set in `bits`, as a mask.
ADSX_SIMD_INLINE vmask mask_from_bits(unsigned bits) {
  vmask lane_bit;
  for (int i = 0; i < simd_width; ++i) lane_bit[i] = 1LL << i;
  return ADSX_CMP(((vmask{} + static_cast<long long>(bits)) & lane_bit) != 0);
}

// Correctly rounded, as std::sqrt.
ADSX_SIMD_INLINE vdouble vsqrt(vdouble x) {
#if ADSX_SIMD_WIDTH == 8 && defined(__AVX512F__)
  // The masked form: GCC 12's _mm512_sqrt_pd trips -Wuninitialized in its own header.
  return (vdouble)_mm512_mask_sqrt_pd((__m512d)x, 0xFF, (__m512d)x);
#elif ADSX_SIMD_WIDTH == 4 && defined(__AVX__)
  return (vdouble)_mm256_sqrt_pd((__m256d)x);
#elif ADSX_SIMD_WIDTH == 2 && defined(__SSE2__)
  return (vdouble)_mm_sqrt_pd((__m128d)x);
#else
  for (int i = 0; i < simd_width; ++i) x[i] = std::sqrt(x[i]);
  return x;
#endif
}

}  // namespace
}  // namespace adsx
