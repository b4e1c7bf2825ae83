#pragma once
// The coherent path of intersect_torus_near, and the any-hit query, for a packet of 16
// rays at once, in SIMD (several vectors per packet, so that their dependent chains
// overlap).
// Conventions: as torus.h — object space, dir of any length, t in units of |dir|,
// double throughout, nothing allocates or throws. Arrays are structure-of-arrays, one
// slot per lane. Lanes not in `active` are computed on with the others (so fill them,
// e.g. value-initialise the packet) but their answers are never written.
// Contract: for every active lane the answer (hit, t, and whether the coherent path
// answered) is bit for bit that of intersect_torus_near(torus, ray, t_min, t_max[i],
// t_hint[i]). The packet code repeats the scalar operations in the same order without
// FMA contraction, so every variant agrees with the scalar code on every machine;
// lanes the coherent path cannot certify are answered by the scalar robust solver.

#include "geometry/torus.h"

#include <string>
#include <vector>

namespace adsx {

constexpr int torus_packet_lanes = 16;

struct TorusRayPacket {
  double origin[3][torus_packet_lanes];  // [axis][lane]
  double dir[3][torus_packet_lanes];
  double t_max[torus_packet_lanes];
  double t_hint[torus_packet_lanes];     // a nearby ray's hit; NaN: none (robust solver)
  unsigned active = 0;                   // bit i: lane i is asked
};

struct TorusPacketResult {
  double t[torus_packet_lanes];  // the first root, for lanes in `hit`
  unsigned hit = 0;
  unsigned coherent = 0;         // lanes the coherent path answered (TorusSolveInfo::used_hint)
};

void intersect_torus_near_packet(const Torus& torus, const TorusRayPacket& packet, double t_min,
                                 TorusPacketResult& result);

// The any-hit query (torus_occludes) for a packet, the shadow rays of several points:
// bit i is set when active lane i has a root in (t_min, t_max[i]). t_hint is not read.
// Bit for bit torus_occludes's answers: the variant's miss and hit certificates settle
// most lanes, torus_occludes the rest.
unsigned torus_occludes_packet(const Torus& torus, const TorusRayPacket& packet, double t_min);

// The implementations this build and this CPU can run, widest first ("avx512": 8
// lanes, "avx2": 4, "sse2": 2 — named "generic" off x86, where it is plain GCC vectors —
// then "scalar", the loop over intersect_torus_near or torus_occludes).
// intersect_torus_near_packet and torus_occludes_packet above use the first.
std::vector<std::string> torus_packet_variants();

using TorusPacketFunction = void (*)(const Torus&, const TorusRayPacket&, double,
                                     TorusPacketResult&);
using TorusOccludesPacketFunction = unsigned (*)(const Torus&, const TorusRayPacket&, double);
// The named variant, or null when this build or CPU cannot run it (tests, benchmarks).
TorusPacketFunction torus_packet_function(const std::string& variant);
TorusOccludesPacketFunction torus_occludes_packet_function(const std::string& variant);

}  // namespace adsx
