#pragma once
// The analytic torus, in object space: centred at the origin, symmetry axis +y, ring in
// the xz-plane, major radius R, minor radius r (r >= R, horn and spindle, is legal).
// Implicit form f(p) = (|p|² + R² − r²)² − 4R²(x² + z²); f < 0 inside the tube.
// Conventions: rays are in object space; dir need not be unit length and t is in units
// of |dir| (so world-space t survives an affine object_from_world). Everything is
// double; no function allocates or throws. A miss is std::nullopt or a count of 0.
// Accuracy (docs/numerics.md, tests/stability): against a __float128 oracle on the
// stability families, no lost or invented roots and depth error <= 1e-9·(R+r).
// Rays leaving the surface (shadow rays) see their own start point as a root within
// ~1e-12·(R+r)/(N·d) of t = 0; callers pass t_min >= 1e-9·(R+r)/|dir| to skip it.
// The whole quartic surface is rendered: for a spindle (r > R) that includes the
// inner "lemon", as POV-Ray 3.7.0's torus does.

#include "core/ray.h"
#include "core/vec.h"

#include <optional>

namespace adsx {

struct Torus {
  double major_radius = 1.0;   // R
  double minor_radius = 0.25;  // r
};

// Solver variants, for the accuracy/time study (docs/numerics.md). robust is the
// default everywhere and the only one the reference renderer uses.
enum class TorusSolver {
  closed_form,         // Ferrari-style closed form on the shifted quartic, no polish
  closed_form_newton,  // the same, each root polished by Newton steps
  robust,              // closed form + polish, with a root-isolating fallback that
                       // cannot lose a root (see torus.cpp)
};

// Optional report of how a query was solved, for the fallback-rate statistics.
struct TorusSolveInfo {
  bool used_fallback = false;  // the certifying critical-point search ran
  bool used_hint = false;      // intersect_torus_near: the coherent path answered
};

// Cheap hit test: the first root t with t_min < t < t_max, or nullopt.
std::optional<double> intersect_torus(const Torus& torus, const Ray& ray, double t_min,
                                      double t_max, TorusSolver solver = TorusSolver::robust);

// The same query, given t_hint, the hit of a nearby ray (the neighbouring pixel's):
// Newton from it to a root, accepted only with a certificate (Bernstein bounds of the
// deflated quartic) that no root lies before it; otherwise the robust solver answers.
// The answer is the robust one to within the solver's accuracy, not bit for bit.
std::optional<double> intersect_torus_near(const Torus& torus, const Ray& ray, double t_min,
                                           double t_max, double t_hint,
                                           TorusSolveInfo* info = nullptr);

// Every root with t_min < t < t_max, ascending, at most 4 (a double root once).
// Returns the count.
int torus_roots(const Torus& torus, const Ray& ray, double t_min, double t_max,
                double roots[4], TorusSolver solver = TorusSolver::robust,
                TorusSolveInfo* info = nullptr);

// True if any root lies in (t_min, t_max): the shadow-ray query. The same answer as
// torus_roots(...) > 0; most rays are settled by one of the two certificates below
// first.
bool torus_occludes(const Torus& torus, const Ray& ray, double t_min, double t_max);

// True when the bounds or a certificate (Bernstein bounds of the quartic above a margin
// on the whole search interval) show that torus_roots finds no root in (t_min, t_max);
// false means undecided, not a hit.
bool torus_miss_certified(const Torus& torus, const Ray& ray, double t_min, double t_max);

// True when f changes sign between two sample points well inside the search interval,
// so that torus_roots finds a root in (t_min, t_max); false means undecided, not a miss.
bool torus_hit_certified(const Torus& torus, const Ray& ray, double t_min, double t_max);

// Outward unit normal at a point on (or within rounding of) the surface. On the
// symmetry axis (the cusps of horn and spindle tori) the normal is undefined; there it
// returns ±y, the direction away from the ring plane (docs/model.md, "cusps").
Vec3 torus_normal(const Torus& torus, const Vec3& p);

// Radius of the bounding sphere, R + r.
inline double torus_bounding_radius(const Torus& t) { return t.major_radius + t.minor_radius; }

}  // namespace adsx
