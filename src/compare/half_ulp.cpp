#include "compare/half_ulp.h"

#include <cmath>
#include <cstdlib>
#include <cstring>

namespace adsx {

std::uint16_t float_to_half_bits(float value) {
  std::uint32_t f;
  std::memcpy(&f, &value, sizeof f);
  const std::uint16_t sign = static_cast<std::uint16_t>((f >> 16) & 0x8000u);
  const std::uint32_t abs = f & 0x7fffffffu;
  if (abs >= 0x7f800000u)  // inf or NaN; NaN keeps a quiet payload bit
    return static_cast<std::uint16_t>(sign | 0x7c00u | (abs > 0x7f800000u ? 0x0200u : 0u));
  // Half's largest finite value is 65504; from 65520 on, nearest-even rounds to inf.
  if (abs >= 0x477ff000u) return static_cast<std::uint16_t>(sign | 0x7c00u);
  const int exponent = static_cast<int>(abs >> 23) - 127;
  if (exponent >= -14) {
    // Normal half: keep 10 of the 23 mantissa bits, round the 13 dropped to nearest even.
    const std::uint32_t mantissa = abs & 0x7fffffu;
    std::uint32_t h = (static_cast<std::uint32_t>(exponent + 15) << 10) | (mantissa >> 13);
    const std::uint32_t dropped = mantissa & 0x1fffu;
    if (dropped > 0x1000u || (dropped == 0x1000u && (h & 1u))) ++h;  // may carry into exponent
    return static_cast<std::uint16_t>(sign | h);
  }
  // Subnormal half (or zero): value = m * 2^-24 with m < 1024. Shift the full
  // significand (with its implicit 1) right and round to nearest even.
  if (exponent < -25) return sign;  // below half of the smallest subnormal: rounds to 0
  const std::uint32_t significand = (abs & 0x7fffffu) | 0x800000u;
  const int shift = -exponent - 1;  // 14..24: from 2^exponent·(1.m) to units of 2^-24
  std::uint32_t h = significand >> shift;
  const std::uint32_t dropped = significand & ((1u << shift) - 1u);
  const std::uint32_t halfway = 1u << (shift - 1);
  if (dropped > halfway || (dropped == halfway && (h & 1u))) ++h;
  return static_cast<std::uint16_t>(sign | h);
}

float half_bits_to_float(std::uint16_t bits) {
  const float sign = (bits & 0x8000u) ? -1.0f : 1.0f;
  const int exponent = (bits >> 10) & 0x1f;
  const int mantissa = bits & 0x3ff;
  if (exponent == 0x1f)
    return mantissa ? std::numeric_limits<float>::quiet_NaN()
                    : sign * std::numeric_limits<float>::infinity();
  if (exponent == 0) return sign * std::ldexp(static_cast<float>(mantissa), -24);
  return sign * std::ldexp(static_cast<float>(mantissa | 0x400), exponent - 25);
}

namespace {

// Maps a half bit pattern onto a line where consecutive halves are consecutive
// integers and +0 and -0 coincide.
long ordered_position(std::uint16_t bits) {
  const long magnitude = bits & 0x7fff;
  return (bits & 0x8000u) ? -magnitude : magnitude;
}

bool is_half_nan(std::uint16_t bits) { return (bits & 0x7c00u) == 0x7c00u && (bits & 0x3ffu); }

}  // namespace

long half_ulp_distance(float a, float b) {
  const std::uint16_t ha = float_to_half_bits(a), hb = float_to_half_bits(b);
  if (is_half_nan(ha) || is_half_nan(hb)) return half_ulp_nan;
  return std::labs(ordered_position(ha) - ordered_position(hb));
}

}  // namespace adsx
