#pragma once
// Ray queries against a triangle mesh: a BVH over watertight ray/triangle tests
// (Woop, Benthin, Wald 2013), so that a ray through a shared edge or vertex hits
// exactly one of the triangles and never slips between them. Object space, double.
// The accelerator keeps its own copy of the mesh.

#include "core/ray.h"
#include "geometry/torus_mesh.h"

#include <cstdint>
#include <optional>
#include <vector>

namespace adsx {

struct MeshHit {
  double t = 0.0;
  double b0 = 0.0, b1 = 0.0, b2 = 0.0;  // barycentrics of the triangle's vertices 0,1,2
  int triangle = -1;
};

class MeshAccel {
 public:
  explicit MeshAccel(TriangleMesh mesh);

  // Nearest hit with t_min < t < t_max.
  std::optional<MeshHit> intersect(const Ray& ray, double t_min, double t_max) const;
  // Any hit with t_min < t < t_max.
  bool occluded(const Ray& ray, double t_min, double t_max) const;

  // normalize(b0·n0 + b1·n1 + b2·n2): the smooth shading normal, as Cycles computes it.
  Vec3 shading_normal(const MeshHit& hit) const;
  // The geometric normal of the hit triangle, from its counter-clockwise winding.
  Vec3 geometric_normal(const MeshHit& hit) const;

  const TriangleMesh& mesh() const { return mesh_; }

 private:
  TriangleMesh mesh_;
};

}  // namespace adsx
