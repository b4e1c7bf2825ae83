// Ray/torus intersection. Design (docs/numerics.md has the measurements):
//  1. Local frame: unit direction u, origin moved to pc, the point of the ray closest to
//     the torus centre (computed with error-free products so pc stays on the double
//     ray even for far cameras), lengths divided by S = R + r. In that frame the
//     quartic is already depressed: f(s) = s^4 + p s^2 + q s + c0, |s| <= 1 inside the
//     bounding sphere, every coefficient O(1) at any scale.
//  2. Bounds: sphere, |y| <= r slab and the hole cylinder reject most misses cheaply.
//  3. Fast path: Descartes factorisation into two quadratics, trusted only when the
//     factorisation reproduces the quartic and no root pair is nearly double (a pair
//     that could flip between real and complex under rounding).
//  4. Certifying fallback: the critical points (roots of the cubic f') cut the ray into
//     monotone pieces, f is evaluated in the factored geometric form at the piece ends,
//     and every sign change is solved by safeguarded Newton/bisection. Roots are never
//     lost except inside a sign ambiguity of f itself (~1e-16·S from the surface).
//  Every root is polished against the geometric form of f, which near the surface is
//  far more accurate than the expanded polynomial (thin tori need it).

#include "geometry/torus.h"
#include "geometry/quartic_closed_form.h"
#include "geometry/torus_detail.h"

#include <algorithm>
#include <cmath>

