#pragma once
// The instruction sets adsx builds its SIMD variants for (core/simd.h), and whether
// this CPU runs each: the one list that every dispatcher walks, widest first
// (geometry/torus_packet.cpp for the torus packets, render/lane_variants.cpp for the
// render lanes). Every variant gives the same bits; the widest that runs is the fastest
// (docs/performance-log.md measures each). The AVX variants are built on x86-64 only;
// the baseline (SSE2 there, a portable 2-double vector elsewhere) everywhere.

namespace adsx {

enum class Isa { avx512, avx2, baseline };

inline constexpr Isa all_isas[] = {Isa::avx512, Isa::avx2, Isa::baseline};

// "avx512", "avx2", and "sse2" or "generic" for the baseline.
const char* isa_name(Isa isa);
// Built into this binary (CMake compiled its variant files) and run by this CPU.
bool isa_runs_here(Isa isa);

}  // namespace adsx
