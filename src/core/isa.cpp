// Which instruction sets this binary and CPU run (isa.h).

#include "core/isa.h"

namespace adsx {

const char* isa_name(Isa isa) {
  switch (isa) {
    case Isa::avx512: return "avx512";
    case Isa::avx2: return "avx2";
    case Isa::baseline: break;
  }
#if defined(__SSE2__)
  return "sse2";
#else
  return "generic";
#endif
}

bool isa_runs_here(Isa isa) {
#if defined(__x86_64__) && defined(ADSX_BUILD_AVX_VARIANTS)
  if (isa == Isa::avx512) return __builtin_cpu_supports("avx512f");
  if (isa == Isa::avx2) return __builtin_cpu_supports("avx2");
#endif
  return isa == Isa::baseline;
}

}  // namespace adsx
