// The sample path in lanes (lane_path.h): primary-ray packets, camera rays, shadow
// packets.

#include "render/lane_path.h"

#include "render/depth_hint.h"
#include "render/ray_lanes.h"

#include <algorithm>

namespace adsx::render_detail {

namespace {

// The coherent path's start for lane i (depth_hint.h): NaN when its nearest neighbour
// missed this object; a farther one that missed shortens the line.
double depth_hint(const Neighbours& from, int lane, int object) {
  const SampleHit* near = from.nearest + lane * from.lane_stride;
  double t[3];
  int count = 0;
  for (; count < from.rows; ++count) {
    const SampleHit& earlier = near[-static_cast<std::ptrdiff_t>(count * from.row_stride)];
    if (earlier.object != object) break;
    t[count] = earlier.t;
  }
  return continued_depth(t, count);
}

}  // namespace

int intersect_samples(const Prepared& prep, const Ray* rays, const Neighbours& from, int n,
                      SampleHit* hits) {
  double nearest[ray_lanes];
  double dir[3][ray_lanes];
  for (int i = 0; i < ray_lanes; ++i) {
    const Ray& ray = rays[i < n ? i : 0];  // spare lanes repeat a real ray
    for (int axis = 0; axis < 3; ++axis) dir[axis][i] = ray.dir[axis];
    nearest[i] = infinity;
    if (i < n) hits[i].object = -1;
  }
  const Vec3& eye = rays[0].origin;
  const unsigned lanes = (1u << n) - 1u;
  unsigned coherent = 0;
  for (std::size_t k = 0; k < prep.objects.size(); ++k) {
    const PreparedObject& obj = prep.objects[k];
    const int index = static_cast<int>(k);
    if (obj.mesh) {
      for (int i = 0; i < n; ++i)
        if (!culled(obj, rays[i], nearest[i]))
          intersect_mesh(obj, index, obj.object_from_world.apply(rays[i]), nearest[i], hits[i]);
      continue;
    }
    const Vec3 oc = eye - obj.world_centre;
    TorusRayPacket packet;  // every field is set below (zeroing it first cost ~2% of a render)
    packet.active = lanes & reaching_lanes(&oc.x, glm::dot(oc, oc) - obj.cull_radius_squared,
                                           dir, nearest);
    if (packet.active == 0) continue;
    apply_vector_lanes(obj.object_from_world.matrix(), dir, packet.dir);
    const Vec3 origin = obj.object_from_world.apply_point(eye);
    for (int i = 0; i < ray_lanes; ++i) {
      for (int axis = 0; axis < 3; ++axis) packet.origin[axis][i] = origin[axis];
      packet.t_max[i] = nearest[i];
      packet.t_hint[i] = depth_hint(from, i < n ? i : 0, index);
    }
    TorusPacketResult result;
    prep.packet(obj.torus, packet, 0.0, result);
    coherent |= result.coherent;
    for (int i = 0; i < n; ++i)
      if (result.hit & (1u << i)) {
        const double t = result.t[i];
        nearest[i] = t;
        hits[i].object = index;
        // Ray::at of the object-space ray.
        hits[i].p_object = Vec3(origin.x + t * packet.dir[0][i], origin.y + t * packet.dir[1][i],
                                origin.z + t * packet.dir[2][i]);
      }
  }
  for (int i = 0; i < n; ++i) hits[i].t = nearest[i];
  return count_lanes(coherent);
}

unsigned cover_samples(const Prepared& prep, const double dir[3][ray_lanes], int n) {
  double unbounded[ray_lanes];
  std::fill(unbounded, unbounded + ray_lanes, infinity);
  const Vec3& eye = prep.camera.eye;
  const unsigned lanes = (1u << n) - 1u;
  unsigned covered = 0;
  for (std::size_t k = 0; k < prep.objects.size() && covered != lanes; ++k) {
    const PreparedObject& obj = prep.objects[k];
    const unsigned open = lanes & ~covered;
    if (obj.mesh) {
      for (unsigned bits = open; bits != 0; bits &= bits - 1) {
        const int i = __builtin_ctz(bits);
        const Ray ray{eye, Vec3(dir[0][i], dir[1][i], dir[2][i])};  // camera_row's ray
        if (!culled(obj, ray, infinity) &&
            obj.mesh->occluded(obj.object_from_world.apply(ray), 0.0, infinity))
          covered |= 1u << i;
      }
      continue;
    }
    const Vec3 oc = eye - obj.world_centre;
    TorusRayPacket packet;
    packet.active = open & reaching_lanes(&oc.x, glm::dot(oc, oc) - obj.cull_radius_squared,
                                          dir, unbounded);
    if (packet.active == 0) continue;
    apply_vector_lanes(obj.object_from_world.matrix(), dir, packet.dir);
    const Vec3 origin = obj.object_from_world.apply_point(eye);
    for (int i = 0; i < ray_lanes; ++i) {
      for (int axis = 0; axis < 3; ++axis) packet.origin[axis][i] = origin[axis];
      packet.t_max[i] = infinity;
      packet.t_hint[i] = 0.0;  // not read
    }
    covered |= prep.occludes_packet(obj.torus, packet, 0.0);
  }
  return covered;
}

void camera_lanes(const Prepared& prep, int x0, int y, std::size_t first, std::size_t count,
                  double dir[3][ray_lanes]) {
  const std::size_t spp = prep.offsets.size();
  double px[ray_lanes], py[ray_lanes];
  for (int i = 0; i < ray_lanes; ++i) {
    const std::size_t sample = std::min(first + i, count - 1);  // spare lanes repeat one
    // One sample per pixel: no integer divisions by spp, two per lane otherwise.
    const std::size_t pixel = spp == 1 ? sample : sample / spp;
    const SampleOffset& o = prep.offsets[spp == 1 ? 0 : sample % spp];
    px[i] = x0 + static_cast<int>(pixel) + 0.5 + o.dx;
    py[i] = y + 0.5 + o.dy;
  }
  camera_directions(prep.camera, px, py, dir);
}

void camera_row(const Prepared& prep, int x0, int x1, int y, Ray* rays) {
  const std::size_t count = static_cast<std::size_t>(x1 - x0) * prep.offsets.size();
  for (std::size_t j = 0; j < count; j += ray_lanes) {
    double dir[3][ray_lanes];
    camera_lanes(prep, x0, y, j, count, dir);
    for (std::size_t i = 0; i < ray_lanes && j + i < count; ++i)
      rays[j + i] = Ray{prep.camera.eye, Vec3(dir[0][i], dir[1][i], dir[2][i])};
  }
}

unsigned batch_occluded(void* context, unsigned lanes, const LaneShadowRays& in) {
  BatchShadows& b = *static_cast<BatchShadows*>(context);
  lanes &= (1u << b.n) - 1u;
  if (lanes == 0) return 0;
  // The world rays (occluded()'s p + offset · n and l), 16 lanes as a torus packet has;
  // the lanes not cast repeat the first that is.
  double origin[3][ray_lanes], dir[3][ray_lanes], t_max[ray_lanes];
  for (unsigned bits = lanes; bits != 0; bits &= bits - 1) {
    const int i = __builtin_ctz(bits);
    const std::size_t k = b.batch[i];
    const double offset = shadow_offset(b.obj, b.rays[k], b.hits[k]);
    for (int axis = 0; axis < 3; ++axis) {
      origin[axis][i] = in.p[axis][i] + offset * in.n[axis][i];
      dir[axis][i] = in.l[axis][i];
    }
    t_max[i] = in.distance[i];
    ++b.shadow_rays;
  }
  const int first = __builtin_ctz(lanes);
  for (int i = 0; i < ray_lanes; ++i) {
    if (lanes & (1u << i)) continue;
    for (int axis = 0; axis < 3; ++axis) {
      origin[axis][i] = origin[axis][first];
      dir[axis][i] = dir[axis][first];
    }
    t_max[i] = t_max[first];
  }
  unsigned blocked = 0;
  for (const PreparedObject& obj : b.prep.objects) {
    const unsigned open = lanes & ~blocked;
    if (open == 0) break;
    if (obj.mesh) {
      for (unsigned bits = open; bits != 0; bits &= bits - 1) {
        const int i = __builtin_ctz(bits);
        const Ray world{Vec3(origin[0][i], origin[1][i], origin[2][i]),
                        Vec3(dir[0][i], dir[1][i], dir[2][i])};
        if (obj.mesh->occluded(obj.object_from_world.apply(world), 0.0, t_max[i])) blocked |= 1u << i;
      }
      continue;
    }
    TorusRayPacket packet;
    apply_point_lanes(obj.object_from_world.matrix(), origin, packet.origin);
    apply_vector_lanes(obj.object_from_world.matrix(), dir, packet.dir);
    std::copy(t_max, t_max + ray_lanes, packet.t_max);
    std::fill(packet.t_hint, packet.t_hint + ray_lanes, 0.0);  // not read
    packet.active = open;
    blocked |= b.prep.occludes_packet(obj.torus, packet, 0.0);
  }
  return blocked;
}

}  // namespace adsx::render_detail
