#pragma once
// Precision::float32's shading: the light loop (light_loop.h) on one point in float.
// F32 is a float whose every operation rounds to float, including those with a double
// operand (a light's colour, a literal): the double converts to float first, as a float
// shader's uniforms and constants are float. So the templates written for double run
// unchanged in float arithmetic. Powers are the C library's powf. Internal to src/render.

#include "render/light_loop.h"

#include <cmath>

namespace adsx {
namespace {
namespace light_loop {

struct F32 {
  float v = 0.0f;
  F32() = default;
  F32(double d) : v(static_cast<float>(d)) {}  // NOLINT: implicit, every double operand rounds
  static F32 of(float f) {
    F32 x;
    x.v = f;
    return x;
  }
  explicit operator double() const { return v; }
};
inline F32 operator+(F32 a, F32 b) { return F32::of(a.v + b.v); }
inline F32 operator-(F32 a, F32 b) { return F32::of(a.v - b.v); }
inline F32 operator*(F32 a, F32 b) { return F32::of(a.v * b.v); }
inline F32 operator/(F32 a, F32 b) { return F32::of(a.v / b.v); }
inline F32 operator-(F32 a) { return F32::of(-a.v); }
inline bool operator<(F32 a, F32 b) { return a.v < b.v; }
inline bool operator>(F32 a, F32 b) { return a.v > b.v; }
inline bool operator<=(F32 a, F32 b) { return a.v <= b.v; }
inline bool operator>=(F32 a, F32 b) { return a.v >= b.v; }
inline bool operator==(F32 a, F32 b) { return a.v == b.v; }

// The lane type of light_loop.h for one point in float.
struct FloatShadingLane : OnePointLane<F32> {
  static D sqrt(D x) { return F32::of(std::sqrt(x.v)); }
  // highlight_power: c^n, 0 for c = 0 and n > 0.
  static D highlight_power(D c, double shininess, bool) {
    if (c.v == 0.0f && shininess > 0.0) return F32::of(0.0f);
    return F32::of(std::pow(c.v, static_cast<float>(shininess)));
  }
  // spot_factor: 0 outside the cone, else max(cos θ, 0)^exponent.
  static D spot_factor(D cos_theta, double cos_cutoff, double exponent, bool lit) {
    if (!(cos_theta.v >= static_cast<float>(cos_cutoff))) return F32::of(0.0f);
    return highlight_power(F32::of(std::fmax(cos_theta.v, 0.0f)), exponent, lit);
  }
};

}  // namespace light_loop
}  // namespace
}  // namespace adsx