namespace adsx {
namespace {

using namespace torus_detail;

// Insertion sort for at most 4 values (std::sort trips -Warray-bounds on tiny arrays).
inline void sort_small(double* v, int n) {
  for (int i = 1; i < n; ++i)
    for (int j = i; j > 0 && v[j] < v[j - 1]; --j) std::swap(v[j], v[j - 1]);
}

// The scalar frame: torus_detail.h's make_frame for one double, with its torus.
struct Frame : FrameLanes<double> {
  TorusScalars k;
};

inline double geometric_f(const Frame& fr, double s) {
  return torus_detail::geometric_f<double, bool, ScalarLanes>(fr.k, fr, s);
}

inline double poly_f(const Frame& fr, double s) {
  const double s2 = s * s;
  return (s2 + fr.p) * s2 + fr.q * s + fr.c0;
}

// Builds the local frame; false when no root can lie in (t_min, t_max).
bool make_frame(const Torus& torus, const Ray& ray, double t_min, double t_max, Frame& fr) {
  if (!solvable(torus)) return false;
  fr.k = torus_scalars(torus);
  const double o[3] = {ray.origin.x, ray.origin.y, ray.origin.z};
  const double d[3] = {ray.dir.x, ray.dir.y, ray.dir.z};
  return torus_detail::make_frame<double, bool, ScalarLanes>(fr.k, o, d, t_min, t_max, fr);
}

struct ClosedForm {
  double roots[4];
  int count = 0;
  bool trusted = false;  // no nearly double pair and an accurate factorisation
};

// quartic_closed_form.h's Descartes factorisation, trusted when both discriminants
// stand clear of a double root and the factors reproduce the quartic.
ClosedForm closed_form_quartic(double p, double q, double c0) {
  const QuarticClosedForm<double> f = quartic_closed_form(p, q, c0);
  ClosedForm cf;
  std::copy(f.roots, f.roots + f.count, cf.roots);
  cf.count = f.count;
  cf.trusted = std::abs(f.disc1) >= trusted_discriminant && std::abs(f.disc2) >= trusted_discriminant &&
               f.residual <= trusted_factor_residual;
  return cf;
}

// Newton steps (torus_detail.h's newton_step) from s. True when the iteration converged
// within max_steps.
bool polish_root(const Frame& fr, double& s, int max_steps) {
  bool running = true, converged = false;
  for (int it = 0; it < max_steps && running; ++it)
    torus_detail::newton_step<double, bool, ScalarLanes>(fr.k, fr, s, running, converged);
  return converged;
}

// The unique root of f in (a, b), where f(a) and f(b) differ in sign and f is monotone:
// Newton from `start`, replaced by bisection whenever it would leave the bracket.
double bracketed_root(const Frame& fr, double a, double b, double fa, double start) {
  double x = (start > a && start < b) ? start : 0.5 * (a + b);
  const bool a_positive = fa > 0.0;
  for (int it = 0; it < 200; ++it) {
    const double fx = geometric_f(fr, x);
    if (fx == 0.0) return x;
    if ((fx > 0.0) == a_positive) a = x; else b = x;
    const double df = poly_df(fr, x);
    double xn = df != 0.0 ? x - fx / df : 0.5 * (a + b);
    if (!(xn > a && xn < b)) xn = 0.5 * (a + b);
    if (std::abs(xn - x) <= newton_tolerance || b - a <= newton_tolerance) return xn;
    x = xn;
  }
  return x;
}

// Certifying search over [fr.lo, fr.hi]; `hints` are closed-form roots used as starts.
int certified_roots(const Frame& fr, const ClosedForm& hints, int wanted, double out[4]) {
  double pts[5];
  int np = 0;
  pts[np++] = fr.lo;
  double crit[3];
  const int nc = solve_cubic(0.0, 0.5 * fr.p, 0.25 * fr.q, crit);  // f'/4
  sort_small(crit, nc);
  for (int i = 0; i < nc; ++i)
    if (crit[i] > fr.lo && crit[i] < fr.hi) pts[np++] = crit[i];
  pts[np++] = fr.hi;

  int n = 0;
  double fa = geometric_f(fr, pts[0]);
  for (int i = 0; i + 1 < np; ++i) {
    const double fb = geometric_f(fr, pts[i + 1]);
    if ((fa > 0.0) != (fb > 0.0)) {
      double start = 0.5 * (pts[i] + pts[i + 1]);
      for (int k = 0; k < hints.count; ++k)
        if (hints.roots[k] > pts[i] && hints.roots[k] < pts[i + 1]) start = hints.roots[k];
      out[n++] = bracketed_root(fr, pts[i], pts[i + 1], fa, start);
      if (n == wanted) break;
    }
    fa = fb;
  }
  return n;
}

// Converts scaled roots to ray parameters, keeps those in (t_min, t_max), sorts, and
// merges a double root (two equal values) into one.
int finish_roots(const Frame& fr, const double* s, int n, double t_min, double t_max,
                 double roots[4]) {
  double t[4];
  int m = 0;
  for (int i = 0; i < n && m < 4; ++i) {
    const double ti = fr.t_c + s[i] * fr.t_per_s;
    if (ti > t_min && ti < t_max) t[m++] = ti;
  }
  sort_small(t, m);
  int k = 0;
  for (int i = 0; i < m; ++i)
    if (k == 0 || t[i] != roots[k - 1]) roots[k++] = t[i];
  return k;
}

// The robust solver: the fast path when the closed form is trusted, otherwise the
// certifying search. Stops after `wanted` roots in (t_min, t_max), ascending.
int solve_robust(const Frame& fr, ClosedForm& cf, double t_min, double t_max, int wanted,
                 double roots[4], TorusSolveInfo* info) {
  if (cf.trusted) {
    double s[4];
    const int n = cf.count;
    std::copy(cf.roots, cf.roots + n, s);
    sort_small(s, n);
    // Roots of different factors can also be nearly double; such a pair may be a
    // rounding artefact of a complex pair, so the fallback decides.
    for (int i = 0; i + 1 < n && cf.trusted; ++i) cf.trusted = s[i + 1] - s[i] >= trusted_separation;
    int m = 0;
    for (int i = 0; i < n && cf.trusted && m < wanted; ++i) {
      if (s[i] < fr.lo - range_margin || s[i] > fr.hi + range_margin) continue;
      double si = s[i];
      cf.trusted = polish_root(fr, si, 4);
      const double t = fr.t_c + si * fr.t_per_s;
      if (t > t_min && t < t_max && (m == 0 || t > roots[m - 1])) roots[m++] = t;
    }
    if (cf.trusted) return m;
  }
  if (info) info->used_fallback = true;
  double s[4];
  const int n = certified_roots(fr, cf, wanted, s);
  return finish_roots(fr, s, n, t_min, t_max, roots);
}

// No root solve_robust could return (torus_detail.h). The packet path's certified_miss,
// lane by lane.
bool certified_miss(const Frame& fr) {
  return certified_miss_on<double, bool, ScalarLanes>(fr.p, fr.q, fr.c0, fr.lo, fr.hi);
}

// A root solve_robust must return (torus_detail.h). The packet path's certified_hit.
bool certified_hit(const Frame& fr) {
  return certified_hit_on<double, bool, ScalarLanes>(fr.p, fr.q, fr.c0, fr.lo, fr.hi, true);
}

// Is s a root of f with no root of f in [fr.lo, s)? f = (x − s)·g + rem with g the
// deflated cubic; g < 0 on [lo, s] means f > 0 before s and f changes sign at s (the
// ray enters the tube), g > 0 that f < 0 before s (it starts inside and leaves).
bool first_root_certified(const Frame& fr, double s) {
  return first_root_certified_on<double, bool, ScalarLanes>(fr.p, fr.q, fr.c0, fr.lo, s);
}

// The coherent path: Newton from s_hint to a root, certified to be the first in
// [lo, hi]. A hint outside the interval starts at its nearer end: a neighbour's hit
// just before this ray enters the slab |y| <= r (the top of the tube seen at an angle)
// then still leads to this ray's first root. False when there is no hint (NaN) or
// either step fails; the caller then runs the robust solver.
bool hinted_first_root(const Frame& fr, double s_hint, double& s) {
  if (std::isnan(s_hint)) return false;
  s = std::min(std::max(s_hint, fr.lo), fr.hi);
  if (!polish_root(fr, s, hint_newton_steps)) return false;
  return s > fr.lo && s < fr.hi && first_root_certified(fr, s);
}

int solve(const Torus& torus, const Ray& ray, double t_min, double t_max, double roots[4],
          TorusSolver solver, int wanted, TorusSolveInfo* info) {
  if (info) info->used_fallback = false;
  Frame fr;
  if (!make_frame(torus, ray, t_min, t_max, fr)) return 0;
  ClosedForm cf = closed_form_quartic(fr.p, fr.q, fr.c0);
  if (solver == TorusSolver::robust) return solve_robust(fr, cf, t_min, t_max, wanted, roots, info);
  if (solver == TorusSolver::closed_form_newton) {
    // Two polynomial Newton steps per root, each kept only if |f| decreases.
    for (int i = 0; i < cf.count; ++i) {
      double& s = cf.roots[i];
      for (int it = 0; it < 2; ++it) {
        const double df = poly_df(fr, s);
        if (df == 0.0) break;
        const double sn = s - poly_f(fr, s) / df;
        if (!(std::abs(poly_f(fr, sn)) < std::abs(poly_f(fr, s)))) break;
        s = sn;
      }
    }
  }
  return finish_roots(fr, cf.roots, cf.count, t_min, t_max, roots);
}

}  // namespace

int torus_roots(const Torus& torus, const Ray& ray, double t_min, double t_max,
                double roots[4], TorusSolver solver, TorusSolveInfo* info) {
  return solve(torus, ray, t_min, t_max, roots, solver, 4, info);
}

std::optional<double> intersect_torus(const Torus& torus, const Ray& ray, double t_min,
                                      double t_max, TorusSolver solver) {
  double roots[4];
  if (solve(torus, ray, t_min, t_max, roots, solver, 1, nullptr) == 0) return std::nullopt;
  return roots[0];
}

std::optional<double> intersect_torus_near(const Torus& torus, const Ray& ray, double t_min,
                                           double t_max, double t_hint, TorusSolveInfo* info) {
  if (info) *info = TorusSolveInfo{};
  Frame fr;
  if (!make_frame(torus, ray, t_min, t_max, fr)) return std::nullopt;
  double s = 0.0;
  if (hinted_first_root(fr, (t_hint - fr.t_c) / fr.t_per_s, s)) {
    const double t = fr.t_c + s * fr.t_per_s;
    if (t > t_min && t < t_max) {
      if (info) info->used_hint = true;
      return t;
    }
  }
  double roots[4];
  ClosedForm cf = closed_form_quartic(fr.p, fr.q, fr.c0);
  if (solve_robust(fr, cf, t_min, t_max, 1, roots, info) == 0) return std::nullopt;
  return roots[0];
}

bool torus_miss_certified(const Torus& torus, const Ray& ray, double t_min, double t_max) {
  Frame fr;
  return !make_frame(torus, ray, t_min, t_max, fr) || certified_miss(fr);
}

bool torus_hit_certified(const Torus& torus, const Ray& ray, double t_min, double t_max) {
  Frame fr;
  return make_frame(torus, ray, t_min, t_max, fr) && certified_hit(fr);
}

bool torus_occludes(const Torus& torus, const Ray& ray, double t_min, double t_max) {
  Frame fr;
  if (!make_frame(torus, ray, t_min, t_max, fr)) return false;
  // Most shadow rays miss, and most blocked ones cross the tube well inside: the
  // certificates settle both without the closed form.
  if (certified_miss(fr)) return false;
  if (certified_hit(fr)) return true;
  ClosedForm cf = closed_form_quartic(fr.p, fr.q, fr.c0);
  double roots[4];
  return solve_robust(fr, cf, t_min, t_max, 1, roots, nullptr) > 0;
}

Vec3 torus_normal(const Torus& torus, const Vec3& p) {
  const double R = torus.major_radius, r = torus.minor_radius;
  const double rho = std::sqrt(p.x * p.x + p.z * p.z);
  // On the axis (ρ below 1e-300·S is indistinguishable from 0) the ring direction is
  // undefined: the cusp normal of docs/model.md.
  if (!(rho > 1e-300 * (R + r))) return Vec3(0.0, p.y < 0.0 ? -1.0 : 1.0, 0.0);
  const Vec3 ring_dir(p.x / rho, 0.0, p.z / rho);
  // From the nearest ring point rather than the expanded gradient: stays accurate on
  // thin tori, where the gradient's terms cancel.
  const Vec3 from_near = p - R * ring_dir;   // tube around the ring point on p's side
  const double len = glm::length(from_near);
  if (r > R) {
    const Vec3 from_far = p + R * ring_dir;  // the spindle's inner "lemon" (F2 = 0)
    // On the lemon f = F1·F2 with F1 < 0, so grad f points into the lemon.
    if (std::abs(glm::length(from_far) - r) < std::abs(len - r)) return -glm::normalize(from_far);
  }
  if (!(len > 0.0)) return Vec3(0.0, p.y < 0.0 ? -1.0 : 1.0, 0.0);
  return from_near / len;
}

}  // namespace adsx
