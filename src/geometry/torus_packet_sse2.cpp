// The 2-lane variant of the torus packet: SSE2 on x86-64, whose baseline it is; on other
// hosts the same GCC vectors in whatever the compiler makes of them ("generic").
#define ADSX_PACKET_NAMESPACE packet_sse2
#define ADSX_SIMD_WIDTH 2
#include "geometry/torus_packet_impl.h"
