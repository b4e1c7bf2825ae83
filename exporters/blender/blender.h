#pragma once
// The Blender backend (docs/exporters.md, "Blender"): turns a Scene into data for the
// driver script (driver.py, embedded here), which builds the scene in Blender 3.4+ and
// renders it with Cycles. Two modes:
//   shader_nodes  the model evaluated in Cycles shader math, terms in shader AOVs,
//                 emitted through an Emission shader: exact to ~1e-5 (no shadows);
//   physical      Blender lamps and a Diffuse BSDF (+ Ashikhmin–Shirley glossy), one
//                 lamp per render: diffuse exact away from silhouettes, specular only
//                 an approximation, ambient not rendered.
// Conventions: every number the driver gets is in the camera-aligned frame of
// blender_frame (below), a rigid motion of adsx's world in which the camera's rotation
// is the identity (exact in Blender's float Euler angles). Analytic tori are
// replaced by the mesh torus of a stated tessellation (tessellated_scene), and that
// Scene is what the comparison must render with the reference. Scene text reaches
// Python only as escaped data (script_value.h). Errors: InputError for scenes that
// cannot be written (non-finite numbers, invalid UTF-8 paths).

#include "core/vec.h"
#include "exporters/blender/script_value.h"
#include "exporters/common/backend.h"
#include "scene/scene.h"

#include <array>
#include <string>
#include <vector>

namespace adsx {

enum class BlenderMode { shader_nodes, physical };

// Deliberate mistakes, for negative-control tests only: each must make a conformance
// check fail (or the run fail), proving the check can see it.
enum class BlenderFault {
  none,
  wrong_axes,        // camera turned to Blender's +z up while the scene is in the camera frame
  horizontal_fov,    // fov_y used as the horizontal angle
  default_sampling,  // Blender's defaults: 16 jittered samples, Blackman–Harris 1.5
  denoise,           // use_denoising left on (this build has no OIDN: render fails)
  python_error,      // the job raises a Python exception before building anything
  crash_process,     // the job kills Blender with SIGKILL
  plain_power,       // highlights as POWER(c, n) in float (off by n·1e-7 of the peak)
  rotated_camera,    // scene and camera turned +90° about x together (Blender's z-up):
                     // the same picture, but the camera rotation is float-rounded
};

struct BlenderOptions {
  BlenderMode mode = BlenderMode::shader_nodes;
  // Used for objects without their own tessellation (backend.h explains the default).
  Tessellation default_tessellation = default_mesh_tessellation;
  int threads = 1;  // Cycles threads; at 1 spp the image does not depend on it
  BlenderFault fault = BlenderFault::none;
};

// Shader-node mode: exact, or not expressible (shadows; a sample pattern other than the
// n×n grid). Physical mode: approximate, with what is approximate in the reason.
Expressibility blender_expressibility(const Scene& scene, const BlenderOptions& options);

// The scene Blender actually renders: every object without a tessellation gets
// options.default_tessellation. Render this one with the reference to compare.
Scene tessellated_scene(const Scene& scene, const BlenderOptions& options);

// The frame Blender gets the scene in: adsx world → rotation · (p − pivot), with the
// rotation's rows the camera's right, true up and back (−forward). In it the camera
// sits at (0, 0, d) looking down −z with +y up, its rotation is the identity, and the
// objects are near the origin. Why: Cycles builds camera rays in float32, and Blender
// stores an object's rotation as float Euler angles, so any other camera rotation is
// off by ~4e-8 rad (cos(π/2) in float is −4.4e-8) — 1.4e4 units away (golden
// far-camera) that shifted the image by 6e-4 units, 0.2 of diffuse at the terminator.
// The identity and a float-exact d are stored exactly. The model is invariant under
// rigid motions, so the terms are unchanged. d is the depth of the objects' mean
// centre, rounded to float.
struct BlenderFrame {
  Vec3 right, forward, true_up;  // the camera basis in adsx world axes; rows right, true_up, −forward
  Vec3 pivot;                    // the world point at the frame's origin
  double camera_distance = 0.0;  // d: the camera is at (0, 0, d)
  bool z_up = false;             // the rotated_camera fault: everything turned +90° about x
  Vec3 point(const Vec3& world) const { return vector(world - pivot); }
  Vec3 vector(const Vec3& world) const;
  Vec3 world_point(const Vec3& framed) const { return world_vector(framed) + pivot; }
  Vec3 world_vector(const Vec3& framed) const;
};
BlenderFrame blender_frame(const Scene& scene, BlenderFault fault = BlenderFault::none);

// Camera-to-frame, row-major (m[row*4 + col]): the identity rotation and the eye
// (0, 0, d). The camera looks down its local −z.
std::array<double, 16> blender_camera_matrix(const BlenderFrame& frame, BlenderFault fault);

// One render job for the driver. `scene` should come from tessellated_scene.
// `light_index` >= 0 restricts a physical-mode job to that one light (one lamp per
// render); shader-node jobs use every light and must pass -1.
struct BlenderJobPaths {
  std::string output_exr;  // Blender's multilayer EXR (absolute path)
  std::string status;      // status file the driver writes after the job
};
ScriptValue blender_job(const Scene& scene, const BlenderOptions& options,
                        const BlenderJobPaths& paths, int light_index = -1);

// The driver script (driver.py) verbatim.
const std::string& blender_driver_source();

// A self-contained script: the driver, the jobs as a Python literal, and a call to
// main. Run it with `blender -b --factory-startup -noaudio --python-exit-code 1 -P it`.
std::string blender_script(const std::vector<ScriptValue>& jobs);

// For `adsx export --to blender`: the self-contained script of one scene, tessellated
// with options.default_tessellation; Blender writes output_exr (physical mode: one
// file per light, output_exr + ".light<k>.exr") and a status file next to each.
std::string blender_script_for_scene(const Scene& scene, const BlenderOptions& options,
                                     const std::string& output_exr);

// A JSON manifest {"jobs": [...]} for `-P driver.py -- --manifest file`.
std::string blender_manifest(const std::vector<ScriptValue>& jobs);

}  // namespace adsx
