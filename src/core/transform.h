#pragma once
// Affine transforms in double. Names read right to left: world_from_object maps
// object-space points to world space, so world_from_object * object_from_mesh
// composes. Normals transform with the inverse transpose (apply_normal).

#include "core/ray.h"
#include "core/vec.h"

#include <glm/mat4x4.hpp>

namespace adsx {

class Transform {
 public:
  Transform() = default;  // identity
  // m must be invertible; the inverse is computed once here.
  explicit Transform(const glm::dmat4& m);
  Transform(const glm::dmat4& m, const glm::dmat4& m_inverse) : m_(m), m_inv_(m_inverse) {}

  // Inline: every primary ray is moved to object space with these.
  Vec3 apply_point(const Vec3& p) const { return Vec3(m_ * glm::dvec4(p, 1.0)); }
  Vec3 apply_vector(const Vec3& v) const { return Vec3(m_ * glm::dvec4(v, 0.0)); }
  // Transforms a surface normal (not normalised afterwards).
  Vec3 apply_normal(const Vec3& n) const;
  Ray apply(const Ray& r) const { return Ray{apply_point(r.origin), apply_vector(r.dir)}; }

  Transform inverse() const { return Transform(m_inv_, m_); }
  Transform operator*(const Transform& rhs) const;
  const glm::dmat4& matrix() const { return m_; }
  const glm::dmat4& inverse_matrix() const { return m_inv_; }
  bool is_identity() const;

 private:
  glm::dmat4 m_{1.0};
  glm::dmat4 m_inv_{1.0};
};

// world_from_object = translate · Rz · Ry · Rx · scale (docs/scene-format.md): x rotation is
// applied first, right-hand rule, angles in degrees. The inverse is built exactly from
// the inverted factors rather than by a general matrix inverse.
Transform make_world_from_object(const Vec3& scale, const Vec3& rotate_deg, const Vec3& translate);

}  // namespace adsx
