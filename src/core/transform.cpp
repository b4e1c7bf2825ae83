#include "core/transform.h"

#include <glm/gtc/matrix_transform.hpp>
#include <glm/matrix.hpp>

namespace adsx {

Transform::Transform(const glm::dmat4& m) : m_(m), m_inv_(glm::inverse(m)) {}

Vec3 Transform::apply_normal(const Vec3& n) const {
  // (M^-1)^T n: row i of M^-1 dotted with n.
  return Vec3(glm::transpose(m_inv_) * glm::dvec4(n, 0.0));
}

Transform Transform::operator*(const Transform& rhs) const {
  return Transform(m_ * rhs.m_, rhs.m_inv_ * m_inv_);
}

bool Transform::is_identity() const { return m_ == glm::dmat4(1.0); }

namespace {

// Rotation about a principal axis by an exact-as-possible angle: multiples of 90°
// give exact 0/±1 entries so axis-aligned scenes stay exact.
void exact_sin_cos(double deg, double& s, double& c) {
  const double turns = deg / 90.0;
  if (turns == std::floor(turns)) {
    const long k = static_cast<long>(std::fmod(std::fmod(turns, 4.0) + 4.0, 4.0));
    const double sv[4] = {0.0, 1.0, 0.0, -1.0};
    const double cv[4] = {1.0, 0.0, -1.0, 0.0};
    s = sv[k];
    c = cv[k];
    return;
  }
  s = std::sin(radians(deg));
  c = std::cos(radians(deg));
}

glm::dmat4 rotation(int axis, double deg) {
  double s = 0.0, c = 1.0;
  exact_sin_cos(deg, s, c);
  glm::dmat4 m(1.0);
  const int a = (axis + 1) % 3, b = (axis + 2) % 3;  // rotate a towards b
  m[a][a] = c;
  m[a][b] = s;   // column a (image of axis a) gains +s along b
  m[b][a] = -s;
  m[b][b] = c;
  return m;
}

}  // namespace

Transform make_world_from_object(const Vec3& scale, const Vec3& rotate_deg, const Vec3& translate) {
  const glm::dmat4 s = glm::scale(glm::dmat4(1.0), scale);
  const glm::dmat4 s_inv = glm::scale(glm::dmat4(1.0), Vec3(1.0) / scale);
  const glm::dmat4 rx = rotation(0, rotate_deg.x), ry = rotation(1, rotate_deg.y),
                   rz = rotation(2, rotate_deg.z);
  const glm::dmat4 t = glm::translate(glm::dmat4(1.0), translate);
  const glm::dmat4 t_inv = glm::translate(glm::dmat4(1.0), -translate);
  const glm::dmat4 m = t * rz * ry * rx * s;
  // Rotations are orthonormal: their inverse is the transpose.
  const glm::dmat4 m_inv =
      s_inv * glm::transpose(rx) * glm::transpose(ry) * glm::transpose(rz) * t_inv;
  return Transform(m, m_inv);
}

}  // namespace adsx
