// BVH over watertight ray/triangle tests (Woop, Benthin, Wald, "Watertight Ray/Triangle
// Intersection", JCGT 2013), in double.

#include "geometry/mesh_accel.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace adsx {
namespace {

// Leaves hold at most this many triangles: small enough that a leaf test is cheap,
// large enough to keep the tree shallow.
constexpr int max_leaf_size = 4;
// Slab distances are computed with rounding; widening t_far by 2γ(3) (pbrt-v4,
// Bounds3::IntersectP) makes the box test conservative so no triangle is skipped.
constexpr double box_t_far_scale = 1.0 + 2.0 * (3.0 * 0x1.0p-53) / (1.0 - 3.0 * 0x1.0p-53);

// Per-ray constants of the watertight test: the dominant axis kz and the shear.
struct ShearedRay {
  int kx, ky, kz;
  double sx, sy, sz;
  Vec3 inv_dir;
};

ShearedRay shear(const Ray& ray) {
  ShearedRay s;
  const Vec3 a = glm::abs(ray.dir);
  s.kz = (a.x > a.y) ? (a.x > a.z ? 0 : 2) : (a.y > a.z ? 1 : 2);
  s.kx = (s.kz + 1) % 3;
  s.ky = (s.kx + 1) % 3;
  if (ray.dir[s.kz] < 0.0) std::swap(s.kx, s.ky);  // keep the winding
  s.sx = ray.dir[s.kx] / ray.dir[s.kz];
  s.sy = ray.dir[s.ky] / ray.dir[s.kz];
  s.sz = 1.0 / ray.dir[s.kz];
  s.inv_dir = Vec3(1.0 / ray.dir.x, 1.0 / ray.dir.y, 1.0 / ray.dir.z);
  return s;
}

// Watertight test; on a hit in (t_min, t_max) writes t and barycentrics.
bool hit_triangle(const Ray& ray, const ShearedRay& s, const Vec3& v0, const Vec3& v1,
                  const Vec3& v2, double t_min, double t_max, MeshHit& out) {
  const Vec3 A = v0 - ray.origin, B = v1 - ray.origin, C = v2 - ray.origin;
  const double ax = A[s.kx] - s.sx * A[s.kz], ay = A[s.ky] - s.sy * A[s.kz];
  const double bx = B[s.kx] - s.sx * B[s.kz], by = B[s.ky] - s.sy * B[s.kz];
  const double cx = C[s.kx] - s.sx * C[s.kz], cy = C[s.ky] - s.sy * C[s.kz];
  // Edge functions: a shared edge gives exactly opposite values in its two triangles,
  // so a ray through it cannot miss both.
  const double U = cx * by - cy * bx;
  const double V = ax * cy - ay * cx;
  const double W = bx * ay - by * ax;
  if ((U < 0.0 || V < 0.0 || W < 0.0) && (U > 0.0 || V > 0.0 || W > 0.0)) return false;
  const double det = U + V + W;
  if (det == 0.0) return false;  // ray in the triangle's plane
  const double T = U * (s.sz * A[s.kz]) + V * (s.sz * B[s.kz]) + W * (s.sz * C[s.kz]);
  const double t = T / det;
  if (!(t > t_min && t < t_max)) return false;
  out.t = t;
  out.b0 = U / det;
  out.b1 = V / det;
  out.b2 = W / det;
  return true;
}

bool hit_box(const Ray& ray, const ShearedRay& s, const Vec3& lo, const Vec3& hi, double t_min,
             double t_max) {
  double t0 = t_min, t1 = t_max;
  for (int k = 0; k < 3; ++k) {
    if (ray.dir[k] == 0.0) {
      if (ray.origin[k] < lo[k] || ray.origin[k] > hi[k]) return false;
      continue;
    }
    double a = (lo[k] - ray.origin[k]) * s.inv_dir[k];
    double b = (hi[k] - ray.origin[k]) * s.inv_dir[k];
    if (a > b) std::swap(a, b);
    b *= box_t_far_scale;
    t0 = std::max(t0, a);
    t1 = std::min(t1, b);
    if (t0 > t1) return false;
  }
  return true;
}

}  // namespace

std::optional<MeshHit> intersect_triangle(const Ray& ray, const Vec3& v0, const Vec3& v1,
                                          const Vec3& v2, double t_min, double t_max) {
  const ShearedRay s = shear(ray);
  if (!(std::isfinite(s.sx) && std::isfinite(s.sy) && std::isfinite(s.sz))) return std::nullopt;
  MeshHit h;
  if (!hit_triangle(ray, s, v0, v1, v2, t_min, t_max, h)) return std::nullopt;
  return h;
}

MeshAccel::MeshAccel(TriangleMesh mesh) : mesh_(std::move(mesh)) {
  const int n = int(mesh_.triangles.size());
  std::vector<Vec3> centroids(n);
  order_.resize(n);
  for (int i = 0; i < n; ++i) {
    const auto& tri = mesh_.triangles[i];
    centroids[i] = (mesh_.positions[tri[0]] + mesh_.positions[tri[1]] + mesh_.positions[tri[2]]) / 3.0;
    order_[i] = i;
  }
  nodes_.reserve(n > 0 ? 2 * (n / max_leaf_size + 1) : 1);
  if (n > 0) build(0, n, centroids);
}

