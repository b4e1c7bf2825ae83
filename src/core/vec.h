#pragma once
// Conventions for all of adsx:
// - World space is right-handed, +y up (GLM/OpenGL). Units are the scene's own.
// - Every vector and point is double precision (Vec3 = glm::dvec3); colours are
//   linear RGB in double (Rgb), never clamped, and become float32 only in images.
// - Angles are radians inside the code; only scene files and CLI flags use degrees,
//   and there every name ends in _deg.
// - Functions never own what they are given; errors are exceptions (core/error.h).

#include <glm/vec3.hpp>
#include <glm/geometric.hpp>

#include <cmath>

namespace adsx {

using Vec3 = glm::dvec3;
using Rgb = glm::dvec3;  // linear RGB, one double per channel

constexpr double pi = 3.14159265358979323846;

inline double radians(double deg) { return deg * (pi / 180.0); }

inline bool is_zero(const Vec3& v) { return v.x == 0.0 && v.y == 0.0 && v.z == 0.0; }

inline bool is_finite(const Vec3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

// Component-wise (Hadamard) product, spelled out where it stands for the model's ⊙.
inline Rgb mul(const Rgb& a, const Rgb& b) { return Rgb(a.x * b.x, a.y * b.y, a.z * b.z); }

}  // namespace adsx
