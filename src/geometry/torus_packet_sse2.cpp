// The sse2 variant of the torus packet (2 doubles per vector); CMake compiles this
// file with that instruction set, and torus_packet.cpp calls it only on a CPU that has it.
#define ADSX_PACKET_NAMESPACE packet_sse2
#define ADSX_PACKET_WIDTH 2
#include "geometry/torus_packet_impl.h"
