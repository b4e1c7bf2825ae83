#include "exporters/common/frames.h"

namespace adsx {

Vec3 blender_from_world(const Vec3& p) { return Vec3(p.x, -p.z, p.y); }

Vec3 world_from_blender(const Vec3& p) { return Vec3(p.x, p.z, -p.y); }

glm::dmat4 blender_from_world_matrix() {
  glm::dmat4 m(0.0);  // columns are the images of the world axes
  m[0] = glm::dvec4(1.0, 0.0, 0.0, 0.0);   // x → x
  m[1] = glm::dvec4(0.0, 0.0, 1.0, 0.0);   // y → z
  m[2] = glm::dvec4(0.0, -1.0, 0.0, 0.0);  // z → −y
  m[3] = glm::dvec4(0.0, 0.0, 0.0, 1.0);
  return m;
}

}  // namespace adsx
