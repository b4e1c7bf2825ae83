// The tessellated scene as an OBJ (mesh_obj.h).

#include "exporters/common/mesh_obj.h"

#include "core/error.h"
#include "exporters/common/format.h"
#include "geometry/torus_mesh.h"

#include <cmath>
#include <sstream>

namespace adsx {

MeshObj write_mesh_obj(const Scene& scene, const ObjFrame& frame, const std::string& comment) {
  std::ostringstream obj;
  obj << "# adsx: the mesh of scene " << comment_text(scene.name) << (comment.empty() ? "" : " " + comment) << "\n";
  MeshObj out;
  out.nearest = INFINITY;
  int first = 1;  // OBJ indices start at 1
  const auto f = [](double v) { return format_number(static_cast<double>(static_cast<float>(v))); };
  for (std::size_t k = 0; k < scene.objects.size(); ++k) {
    const TorusObject& o = scene.objects[k];
    if (!o.tessellation) throw InputError("mesh: object " + std::to_string(k) + " is analytic: tessellate first");
    const TriangleMesh mesh =
        make_torus_mesh(o.major_radius, o.minor_radius, o.tessellation->rings, o.tessellation->sides);
    obj << "g object" << k << "\n";
    std::vector<Vec3> points;
    for (const Vec3& p : mesh.positions) {
      const Vec3 e = frame.point(frame.object_space ? p : o.world_from_object.apply_point(p));
      points.push_back(e);
      out.nearest = std::min(out.nearest, glm::length(e));
      obj << "v " << f(e.x) << " " << f(e.y) << " " << f(e.z) << "\n";
    }
    for (std::size_t i = 0; i < mesh.normals.size(); ++i) {
      Vec3 n = frame.vector(frame.object_space ? mesh.normals[i] : o.world_from_object.apply_normal(mesh.normals[i]));
      if (frame.unit_normals_facing_origin) {
        n = glm::normalize(n);
        if (glm::dot(n, -points[i]) < 0.0) n = -n;
      }
      obj << "vn " << f(n.x) << " " << f(n.y) << " " << f(n.z) << "\n";
    }
    for (const auto& t : mesh.triangles)
      obj << "f " << first + t[0] << "//" << first + t[0] << " " << first + t[1] << "//" << first + t[1] << " "
          << first + t[2] << "//" << first + t[2] << "\n";
    first += static_cast<int>(mesh.positions.size());
  }
  out.text = obj.str();
  return out;
}

}  // namespace adsx
