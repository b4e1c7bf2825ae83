#pragma once
// Test-only __float128 oracle for ray/torus roots. The double ray is taken as exact;
// the origin is moved to the ray point nearest the centre in quad precision, the
// quartic coefficients are formed in quad, and all real roots are isolated between
// critical points (roots of f', themselves isolated between the roots of f'') and
// refined by safeguarded Newton/bisection to ~1e-30·S. Independent of the solver under
// test (no shared code). Conventions as geometry/torus.h: axis +y, t in units of |dir|.

#include <quadmath.h>

#include <algorithm>

namespace adsx::oracle {

using quad = __float128;

inline quad qabs(quad x) { return x < 0 ? -x : x; }

// p(x) = x^4 + a3 x^3 + a2 x^2 + a1 x + a0 and its derivatives.
struct Quartic {
  quad a3, a2, a1, a0;
  quad f(quad x) const { return (((x + a3) * x + a2) * x + a1) * x + a0; }
  quad d1(quad x) const { return ((4 * x + 3 * a3) * x + 2 * a2) * x + a1; }
  quad d2(quad x) const { return (12 * x + 6 * a3) * x + 2 * a2; }
};

// Root of g in (a, b) where g(a), g(b) differ in sign; dg its derivative.
template <class G, class DG>
quad bracketed(G g, DG dg, quad a, quad b, quad ga) {
  const quad tol = quad(1e-31);  // x is in units of S: 1e-31·S, beyond the 1e-30 target
  const bool a_pos = ga > 0;
  quad x = (a + b) / 2;
  for (int it = 0; it < 400; ++it) {
    const quad gx = g(x);
    if (gx == 0) return x;
    if ((gx > 0) == a_pos) a = x; else b = x;
    if (b - a <= tol) return (a + b) / 2;
    const quad d = dg(x);
    quad xn = d != 0 ? x - gx / d : (a + b) / 2;
    if (!(xn > a && xn < b)) xn = (a + b) / 2;
    if (qabs(xn - x) <= tol) return xn;
    x = xn;
  }
  return x;
}

// Roots of g in (lo, hi) given sorted split points inside it where g is monotone
// between consecutive ones.
template <class G, class DG>
int roots_on_pieces(G g, DG dg, const quad* pts, int np, quad* out) {
  int n = 0;
  quad ga = g(pts[0]);
  for (int i = 0; i + 1 < np; ++i) {
    const quad gb = g(pts[i + 1]);
    if ((ga > 0) != (gb > 0)) out[n++] = bracketed(g, dg, pts[i], pts[i + 1], ga);
    ga = gb;
  }
  return n;
}

// All real roots t (ascending) of the torus quartic on the double ray o + t·d, R, r;
// returns the count (0..4). A root is reported where f changes sign.
inline int torus_roots_quad(double R_d, double r_d, const double o_d[3], const double d_d[3],
                            quad roots[4]) {
  const quad R = R_d, r = r_d, S = R + r;
  const quad o[3] = {o_d[0], o_d[1], o_d[2]}, d[3] = {d_d[0], d_d[1], d_d[2]};
  const quad dd = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
  const quad s = -(o[0] * d[0] + o[1] * d[1] + o[2] * d[2]) / dd;
  quad pc[3];
  for (int i = 0; i < 3; ++i) pc[i] = o[i] + s * d[i];
  // t = s + lambda·x, x in units of S along the unit direction.
  const quad lambda = S / sqrtq(dd);
  quad u[3];
  for (int i = 0; i < 3; ++i) u[i] = d[i] * lambda / S;  // unit vector
  // Scaled point P(x) = pc/S + x·u, radii / S.
  quad P[3];
  for (int i = 0; i < 3; ++i) P[i] = pc[i] / S;
  const quad Rs = R / S, rs = r / S;
  const quad B1 = P[0] * u[0] + P[1] * u[1] + P[2] * u[2];
  const quad C0 = P[0] * P[0] + P[1] * P[1] + P[2] * P[2];
  const quad k = C0 + Rs * Rs - rs * rs;
  const quad a = u[0] * u[0] + u[2] * u[2];
  const quad b = P[0] * u[0] + P[2] * u[2];
  const quad c = P[0] * P[0] + P[2] * P[2];
  const quad A2 = u[0] * u[0] + u[1] * u[1] + u[2] * u[2];  // 1 up to quad rounding
  const quad R2 = Rs * Rs;
  // f = (A2 x² + 2 B1 x + k)² − 4R²(a x² + 2 b x + c), made monic.
  const quad c4 = A2 * A2;
  Quartic q;
  q.a3 = 4 * A2 * B1 / c4;
  q.a2 = (2 * A2 * k + 4 * B1 * B1 - 4 * R2 * a) / c4;
  q.a1 = (4 * B1 * k - 8 * R2 * b) / c4;
  q.a0 = (k * k - 4 * R2 * c) / c4;

  // Every root lies in the bounding sphere |P| <= 1.
  const quad disc = B1 * B1 - A2 * (C0 - 1);
  if (disc < 0) return 0;
  const quad h = sqrtq(disc);
  const quad pad = quad(1e-25);  // rounding of the bound is ~1e-34; torus points lie inside
  const quad lo = (-B1 - h) / A2 - pad, hi = (-B1 + h) / A2 + pad;

  // Inflection points split f' into monotone pieces; its roots split f.
  quad pts1[4];
  int n1 = 0;
  pts1[n1++] = lo;
  const quad a2q = 12, b2q = 6 * q.a3, c2q = 2 * q.a2;
  const quad disc2 = b2q * b2q - 4 * a2q * c2q;
  if (disc2 > 0) {
    const quad sq = sqrtq(disc2);
    const quad w1 = (-b2q - sq) / (2 * a2q), w2 = (-b2q + sq) / (2 * a2q);
    if (w1 > lo && w1 < hi) pts1[n1++] = w1;
    if (w2 > lo && w2 < hi) pts1[n1++] = w2;
  }
  pts1[n1++] = hi;
  quad crit[3];
  const int nc = roots_on_pieces([&](quad x) { return q.d1(x); },
                                 [&](quad x) { return q.d2(x); }, pts1, n1, crit);
  quad pts[5];
  int np = 0;
  pts[np++] = lo;
  for (int i = 0; i < nc; ++i) pts[np++] = crit[i];
  pts[np++] = hi;
  quad xs[4];
  const int n = roots_on_pieces([&](quad x) { return q.f(x); },
                                [&](quad x) { return q.d1(x); }, pts, np, xs);
  for (int i = 0; i < n; ++i) roots[i] = s + lambda * xs[i];
  std::sort(roots, roots + n);
  return n;
}

}  // namespace adsx::oracle
