#pragma once
// Private to src/geometry: the closed form of the depressed quartic s⁴ + p s² + q s + c0
// (Descartes' factorisation through the resolvent cubic), written once for the solver's
// scalar types: double (torus.cpp, the robust solver's fast path) and float
// (torus_float.cpp, the precision knob). T's literals are T(·) of the double ones, so
// the double instantiation is the double code.

#include <algorithm>
#include <cmath>

namespace adsx::torus_detail {

// Real roots of x³ + a x² + b x + c (1 or 3), Newton-polished once each.
template <typename T>
int solve_cubic(T a, T b, T c, T x[3]) {
  const T Q = (a * a - T(3.0) * b) / T(9.0);
  const T Rc = (T(2.0) * a * a * a - T(9.0) * a * b + T(27.0) * c) / T(54.0);
  const T Q3 = Q * Q * Q;
  const T shift = a / T(3.0);
  int n;
  if (Rc * Rc < Q3) {
    const T sq = std::sqrt(Q);
    const T theta = std::acos(std::clamp(Rc / (sq * Q), T(-1.0), T(1.0)));
    const T ct = std::cos(theta / T(3.0)), st = std::sin(theta / T(3.0));
    const T half_sqrt3 = T(0.86602540378443864676);
    // cos((θ ± 2π)/3) from cos(θ/3), sin(θ/3).
    x[0] = T(-2.0) * sq * ct - shift;
    x[1] = T(-2.0) * sq * (T(-0.5) * ct - half_sqrt3 * st) - shift;
    x[2] = T(-2.0) * sq * (T(-0.5) * ct + half_sqrt3 * st) - shift;
    n = 3;
  } else {
    const T A = -std::copysign(std::cbrt(std::abs(Rc) + std::sqrt(Rc * Rc - Q3)), Rc);
    const T B = A != T(0.0) ? Q / A : T(0.0);
    x[0] = A + B - shift;
    n = 1;
  }
  for (int i = 0; i < n; ++i) {
    const T v = ((x[i] + a) * x[i] + b) * x[i] + c;
    const T dv = (T(3.0) * x[i] + T(2.0) * a) * x[i] + b;
    if (dv != T(0.0)) {
      const T xn = x[i] - v / dv;
      const T vn = ((xn + a) * xn + b) * xn + c;
      if (std::abs(vn) < std::abs(v)) x[i] = xn;
    }
  }
  return n;
}

// Largest real root of x³ + a x² + b x + c, polished by one more Newton step (two in
// all): the trusted-path checks and the root polish absorb what remains.
template <typename T>
T largest_cubic_root(T a, T b, T c) {
  T x[3];
  const int n = solve_cubic(a, b, c, x);
  T z = x[0];
  for (int i = 1; i < n; ++i) z = std::max(z, x[i]);
  for (int it = 0; it < 1; ++it) {
    const T v = ((z + a) * z + b) * z + c;
    const T dv = (T(3.0) * z + T(2.0) * a) * z + b;
    if (dv == T(0.0)) break;
    const T zn = z - v / dv;
    const T vn = ((zn + a) * zn + b) * zn + c;
    if (!(std::abs(vn) < std::abs(v))) break;
    z = zn;
  }
  return z;
}

// Roots of x² + b x + c appended to out; returns the discriminant b² − 4c.
template <typename T>
T solve_monic_quadratic(T b, T c, T* out, int& n) {
  const T disc = b * b - T(4.0) * c;
  if (disc >= T(0.0)) {
    const T qq = T(-0.5) * (b + std::copysign(std::sqrt(disc), b));
    if (qq != T(0.0)) {
      out[n++] = qq;
      out[n++] = c / qq;
    } else {
      out[n++] = T(0.0);
      out[n++] = T(0.0);
    }
  }
  return disc;
}

// The closed form's roots (unsorted, unpolished) and what judges them: the two
// quadratic factors' discriminants and how well the factors reproduce p, q, c0.
template <typename T>
struct QuarticClosedForm {
  T roots[4];
  int count = 0;
  T disc1 = T(0.0), disc2 = T(0.0), residual = T(0.0);
};

// Descartes: s⁴ + p s² + q s + c0 = (s² + k s + u1)(s² − k s + u2), k² = z the largest
// root of the resolvent z³ + 2p z² + (p² − 4c0) z − q².
template <typename T>
QuarticClosedForm<T> quartic_closed_form(T p, T q, T c0) {
  QuarticClosedForm<T> cf;
  T z = largest_cubic_root(T(2.0) * p, p * p - T(4.0) * c0, -q * q);
  if (z <= T(0.0) && q != T(0.0) && p * p - T(4.0) * c0 > T(0.0)) {
    // The resolvent is negative at 0, so its largest root is positive; restart from
    // the first-order estimate when the closed form rounded it away.
    z = q * q / (p * p - T(4.0) * c0);
    for (int it = 0; it < 3; ++it) {
      const T v = ((z + T(2.0) * p) * z + p * p - T(4.0) * c0) * z - q * q;
      const T dv = (T(3.0) * z + T(4.0) * p) * z + p * p - T(4.0) * c0;
      if (dv == T(0.0)) break;
      z -= v / dv;
    }
  }
  z = std::max(z, T(0.0));
  T k = std::sqrt(z), u1, u2;
  if (k > T(0.0)) {
    const T w = q / k;
    u1 = T(0.5) * (p + z - w);
    u2 = T(0.5) * (p + z + w);
  } else {
    const T disc = std::max(p * p - T(4.0) * c0, T(0.0));
    u1 = T(0.5) * (p + std::copysign(std::sqrt(disc), p));
    u2 = T(0.0);
  }
  // The smaller constant term from the product u1·u2 = c0 avoids its cancellation.
  if (std::abs(u1) >= std::abs(u2)) {
    if (u1 != T(0.0)) u2 = c0 / u1;
  } else {
    u1 = c0 / u2;
  }
  cf.disc1 = solve_monic_quadratic(k, u1, cf.roots, cf.count);
  cf.disc2 = solve_monic_quadratic(-k, u2, cf.roots, cf.count);
  cf.residual = std::max({std::abs(u1 + u2 - z - p), std::abs(k * (u2 - u1) - q), std::abs(u1 * u2 - c0)});
  return cf;
}

}  // namespace adsx::torus_detail
