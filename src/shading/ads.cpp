#include "shading/ads.h"

#include "shading/ads_lanes.h"
#include "shading/unit_power.h"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstdint>
#include <cstring>

namespace adsx {

namespace {
// unit_power.h's operations on one double.
struct ScalarPowerOps {
  static std::uint64_t bits(double x) {
    std::uint64_t u;
    std::memcpy(&u, &x, sizeof u);
    return u;
  }
  static double from_bits(std::uint64_t u) {
    double x;
    std::memcpy(&x, &u, sizeof x);
    return x;
  }
  static std::uint64_t bit_constant(std::uint64_t u) { return u; }
  static bool greater(double a, double b) { return a > b; }
  static double select(bool m, double a, double b) { return m ? a : b; }
};
}  // namespace

double phong_cosine(const Vec3& n, const Vec3& l, const Vec3& v) {
  return phong_cosine_on<ScalarLane>(v3(n), v3(l), v3(v));
}

double blinn_cosine(const Vec3& n, const Vec3& l, const Vec3& v) {
  return blinn_cosine_on<ScalarLane>(v3(n), v3(l), v3(v));
}

double highlight_power(double c, double shininess) {
  // pow(±0, n > 0) is ±0, which the cut below makes +0: the same answer without the
  // call, for the half of a lit surface whose highlight cosine is clamped to 0.
  if (c == 0.0 && shininess > 0.0) return 0.0;
  if (c >= DBL_MIN && c <= 1.0) {
    if (integer_exponent(shininess)) {
      const double p = unit_power_integer(c, static_cast<int>(shininess));
      return p < 1e-300 ? 0.0 : p;
    }
    if (shininess >= 0.0) {
      const double z = unit_power_exponent<double, ScalarPowerOps>(c, shininess);
      if (z < unit_power_detail::z_floor) return 0.0;
      if (z <= 0.0) {
        const double p = unit_power_exp<double, ScalarPowerOps>(z);
        return p < 1e-300 ? 0.0 : p;
      }
    }
  }
  // The rest (subnormal c, c > 1, NaN, 0^0, and n = inf at c = 1) as IEEE pow has it.
  const double p = std::pow(c, shininess);  // pow(0, 0) = 1 by IEEE 754
  return p < 1e-300 ? 0.0 : p;
}

double distance_attenuation(double kc, double kl, double kq, double d) {
  // The denominator kept >= DBL_MIN (ads.h).
  return distance_attenuation_on<ScalarLane>(kc, kl, kq, d);
}

double spot_factor(double cos_theta, double cos_cutoff, double exponent) {
  if (!(cos_theta >= cos_cutoff)) return 0.0;
  return highlight_power(std::max(cos_theta, 0.0), exponent);
}

double spot_cos_cutoff(double cutoff_deg) {
  if (cutoff_deg == 90.0) return 0.0;
  return std::cos(radians(cutoff_deg));
}

}  // namespace adsx
