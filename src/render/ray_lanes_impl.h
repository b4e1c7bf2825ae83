// Private to src/render: the bodies of ray_lanes.h for one instruction set, included by
// lanes_<isa>.cpp, which defines ADSX_LANES_NAMESPACE and is compiled with that set's
// flags (core/simd.h says why one native width per file). Like
// geometry/torus_packet_impl.h, nothing here calls an inline function shared with other
// translation units (no glm functions: the matrix comes as 16 doubles), because the
// linker could pick this file's copy, built for a wider instruction set, for all.

#include "core/simd.h"
#include "render/ray_lanes.h"

namespace adsx::ADSX_LANES_NAMESPACE {

static_assert(ray_lanes % simd_width == 0);

void camera_directions(const PinholeCamera& cam, const double px[ray_lanes],
                       const double py[ray_lanes], double dir[3][ray_lanes]) {
  const double width = cam.width, height = cam.height;
  // x / w is x · (1/w), bit for bit, when w is a power of two: 1/w is exact and both
  // scale x by it exactly. The multiply is much cheaper than the division.
  const auto power_of_two = [](int n) { return n > 0 && (n & (n - 1)) == 0; };
  const bool scale_x = power_of_two(cam.width), scale_y = power_of_two(cam.height);
  for (int k = 0; k < ray_lanes; k += simd_width) {
    const vdouble sx = scale_x ? load(px + k) * (1.0 / width) : load(px + k) / width;
    const vdouble sy = scale_y ? load(py + k) * (1.0 / height) : load(py + k) / height;
    const vdouble ndc_x = sx * 2.0 - 1.0;
    const vdouble ndc_y = 1.0 - sy * 2.0;
    const vdouble a = ndc_x * cam.half_width, b = ndc_y * cam.half_height;
    const vdouble x = cam.forward.x + a * cam.right.x + b * cam.true_up.x;
    const vdouble y = cam.forward.y + a * cam.right.y + b * cam.true_up.y;
    const vdouble z = cam.forward.z + a * cam.right.z + b * cam.true_up.z;
    // glm::normalize: v · (1 / sqrt(v·v)).
    const vdouble inv = 1.0 / vsqrt(x * x + y * y + z * z);
    store(dir[0] + k, x * inv);
    store(dir[1] + k, y * inv);
    store(dir[2] + k, z * inv);
  }
}

unsigned reaching_lanes(const double oc[3], double c, const double dir[3][ray_lanes],
                        const double nearest[ray_lanes]) {
  if (c <= 0.0) return (1u << ray_lanes) - 1u;  // the origin is inside the sphere
  unsigned reaching = 0;
  for (int k = 0; k < ray_lanes; k += simd_width) {
    const vdouble b = oc[0] * load(dir[0] + k) + oc[1] * load(dir[1] + k) + oc[2] * load(dir[2] + k);
    const vdouble disc = b * b - c;
    const vdouble limit = load(nearest + k);
    // Not pointing away and not passing by; then the entry distance matters only behind
    // an earlier hit (sqrt of a negative disc gives NaN, in a lane already ruled out).
    const vmask passes = ~((vmask)(b >= 0.0) | (vmask)(disc < 0.0));
    // Its square root (a slow instruction) is left out while no lane has an earlier hit:
    // then every lane is in time.
    const vmask unlimited = (vmask)(limit == infinity);
    const vmask in_time =
        all(unlimited) ? unlimited : unlimited | ~(vmask)(-b - vsqrt(disc) > limit);
    reaching |= lane_bits(passes & in_time) << k;
  }
  return reaching;
}

namespace {
// glm's mat4 · vec4: (m0·x + m1·y) + (m2·z + m3·w), column k at m + 4k; w is 0 for a
// vector, 1 for a point.
ADSX_SIMD_INLINE void apply_lanes(const double* m, double w, const double in[3][ray_lanes],
                                  double out[3][ray_lanes]) {
  for (int k = 0; k < ray_lanes; k += simd_width) {
    const vdouble x = load(in[0] + k), y = load(in[1] + k), z = load(in[2] + k);
    for (int row = 0; row < 3; ++row)
      store(out[row] + k, (m[row] * x + m[4 + row] * y) + (m[8 + row] * z + m[12 + row] * w));
  }
}
}  // namespace

void apply_vector_lanes(const double* m, const double in[3][ray_lanes],
                        double out[3][ray_lanes]) {
  apply_lanes(m, 0.0, in, out);
}

void apply_point_lanes(const double* m, const double in[3][ray_lanes], double out[3][ray_lanes]) {
  apply_lanes(m, 1.0, in, out);
}

}  // namespace adsx::ADSX_LANES_NAMESPACE