// Builds the subtree over order_[begin, end) and returns its node index.
int MeshAccel::build(int begin, int end, std::vector<Vec3>& centroids) {
  const int index = int(nodes_.size());
  nodes_.emplace_back();
  Vec3 lo(std::numeric_limits<double>::infinity()), hi(-std::numeric_limits<double>::infinity());
  Vec3 clo = lo, chi = hi;
  for (int i = begin; i < end; ++i) {
    for (int v : mesh_.triangles[order_[i]]) {
      lo = glm::min(lo, mesh_.positions[v]);
      hi = glm::max(hi, mesh_.positions[v]);
    }
    clo = glm::min(clo, centroids[order_[i]]);
    chi = glm::max(chi, centroids[order_[i]]);
  }
  nodes_[index].lo = lo;
  nodes_[index].hi = hi;
  if (end - begin <= max_leaf_size) {
    nodes_[index].first = begin;
    nodes_[index].count = end - begin;
    return index;
  }
  const Vec3 extent = chi - clo;
  const int axis = (extent.x >= extent.y && extent.x >= extent.z) ? 0 : (extent.y >= extent.z ? 1 : 2);
  const int mid = begin + (end - begin) / 2;
  // A total order (centroid, then index) makes the split sets unique.
  std::nth_element(order_.begin() + begin, order_.begin() + mid, order_.begin() + end,
                   [&](int a, int b) {
                     const double ca = centroids[a][axis], cb = centroids[b][axis];
                     return ca < cb || (ca == cb && a < b);
                   });
  build(begin, mid, centroids);
  const int right = build(mid, end, centroids);
  nodes_[index].first = right;
  nodes_[index].axis = axis;
  return index;
}

template <bool any_hit>
bool MeshAccel::traverse(const Ray& ray, double t_min, double t_max, MeshHit* hit) const {
  if (nodes_.empty()) return false;
  const ShearedRay s = shear(ray);
  if (!(std::isfinite(s.sx) && std::isfinite(s.sy) && std::isfinite(s.sz))) return false;
  int stack[128];
  int top = 0;
  stack[top++] = 0;
  bool found = false;
  double best = t_max;
  while (top > 0) {
    const Node& node = nodes_[stack[--top]];
    if (!hit_box(ray, s, node.lo, node.hi, t_min, found ? std::nextafter(best, infinity) : best)) continue;
    if (node.count > 0) {
      for (int i = node.first; i < node.first + node.count; ++i) {
        const int tri = order_[i];
        const auto& v = mesh_.triangles[tri];
        MeshHit h;
        // Ties at equal t go to the lower index: widen the range by one ulp for them.
        const double limit = (found && tri < hit->triangle) ? std::nextafter(best, infinity) : best;
        if (!hit_triangle(ray, s, mesh_.positions[v[0]], mesh_.positions[v[1]],
                          mesh_.positions[v[2]], t_min, any_hit ? t_max : limit, h))
          continue;
        if (any_hit) return true;
        h.triangle = tri;
        *hit = h;
        best = h.t;
        found = true;
      }
      continue;
    }
    // Visit the nearer child first.
    const int left = int(&node - nodes_.data()) + 1, right = node.first;
    if (ray.dir[node.axis] >= 0.0) {
      stack[top++] = right;
      stack[top++] = left;
    } else {
      stack[top++] = left;
      stack[top++] = right;
    }
  }
  return found;
}

std::optional<MeshHit> MeshAccel::intersect(const Ray& ray, double t_min, double t_max) const {
  MeshHit hit;
  if (!traverse<false>(ray, t_min, t_max, &hit)) return std::nullopt;
  return hit;
}

bool MeshAccel::occluded(const Ray& ray, double t_min, double t_max) const {
  return traverse<true>(ray, t_min, t_max, nullptr);
}

Vec3 MeshAccel::shading_normal(const MeshHit& hit) const {
  const auto& v = mesh_.triangles[hit.triangle];
  const Vec3 n = hit.b0 * mesh_.normals[v[0]] + hit.b1 * mesh_.normals[v[1]] + hit.b2 * mesh_.normals[v[2]];
  const double len = glm::length(n);
  // Opposite vertex normals can cancel (only on degenerate meshes): fall back to the
  // geometric normal rather than return NaN.
  return len > 0.0 ? n / len : geometric_normal(hit);
}

Vec3 MeshAccel::geometric_normal(const MeshHit& hit) const {
  const auto& v = mesh_.triangles[hit.triangle];
  const Vec3& p0 = mesh_.positions[v[0]];
  const Vec3 n = glm::cross(mesh_.positions[v[1]] - p0, mesh_.positions[v[2]] - p0);
  const double len = glm::length(n);
  return len > 0.0 ? n / len : Vec3(0.0, 1.0, 0.0);
}

}  // namespace adsx
