#pragma once
// The reference renderer: the normative ADS model (docs/model.md) on analytic or mesh tori,
// written to the canonical image (image/image.h). Conventions: world space right-handed,
// +y up; camera and sampling as in scene/camera.h; normals face the viewer; colours
// linear and unclamped, computed in double and rounded to float32 once per pixel.
// Output is bit-identical for every thread count, every run and every instruction set:
// each pixel is computed by one thread from the scene alone, samples are summed in a
// fixed order, and the SIMD paths (8 primary rays or 8 hits at a time) repeat the scalar
// operations lane by lane. Tiles no object can reach are not traced.
// The kernel is specialised for the scene's effect set, so a term, attenuation, spot
// cone or shadow ray the scene does not use costs nothing (docs/model.md, "Effects").
// A scene's conventions (scene/conventions.h) are its model: the same kernels follow
// them with per-render switches (the light loop's gate and weight, the normal's face
// flip, the highlight's view vector, the Blinn–Phong exponent), shadows included.
// render() throws InputError only for scenes that bypassed validation.

#include "geometry/torus.h"
#include "image/image.h"
#include "scene/scene.h"

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace adsx {

// The arithmetic of the reference (docs/accuracy.md, "precision"). float64 is the
// reference. float32: each analytic torus's rays (primary and shadow) are moved to
// object space and solved in float (geometry/torus_float.h), and the light loop at its
// hits runs in float (render/float_lane.h); meshes and the camera ray stay double.
enum class Precision { float64, float32 };

struct RenderOptions {
  int threads = 0;                // 0: one per hardware thread
  int samples_per_pixel = 0;      // 0: the scene's; else 1 or n*n, overriding it
  bool extra_channels = false;    // also write N.X/Y/Z, Z and id
  // The accuracy/time study only (docs/accuracy.md); the defaults are the reference.
  TorusSolver solver = TorusSolver::robust;  // analytic tori, primary rays
  Precision precision = Precision::float64;
};
// (The knobs that switch one optimisation off, for tests and benchmarks, are in
// render/tuning.h.)

struct RenderStats {
  Effects effects;                 // the kernel that ran
  int threads = 0;
  bool reused_pixels = false;      // the image took a released image's pixels (image.h)
  std::int64_t primary_rays = 0;   // camera samples traced
  std::int64_t hits = 0;           // samples that hit an object
  std::int64_t shadow_rays = 0;
  std::int64_t coherent_solves = 0;  // primary rays answered by intersect_torus_near's fast path
  std::int64_t rays_in_empty_tiles = 0;  // of primary_rays: in tiles no object can reach, not traced
  // Only coverage was asked of the primary rays (no diffuse or specular term, one
  // ambient colour): each ray's any-hit answer, no first root, no normal, no shading.
  bool coverage_only = false;
  // Wall-clock phases of the whole render: setup (preparing the scene, building mesh
  // BVHs), and, summed over threads then divided by the thread count, intersection,
  // shading and output.
  double seconds_setup = 0.0;
  double seconds_intersect = 0.0;
  double seconds_shade = 0.0;
  double seconds_output = 0.0;
  double seconds_total = 0.0;      // wall clock of render()
  double rays_per_second() const {
    return seconds_total > 0.0 ? static_cast<double>(primary_rays) / seconds_total : 0.0;
  }
};

Image render(const Scene& scene, const RenderOptions& options = {}, RenderStats* stats = nullptr);

// One camera sample traced exactly as render() traces it, with the double-precision
// terms before they are averaged and rounded to float: for tests and `adsx trace`.
struct SampleProbe {
  bool hit = false;
  int object = -1;       // index into Scene::objects
  double t = 0.0;        // world distance along the unit camera ray
  Vec3 point{0.0};       // world hit point
  Vec3 normal{0.0};      // world shading normal: facing the viewer, unless the scene is one-sided
  Vec3 outward_normal{0.0};  // the same normal before it was turned to face the viewer
  int triangle = -1;         // a mesh hit: its triangle, and the barycentrics of its
  double barycentric[3] = {0.0, 0.0, 0.0};  // vertices 0, 1, 2 (geometry/mesh_accel.h)
  Rgb ambient{0.0}, diffuse{0.0}, specular{0.0};
};
SampleProbe probe_sample(const Scene& scene, double px, double py);
// The samples at (px[i], py[i]) shaded together as render() shades a tile's hits:
// runs of hits on one analytic torus in SIMD lanes. For the tests that hold the lanes
// to probe_sample's bits.
std::vector<SampleProbe> probe_samples(const Scene& scene, const std::vector<double>& px,
                                       const std::vector<double>& py);

}  // namespace adsx
