// Scene → the helper's job (gl_job.h): the eye-space mesh, the passes and the lighting.

#include "exporters/opengl/gl_job.h"

#include "core/error.h"
#include "exporters/common/format.h"
#include "exporters/common/mesh_obj.h"
#include "scene/camera.h"
#include "shading/ads.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <sstream>

namespace adsx {

namespace {

using json = nlohmann::ordered_json;

// A float value, written so that it reads back as exactly that float.
json number(double v) { return static_cast<double>(static_cast<float>(v)); }
json floats(std::initializer_list<double> values) {
  json a = json::array();
  for (double v : values) a.push_back(number(v));
  return a;
}
json rgb1(const Rgb& c) { return floats({c.x, c.y, c.z, 1.0}); }
json rgb0(const Rgb& c) { return floats({c.x, c.y, c.z, 0.0}); }
json vec3(const Vec3& v) { return floats({v.x, v.y, v.z}); }

// World → eye space, in double (gl_job.h): x right, y true up, z backwards.
struct EyeFrame {
  PinholeCamera camera;
  Vec3 point(const Vec3& p) const { return vector(p - camera.eye); }
  Vec3 vector(const Vec3& v) const {
    return Vec3(glm::dot(v, camera.right), glm::dot(v, camera.true_up), -glm::dot(v, camera.forward));
  }
};

// One pass per sample offset; column-major projections (gl_job.h).
json passes(const Scene& scene, const EyeFrame& eye, double near, const GlFaults& faults) {
  const double w = scene.image.width, h = scene.image.height;
  double half_width = eye.camera.half_width, half_height = eye.camera.half_height;
  if (faults.fov_horizontal) {
    half_width = eye.camera.half_height;
    half_height = half_width * h / w;
  }
  json out = json::array();
  for (const SampleOffset& s : sample_offsets(scene.image.samples_per_pixel, scene.image.sample_pattern)) {
    double m[16] = {0};
    m[0] = 1.0 / half_width;
    m[5] = 1.0 / half_height;
    m[8] = 2.0 * s.dx / w + (faults.half_pixel ? 1.0 / w : 0.0);
    m[9] = -2.0 * s.dy / h;
    m[11] = -1.0;  // w_clip = −z: the distance in front of the eye
    m[14] = near;  // reversed depth: z_ndc = near / (−z), 1 at the near plane, 0 at infinity
    json matrix = json::array();
    for (double v : m) matrix.push_back(number(v));
    out.push_back({{"offset", floats({s.dx, s.dy})}, {"proj_matrix", matrix}});
  }
  return out;
}

json uniform(const std::string& name, const std::string& type, json value) {
  if (!value.is_array()) value = json::array({value});
  return {{"name", name}, {"type", type}, {"value", value}};
}

Rgb ambient_light(const Scene& scene) {
  Rgb sum = scene.global_ambient;
  for (const Light& l : scene.lights) sum += l.ambient;
  return sum;
}

// The eye-space direction towards a directional light, or a spot's unit axis.
Vec3 light_direction(const Light& l, const EyeFrame& eye) {
  const Vec3 d = eye.vector(glm::normalize(l.direction));
  return l.type == LightType::directional ? -d : d;
}

json glsl_uniforms(const Scene& scene, const EyeFrame& eye) {
  const Effects& e = scene.effects;
  json u = json::array();
  const json identity = floats({1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1});
  u.push_back(uniform("mv_matrix", "mat4", identity));
  u.push_back(uniform("norm_matrix", "mat4", identity));
  u.push_back(uniform("globalAmbient", "vec4", rgb1(ambient_light(scene))));
  u.push_back(uniform("light_count", "int", static_cast<int>(scene.lights.size())));
  for (std::size_t i = 0; i < scene.lights.size(); ++i) {
    const Light& l = scene.lights[i];
    // lights[i], and the textbook's single `light` as the first of them.
    for (const std::string& name : {"lights[" + std::to_string(i) + "]", std::string("light")}) {
      if (name == "light" && i > 0) continue;
      u.push_back(uniform(name + ".type", "int", static_cast<int>(l.type)));
      u.push_back(uniform(name + ".position", "vec3", vec3(eye.point(l.position))));
      u.push_back(uniform(name + ".direction", "vec3", vec3(light_direction(l, eye))));
      u.push_back(uniform(name + ".ambient", "vec4", floats({0, 0, 0, 1})));  // in globalAmbient
      u.push_back(uniform(name + ".diffuse", "vec4", rgb1(l.diffuse)));
      u.push_back(uniform(name + ".specular", "vec4", rgb1(l.specular)));
      const Attenuation a = e.attenuation ? l.attenuation : Attenuation{};
      u.push_back(uniform(name + ".attenuation", "vec3", floats({a.constant, a.linear, a.quadratic})));
      u.push_back(uniform(name + ".cos_cutoff", "float", number(spot_cos_cutoff(l.cutoff_deg))));
      u.push_back(uniform(name + ".exponent", "float", number(l.exponent)));
    }
  }
  return u;
}

// material.shininess: the model's exponent for adsx's shaders (model_shininess), the
// scene's shininess as written for a user's, which follow the scene's conventions
// themselves or not.
json glsl_objects(const Scene& scene, bool model_exponent) {
  json objects = json::array();
  for (std::size_t k = 0; k < scene.objects.size(); ++k) {
    const Material& m = scene.materials[scene.objects[k].material];
    json u = json::array();
    u.push_back(uniform("material.ambient", "vec4", rgb1(m.ambient)));
    u.push_back(uniform("material.diffuse", "vec4", rgb1(m.diffuse)));
    u.push_back(uniform("material.specular", "vec4", rgb1(m.specular)));
    u.push_back(uniform("material.shininess", "float",
                        number(model_exponent ? model_shininess(scene, m) : m.shininess)));
    objects.push_back({{"group", "object" + std::to_string(k)}, {"uniforms", u}});
  }
  return objects;
}

// The GL 1.x lighting of one output: only the terms in `on` (and in the effect set) lit.
json fixed_term(const Scene& scene, const EyeFrame& eye, bool ambient, bool diffuse, bool specular) {
  const Effects& e = scene.effects;
  ambient = ambient && e.ambient;
  diffuse = diffuse && e.diffuse;
  specular = specular && e.specular;
  const Rgb zero(0.0);
  json lights = json::array();
  for (const Light& l : scene.lights) {
    const bool directional = l.type == LightType::directional;
    const Vec3 p = directional ? light_direction(l, eye) : eye.point(l.position);
    const Attenuation a = directional || !e.attenuation ? Attenuation{} : l.attenuation;
    const bool spot = l.type == LightType::spot;
    lights.push_back({{"position", floats({p.x, p.y, p.z, directional ? 0.0 : 1.0})},
                      {"ambient", floats({0, 0, 0, 1})},  // the lights' ambient is global (never attenuated)
                      {"diffuse", rgb1(diffuse ? l.diffuse : zero)},
                      {"specular", rgb1(specular ? l.specular : zero)},
                      {"spot_direction", vec3(spot ? light_direction(l, eye) : Vec3(0.0, 0.0, -1.0))},
                      {"spot_cutoff", number(spot ? l.cutoff_deg : 180.0)},
                      {"spot_exponent", number(spot ? l.exponent : 0.0)},
                      {"attenuation", floats({a.constant, a.linear, a.quadratic})}});
  }
  json materials = json::array();
  for (const TorusObject& o : scene.objects) {
    const Material& m = scene.materials[o.material];
    // GL takes the lit colour's alpha from the diffuse material: 1, the coverage.
    materials.push_back({{"ambient", rgb1(ambient ? m.ambient : zero)},
                         {"diffuse", rgb1(diffuse ? m.diffuse : zero)},
                         {"specular", rgb1(specular ? m.specular : zero)},
                         {"emission", rgb0(zero)},
                         {"shininess", number(model_shininess(scene, m))}});
  }
  return {{"light_model_ambient", rgb1(ambient ? ambient_light(scene) : zero)}, {"lights", lights},
          {"materials", materials}};
}

// The distance of the vertex nearest the eye, over every object's mesh.
double nearest_vertex(const Scene& scene, const EyeFrame& eye) {
  ObjFrame frame;
  frame.point = [&eye](const Vec3& p) { return eye.point(p); };
  frame.vector = [&eye](const Vec3& v) { return eye.vector(v); };
  return write_mesh_obj(scene, frame).nearest;
}

// Near plane: far in front of every vertex (reversed float depth keeps its relative
// precision at any distance, so a small near plane costs nothing).
double near_plane(const Scene& scene, double nearest) {
  const double near = 1e-4 * nearest;
  if (!(near > 0.0) || !std::isfinite(near))
    throw InputError("opengl: scene " + comment_text(scene.name) + ": the eye lies on the mesh");
  return near;
}

json job_header(const Scene& scene, const std::string& mode, const std::string& stem) {
  json job;
  job["adsx_gl_job"] = 1;
  job["name"] = scene.name;
  job["width"] = scene.image.width;
  job["height"] = scene.image.height;
  job["mode"] = mode;
  job["mesh"] = stem + ".obj";
  job["outputs"] = {"combined", "ambient", "diffuse", "specular"};
  return job;
}

// A column-major float mat4 of a double matrix.
json mat4(const glm::dmat4& m) {
  json a = json::array();
  for (int col = 0; col < 4; ++col)
    for (int row = 0; row < 4; ++row) a.push_back(number(m[col][row]));
  return a;
}

}  // namespace

// What the textbook's shader convention carries: one positional light, no attenuation,
// no spot cone. The ambient term needs no light, so it is always there.
void gl_user_shader_limits(const Scene& scene, TermSupport& t) {
  const std::string convention = "the textbook's shader convention has one positional light (light.*)";
  if (scene.lights.size() > 1)
    lit_terms_not_expressible(t, scene, std::to_string(scene.lights.size()) + " lights: " + convention);
  for (const Light& l : scene.lights) {
    if (l.type == LightType::directional) lit_terms_not_expressible(t, scene, "a directional light: " + convention);
    if (l.type == LightType::spot) lit_terms_not_expressible(t, scene, "a spot light: " + convention + ", no cone");
  }
  if (scene.effects.attenuation)
    lit_terms_not_expressible(t, scene, "attenuation: " + convention + ", without attenuation");
}

GlslOptions gl_glsl_options(const Scene& scene, const GlFaults& faults) {
  GlslOptions o;
  o.gouraud = scene.interpolation == Interpolation::gouraud;
  o.blinn = scene.specular_model == SpecularModel::blinn_phong;
  o.ambient = scene.effects.ambient;
  o.diffuse = scene.effects.diffuse;
  o.specular = scene.effects.specular;
  o.attenuation = scene.effects.attenuation;
  o.spot = scene.effects.spot;
  o.lights = static_cast<int>(scene.lights.size());
  o.specular_not_gated = scene.conventions.specular_not_gated;
  o.specular_times_ndotl = scene.conventions.specular_times_ndotl;
  o.viewer_at_infinity = scene.conventions.viewer_at_infinity;
  o.one_sided = scene.conventions.one_sided;
  o.fault_no_renormalise = faults.no_renormalise;
  o.fault_phong_blinn_vector = faults.phong_blinn_vector;
  o.fault_syntax_error = faults.syntax_error;
  return o;
}

GlJobFiles gl_user_job_files(const Scene& scene, const std::string& vertex_path, const std::string& fragment_path,
                             const GlFaults& faults, const std::string& stem) {
  EyeFrame eye;
  eye.camera = PinholeCamera(scene.camera, scene.image.width, scene.image.height);
  const double near = near_plane(scene, nearest_vertex(scene, eye));
  ObjFrame frame;
  frame.object_space = true;
  json job = job_header(scene, "glsl", stem);
  job["passes"] = passes(scene, eye, near, faults);
  job["vertex_shader"] = vertex_path;
  job["fragment_shader"] = fragment_path;
  job["user_shaders"] = true;
  job["coverage_pass"] = true;
  const Effects& e = scene.effects;
  const Rgb zero(0.0);
  const Light none = [] {
    Light l;
    l.type = LightType::positional;
    l.diffuse = l.specular = Rgb(0.0);
    return l;
  }();
  const Light& light = scene.lights.empty() ? none : scene.lights.front();
  const json g = rgb1(e.ambient ? ambient_light(scene) : zero);
  const json d = rgb1(e.diffuse ? light.diffuse : zero), sp = rgb1(e.specular ? light.specular : zero);
  job["uniforms"] = {uniform("globalAmbient", "vec4", g), uniform("light.ambient", "vec4", floats({0, 0, 0, 1})),
                     uniform("light.diffuse", "vec4", d), uniform("light.specular", "vec4", sp),
                     uniform("light.position", "vec3", vec3(eye.point(light.position)))};
  // Each term alone: the others' light zeroed (ambient: no light colours; diffuse: no
  // ambient light and no light specular; specular: no ambient and no light diffuse).
  const json black = floats({0, 0, 0, 1});
  job["output_uniforms"] = {json::array(),
                            {uniform("light.diffuse", "vec4", black), uniform("light.specular", "vec4", black)},
                            {uniform("globalAmbient", "vec4", black), uniform("light.specular", "vec4", black)},
                            {uniform("globalAmbient", "vec4", black), uniform("light.diffuse", "vec4", black)}};
  // Eye from world: the camera's basis in rows (gl_job.h).
  const PinholeCamera& c = eye.camera;
  glm::dmat4 view(1.0);
  for (int k = 0; k < 3; ++k) {
    view[k][0] = c.right[k];
    view[k][1] = c.true_up[k];
    view[k][2] = -c.forward[k];
  }
  view[3] = glm::dvec4(-glm::dot(c.right, c.eye), -glm::dot(c.true_up, c.eye), glm::dot(c.forward, c.eye), 1.0);
  json objects = glsl_objects(scene, false);
  for (std::size_t k = 0; k < scene.objects.size(); ++k) {
    const glm::dmat4 mv = view * scene.objects[k].world_from_object.matrix();
    objects[k]["uniforms"].push_back(uniform("mv_matrix", "mat4", mat4(mv)));
    objects[k]["uniforms"].push_back(uniform("norm_matrix", "mat4", mat4(glm::transpose(glm::inverse(mv)))));
  }
  job["objects"] = objects;
  GlJobFiles files;
  files.mesh = write_mesh_obj(scene, frame, "in object space (docs/own-renderer.md)").text;
  files.job = job.dump(1) + "\n";
  return files;
}

GlJobFiles gl_job_files(const Scene& scene, GlMode mode, const GlFaults& faults, const std::string& stem) {
  EyeFrame eye;
  eye.camera = PinholeCamera(scene.camera, scene.image.width, scene.image.height);
  ObjFrame frame;
  frame.point = [&eye](const Vec3& p) { return eye.point(p); };
  frame.vector = [&eye](const Vec3& v) { return eye.vector(v); };
  // GL 1.x lights one side (LIGHT_MODEL_TWO_SIDE false): the normals given face the eye,
  // or are the outward ones of a one-sided scene.
  frame.unit_normals_facing_origin = mode == GlMode::fixed_function && !scene.conventions.one_sided;
  const MeshObj mesh = write_mesh_obj(scene, frame, "in eye space (docs/exporters.md, \"OpenGL\")");
  const double near = near_plane(scene, mesh.nearest);
  json job = job_header(scene, mode == GlMode::glsl ? "glsl" : "fixed-function", stem);
  job["passes"] = passes(scene, eye, near, faults);
  GlJobFiles files;
  files.mesh = mesh.text;
  if (mode == GlMode::glsl) {
    const GlslOptions options = gl_glsl_options(scene, faults);
    job["vertex_shader"] = stem + ".vert";
    job["fragment_shader"] = stem + ".frag";
    job["uniforms"] = glsl_uniforms(scene, eye);
    job["objects"] = glsl_objects(scene, true);
    files.vertex = glsl_vertex_shader(options);
    files.fragment = glsl_fragment_shader(options);
  } else {
    json objects = json::array();
    for (std::size_t k = 0; k < scene.objects.size(); ++k) objects.push_back({{"group", "object" + std::to_string(k)}});
    job["objects"] = objects;
    job["fixed_function"] = {fixed_term(scene, eye, true, true, true), fixed_term(scene, eye, true, false, false),
                             fixed_term(scene, eye, false, true, false), fixed_term(scene, eye, false, false, true)};
    job["local_viewer"] = !scene.conventions.viewer_at_infinity;
  }
  files.job = job.dump(1) + "\n";
  return files;
}

}  // namespace adsx
