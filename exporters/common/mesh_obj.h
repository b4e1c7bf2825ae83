#pragma once
// The mesh torus of every object of a tessellated scene as a Wavefront OBJ: `v`, `vn`
// and `f a//a b//b c//c` lines, one group `g object<k>` per object, vertices in the order
// of geometry/torus_mesh.h. Positions are world_from_object · p and normals M^-T · n
// (not normalised: normalising after interpolation gives the reference's normal), both
// mapped through `frame` in double and written as the float they round to (exactly:
// strtof reads each back as that float). Throws InputError for an analytic object.

#include "scene/scene.h"

#include <functional>
#include <string>

namespace adsx {

struct ObjFrame {
  // World → the OBJ's space; the identity by default (world space).
  std::function<Vec3(const Vec3&)> point = [](const Vec3& p) { return p; };
  std::function<Vec3(const Vec3&)> vector = [](const Vec3& v) { return v; };
  // Unit normals turned to face the origin of the OBJ's space from their vertex (the eye,
  // in an eye-space OBJ): for per-vertex lighting that cannot flip them itself.
  bool unit_normals_facing_origin = false;
  // Object space: each object's own vertices and normals, world_from_object not applied
  // (`point` and `vector` still are).
  bool object_space = false;
};

struct MeshObj {
  std::string text;
  double nearest = 0.0;  // the smallest distance of a vertex from the OBJ's origin
};

MeshObj write_mesh_obj(const Scene& scene, const ObjFrame& frame = {}, const std::string& comment = "");

}  // namespace adsx
