#pragma once
// Private to src/geometry: the tolerances of the torus solver, shared by the scalar
// solver (torus.cpp) and the packet path (torus_packet_impl.h), which must take the
// same decisions bit for bit. Lengths are in the solver's scaled units (S = R + r).

#include "geometry/torus_packet.h"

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

// Miss certificate of the packet path: f > miss_margin on the search interval widened
// by range_margin means no root the scalar solver could return. The margin covers the
// polynomial's error (certificate_f_error) and the rounding of its Bernstein
// coefficients (|b| <= ~50, four de Casteljau levels: ~2e-14) ten times over; and
// since |f''| = O(10), no point of the interval can pass Newton's trusted_last_step
// test either (that would put f below the margin within 1e-10 of it).
constexpr double miss_margin = 1e-12;
// Bernstein bounds of the quartic are split this many times before giving up.
constexpr int miss_splits = 4;

// What one packet variant decides (torus_packet_impl.h); torus_packet.cpp answers the
// `undecided` lanes with the scalar query. Lanes in neither mask have no root.
struct PacketCertificate {
  double t[torus_packet_lanes];
  unsigned certified = 0;  // the coherent path's root, certified first, is t
  unsigned undecided = 0;  // neither a certified root nor a certified miss
};
using CertifyFunction = void (*)(const Torus&, const TorusRayPacket&, double,
                                 PacketCertificate&);

}  // namespace adsx::torus_detail
