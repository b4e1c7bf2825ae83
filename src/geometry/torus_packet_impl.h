// Private to src/geometry: the body of intersect_torus_near_packet for one vector width.
// Included once per variant by torus_packet_<isa>.cpp, which defines
//   ADSX_PACKET_NAMESPACE  the variant's namespace (each is compiled with other flags,
//                          so nothing here may be shared between them: no ODR clash),
//   ADSX_SIMD_WIDTH        doubles per vector (8, 4 or 2), for core/simd.h.
// Every function mirrors one of torus.cpp's (named in its comment) operation for
// operation: the same expressions in the same order, a branch replaced by computing
// both sides and selecting per lane. What can be one source already is, templated on
// the lane type in torus_detail.h (the exact products, the Bernstein forms and
// certificates, the hit certificate's samples); keep the rest in step: the packet unit
// tests compare the two bit for bit.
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

// The per-torus scalars of torus.cpp's Frame, computed by the same expressions.
struct TorusScalars {
  double S, inv_S, R, r, R2_minus_r2, B, hole2, sphere_pad, slab_limit;
  double two_R, r2, R2, p_R2_4, q_R2_8;
  bool has_hole;
};

// make_frame's per-lane state (Frame), for W lanes.
struct FrameW {
  vdouble pcx, pcy, pcz, ux, uy, uz;
  vdouble t_c, t_per_s, lo, hi, p, q, c0;
};

// geometric_f.
inline vdouble geometric_f(const TorusScalars& k, const FrameW& fr, vdouble s) {
  const vdouble px = fr.pcx + s * fr.ux, py = fr.pcy + s * fr.uy, pz = fr.pcz + s * fr.uz;
  const vdouble rho = vsqrt(px * px + pz * pz);
  const vdouble y2 = py * py;
  const vdouble c = y2 + k.R2_minus_r2;
  const vdouble near_axis = (rho * (rho - k.two_R) + c) * (rho * (rho + k.two_R) + c);
  const vdouble a = rho - k.R, b = rho + k.R;
  const vdouble tube = (a * a + y2 - k.r2) * (b * b + y2 - k.r2);
  return select(ADSX_CMP(rho < 0.5 * k.R), near_axis, tube);
}

inline vdouble poly_df(const FrameW& fr, vdouble s) { return (4.0 * s * s + 2.0 * fr.p) * s + fr.q; }

// make_frame for W lanes; returns the lanes it keeps (the others cannot have a root).
// Always inline: both certify variants call it, and out of line its many vector
// arguments and results would go through memory.
ADSX_SIMD_INLINE vmask make_frame(const TorusScalars& k, const vdouble o[3], const vdouble d[3],
                                  double t_min, vdouble t_max, FrameW& fr) {
  const vdouble d2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
  vmask keep = ADSX_CMP(d2 > 0.0);
  fr.t_c = -(o[0] * d[0] + o[1] * d[1] + o[2] * d[2]) / d2;
  {
    const vdouble px = o[0] + fr.t_c * d[0], py = o[1] + fr.t_c * d[1], pz = o[2] + fr.t_c * d[2];
    const vdouble m_plain = px * px + py * py + pz * pz;
    const vdouble oo = o[0] * o[0] + o[1] * o[1] + o[2] * o[2];
    const vdouble margin = 1e-14 * vsqrt(oo * m_plain) + k.sphere_pad;
    keep &= ADSX_CMP(m_plain - k.S * k.S <= margin);
  }
  vdouble pc[3];
  for (int i = 0; i < 3; ++i) {
    vdouble hi, lo, sum, err;
    two_prod(fr.t_c, d[i], hi, lo);
    two_sum(o[i], hi, sum, err);
    pc[i] = sum + (err + lo);
  }
  const vdouble len = vsqrt(d2);
  const vdouble inv_len = 1.0 / len;
  fr.ux = d[0] * inv_len;
  fr.uy = d[1] * inv_len;
  fr.uz = d[2] * inv_len;
  fr.pcx = pc[0] * k.inv_S;
  fr.pcy = pc[1] * k.inv_S;
  fr.pcz = pc[2] * k.inv_S;
  fr.t_per_s = k.S / len;

  const vdouble m = fr.pcx * fr.pcx + fr.pcy * fr.pcy + fr.pcz * fr.pcz;
  const vdouble h2 = k.B * k.B - m;
  keep &= ADSX_CMP(h2 > -bound_pad);
  const vdouble h = vsqrt(vmax(h2, splat(0.0)));
  vdouble lo = -h - bound_pad, hi = h + bound_pad;
  // Slab |y| <= r.
  const vmask slanted = ADSX_CMP(fr.uy != 0.0);
  {
    const vdouble inv_uy = 1.0 / fr.uy;
    const vdouble a = (-k.r - fr.pcy) * inv_uy, b = (k.r - fr.pcy) * inv_uy;
    const vmask swap = ADSX_CMP(a > b);
    const vdouble first = select(swap, b, a), second = select(swap, a, b);
    lo = select(slanted, vmax(lo, first - bound_pad), lo);
    hi = select(slanted, vmin(hi, second + bound_pad), hi);
    keep &= slanted | ~ADSX_CMP(vabs(fr.pcy) > k.slab_limit);
  }
  const vdouble s_per_t = len * k.inv_S;
  lo = vmax(lo, (t_min - fr.t_c) * s_per_t);
  hi = vmin(hi, (t_max - fr.t_c) * s_per_t);
  keep &= ADSX_CMP(lo < hi);
  if (k.has_hole) {
    const vdouble ax = fr.pcx + lo * fr.ux, az = fr.pcz + lo * fr.uz;
    const vdouble bx = fr.pcx + hi * fr.ux, bz = fr.pcz + hi * fr.uz;
    keep &= ~(ADSX_CMP(ax * ax + az * az < k.hole2) & ADSX_CMP(bx * bx + bz * bz < k.hole2));
  }
  fr.lo = lo;
  fr.hi = hi;
  fr.p = 2.0 * (m - k.R2 - k.r2) + k.p_R2_4 * fr.uy * fr.uy;
  fr.q = k.q_R2_8 * fr.pcy * fr.uy;
  fr.c0 = geometric_f(k, fr, splat(0.0));
  return keep;
}

