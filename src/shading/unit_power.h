#pragma once
// c^n for c in [DBL_MIN, 1] and n >= 0 in plain double arithmetic: integer n in 1 … 1024
// by repeated squaring (unit_power_integer), any other n as exp(n · log c)
// (unit_power_exponent, then unit_power_exp). These are the one algorithm behind
// highlight_power (shading/ads.cpp, on doubles) and its SIMD twin
// (render/shade_lanes_impl.h, on 8-lane vectors): both instantiate the templates below
// with the same operations in the same order, so each lane holds the scalar bits, and
// neither depends on the C library's pow, whose last bits are glibc's to choose (its
// version, its FMA or non-FMA build) (docs/model.md, "Powers").
// Conventions: D is double or a GCC vector of doubles; Ops supplies, for D, bits(D) and
// from_bits (its 64-bit unsigned bit pattern and back), bit_constant(u) (u in every
// lane), greater(D, double) (a lane mask) and select(mask, D, D). Everything has internal
// linkage, so each translation unit (each built for its own instruction set) has its own
// copy.
// Accuracy (tests/unit/shading, against long double powl): the integer powers are within
// (n + 1) · 2^-53 relative. For exp(n · log c), log c is within ~2 ulp, so z = n · log c
// is within ~3.5 ulp of |z|, and the result's relative error is below
// 4e-16 · |z| + 4.5e-16; results that matter are above 1e-300 (highlight_power flushes
// the rest), so |z| < 691 and the error is below 3e-13.
// The caller handles c outside [DBL_MIN, 1], n < 0 and NaN: it passes such lanes to
// std::pow. unit_power_exponent returns z; a z that is NaN or above 0 also goes there.

#include <cstdint>

namespace adsx {
namespace {
namespace unit_power_detail {

// ln 2 split so that k · ln2_hi is exact for |k| < 2^20 (its low 21 bits are zero).
constexpr double ln2_hi = 6.93147180369123816490e-01;
constexpr double ln2_lo = 1.90821492927058770002e-10;
constexpr double inv_ln2 = 1.44269504088896338700e+00;
constexpr double sqrt2 = 1.41421356237309514547e+00;
// Adding and subtracting 1.5 · 2^52 rounds a double below 2^51 to an integer
// (round to nearest even), and leaves that integer in the low bits of the sum.
constexpr double round_shifter = 6755399441055744.0;
// exp(z) for z below this is < 3.3e-308, under the 1e-300 that highlight_power keeps.
constexpr double z_floor = -708.0;
// Integer exponents up to this go by repeated squaring (unit_power_integer).
constexpr double integer_limit = 1024.0;

}  // namespace unit_power_detail

// True for the exponents unit_power_integer takes: the integers 1 … 1024.
inline bool integer_exponent(double n) {
  return n >= 1.0 && n <= unit_power_detail::integer_limit &&
         static_cast<double>(static_cast<int>(n)) == n;
}

// c^n for c in [DBL_MIN, 1] and integer n in [1, 1024] (integer_exponent): ⌊log2 n⌋
// squarings and a multiply per further set bit of n, 6 multiplies for n = 40, where
// exp(n · log c) costs ~60 operations. Each squaring doubles the relative error of the
// power before it and adds one rounding, so the error stays below (n + 1) · 2^-53
// (< 1.2e-13). A partial power below DBL_MIN (slow subnormal arithmetic, but exact IEEE)
// means the result is below it too (c <= 1), and highlight_power flushes that to 0.
template <class D>
inline D unit_power_integer(D c, int n) {
  D result = D{} + 1.0, base = c;
  for (;;) {
    if (n & 1) result = result * base;
    n >>= 1;
    if (n == 0) return result;
    base = base * base;
  }
}

// log c for c in [DBL_MIN, 1], times n. c = 2^e · m with m in [√½, √2); then
// log m = 2 atanh(f), f = (m − 1)/(m + 1), |f| <= 0.1716, and the series
// 2f (1 + f²/3 + f⁴/5 + … + f²⁰/21) leaves out less than 2^-54 of it.
template <class D, class Ops>
inline D unit_power_exponent(D c, double n) {
  using namespace unit_power_detail;
  const auto bits = Ops::bits(c);
  // The biased exponent as a double, exactly: 2^52 + e_biased minus 2^52.
  const D biased =
      Ops::from_bits((bits >> 52) | Ops::bit_constant(0x4330000000000000ULL)) - 4503599627370496.0;
  const D m1 = Ops::from_bits((bits & Ops::bit_constant(0x000FFFFFFFFFFFFFULL)) |
                              Ops::bit_constant(0x3FF0000000000000ULL));  // in [1, 2)
  const auto big = Ops::greater(m1, sqrt2);
  const D m = Ops::select(big, m1 * 0.5, m1);  // exact
  const D e = (biased - 1023.0) + Ops::select(big, D{} + 1.0, D{} + 0.0);
  const D f = (m - 1.0) / (m + 1.0);  // m − 1 is exact
  const D s = f * f;
  // 1/3 + s/5 + … + s⁹/21 by Estrin's scheme: pairs, then powers s², s⁴, s⁸, so that the
  // chain of dependent operations is 4 multiply-adds long instead of Horner's 9.
  const D s2 = s * s, s4 = s2 * s2, s8 = s4 * s4;
  const D pair0 = 1.0 / 3 + s * (1.0 / 5), pair1 = 1.0 / 7 + s * (1.0 / 9),
          pair2 = 1.0 / 11 + s * (1.0 / 13), pair3 = 1.0 / 15 + s * (1.0 / 17),
          pair4 = 1.0 / 19 + s * (1.0 / 21);
  const D series = ((pair0 + s2 * pair1) + s4 * (pair2 + s2 * pair3)) + s8 * pair4;
  const D log_m = 2.0 * f + (2.0 * f) * (s * series);
  const D log_c = e * ln2_hi + (log_m + e * ln2_lo);
  return n * log_c;
}

// exp(z) for z in [z_floor, 0]: z = k ln 2 + r with |r| <= ln 2 / 2, exp(r) by its
// Taylor series to r^13 (the rest is below 2^-54 of it), times 2^k built from bits.
template <class D, class Ops>
inline D unit_power_exp(D z) {
  using namespace unit_power_detail;
  const D shifted = z * inv_ln2 + round_shifter;
  const D k = shifted - round_shifter;
  const D r = (z - k * ln2_hi) - k * ln2_lo;
  // Σ r^i / i! for i <= 13 by Estrin's scheme (see unit_power_exponent).
  const D r2 = r * r, r4 = r2 * r2, r8 = r4 * r4;
  const D pair0 = 1.0 + r, pair1 = 1.0 / 2 + r * (1.0 / 6), pair2 = 1.0 / 24 + r * (1.0 / 120),
          pair3 = 1.0 / 720 + r * (1.0 / 5040), pair4 = 1.0 / 40320 + r * (1.0 / 362880),
          pair5 = 1.0 / 3628800 + r * (1.0 / 39916800),
          pair6 = 1.0 / 479001600 + r * (1.0 / 6227020800.0);
  const D p = ((pair0 + r2 * pair1) + r4 * (pair2 + r2 * pair3)) +
              r8 * ((pair4 + r2 * pair5) + r4 * pair6);
  // The low bits of `shifted` hold k as a two's-complement integer; k >= -1022.
  const auto scale_bits = (Ops::bits(shifted) + Ops::bit_constant(1023)) << 52;
  return p * Ops::from_bits(scale_bits);
}

}  // namespace
}  // namespace adsx
