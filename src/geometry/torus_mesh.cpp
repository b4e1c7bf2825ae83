// The mesh torus generator: the exact formula and ordering are in torus_mesh.h.

#include "geometry/torus_mesh.h"

#include "core/error.h"

#include <cmath>
#include <string>

namespace adsx {
namespace {

// Rounds to the nearest float32 value, as a float consumer (Blender) will store it.
// Not inline: g++ 12 -O3 (SLP vectorisation) dropped the float round trip of the x and
// y components when this was inlined into the Vec3 overload (checked in the
// TorusMesh.ValuesAreFloat32 test).
__attribute__((noinline)) double to_float(double x) {
  const float f = static_cast<float>(x);
  return static_cast<double>(f);
}
inline Vec3 to_float(const Vec3& v) { return Vec3(to_float(v.x), to_float(v.y), to_float(v.z)); }

}  // namespace

TriangleMesh make_torus_mesh(double major_radius, double minor_radius, int rings, int sides) {
  if (rings < 3 || sides < 3)
    throw InputError("torus tessellation: rings and sides must be >= 3, got " +
                     std::to_string(rings) + " and " + std::to_string(sides));
  if (!std::isfinite(major_radius) || !std::isfinite(minor_radius) || major_radius < 0.0 ||
      !(minor_radius > 0.0))
    throw InputError("torus tessellation: radii must be finite, major >= 0, minor > 0");
  TriangleMesh mesh;
  const std::size_t n = std::size_t(rings) * std::size_t(sides);
  mesh.positions.reserve(n);
  mesh.normals.reserve(n);
  for (int i = 0; i < rings; ++i) {
    const double theta = 2.0 * pi * double(i) / double(rings);
    const double ct = std::cos(theta), st = std::sin(theta);
    for (int j = 0; j < sides; ++j) {
      const double phi = 2.0 * pi * double(j) / double(sides);
      const double cp = std::cos(phi), sp = std::sin(phi);
      const double w = major_radius + minor_radius * cp;
      mesh.positions.push_back(to_float(Vec3(w * ct, minor_radius * sp, -w * st)));
      // (cp ct, sp, −cp st) is unit in exact arithmetic; normalising in double first
      // keeps the float normal within float rounding of unit length.
      mesh.normals.push_back(to_float(glm::normalize(Vec3(cp * ct, sp, -cp * st))));
    }
  }
  mesh.triangles.reserve(2 * n);
  for (int i = 0; i < rings; ++i) {
    const int i1 = (i + 1) % rings;
    for (int j = 0; j < sides; ++j) {
      const int j1 = (j + 1) % sides;
      const int a = i * sides + j, b = i1 * sides + j, c = i1 * sides + j1, d = i * sides + j1;
      mesh.triangles.push_back({a, b, c});
      mesh.triangles.push_back({a, c, d});
    }
  }
  return mesh;
}

}  // namespace adsx
