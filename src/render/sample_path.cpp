// The scalar sample path (sample_path.h): the hit test and the shadow ray.

#include "render/sample_path.h"

#include <cmath>

namespace adsx::render_detail {

bool culled(const PreparedObject& obj, const Ray& ray, double nearest) {
  const Vec3 oc = ray.origin - obj.world_centre;
  const double b = glm::dot(oc, ray.dir);
  const double c = glm::dot(oc, oc) - obj.cull_radius_squared;
  if (c <= 0.0) return false;  // the origin is inside the sphere
  const double disc = b * b - c;
  if (b >= 0.0 || disc < 0.0) return true;  // pointing away, or passing by
  if (nearest == infinity) return false;    // nothing nearer yet: no need for the entry
  return -b - std::sqrt(disc) > nearest;   // enters only behind a nearer hit
}

void intersect_mesh(const PreparedObject& obj, int k, const Ray& local, double& nearest,
                    SampleHit& hit) {
  if (auto h = obj.mesh->intersect(local, 0.0, nearest)) {
    nearest = h->t;
    hit.object = k;
    hit.mesh_hit = *h;
    hit.p_object = local.at(h->t);
  }
}

RayF float_ray(const PreparedObject& obj, const Ray& world) {
  const glm::vec4 o = obj.object_from_world_f * glm::vec4(glm::vec3(world.origin), 1.0f);
  const glm::vec4 d = obj.object_from_world_f * glm::vec4(glm::vec3(world.dir), 0.0f);
  return RayF{glm::vec3(o), glm::vec3(d)};
}

bool intersect_sample(const Prepared& prep, const Ray& ray, const SampleHit* near, SampleHit& hit) {
  hit.object = -1;
  bool coherent = false;
  double nearest = infinity;
  for (std::size_t k = 0; k < prep.objects.size(); ++k) {
    const PreparedObject& obj = prep.objects[k];
    if (culled(obj, ray, nearest)) continue;
    // The object-space ray keeps t: dir is transformed without renormalising.
    if (prep.float32 && !obj.mesh) {  // Precision::float32: the ray moved and solved in float
      const RayF local_f = float_ray(obj, ray);
      if (const std::optional<float> t =
              intersect_torus_float(obj.torus, local_f, 0.0f, static_cast<float>(nearest))) {
        nearest = *t;
        hit.object = static_cast<int>(k);
        hit.p_object = Vec3(local_f.origin + *t * local_f.dir);
      }
      continue;
    }
    const Ray local = obj.object_from_world.apply(ray);
    if (obj.mesh) {
      intersect_mesh(obj, static_cast<int>(k), local, nearest, hit);
    } else {
      const bool hinted = prep.coherent && near && near->object == static_cast<int>(k);
      TorusSolveInfo info;
      const std::optional<double> t =
          hinted ? intersect_torus_near(obj.torus, local, 0.0, nearest, near->t, &info)
                 : intersect_torus(obj.torus, local, 0.0, nearest, prep.solver);
      coherent = coherent || info.used_hint;
      if (t) {
        nearest = *t;
        hit.object = static_cast<int>(k);
        hit.p_object = local.at(*t);
      }
    }
  }
  hit.t = nearest;
  return coherent;
}

bool occluded(const Prepared& prep, const Vec3& p, const Vec3& n, const Vec3& l,
              double t_max, double offset, std::int64_t& shadow_rays) {
  ++shadow_rays;
  const Ray ray{p + offset * n, l};
  for (const PreparedObject& obj : prep.objects) {
    if (prep.float32 && !obj.mesh) {
      if (intersect_torus_float(obj.torus, float_ray(obj, ray), 0.0f, static_cast<float>(t_max)))
        return true;
      continue;
    }
    const Ray local = obj.object_from_world.apply(ray);
    if (obj.mesh ? obj.mesh->occluded(local, 0.0, t_max)
                 : torus_occludes(obj.torus, local, 0.0, t_max))
      return true;
  }
  return false;
}

}  // namespace adsx::render_detail
