// The mesh torus generator against its contract in torus_mesh.h.

#include "geometry/torus_mesh.h"

#include "core/error.h"

#include <gtest/gtest.h>

#include <cmath>

namespace adsx {
namespace {

// Float rounding of a coordinate of size ~1: 2^-24 relative, with a factor 4 for the
// rounding of cos/sin products before the final float rounding.
constexpr double float_tol = 4.0 * 0x1.0p-24;

TEST(TorusMesh, CountsAndIndexRanges) {
  const TriangleMesh m = make_torus_mesh(1.0, 0.25, 12, 7);
  ASSERT_EQ(m.positions.size(), 84u);
  ASSERT_EQ(m.normals.size(), 84u);
  ASSERT_EQ(m.triangles.size(), 168u);
  for (const auto& t : m.triangles)
    for (int v : t) {
      EXPECT_GE(v, 0);
      EXPECT_LT(v, 84);
    }
}

TEST(TorusMesh, VertexIndexMatchesRingAndSideAngles) {
  const double R = 2.0, r = 0.5;
  const int rings = 16, sides = 8;
  const TriangleMesh m = make_torus_mesh(R, r, rings, sides);
  for (int i = 0; i < rings; ++i)
    for (int j = 0; j < sides; ++j) {
      const Vec3& p = m.positions[i * sides + j];
      // θ counter-clockwise seen from +y: +x turns towards −z.
      const double theta = std::atan2(-p.z, p.x);
      const double rho = std::hypot(p.x, p.z);
      const double phi = std::atan2(p.y, rho - R);  // j = 0 outer equator, then up
      EXPECT_NEAR(std::remainder(theta - 2 * pi * i / rings, 2 * pi), 0.0, 1e-6) << i << "," << j;
      EXPECT_NEAR(std::remainder(phi - 2 * pi * j / sides, 2 * pi), 0.0, 1e-6) << i << "," << j;
      // On the analytic surface within float rounding.
      EXPECT_NEAR(std::hypot(rho - R, p.y), r, float_tol * (R + r));
    }
}

TEST(TorusMesh, ValuesAreFloat32) {
  const TriangleMesh m = make_torus_mesh(1.0, 0.3, 9, 5);
  for (std::size_t k = 0; k < m.positions.size(); ++k)
    for (int c = 0; c < 3; ++c) {
      EXPECT_EQ(double(float(m.positions[k][c])), m.positions[k][c]);
      EXPECT_EQ(double(float(m.normals[k][c])), m.normals[k][c]);
    }
}

TEST(TorusMesh, NormalsAreUnitAndOutward) {
  const double R = 1.0, r = 0.25;
  const TriangleMesh m = make_torus_mesh(R, r, 24, 12);
  for (std::size_t k = 0; k < m.positions.size(); ++k) {
    const Vec3& p = m.positions[k];
    const Vec3& n = m.normals[k];
    EXPECT_NEAR(glm::length(n), 1.0, float_tol);
    const double rho = std::hypot(p.x, p.z);
    const Vec3 from_ring = p - R * Vec3(p.x / rho, 0.0, p.z / rho);
    EXPECT_LT(glm::length(n - from_ring / r), 1e-5) << k;
  }
}

TEST(TorusMesh, TrianglesAreCounterClockwiseFromOutside) {
  for (const auto& [R, r] : {std::pair{1.0, 0.25}, std::pair{1.0, 0.9}, std::pair{3.0, 0.01}}) {
    const TriangleMesh m = make_torus_mesh(R, r, 32, 16);
    for (const auto& t : m.triangles) {
      const Vec3 g = glm::cross(m.positions[t[1]] - m.positions[t[0]], m.positions[t[2]] - m.positions[t[0]]);
      for (int v : t) EXPECT_GT(glm::dot(g, m.normals[v]), 0.0);
    }
  }
}

TEST(TorusMesh, QuadSplitFollowsTheContract) {
  const int rings = 5, sides = 4;
  const TriangleMesh m = make_torus_mesh(1.0, 0.25, rings, sides);
  // Quad (i, j) = (4, 3) wraps in both directions: a = 19, b = 3, c = 0, d = 16.
  const auto& t0 = m.triangles[2 * (4 * sides + 3)];
  const auto& t1 = m.triangles[2 * (4 * sides + 3) + 1];
  EXPECT_EQ(t0, (std::array<int, 3>{19, 3, 0}));
  EXPECT_EQ(t1, (std::array<int, 3>{19, 0, 16}));
}

TEST(TorusMesh, RejectsBadTessellation) {
  EXPECT_THROW(make_torus_mesh(1.0, 0.25, 2, 8), InputError);
  EXPECT_THROW(make_torus_mesh(1.0, 0.25, 8, 0), InputError);
  EXPECT_THROW(make_torus_mesh(1.0, -0.25, 8, 8), InputError);
  EXPECT_THROW(make_torus_mesh(NAN, 0.25, 8, 8), InputError);
}

}  // namespace
}  // namespace adsx
