// Scene → driver job data (blender.h). Everything geometric is done here in double and
// converted to Blender axes; the driver only builds nodes from the numbers.

#include "exporters/blender/blender.h"

#include "core/error.h"
#include "geometry/torus_mesh.h"
#include "scene/camera.h"
#include "shading/ads.h"

#include <algorithm>
#include <cmath>

namespace adsx {

namespace {

ScriptValue vec_value(const Vec3& v) { return ScriptValue::numbers({v.x, v.y, v.z}); }

int supersampling_factor(const Scene& scene) {
  return static_cast<int>(std::lround(std::sqrt(static_cast<double>(scene.image.samples_per_pixel))));
}

struct WorldMesh {
  std::vector<double> vertices;  // Blender axes, flat xyz
  std::vector<double> normals;   // Blender axes, M^-T n: unit only for rigid transforms
  std::vector<std::int64_t> triangles;
};

// The reference's mesh torus in the Blender frame. Everything is applied in double and
// Blender rounds the result once (~6e-8 of the coordinates, the objects being near the
// frame's origin).
WorldMesh world_mesh(const TorusObject& object, const BlenderFrame& frame) {
  const Tessellation& t = *object.tessellation;
  const TriangleMesh mesh = make_torus_mesh(object.major_radius, object.minor_radius, t.rings, t.sides);
  const Transform& m = object.world_from_object;
  WorldMesh out;
  out.vertices.reserve(mesh.positions.size() * 3);
  out.normals.reserve(mesh.normals.size() * 3);
  for (std::size_t i = 0; i < mesh.positions.size(); ++i) {
    const Vec3 p = frame.point(m.apply_point(mesh.positions[i]));
    // Not normalised per vertex: the driver normalises after interpolation, and the
    // reference interpolates in object space, then transforms. A linear map commutes
    // with the barycentric mix, so both give normalize(M^-T · mix(n)).
    const Vec3 n = frame.vector(m.apply_normal(mesh.normals[i]));
    out.vertices.insert(out.vertices.end(), {p.x, p.y, p.z});
    out.normals.insert(out.normals.end(), {n.x, n.y, n.z});
  }
  out.triangles.reserve(mesh.triangles.size() * 3);
  for (const auto& tri : mesh.triangles) out.triangles.insert(out.triangles.end(), {tri[0], tri[1], tri[2]});
  return out;
}

// Clip planes at camera-space depth (Blender clips by depth, like GL). A triangle's
// nearest and farthest points are vertices, so planes outside the vertex depth range
// never cut the mesh.
void clip_range(const BlenderFrame& frame, const std::vector<WorldMesh>& meshes, double& start, double& end) {
  double nearest = infinity, farthest = 0.0;
  for (const WorldMesh& mesh : meshes)
    for (std::size_t i = 0; i < mesh.vertices.size(); i += 3) {
      const Vec3 p(mesh.vertices[i], mesh.vertices[i + 1], mesh.vertices[i + 2]);
      // The eye is d behind the pivot along forward.
      const double depth = glm::dot(frame.world_vector(p), frame.forward) + frame.camera_distance;
      nearest = std::min(nearest, depth);
      farthest = std::max(farthest, depth);
    }
  // Blender's clip_start has a hard minimum of 1e-6; half the nearest depth keeps a
  // margin of many float ulps; a camera inside the torus gets the minimum.
  start = nearest > 2e-6 ? nearest * 0.5 : 1e-6;
  end = std::max(farthest, 1.0) * 2.0;
}

ScriptValue camera_value(const Scene& scene, const BlenderFrame& frame, const BlenderOptions& options,
                         const std::vector<WorldMesh>& meshes) {
  double start = 0.0, end = 0.0;
  clip_range(frame, meshes, start, end);
  const auto m = blender_camera_matrix(frame, options.fault);
  ScriptValue camera = ScriptValue::dict();
  camera.set("matrix_world", ScriptValue::numbers(std::vector<double>(m.begin(), m.end())));
  camera.set("fov", ScriptValue::number(radians(scene.camera.fov_y_deg)));
  camera.set("sensor_fit", ScriptValue::string(options.fault == BlenderFault::horizontal_fov ? "HORIZONTAL" : "VERTICAL"));
  camera.set("clip_start", ScriptValue::number(start));
  camera.set("clip_end", ScriptValue::number(end));
  return camera;
}

ScriptValue render_value(const BlenderOptions& options) {
  const bool defaults = options.fault == BlenderFault::default_sampling;
  ScriptValue render = ScriptValue::dict();
  // One sample is sample 0, which Cycles puts at the pixel centre; GAUSSIAN at the
  // minimum width 0.01 keeps it there to 2.4e-5 px (BOX would shift it by 4.9e-4 px).
  render.set("samples", ScriptValue::integer(defaults ? 16 : 1));
  render.set("adaptive_sampling", ScriptValue::boolean(defaults));
  render.set("denoising", ScriptValue::boolean(options.fault == BlenderFault::denoise));
  render.set("filter", ScriptValue::string(defaults ? "BLACKMAN_HARRIS" : "GAUSSIAN"));
  render.set("filter_width", ScriptValue::number(defaults ? 1.5 : 0.01));
  render.set("threads", ScriptValue::integer(std::max(0, options.threads)));
  return render;
}

// Light data in the Blender frame. to_light for directional lights; position,
// attenuation (null when it is 1) and spot data otherwise.
ScriptValue light_value(const Light& light, const BlenderFrame& frame) {
  ScriptValue v = ScriptValue::dict();
  if (light.type == LightType::directional) {
    v.set("type", ScriptValue::string("directional"));
    v.set("to_light", vec_value(frame.vector(-glm::normalize(light.direction))));
    return v;
  }
  v.set("type", ScriptValue::string(light.type == LightType::spot ? "spot" : "positional"));
  v.set("position", vec_value(frame.point(light.position)));
  const Attenuation& a = light.attenuation;
  v.set("attenuation", a.is_identity() ? ScriptValue()
                                       : ScriptValue::numbers({a.constant, a.linear, a.quadratic}));
  if (light.type == LightType::spot) {
    const Vec3 axis = frame.vector(glm::normalize(light.direction));
    ScriptValue spot = ScriptValue::dict();
    spot.set("axis", vec_value(axis));
    spot.set("minus_axis", vec_value(-axis));  // cosθ = −L·axis = L·(−axis)
    spot.set("cos_cutoff", ScriptValue::number(spot_cos_cutoff(light.cutoff_deg)));
    spot.set("exponent", ScriptValue::number(light.exponent));
    v.set("spot", spot);
  } else {
    v.set("spot", ScriptValue());
  }
  return v;
}

Rgb ambient_term(const Scene& scene, const Material& material) {
  Rgb sum = scene.global_ambient;
  for (const Light& light : scene.lights) sum += light.ambient;
  return mul(sum, material.ambient);
}

ScriptValue shader_material_value(const Scene& scene, std::size_t index) {
  const Material& m = scene.materials[index];
  ScriptValue v = ScriptValue::dict();
  v.set("blender_name", ScriptValue::string("adsx_material_" + std::to_string(index)));
  v.set("scene_name", ScriptValue::string(m.name));
  v.set("ambient_term", vec_value(ambient_term(scene, m)));
  v.set("shininess", ScriptValue::number(model_shininess(scene, m)));
  ScriptValue products = ScriptValue::list();
  for (const Light& light : scene.lights) {
    ScriptValue p = ScriptValue::dict();
    p.set("diffuse", vec_value(mul(light.diffuse, m.diffuse)));
    p.set("specular", vec_value(mul(light.specular, m.specular)));
    products.push(p);
  }
  v.set("light_products", products);
  return v;
}

// Physical mode, one light: the lamp is white and the BSDF colours carry Ld ⊙ Kd and
// Ls ⊙ Ks, because Cycles 3.4 ignores a lamp's separate diffuse/specular factors.
ScriptValue physical_material_value(const Scene& scene, std::size_t index, const Light& light) {
  const Material& m = scene.materials[index];
  ScriptValue v = ScriptValue::dict();
  v.set("blender_name", ScriptValue::string("adsx_material_" + std::to_string(index)));
  v.set("scene_name", ScriptValue::string(m.name));
  v.set("kd", vec_value(scene.effects.diffuse ? mul(light.diffuse, m.diffuse) : Rgb(0.0)));
  v.set("ks", vec_value(mul(light.specular, m.specular)));
  // Ashikhmin–Shirley exponent 2/α² − 2 with α = r²: r = (2/(n+2))^¼ gives (N·H)^n.
  v.set("glossy_roughness", scene.effects.specular
                                ? ScriptValue::number(std::pow(2.0 / (model_shininess(scene, m) + 2.0), 0.25))
                                : ScriptValue());
  return v;
}

// Lamp matrix: translation at the light; local −z along the light's travel (suns).
std::array<double, 16> lamp_matrix(const Light& light, const BlenderFrame& frame) {
  const Vec3 z = light.type == LightType::directional ? frame.vector(-glm::normalize(light.direction))
                                                      : Vec3(0.0, 0.0, 1.0);
  const Vec3 helper = std::abs(z.x) < 0.9 ? Vec3(1.0, 0.0, 0.0) : Vec3(0.0, 1.0, 0.0);
  const Vec3 x = glm::normalize(glm::cross(helper, z));
  const Vec3 y = glm::cross(z, x);
  const Vec3 t = light.type == LightType::directional ? Vec3(0.0) : frame.point(light.position);
  return {x.x, y.x, z.x, t.x, x.y, y.y, z.y, t.y, x.z, y.z, z.z, t.z, 0.0, 0.0, 0.0, 1.0};
}

ScriptValue lamp_value(const Scene& scene, const Light& light, const BlenderFrame& frame) {
  ScriptValue v = light_value(light, frame);
  v.set("colour", ScriptValue::numbers({1.0, 1.0, 1.0}));
  v.set("cast_shadow", ScriptValue::boolean(scene.effects.shadows));
  const auto m = lamp_matrix(light, frame);
  v.set("matrix_world", ScriptValue::numbers(std::vector<double>(m.begin(), m.end())));
  return v;
}

const char* fault_name(BlenderFault fault) {
  switch (fault) {
    case BlenderFault::python_error: return "python_error";
    case BlenderFault::crash_process: return "crash_process";
    case BlenderFault::plain_power: return "plain_power";
    default: return "";  // the other faults change data, not the driver
  }
}

}  // namespace

Expressibility blender_expressibility(const Scene& scene, const BlenderOptions& options) {
  const int n = supersampling_factor(scene);
  // With one sample both patterns are the pixel centre.
  const bool grid = scene.image.sample_pattern == SamplePattern::grid || n == 1;
  if (n * n != scene.image.samples_per_pixel || !grid)
    return Expressibility::not_expressible(
            "only the n×n grid pattern can be rendered (as 1 spp at n× resolution, averaged)");
  if (options.mode == BlenderMode::shader_nodes) {
    if (scene.effects.shadows)
      return Expressibility::not_expressible(
          "shadows need visibility rays, which Cycles shader nodes cannot trace; "
          "use the physical mode");
    return Expressibility::exactly();
  }
  std::string reason = "physical mode: ambient is not rendered (world light is 0/1 noise at 1 spp)";
  if (scene.effects.specular)
    reason += "; specular is Ashikhmin–Shirley with roughness (2/(n+2))^(1/4), an approximation";
  reason += "; silhouette pixels (small N·V) are off by design (ensure_valid_reflection)";
  return {Fidelity::approximate, reason};
}

Scene tessellated_scene(const Scene& scene, const BlenderOptions& options) {
  return tessellated_scene(scene, options.default_tessellation);
}

namespace {
// +90° about x, (x, y, z) → (x, −z, y): a y-up frame turned to Blender's z-up.
Vec3 turn_to_z_up(const Vec3& v) { return Vec3(v.x, -v.z, v.y); }
Vec3 turn_from_z_up(const Vec3& v) { return Vec3(v.x, v.z, -v.y); }
}  // namespace

Vec3 BlenderFrame::vector(const Vec3& world) const {
  const Vec3 v(glm::dot(right, world), glm::dot(true_up, world), -glm::dot(forward, world));
  return z_up ? turn_to_z_up(v) : v;
}

Vec3 BlenderFrame::world_vector(const Vec3& framed) const {
  const Vec3 v = z_up ? turn_from_z_up(framed) : framed;
  return right * v.x + true_up * v.y - forward * v.z;
}

BlenderFrame blender_frame(const Scene& scene, BlenderFault fault) {
  const PinholeCamera b(scene.camera, scene.image.width, scene.image.height);
  BlenderFrame frame;
  frame.z_up = fault == BlenderFault::rotated_camera;
  frame.right = b.right;
  frame.forward = b.forward;
  frame.true_up = b.true_up;
  Vec3 centre(0.0);
  for (const TorusObject& object : scene.objects) centre += object.world_from_object.apply_point(Vec3(0.0));
  if (!scene.objects.empty()) centre /= static_cast<double>(scene.objects.size());
  const double depth = glm::dot(centre - scene.camera.eye, b.forward);
  // Float-exact, so that Blender stores the camera at exactly (0, 0, d); beyond float's
  // range the camera stays at the origin (such a scene is lost to float anyway).
  frame.camera_distance = std::abs(depth) < 1e30 ? static_cast<double>(static_cast<float>(depth)) : 0.0;
  frame.pivot = scene.camera.eye + b.forward * frame.camera_distance;
  return frame;
}

std::array<double, 16> blender_camera_matrix(const BlenderFrame& frame, BlenderFault fault) {
  // The camera's axes and eye in the frame: the identity and (0, 0, d), turned with the
  // frame under the rotated_camera fault. The wrong_axes fault turns the camera alone,
  // as for a y-up world, while the scene is not turned: a classic Y-up/Z-up bug.
  const bool turn = frame.z_up != (fault == BlenderFault::wrong_axes);
  const auto axis = [turn](const Vec3& v) { return turn ? turn_to_z_up(v) : v; };
  const Vec3 eye(0.0, 0.0, frame.camera_distance);
  const Vec3 cols[4] = {axis(Vec3(1.0, 0.0, 0.0)), axis(Vec3(0.0, 1.0, 0.0)), axis(Vec3(0.0, 0.0, 1.0)),
                        frame.z_up ? turn_to_z_up(eye) : eye};
  std::array<double, 16> m{};
  for (int row = 0; row < 3; ++row)
    for (int col = 0; col < 4; ++col) m[row * 4 + col] = cols[col][row];
  m[15] = 1.0;
  return m;
}

ScriptValue blender_job(const Scene& scene, const BlenderOptions& options,
                        const BlenderJobPaths& paths, int light_index) {
  for (const TorusObject& object : scene.objects)
    if (!object.tessellation) throw InputError("blender_job: scene " + scene.name + " has an analytic torus; use tessellated_scene first");
  const BlenderFrame frame = blender_frame(scene, options.fault);
  std::vector<WorldMesh> meshes;
  for (const TorusObject& object : scene.objects) meshes.push_back(world_mesh(object, frame));
  const int n = supersampling_factor(scene);
  ScriptValue job = ScriptValue::dict();
  job.set("scene_name", ScriptValue::string(scene.name));
  job.set("output", ScriptValue::string(paths.output_exr));
  job.set("status", ScriptValue::string(paths.status));
  job.set("mode", ScriptValue::string(options.mode == BlenderMode::shader_nodes ? "shader" : "physical"));
  job.set("fault", ScriptValue::string(fault_name(options.fault)));
  job.set("width", ScriptValue::integer(scene.image.width * n));
  job.set("height", ScriptValue::integer(scene.image.height * n));
  job.set("render", render_value(options));
  job.set("camera", camera_value(scene, frame, options, meshes));
  job.set("specular_model", ScriptValue::string(scene.specular_model == SpecularModel::phong ? "phong" : "blinn"));
  ScriptValue terms = ScriptValue::dict();
  terms.set("ambient", ScriptValue::boolean(scene.effects.ambient));
  terms.set("diffuse", ScriptValue::boolean(scene.effects.diffuse));
  terms.set("specular", ScriptValue::boolean(scene.effects.specular));
  job.set("terms", terms);
  ScriptValue materials = ScriptValue::list(), lights = ScriptValue::list(), lamps = ScriptValue::list();
  if (options.mode == BlenderMode::shader_nodes) {
    for (const Light& light : scene.lights) lights.push(light_value(light, frame));
    for (std::size_t i = 0; i < scene.materials.size(); ++i) materials.push(shader_material_value(scene, i));
  } else {
    // One lamp per render; a scene without lights is one render without a lamp.
    const bool valid = scene.lights.empty() ? light_index == -1
                                            : light_index >= 0 && light_index < static_cast<int>(scene.lights.size());
    if (!valid)
      throw InputError("blender_job: physical mode needs one light index, got " + std::to_string(light_index));
    Light dark;
    dark.diffuse = dark.specular = Rgb(0.0);
    const Light& light = light_index < 0 ? dark : scene.lights[static_cast<std::size_t>(light_index)];
    if (light_index >= 0) lamps.push(lamp_value(scene, light, frame));
    for (std::size_t i = 0; i < scene.materials.size(); ++i)
      materials.push(physical_material_value(scene, i, light));
  }
  job.set("lights", lights);
  job.set("lamps", lamps);
  job.set("materials", materials);
  ScriptValue objects = ScriptValue::list();
  for (std::size_t i = 0; i < meshes.size(); ++i) {
    ScriptValue o = ScriptValue::dict();
    o.set("blender_name", ScriptValue::string("adsx_torus_" + std::to_string(i)));
    o.set("material", ScriptValue::integer(scene.objects[i].material));
    o.set("vertices", ScriptValue::numbers(meshes[i].vertices));
    o.set("normals", ScriptValue::numbers(meshes[i].normals));
    o.set("triangles", ScriptValue::integers(meshes[i].triangles));
    objects.push(o);
  }
  job.set("objects", objects);
  return job;
}

std::string blender_script(const std::vector<ScriptValue>& jobs) {
  std::string script = blender_driver_source();
  script += "\n\n# Data written by adsx (exporters/blender): a Python literal, never code.\n";
  script += "JOBS = ";
  script += ScriptValue::list(jobs).to_python();
  script += "\n\nif __name__ == \"__main__\":\n    main(JOBS)\n";
  return script;
}

std::string blender_script_for_scene(const Scene& scene, const BlenderOptions& options,
                                     const std::string& output_exr) {
  const Scene tessellated = tessellated_scene(scene, options);
  std::vector<ScriptValue> jobs;
  if (options.mode == BlenderMode::shader_nodes) {
    jobs.push_back(blender_job(tessellated, options, {output_exr, output_exr + ".status"}));
  } else if (scene.lights.empty()) {
    jobs.push_back(blender_job(tessellated, options, {output_exr, output_exr + ".status"}, -1));
  } else {
    for (std::size_t k = 0; k < scene.lights.size(); ++k) {
      const std::string out = output_exr + ".light" + std::to_string(k) + ".exr";
      jobs.push_back(blender_job(tessellated, options, {out, out + ".status"}, static_cast<int>(k)));
    }
  }
  return blender_script(jobs);
}

std::string blender_manifest(const std::vector<ScriptValue>& jobs) {
  ScriptValue manifest = ScriptValue::dict();
  manifest.set("adsx_blender_manifest", ScriptValue::integer(1));
  manifest.set("jobs", ScriptValue::list(jobs));
  return manifest.to_json() + "\n";
}

}  // namespace adsx
