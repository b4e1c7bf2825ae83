#pragma once
// Private to src/geometry: the tolerances of the torus solver, shared by the scalar
// solver (torus.cpp) and the packet path (torus_packet_impl.h), which must take the
// same decisions bit for bit. Lengths are in the solver's scaled units (S = R + r).

#include "geometry/torus_packet.h"

#include <cmath>

// The frame's functions are inlined into every caller: each packet variant's copy keeps
// its own instruction set, and a packet's vectors stay in registers.
#define ADSX_FRAME_INLINE __attribute__((always_inline)) inline

namespace adsx::torus_detail {

// Slack added to the sphere/slab search interval (scaled units). The torus lies inside
// both bounds exactly; rounding of the bound itself is ~1e-16, so 1e-12 never cuts a
// root and only lengthens the interval negligibly.
constexpr double bound_pad = 1e-12;
// A quadratic factor whose discriminant is below this (scaled units, i.e. its two roots
// closer than ~3e-5·S or nearly real) is too close to a double root for the closed form
// to decide real vs complex reliably; coefficient errors of ~1e-15 cannot flip a pair
// whose discriminant is 1e-9, so above it the fast path is trusted.
constexpr double trusted_discriminant = 1e-9;
// The Descartes factors must reproduce p, q, c0 to this absolute accuracy (the
// coefficients are O(1)); a worse factorisation means the resolvent root was poor.
constexpr double trusted_factor_residual = 1e-10;
// Newton stops when a step is below this (scaled units): ~4 ulp of values near 1, i.e.
// depth accurate to ~1e-15·S, far below the 1e-9·S acceptance bar.
constexpr double newton_tolerance = 1e-15;
// A polished fast-path root whose last Newton step was larger than this did not
// converge from the closed-form start; the fallback decides instead.
constexpr double trusted_last_step = 1e-10;
// Fast-path roots closer than this (the square root of trusted_discriminant, in scaled
// units) are treated as a possible double root and sent to the fallback.
constexpr double trusted_separation = 3.2e-5;

// Margin (scaled units) around the search interval within which an unpolished
// closed-form root is still polished before it is judged in or out of range.
constexpr double range_margin = 1e-9;

// Certificate of the coherent path (intersect_torus_near). The polynomial f is computed
// to ~1e-15 (scaled units, O(1) coefficients); 1e-13 bounds that with a 100x margin.
// A deflated factor g <= -gamma on [lo, s*] gives f >= gamma·(s* − s) − error, so a
// root the rounding could hide lies within error/gamma of s*; with gamma = 1e-3 that
// is 1e-10, ten times below the 1e-9 depth bar, where it is the same root.
constexpr double certificate_f_error = 1e-13;
constexpr double certificate_root_slack = 1e-10;
// Bernstein bounds of g are split this many times before the certificate gives up.
constexpr int certificate_splits = 3;
// Newton steps from the hint before the coherent path gives up.
constexpr int hint_newton_steps = 8;

// Miss certificate (the packet path and torus_occludes): f > miss_margin on the search
// interval widened by range_margin means no root the robust solver could return. The
// margin covers the polynomial's error (certificate_f_error) and the rounding of its
// Bernstein coefficients (|b| <= ~50, four de Casteljau levels: ~2e-14) ten times over;
// and since |f''| = O(10), no point of the interval can pass Newton's trusted_last_step
// test either (that would put f below the margin within 1e-10 of it).
constexpr double miss_margin = 1e-12;
// Bernstein bounds of the quartic are split this many times before giving up.
constexpr int miss_splits = 4;
// Hit certificate (the any-hit queries): f above miss_margin at one of hit_samples
// evenly spread points and below −miss_margin at another puts a root between them;
// miss_margin is ten times the polynomial's error, so both signs are f's own. The
// points keep hit_guard (scaled units) inside the search interval: the root is then
// 1e-6·S inside (t_min, t_max), where no rounding of t or of the interval's ends
// (~1e-16·|t|) can move it out. 17 points, 16 intervals: a straight crossing of a
// tube of r/S = 0.2 is sampled several times inside; grazing rays are left to the
// solver.
constexpr int hit_samples = 17;
constexpr double hit_guard = 1e-6;

// Exact product and sum (Dekker/Knuth) so that pc = o + t·d has only a final rounding.
// Dekker's split rather than std::fma: without -mfma, fma is a library call. T is
// double, or a vector of doubles in the packet variants (the same operations per lane).
// Internal linkage: each variant's copy keeps its own instruction set (see
// torus_packet_impl.h on inline functions shared between translation units).
namespace {
template <typename T>
inline void split(T a, T& hi, T& lo) {
  const T c = 134217729.0 * a;  // 2^27 + 1
  hi = c - (c - a);
  lo = a - hi;
}
template <typename T>
inline void two_prod(T a, T b, T& hi, T& lo) {
  hi = a * b;
  T ah, al, bh, bl;
  split(a, ah, al);
  split(b, bh, bl);
  lo = ((ah * bh - hi) + ah * bl + al * bh) + al * bl;
}
template <typename T>
inline void two_sum(T a, T b, T& s, T& e) {
  s = a + b;
  const T bb = s - a;
  e = (a - (s - bb)) + (b - bb);
}

// The per-torus scalars of the frame, for the scalar solver and every packet alike.
struct TorusScalars {
  double S, inv_S, R, r, R2_minus_r2, B, hole2, sphere_pad, slab_limit;
  double two_R, r2, R2, p_R2_4, q_R2_8;
  bool has_hole;
};

// False for a torus no ray can hit (the radii negative, both zero or NaN).
inline bool solvable(const Torus& torus) {
  const double R = torus.major_radius, r = torus.minor_radius;
  return R + r > 0.0 && r >= 0.0 && R >= 0.0;
}

inline TorusScalars torus_scalars(const Torus& torus) {
  TorusScalars k;
  const double R = torus.major_radius, r = torus.minor_radius;
  k.S = R + r;
  k.inv_S = 1.0 / k.S;
  k.R = R * k.inv_S;
  k.r = r * k.inv_S;
  k.R2_minus_r2 = (k.R - k.r) * (k.R + k.r);  // exact for a horn torus
  k.B = k.R + k.r;                             // bounding sphere radius (1 up to rounding)
  k.has_hole = k.R > k.r;
  // The margin 1e-12 is far above the ~1e-16 rounding of ρ² (the hole test).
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

// A ray's local frame (T = double, or one vector of a packet's lanes): origin moved to
// pc, the point closest to the torus centre, lengths divided by S, so the quartic is
// already depressed.
template <typename T>
struct FrameLanes {
  T pcx, pcy, pcz;  // closest point to the centre, divided by S
  T ux, uy, uz;     // unit direction
  T t_c;            // ray parameter of pc
  T t_per_s;        // ray-parameter units per scaled unit, S / |dir|
  T lo, hi;         // search interval in s
  T p, q, c0;       // depressed quartic s^4 + p s^2 + q s + c0
};

// The lane operations the frame and the certificates need. Lanes supplies not_(mask),
// any(mask), max, min, abs, sqrt and select(mask, a, b), and `scalar`: true for one
// double, where a branch is cheaper than computing both sides and where a rejected ray
// returns at once (a packet's lanes all run to the end). Both forms give each lane the
// same value bit for bit.
struct ScalarLanes {
  static constexpr bool scalar = true;
  static bool not_(bool m) { return !m; }
  static bool any(bool m) { return m; }
  static double max(double a, double b) { return a < b ? b : a; }
  static double min(double a, double b) { return b < a ? b : a; }
  static double abs(double x) { return std::fabs(x); }
  static double sqrt(double x) { return std::sqrt(x); }
  static double select(bool m, double a, double b) { return m ? a : b; }
};

// f at s from the point p(s) in the factored form F1·F2, F1 = (ρ−R)² + y² − r² (the
// tube), F2 = (ρ+R)² + y² − r² (positive unless the torus is a spindle). Near the tube
// F1 has absolute error ~1e-16·r·S instead of the polynomial's ~1e-16·S⁴. Near the axis
// (horn and spindle cusps) (ρ∓R)² − r² would cancel; there the equivalent
// ρ(ρ ∓ 2R) + y² + (R−r)(R+r) keeps every term small.
template <typename T, typename Mask, typename Lanes>
ADSX_FRAME_INLINE T geometric_f(const TorusScalars& k, const FrameLanes<T>& fr, T s) {
  const T px = fr.pcx + s * fr.ux, py = fr.pcy + s * fr.uy, pz = fr.pcz + s * fr.uz;
  const T rho = Lanes::sqrt(px * px + pz * pz);
  const T y2 = py * py;
  const auto near_axis = [&]() __attribute__((always_inline)) {
    const T c = y2 + k.R2_minus_r2;
    return (rho * (rho - k.two_R) + c) * (rho * (rho + k.two_R) + c);
  };
  const auto tube = [&]() __attribute__((always_inline)) {
    const T a = rho - k.R, b = rho + k.R;
    return (a * a + y2 - k.r2) * (b * b + y2 - k.r2);
  };
  const Mask axis = static_cast<Mask>(rho < 0.5 * k.R);
  if constexpr (Lanes::scalar) {
    return axis ? near_axis() : tube();
  } else {
    return Lanes::select(axis, near_axis(), tube());
  }
}

template <typename T>
ADSX_FRAME_INLINE T poly_df(const FrameLanes<T>& fr, T s) {
  return (4.0 * s * s + 2.0 * fr.p) * s + fr.q;
}

// One Newton step on the geometric f (the derivative from the polynomial, whose relative
// error only slows convergence) for the lanes still `running`: a lane whose f is 0, or
// whose step is below trusted_last_step, moves to `converged`; one on a flat f (f' = 0)
// stops unconverged. s changes only in the lanes that step.
template <typename T, typename Mask, typename Lanes>
ADSX_FRAME_INLINE void newton_step(const TorusScalars& k, const FrameLanes<T>& fr, T& s, Mask& running,
                                   Mask& converged) {
  const T fs = geometric_f<T, Mask, Lanes>(k, fr, s);
  const Mask zero_f = running & static_cast<Mask>(fs == 0.0);
  converged |= zero_f;
  running &= Lanes::not_(zero_f);
  const T df = poly_df(fr, s);
  running &= Lanes::not_(static_cast<Mask>(df == 0.0));
  const T step = fs / df;
  s = Lanes::select(running, s - step, s);
  // Newton converges quadratically at a simple root: after a step this small the
  // remaining error is ~step², far below newton_tolerance.
  const Mask small = running & static_cast<Mask>(Lanes::abs(step) <= trusted_last_step);
  converged |= small;
  running &= Lanes::not_(small);
}

// Builds the local frame of the ray o + t·d; the lanes it keeps, the others cannot have
// a root in (t_min, t_max). The torus must be solvable(). pc comes from error-free
// products so that it stays on the double ray even for far cameras. Bounds: the sphere
// of radius R + r, the slab |y| <= r and the hole cylinder. Always inline: out of line a
// packet's many vector arguments and results would go through memory.
template <typename T, typename Mask, typename Lanes>
ADSX_FRAME_INLINE Mask make_frame(const TorusScalars& k, const T o[3], const T d[3], double t_min,
                                  T t_max, FrameLanes<T>& fr) {
  const T d2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
  Mask keep = static_cast<Mask>(d2 > 0.0);
  if constexpr (Lanes::scalar) if (!keep) return keep;
  fr.t_c = -(o[0] * d[0] + o[1] * d[1] + o[2] * d[2]) / d2;
  // Cheap sphere rejection with the plainly rounded pc, whose error is at most ~4ε|o|
  // per component; the margin 1e-14·|o|·|pc| covers the resulting error in |pc|².
  {
    const T px = o[0] + fr.t_c * d[0], py = o[1] + fr.t_c * d[1], pz = o[2] + fr.t_c * d[2];
    const T m_plain = px * px + py * py + pz * pz;
    const T oo = o[0] * o[0] + o[1] * o[1] + o[2] * o[2];
    const T margin = 1e-14 * Lanes::sqrt(oo * m_plain) + k.sphere_pad;
    keep &= static_cast<Mask>(m_plain - k.S * k.S <= margin);  // also rejects NaN
    if constexpr (Lanes::scalar) if (!keep) return keep;
  }
  T pc[3];
  for (int i = 0; i < 3; ++i) {
    T hi, lo, sum, err;
    two_prod(fr.t_c, d[i], hi, lo);
    two_sum(o[i], hi, sum, err);
    pc[i] = sum + (err + lo);
  }
  const T len = Lanes::sqrt(d2);
  const T inv_len = 1.0 / len;
  fr.ux = d[0] * inv_len;
  fr.uy = d[1] * inv_len;
  fr.uz = d[2] * inv_len;
  fr.pcx = pc[0] * k.inv_S;
  fr.pcy = pc[1] * k.inv_S;
  fr.pcz = pc[2] * k.inv_S;
  fr.t_per_s = k.S / len;

  // Bounding sphere.
  const T m = fr.pcx * fr.pcx + fr.pcy * fr.pcy + fr.pcz * fr.pcz;
  const T h2 = k.B * k.B - m;
  keep &= static_cast<Mask>(h2 > -bound_pad);  // also rejects NaN
  if constexpr (Lanes::scalar) if (!keep) return keep;
  const T h = Lanes::sqrt(Lanes::max(h2, T{} + 0.0));
  T lo = -h - bound_pad, hi = h + bound_pad;
  // Slab |y| <= r; a direction in the plane y = 0 keeps the sphere's interval or misses.
  {
    const Mask slanted = static_cast<Mask>(fr.uy != 0.0);
    const T inv_uy = 1.0 / fr.uy;
    const T a = (-k.r - fr.pcy) * inv_uy, b = (k.r - fr.pcy) * inv_uy;
    const Mask swap = static_cast<Mask>(a > b);
    const T first = Lanes::select(swap, b, a), second = Lanes::select(swap, a, b);
    lo = Lanes::select(slanted, Lanes::max(lo, first - bound_pad), lo);
    hi = Lanes::select(slanted, Lanes::min(hi, second + bound_pad), hi);
    keep &= slanted | Lanes::not_(static_cast<Mask>(Lanes::abs(fr.pcy) > k.slab_limit));
  }
  // The caller's range; (t − t_c) is exact enough: its rounding is ~1e-16·t.
  const T s_per_t = len * k.inv_S;
  lo = Lanes::max(lo, (t_min - fr.t_c) * s_per_t);
  hi = Lanes::min(hi, (t_max - fr.t_c) * s_per_t);
  keep &= static_cast<Mask>(lo < hi);
  if constexpr (Lanes::scalar) if (!keep) return keep;
  // Hole: ρ² is convex along the ray, so both ends inside ρ < R − r means the whole
  // segment is.
  if (k.has_hole) {
    const T ax = fr.pcx + lo * fr.ux, az = fr.pcz + lo * fr.uz;
    const T bx = fr.pcx + hi * fr.ux, bz = fr.pcz + hi * fr.uz;
    keep &= Lanes::not_(static_cast<Mask>(ax * ax + az * az < k.hole2) &
                        static_cast<Mask>(bx * bx + bz * bz < k.hole2));
  }
  fr.lo = lo;
  fr.hi = hi;
  // Depressed quartic (pc·u = 0): p = 2(m − R² − r²) + 4R²u_y², q = 8R² y_c u_y,
  // c0 = f(pc) in the factored form.
  fr.p = 2.0 * (m - k.R2 - k.r2) + k.p_R2_4 * fr.uy * fr.uy;
  fr.q = k.q_R2_8 * fr.pcy * fr.uy;
  fr.c0 = geometric_f<T, Mask, Lanes>(k, fr, T{} + 0.0);
  return keep;
}

// The coherent path's certificate data for a root s of s⁴ + p s² + q s + c0 searched
// from lo: f = (x − s)·g + rem with g = x³ + b2 x² + b1 x + b0, g on [lo, s] in the
// Bernstein basis (beta), and the bound gamma that g must keep from 0. abs is |·| for T.
template <typename T, typename Abs>
inline void deflated_bernstein(T p, T q, T c0, T lo, T s, Abs abs, T beta[4], T& gamma) {
  const T b2 = s, b1 = p + s * b2, b0 = q + s * b1;
  const T rem = c0 + s * b0;
  gamma = (certificate_f_error + abs(rem)) / certificate_root_slack;
  // g on [a, s] in powers of w = (x − a)/h, then in the Bernstein basis.
  const T a = lo, h = s - a;
  const T g0 = ((a + b2) * a + b1) * a + b0;
  const T g1 = ((3.0 * a + 2.0 * b2) * a + b1) * h;
  const T g2 = (3.0 * a + b2) * h * h;
  const T g3 = h * h * h;
  beta[0] = g0;
  beta[1] = g0 + g1 / 3.0;
  beta[2] = g0 + (2.0 * g1 + g2) / 3.0;
  beta[3] = g0 + g1 + g2 + g3;
}

// The miss certificate's quartic s⁴ + p s² + q s + c0 on [a, a + h] in the Bernstein
// basis (degree 4): its Taylor coefficients at a in powers of w = (s − a)/h, then the
// change of basis. Shared by the scalar any-hit query and the packet path.
template <typename T>
inline void quartic_bernstein(T p, T q, T c0, T a, T h, T beta[5]) {
  const T a2 = a * a;
  const T t0 = (a2 + p) * a2 + q * a + c0;
  const T t1 = ((4.0 * a2 + 2.0 * p) * a + q) * h;
  const T t2 = (6.0 * a2 + p) * (h * h);
  const T t3 = 4.0 * a * (h * h * h);
  const T t4 = (h * h) * (h * h);
  beta[0] = t0;
  beta[1] = t0 + 0.25 * t1;
  beta[2] = t0 + 0.5 * t1 + t2 / 6.0;
  beta[3] = t0 + 0.75 * t1 + 0.5 * t2 + 0.25 * t3;
  beta[4] = t0 + t1 + t2 + t3 + t4;
}

// The hit certificate's test on [a, b] (a < b): true where one of the hit_samples
// values of s⁴ + p s² + q s + c0 exceeds miss_margin and another is below −miss_margin.
// Shared by the scalar any-hit query and the packet path; Mask is bool there, the
// lane mask here (a comparison of T, cast). The samples stop once every lane of `need`
// has both signs: a lane's answer can only turn true, so the lanes of `need` get the
// answer of all the samples (the others are the caller's to ignore).
template <typename T, typename Mask, typename Lanes>
inline Mask quartic_changes_sign(T p, T q, T c0, T a, T b, Mask need) {
  Mask above{}, below{};
  const T step = (b - a) / double(hit_samples - 1);
  for (int k = 0; k < hit_samples; ++k) {
    const T s = k + 1 == hit_samples ? b : a + double(k) * step;
    const T s2 = s * s;
    const T f = (s2 + p) * s2 + q * s + c0;
    above |= static_cast<Mask>(f > miss_margin);
    below |= static_cast<Mask>(f < -miss_margin);
    if (!Lanes::any(need & Lanes::not_(above & below))) break;
  }
  return above & below;
}

// The Bernstein certificates, one source for the scalar solver and the packet path:
// T is double with Mask bool (Lanes = ScalarLanes), or a packet's vector with its lane
// mask (torus_packet_impl.h's PacketLanes). Both halves of a split are decided for
// every lane, and the split runs while any lane still needs it, so the answer per lane
// is the scalar one.

// Mask is bool for the scalar code and a lane mask for packets: one source, so `&` and
// `|` are meant on bools too (both halves are decided in a packet, so in scalar too).
#ifdef __clang__
#pragma clang diagnostic push
#pragma clang diagnostic ignored "-Wbitwise-instead-of-logical"
#endif

// True where the quartic with Bernstein coefficients beta (degree 4) on an interval
// exceeds margin on all of it: the ends are values, the hull bounds the rest; else both
// halves (de Casteljau at w = 1/2), up to `splits` times.
template <typename T, typename Mask, typename Lanes>
inline Mask bernstein_above(const T beta[5], double margin, int splits) {
  const Mask ends = static_cast<Mask>(beta[0] > margin) & static_cast<Mask>(beta[4] > margin);
  const Mask hull = static_cast<Mask>(beta[1] > margin) & static_cast<Mask>(beta[2] > margin) &
                    static_cast<Mask>(beta[3] > margin);
  if (splits == 0 || !Lanes::any(ends & Lanes::not_(hull))) return ends & hull;
  T level[5] = {beta[0], beta[1], beta[2], beta[3], beta[4]};
  T left[5], right[5];
  for (int k = 0; k < 5; ++k) {
    left[k] = level[0];
    right[4 - k] = level[4 - k];
    for (int i = 0; i + k < 4; ++i) level[i] = 0.5 * (level[i] + level[i + 1]);
  }
  return ends & (hull | (bernstein_above<T, Mask, Lanes>(left, margin, splits - 1) &
                         bernstein_above<T, Mask, Lanes>(right, margin, splits - 1)));
}

// True where the cubic with Bernstein coefficients beta on an interval is <= −gamma on
// all of it: every coefficient is (their hull contains the curve), or both halves are.
template <typename T, typename Mask, typename Lanes>
inline Mask bernstein_below(const T beta[4], T gamma, int splits) {
  const T neg_gamma = -gamma;
  // The ends are values of the cubic.
  const Mask ends = Lanes::not_(static_cast<Mask>(beta[0] > neg_gamma)) &
                    Lanes::not_(static_cast<Mask>(beta[3] > neg_gamma));
  const Mask hull = static_cast<Mask>(Lanes::max(beta[1], beta[2]) <= neg_gamma);
  if (splits == 0 || !Lanes::any(ends & Lanes::not_(hull))) return ends & hull;
  const T m01 = 0.5 * (beta[0] + beta[1]), m12 = 0.5 * (beta[1] + beta[2]), m23 = 0.5 * (beta[2] + beta[3]);
  const T m012 = 0.5 * (m01 + m12), m123 = 0.5 * (m12 + m23);
  const T mid = 0.5 * (m012 + m123);
  const T left[4] = {beta[0], m01, m012, mid}, right[4] = {mid, m123, m23, beta[3]};
  return ends & (hull | (bernstein_below<T, Mask, Lanes>(left, gamma, splits - 1) &
                         bernstein_below<T, Mask, Lanes>(right, gamma, splits - 1)));
}

#ifdef __clang__
#pragma clang diagnostic pop
#endif

// The three certificates on a frame's quartic s⁴ + p s² + q s + c0 and its search
// interval [lo, hi] (scaled units), for the scalar Frame and the packets' FrameW alike.

// The miss certificate: f > miss_margin on [lo − range_margin, hi + range_margin], so no
// root the robust solver could return.
template <typename T, typename Mask, typename Lanes>
inline Mask certified_miss_on(T p, T q, T c0, T lo, T hi) {
  const T a = lo - range_margin, h = (hi + range_margin) - a;
  T beta[5];
  quartic_bernstein(p, q, c0, a, h, beta);
  return bernstein_above<T, Mask, Lanes>(beta, miss_margin, miss_splits);
}

// The hit certificate: f changes sign between two points hit_guard inside [lo, hi].
// Lanes outside `need` may answer false (quartic_changes_sign).
template <typename T, typename Mask, typename Lanes>
inline Mask certified_hit_on(T p, T q, T c0, T lo, T hi, Mask need) {
  const T a = lo + hit_guard, b = hi - hit_guard;
  const Mask ordered = static_cast<Mask>(a < b);
  return ordered & quartic_changes_sign<T, Mask, Lanes>(p, q, c0, a, b, need & ordered);
}

// The coherent path's certificate that s is the first root in [lo, s]: with f = (x − s)·g
// + rem, g <= −gamma on [lo, s] after its sign is set by its value at lo (g < 0 there:
// the ray enters the tube; g > 0: it starts inside and leaves).
template <typename T, typename Mask, typename Lanes>
inline Mask first_root_certified_on(T p, T q, T c0, T lo, T s) {
  T beta[4], gamma;
  deflated_bernstein(p, q, c0, lo, s, [](T x) { return Lanes::abs(x); }, beta, gamma);
  const Mask entering = static_cast<Mask>(beta[0] < 0.0);
  T signed_beta[4];
  for (int k = 0; k < 4; ++k) signed_beta[k] = Lanes::select(entering, beta[k], -beta[k]);
  return bernstein_below<T, Mask, Lanes>(signed_beta, gamma, certificate_splits);
}
}  // namespace

// What one packet variant decides (torus_packet_impl.h); torus_packet.cpp answers the
// `undecided` lanes with the scalar query. Lanes in no mask have no root.
struct PacketCertificate {
  double t[torus_packet_lanes];
  unsigned certified = 0;  // the coherent path's root, certified first, is t
  unsigned undecided = 0;  // no certificate settled the lane
  unsigned blocked = 0;    // the any-hit form: a root is certified in (t_min, t_max)
};
using CertifyFunction = void (*)(const Torus&, const TorusRayPacket&, double,
                                 PacketCertificate&);

}  // namespace adsx::torus_detail
