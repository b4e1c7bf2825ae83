// The avx2 variant of the torus packet (4 doubles per vector); CMake compiles this
// file with that instruction set, and torus_packet.cpp calls it only on a CPU that has it.
#define ADSX_PACKET_NAMESPACE packet_avx2
#define ADSX_SIMD_WIDTH 4
#include "geometry/torus_packet_impl.h"
