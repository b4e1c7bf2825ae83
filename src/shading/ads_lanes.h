#pragma once
// The ADS functions of ads.h that the light loop runs per shading point, written once as
// templates on a lane type L, so that one point (ScalarLane, what ads.cpp and the scalar
// sample path use) and a vector of points (render/shade_lanes_impl.h's VectorLane) run
// the same operations in the same order and each lane holds the scalar bits.
// Conventions: a lane type supplies
//   D, M                 the value type (double, or a GCC vector of doubles) and its mask
//   mask(c)              a comparison's result as M
//   any(m), both(a, b), and_not(a, b)
//   select(m, a, b), sqrt(x)   lane-wise; sqrt correctly rounded
// Vectors are V3<D> (structure of arrays for vectors); dot is glm::dot's order,
// (x + y) + z. Everything has internal linkage, as in unit_power.h: each translation unit
// built for its own instruction set keeps its own copy.

#include "core/vec.h"

#include <cfloat>
#include <cmath>

namespace adsx {
namespace {

template <class D>
struct V3 {
  D x, y, z;
};

template <class D>
inline D dot(const V3<D>& a, const V3<D>& b) {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}

inline V3<double> v3(const Vec3& a) { return {a.x, a.y, a.z}; }
inline Vec3 vec3(const V3<double>& a) { return {a.x, a.y, a.z}; }

// The lane operations of one point whose values are T (a bool mask); the lane type adds
// sqrt. ScalarLane is the double one; render/float_lane.h has a float one.
template <class T>
struct OnePointLane {
  using D = T;
  using M = bool;
  static M mask(bool c) { return c; }
  static bool any(M m) { return m; }
  static M both(M a, M b) { return a && b; }
  static M and_not(M a, M b) { return a && !b; }
  static D select(M m, D a, D b) { return m ? a : b; }
};

struct ScalarLane : OnePointLane<double> {
  static D sqrt(D x) { return std::sqrt(x); }
};

// std::clamp(c, 0, 1), which is c < 0 ? 0 : (1 < c ? 1 : c).
template <class L>
inline typename L::D clamp_unit(typename L::D c) {
  using D = typename L::D;
  return L::select(L::mask(c < 0.0), D{} + 0.0, L::select(L::mask(1.0 < c), D{} + 1.0, c));
}

// phong_cosine: max(R·V, 0) with R = 2(N·L)N − L, clamped to 1 (R is unit only to
// rounding, and c^n must never see 1 + ε).
template <class L>
inline typename L::D phong_cosine_on(const V3<typename L::D>& n, const V3<typename L::D>& l,
                                     const V3<typename L::D>& v) {
  using D = typename L::D;
  const D s = 2.0 * dot(n, l);
  const V3<D> r{s * n.x - l.x, s * n.y - l.y, s * n.z - l.z};
  return clamp_unit<L>(dot(r, v));
}

// blinn_cosine: N·H with H = (L + V)/|L + V|, 0 where L = −V (no halfway vector).
template <class L>
inline typename L::D blinn_cosine_on(const V3<typename L::D>& n, const V3<typename L::D>& l,
                                     const V3<typename L::D>& v) {
  using D = typename L::D;
  const V3<D> h{l.x + v.x, l.y + v.y, l.z + v.z};
  const D length = L::sqrt(dot(h, h));
  return clamp_unit<L>(L::select(L::mask(length > 0.0), dot(n, h) / length, D{} + 0.0));
}

template <class L>
inline typename L::D highlight_cosine_on(bool blinn, const V3<typename L::D>& n,
                                         const V3<typename L::D>& l, const V3<typename L::D>& v) {
  return blinn ? blinn_cosine_on<L>(n, l, v) : phong_cosine_on<L>(n, l, v);
}

// distance_attenuation: 1 / max(kc + kl·d + kq·d², DBL_MIN).
template <class L>
inline typename L::D distance_attenuation_on(double kc, double kl, double kq, typename L::D d) {
  using D = typename L::D;
  const D denominator = kc + kl * d + kq * d * d;
  return 1.0 / L::select(L::mask(denominator < DBL_MIN), D{} + DBL_MIN, denominator);
}

}  // namespace
}  // namespace adsx
