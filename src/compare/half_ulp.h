#pragma once
// Distances in half-float (IEEE 754 binary16) units in the last place.
// Conventions: a float is rounded to half with round-to-nearest-even (overflow → ±inf,
// NaN stays NaN); the distance between two values is the number of representable
// halves between their roundings, counting across zero (+0 and -0 are the same place,
// so the distance from the smallest positive subnormal to the smallest negative one is 2).
// NaN has no place: the distance is then `half_ulp_nan` (compare rejects NaN before it
// ever gets here; the constant keeps these functions total).

#include <cstdint>

namespace adsx {

constexpr long half_ulp_nan = 1L << 20;

// The binary16 bit pattern nearest to `value` (ties to even).
std::uint16_t float_to_half_bits(float value);
// The exact float value of a binary16 bit pattern.
float half_bits_to_float(std::uint16_t bits);
// Half ULPs between the half roundings of `a` and `b`.
long half_ulp_distance(float a, float b);

}  // namespace adsx
