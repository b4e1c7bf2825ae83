// Private to src/geometry: the body of intersect_torus_near_packet for one vector width.
// Included once per variant by torus_packet_<isa>.cpp, which defines
//   ADSX_PACKET_NAMESPACE  the variant's namespace (each is compiled with other flags,
//                          so nothing here may be shared between them: no ODR clash),
//   ADSX_SIMD_WIDTH        doubles per vector (8, 4 or 2), for core/simd.h.
// The frame (make_frame, geometric_f) and the certificates are torus.cpp's own source,
// templated on the lane type in torus_detail.h; what is left here is the packet's
// schedule: the hinted Newton rounds of polish_root for all vectors in lockstep, the
// range checks, and sorting lanes into answers. Those mirror torus.cpp's functions
// (named in each comment) operation for operation, a branch replaced by computing both
// sides and selecting per lane; the packet unit tests compare the two bit for bit.
// This file calls no inline function shared with other translation units (no glm, no
// std::optional): such a function could be emitted here with this variant's
// instruction set and chosen by the linker for the whole program.

#include "core/simd.h"
#include "geometry/torus_detail.h"
#include "geometry/torus_packet.h"

#include <cmath>

namespace adsx::ADSX_PACKET_NAMESPACE {
namespace {

using namespace torus_detail;

constexpr int W = simd_width;

// The lane operations of torus_detail.h's frame and certificates, for W lanes.
struct PacketLanes {
  static constexpr bool scalar = false;
  static vmask not_(vmask m) { return ~m; }
  static bool any(vmask m) { return adsx::any(m); }
  static vdouble max(vdouble a, vdouble b) { return vmax(a, b); }
  static vdouble min(vdouble a, vdouble b) { return vmin(a, b); }
  static vdouble abs(vdouble x) { return vabs(x); }
  static vdouble sqrt(vdouble x) { return vsqrt(x); }
  static vdouble select(vmask m, vdouble a, vdouble b) { return adsx::select(m, a, b); }
};

using FrameW = FrameLanes<vdouble>;

constexpr int N = torus_packet_lanes / W;  // vectors per packet

// One vector of a packet (lanes W·h … W·h + W − 1) between its frame and its answer.
struct VectorState {
  FrameW fr;
  vmask framed, hinted;  // lanes asked whose frame may hold a root; those with a hint
  vdouble s;             // the Newton iterate
  vdouble t;             // its depth
};

// polish_root with hint_newton_steps: torus_detail.h's newton_step until a step is below
// trusted_last_step, for the N vectors of a packet in lockstep, so that their chains of
// dependent square roots and divisions overlap (one vector's chain alone leaves the
// units idle). Returns in converged the lanes that converged; s moves only while a lane
// runs, so the extra rounds a lane sits out while others run change nothing.
void polish_roots(const TorusScalars& k, VectorState v[N], vmask running[N], vmask converged[N]) {
  for (int h = 0; h < N; ++h) converged[h] = vmask{};
  for (int it = 0; it < hint_newton_steps; ++it) {
    vmask still = vmask{};
    for (int h = 0; h < N; ++h) still |= running[h];
    if (!any(still)) return;
    for (int h = 0; h < N; ++h) {
      if (!any(running[h])) continue;
      torus_detail::newton_step<vdouble, vmask, PacketLanes>(k, v[h].fr, v[h].s, running[h], converged[h]);
    }
  }
}

// first_root_certified.
vmask first_root_certified(const FrameW& fr, vdouble s) {
  return first_root_certified_on<vdouble, vmask, PacketLanes>(fr.p, fr.q, fr.c0, fr.lo, s);
}

// certified_miss.
vmask certified_miss(const FrameW& fr) {
  return certified_miss_on<vdouble, vmask, PacketLanes>(fr.p, fr.q, fr.c0, fr.lo, fr.hi);
}

// certified_hit, for the lanes of `need` (the others may answer false).
vmask certified_hit(const FrameW& fr, vmask need) {
  return certified_hit_on<vdouble, vmask, PacketLanes>(fr.p, fr.q, fr.c0, fr.lo, fr.hi, need);
}

// make_frame for one vector, then hinted_first_root's start (its Newton rounds run for
// all vectors at once, in polish_roots). Without Hinted, no lane has a hint.
template <bool Hinted>
void frame_vector(const TorusScalars& k, const TorusRayPacket& packet, int first, double t_min,
                  VectorState& v) {
  vdouble o[3], d[3];
  for (int axis = 0; axis < 3; ++axis) {
    o[axis] = load(packet.origin[axis] + first);
    d[axis] = load(packet.dir[axis] + first);
  }
  const vdouble t_max = load(packet.t_max + first);
  const vmask asked = mask_from_bits(packet.active >> first);
  v.framed = asked & torus_detail::make_frame<vdouble, vmask, PacketLanes>(k, o, d, t_min, t_max, v.fr);
  if (!Hinted) {
    v.hinted = vmask{};
    v.s = vdouble{};
    return;
  }
  // hinted_first_root, then intersect_torus_near's range check.
  const vdouble s_hint = (load(packet.t_hint + first) - v.fr.t_c) / v.fr.t_per_s;
  v.hinted = v.framed & ADSX_CMP(s_hint == s_hint);  // not NaN
  v.s = vmin(vmax(s_hint, v.fr.lo), v.fr.hi);
}

// After Newton, where the root is certified: in range, first (first_root_certified)
// and with t in (t_min, t_max). Sets v.t.
vmask certified_roots(const TorusRayPacket& packet, int first, double t_min, VectorState& v,
                      vmask certified) {
  const FrameW& fr = v.fr;
  const vdouble t_max = load(packet.t_max + first);
  certified &= ADSX_CMP(v.s > fr.lo) & ADSX_CMP(v.s < fr.hi);
  if (any(certified)) certified &= first_root_certified(fr, v.s);
  v.t = fr.t_c + v.s * fr.t_per_s;
  return certified & ADSX_CMP(v.t > t_min) & ADSX_CMP(v.t < t_max);
}

// The lanes certified get their t; those whose frame or miss certificate rules out a
// root are done; in the any-hit form (no Hinted), so are those the hit certificate
// shows blocked. The rest are undecided.
template <bool Hinted>
void settle_vector(int first, const VectorState& v, vmask certified, PacketCertificate& out) {
  vmask undecided = v.framed & ~certified;
  if (!Hinted && any(undecided)) {
    const vmask blocked = undecided & certified_hit(v.fr, undecided);
    out.blocked |= lane_bits(blocked) << first;
    undecided &= ~blocked;
  }
  if (any(undecided)) undecided &= ~certified_miss(v.fr);
  out.undecided |= lane_bits(undecided) << first;
  const unsigned certified_bits = lane_bits(certified);
  out.certified |= certified_bits << first;
  for (unsigned bits = certified_bits; bits != 0; bits &= bits - 1) {
    const int lane = __builtin_ctz(bits);
    out.t[first + lane] = v.t[lane];
  }
}

// certify_packet, and with Hinted false its any-hit form certify_any_hit: no Newton
// from the hints (t_hint is not read), so no lane gets a t; the hit certificate marks
// the lanes that are blocked.
template <bool Hinted>
void certify(const Torus& torus, const TorusRayPacket& packet, double t_min,
             PacketCertificate& out) {
  out.undecided = 0;
  out.certified = 0;
  out.blocked = 0;
  if (!solvable(torus)) return;
  const TorusScalars k = torus_scalars(torus);
  VectorState v[N];
  vmask running[N], converged[N];
  for (int h = 0; h < N; ++h) {
    if (packet.active & (((1u << W) - 1u) << (W * h))) {
      frame_vector<Hinted>(k, packet, W * h, t_min, v[h]);
    } else {
      v[h] = VectorState{};  // no lane asked: framed and hinted are empty
    }
    running[h] = v[h].hinted;
  }
  if (Hinted) polish_roots(k, v, running, converged);
  // Each step for every vector before the next, as in polish_roots.
  vmask certified[N];
  for (int h = 0; h < N; ++h)
    certified[h] = Hinted && any(v[h].framed)
                       ? certified_roots(packet, W * h, t_min, v[h], converged[h])
                       : vmask{};
  for (int h = 0; h < N; ++h)
    if (any(v[h].framed)) settle_vector<Hinted>(W * h, v[h], certified[h], out);
}
}  // namespace

void certify_packet(const Torus& torus, const TorusRayPacket& packet, double t_min,
                    PacketCertificate& out) {
  certify<true>(torus, packet, t_min, out);
}

void certify_any_hit(const Torus& torus, const TorusRayPacket& packet, double t_min,
                    PacketCertificate& out) {
  certify<false>(torus, packet, t_min, out);
}

}  // namespace adsx::ADSX_PACKET_NAMESPACE
