#pragma once
// The scene as the reference renderer uses it, prepared once per render (prepare.cpp):
// transforms inverted, lights normalised, every light × material colour product the
// kernels need multiplied out. Internal to src/render; world units, radians, the
// conventions of render/renderer.h.

#include "core/transform.h"
#include "geometry/mesh_accel.h"
#include "geometry/torus.h"
#include "geometry/torus_packet.h"
#include "render/light_loop.h"
#include "render/renderer.h"
#include "render/tuning.h"
#include "render/shade_lanes.h"
#include "scene/camera.h"
#include "scene/scene.h"
#include "shading/ads.h"

#include <glm/mat4x4.hpp>

#include <memory>
#include <vector>

namespace adsx::render_detail {

struct PreparedObject {
  Transform world_from_object;
  Transform object_from_world;
  glm::mat4 object_from_world_f{1.0f};  // Precision::float32: object_from_world in float
  Torus torus;
  std::shared_ptr<const MeshAccel> mesh;  // null: the analytic torus
  int material = 0;
  double world_size = 0.0;  // bounding radius in world units, for offsets
  Vec3 world_centre{0.0};   // centre of the bounding sphere in world space
  // Squared radius of a world-space sphere that contains the object with a margin of
  // 1e-9 of its size: the torus touches its bounding sphere along the outer equator,
  // so the cull must never reject a ray that grazes the surface there.
  double cull_radius_squared = 0.0;
  // The cull sphere seen from the eye, for tile_misses_everything: the direction to its
  // centre and its angular radius; eye_near_cull when the eye is (nearly) inside it.
  Vec3 eye_to_centre{0.0};
  double cull_angle = 0.0;
  bool eye_near_cull = true;
};

struct PreparedMaterial {
  Rgb ambient{0.0};                  // (global_ambient + Σ La) ⊙ Ka
  std::vector<ShadingLight> lights;  // the scene's lights with these colours multiplied in
  double shininess = 0.0;            // model_shininess: the exponent the model uses
};

struct Prepared {
  PinholeCamera camera;
  std::vector<PreparedObject> objects;
  std::vector<PreparedMaterial> materials;
  std::vector<SampleOffset> offsets;
  HighlightModel highlight = HighlightModel::phong;
  bool extra_channels = false;
  TorusSolver solver = TorusSolver::robust;
  bool gouraud = false;
  bool coherent = true;  // neighbouring hits start the robust solver's coherent path
  bool float32 = false;  // Precision::float32: the tori's rays solved in float
  TorusPacketFunction packet = nullptr;  // the coherent path, 16 samples at a time
  TorusOccludesPacketFunction occludes_packet = nullptr;  // shadow rays, 8 at a time
  bool skip_empty_tiles = true;
  // Only coverage is asked of the primary rays (cover_samples): no diffuse or specular
  // term, no extra channel, the robust solver, and one ambient colour for every
  // object, so that which object a sample meets does not change its value.
  bool coverage_only = false;
  std::vector<float> coverage_pixels;  // film.h's coverage_pixels, when coverage_only
  bool lane_shading = true;
  // The scene's conventions (scene/conventions.h), the light loop's and its callers'
  // rules; the Blinn–Phong exponent ×3 is in PreparedMaterial::shininess.
  LightRules rules;
  Vec3 backward{0.0};  // −camera.forward: a viewer at infinity's V
};

Prepared prepare(const Scene& scene, const TunedRenderOptions& options);

}  // namespace adsx::render_detail