constexpr int N = torus_packet_lanes / W;  // vectors per packet

// One vector of a packet (lanes W·h … W·h + W − 1) between its frame and its answer.
struct VectorState {
  FrameW fr;
  vmask framed, hinted;  // lanes asked whose frame may hold a root; those with a hint
  vdouble s;             // the Newton iterate
  vdouble t;             // its depth
};

// polish_root with hint_newton_steps: Newton on the geometric f until a step is below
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
      const vdouble fs = geometric_f(k, v[h].fr, v[h].s);
      const vmask zero_f = running[h] & ADSX_CMP(fs == 0.0);
      converged[h] |= zero_f;
      running[h] &= ~zero_f;
      const vdouble df = poly_df(v[h].fr, v[h].s);
      running[h] &= ~ADSX_CMP(df == 0.0);  // a flat f: the scalar code gives up
      const vdouble step = fs / df;
      v[h].s = select(running[h], v[h].s - step, v[h].s);
      const vmask small = running[h] & ADSX_CMP(vabs(step) <= trusted_last_step);
      converged[h] |= small;
      running[h] &= ~small;
    }
  }
}

// The lane operations of torus_detail.h's Bernstein certificates.
struct PacketLanes {
  static vmask not_(vmask m) { return ~m; }
  static bool any(vmask m) { return adsx::any(m); }
  static vdouble max(vdouble a, vdouble b) { return vmax(a, b); }
  static vdouble abs(vdouble x) { return vabs(x); }
  static vdouble select(vmask m, vdouble a, vdouble b) { return adsx::select(m, a, b); }
};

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

TorusScalars torus_scalars(const Torus& torus) {
  TorusScalars k;
  const double R = torus.major_radius, r = torus.minor_radius;
  k.S = R + r;
  k.inv_S = 1.0 / k.S;
  k.R = R * k.inv_S;
  k.r = r * k.inv_S;
  k.R2_minus_r2 = (k.R - k.r) * (k.R + k.r);
  k.B = k.R + k.r;
  k.has_hole = k.R > k.r;
  k.hole2 = (k.R - k.r) * (k.R - k.r) - bound_pad;
  k.sphere_pad = bound_pad * k.S * k.S;
  k.slab_limit = k.r + bound_pad;
  k.two_R = 2.0 * k.R;
  k.r2 = k.r * k.r;
  k.R2 = k.R * k.R;
  k.p_R2_4 = 4.0 * k.R2;
  k.q_R2_8 = 8.0 * k.R2;
  return k;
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
  v.framed = asked & make_frame(k, o, d, t_min, t_max, v.fr);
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
  const double R = torus.major_radius, r = torus.minor_radius;
  if (!(R + r > 0.0) || !(r >= 0.0) || !(R >= 0.0)) return;  // make_frame's torus check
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
