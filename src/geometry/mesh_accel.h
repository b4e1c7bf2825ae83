#pragma once
// Ray queries against a triangle mesh: a BVH over watertight ray/triangle tests
// (Woop, Benthin, Wald 2013), so that a ray through a shared edge or vertex hits
// exactly one of the triangles and never slips between them. Object space, double.
// The accelerator keeps its own copy of the mesh. The BVH is built deterministically
// (median split on centroids, ties by triangle index), and equal-t hits resolve to the
// lower triangle index, so results never depend on build or traversal order.
// Triangles are two-sided; t is in units of |dir|.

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

// The watertight test on one triangle (v0, v1, v2), two-sided: the hit with
// t_min < t < t_max, barycentrics of v0, v1, v2 (triangle left at -1). MeshAccel uses
// exactly this function, so a brute-force loop over it gives bit-identical hits.
std::optional<MeshHit> intersect_triangle(const Ray& ray, const Vec3& v0, const Vec3& v1,
                                          const Vec3& v2, double t_min, double t_max);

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
  struct Node {
    Vec3 lo{0.0}, hi{0.0};  // bounds
    int first = 0;          // leaf: first index into order_; inner: right child
    int count = 0;          // leaf: triangle count; inner: 0 (left child is this + 1)
    int axis = 0;           // inner: split axis, for front-to-back traversal
  };
  template <bool any_hit>
  bool traverse(const Ray& ray, double t_min, double t_max, MeshHit* hit) const;
  int build(int begin, int end, std::vector<Vec3>& centroids);

  TriangleMesh mesh_;
  std::vector<Node> nodes_;
  std::vector<int> order_;  // triangle indices, grouped by leaf
};

}  // namespace adsx
