// The OpenGL backend (backend.h): expressibility, the job files, the helper's runs.

#include "exporters/opengl/backend.h"

#include "core/error.h"
#include "core/own_files.h"
#include "exporters/common/format.h"
#include "exporters/opengl/gl_job.h"
#include "exporters/opengl/runner.h"
#include "json/strict.h"

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <functional>

namespace adsx {

namespace {

namespace fs = std::filesystem;

// The fixed-function path's limits (GL 2.1 specification, 2.14.1 and Table 6.11).
constexpr int max_fixed_lights = 8;
constexpr double max_fixed_power = 128.0;  // GL_SHININESS and GL_SPOT_EXPONENT
// Uniform space: a light takes ~24 components of the 4096 a fragment shader has here.
constexpr int max_glsl_lights = 64;

struct Fault {
  GlFaults gl;
  bool context_refused = false;
  bool library_missing = false;
};

Fault fault_from_name(const std::string& name) {
  Fault f;
  if (name.empty()) return f;
  if (name == "half_pixel") f.gl.half_pixel = true;
  else if (name == "fov_horizontal") f.gl.fov_horizontal = true;
  else if (name == "no_renormalise") f.gl.no_renormalise = true;
  else if (name == "phong_blinn_vector") f.gl.phong_blinn_vector = true;
  else if (name == "shader_syntax_error") f.gl.syntax_error = true;
  else if (name == "context_refused") f.context_refused = true;
  else if (name == "library_missing") f.library_missing = true;
  else
    throw InputError("opengl: unknown fault '" + name + "' (expected half_pixel, fov_horizontal, no_renormalise, "
                     "phong_blinn_vector, shader_syntax_error, context_refused or library_missing)");
  return f;
}

// The helper adsx-gl: beside the program (the build tree) or in PREFIX/lib/adsx.
std::string default_helper() {
  const std::string path = own_helper("adsx-gl");
  return !path.empty() && ::access(path.c_str(), X_OK) == 0 ? path : "";
}

class OpenglBackend final : public Backend {
 public:
  explicit OpenglBackend(const BackendSettings& settings) : Backend(settings), fault_(fault_from_name(settings.fault)) {
    if (settings.mode == "fixed-function") mode_ = GlMode::fixed_function;
    else if (!settings.mode.empty())
      throw InputError("opengl: unknown mode '" + settings.mode + "' (expected fixed-function, or none for GLSL)");
    user_shaders_ = !settings.vertex_shader.empty() || !settings.fragment_shader.empty();
    if (user_shaders_ && (settings.vertex_shader.empty() || settings.fragment_shader.empty()))
      throw InputError("opengl: user shaders need both a vertex and a fragment shader");
    if (user_shaders_ && mode_ == GlMode::fixed_function)
      throw InputError("opengl: the fixed-function mode runs no shaders");
  }

  // A backend file's name for the user's shaders, else the registry's.
  std::string name() const override { return settings().name.empty() ? "opengl" : settings().name; }
  std::string renderer_name() const override { return "OpenGL (Mesa llvmpipe)"; }
  bool renders_tessellated() const override { return true; }
  Scene reference_scene(const Scene& scene) const override {
    return tessellated_scene(scene, default_mesh_tessellation);
  }
  std::string compared_with() const override {
    return tessellated_comparison(default_mesh_tessellation, "llvmpipe's bits depend on the CPU");
  }
  Batching batching() const override { return Batching::whole_batch; }
  bool reproducible_across_machines() const override { return false; }
  std::string version() const override {
    std::string v = gl_renderer_version(helper());
    if (!v.empty() && user_shaders_)
      for (const std::string& path : {settings().vertex_shader, settings().fragment_shader}) {
        std::ifstream in(path, std::ios::binary);
        const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
        v += "; " + fs::path(path).filename().string() + " " + strict::fnv1a_hex(text);
      }
    return v;
  }
  std::string machine_details() const override { return gl_cpu_features(); }

  TermSupport expressibility(const Scene& scene) const override {
    TermSupport t;
    undrawn_light_types_not_expressible(t, scene, {LightType::directional, LightType::positional, LightType::spot},
                                        "OpenGL");
    if (scene.effects.shadows)
      lit_terms_not_expressible(t, scene, "shadows need visibility rays, and a rasteriser has none");
    const int lights = static_cast<int>(scene.lights.size());
    if (lights > max_glsl_lights)
      lit_terms_not_expressible(t, scene, std::to_string(lights) + " lights: this backend's shaders take at most " +
                                              std::to_string(max_glsl_lights));
    if (mode_ == GlMode::fixed_function) fixed_function_limits(scene, t);
    if (user_shaders_) gl_user_shader_limits(scene, t);
    // adsx's GLSL draws every convention (#defines); a user's shaders follow the scene's
    // conventions or not, as the comparison will show.
    return t;
  }

  // The rasteriser's own knobs, each from the default (1 pass, the default mesh, the
  // scene's interpolation, GLSL): sample passes 4, 9, 16 on the grid; coarser and finer
  // meshes; the other interpolation; the fixed-function pipeline. Each is compared with
  // the reference's render of the mesh it drew and with the analytic ground truth
  // (accuracy_peers.cpp). A user's shaders keep the one default setting.
  std::vector<AccuracyVariant> accuracy_variants(const Scene& base) const override {
    if (user_shaders_) return Backend::accuracy_variants(base);
    const Tessellation& mesh = default_mesh_tessellation;
    const auto variant = [&](const std::string& setting, int passes, Tessellation tess) {
      AccuracyVariant v;
      v.setting = setting;
      v.scene = base;
      v.scene.image.samples_per_pixel = passes;
      v.scene.image.sample_pattern = SamplePattern::grid;
      for (TorusObject& o : v.scene.objects) o.tessellation = tess;
      v.samples_per_pixel = passes;
      return v;
    };
    const auto mesh_name = [](Tessellation t) { return std::to_string(t.rings) + "x" + std::to_string(t.sides); };
    std::vector<AccuracyVariant> variants;
    variants.push_back(variant("1 pass", 1, mesh));
    variants.back().is_default = true;
    for (int passes : {4, 9, 16}) variants.push_back(variant(std::to_string(passes) + " passes", passes, mesh));
    for (Tessellation t : {Tessellation{24, 12}, Tessellation{48, 24}, Tessellation{192, 96}})
      variants.push_back(variant("mesh " + mesh_name(t), 1, t));
    const bool gouraud = base.interpolation == Interpolation::gouraud;
    variants.push_back(variant(gouraud ? "per-pixel" : "gouraud", 1, mesh));
    variants.back().scene.interpolation = gouraud ? Interpolation::per_pixel : Interpolation::gouraud;
    variants.push_back(variant("fixed function", 1, mesh));
    variants.back().mode = "fixed-function";
    return variants;
  }

  std::vector<std::string> export_scene(const Scene& scene, const std::string& dir) const override {
    const TermSupport t = expressibility(scene);
    if (!t.any()) throw InputError(scene.name + ": not expressible for " + spec() + ": " + t.first_problem().reason);
    return write_job(reference_scene(scene), dir, scene.name);
  }

  std::vector<BackendRun> render(const std::vector<Scene>& scenes, const std::string& work_dir) const override;

 private:
  void fixed_function_limits(const Scene& scene, TermSupport& t) const;
  std::vector<std::string> write_job(const Scene& tessellated, const std::string& dir, const std::string& stem) const;
  std::string helper() const {
    return settings().executable.empty() ? default_helper() : find_executable(settings().executable, settings().path_list);
  }

  Fault fault_;
  GlMode mode_ = GlMode::glsl;
  bool user_shaders_ = false;
};

void OpenglBackend::fixed_function_limits(const Scene& scene, TermSupport& t) const {
  const Effects& e = scene.effects;
  const auto specular_out = [&](const std::string& why) {
    const Expressibility x = Expressibility::not_expressible(why);
    if (e.specular && t.renders(Component::specular)) t[Component::specular] = x;
    if (e.specular && t.renders(Component::combined)) t[Component::combined] = x;
  };
  if (scene.interpolation != Interpolation::gouraud)
    lit_terms_not_expressible(t, scene, "fixed-function lighting runs per vertex only; the scene is lit per pixel");
  if (static_cast<int>(scene.lights.size()) > max_fixed_lights)
    lit_terms_not_expressible(t, scene, std::to_string(scene.lights.size()) + " lights: fixed function has " +
                                            std::to_string(max_fixed_lights));
  for (const Light& l : scene.lights)
    if (l.type == LightType::spot && l.exponent > max_fixed_power)
      lit_terms_not_expressible(t, scene, "spot exponent " + format_number(l.exponent) + " above GL_SPOT_EXPONENT's 128");
  if (scene.specular_model != SpecularModel::blinn_phong)
    specular_out("fixed-function highlights are Blinn-Phong only; the scene asks for Phong");
  for (const TorusObject& o : scene.objects) {
    const double n = model_shininess(scene, scene.materials[o.material]);
    if (n > max_fixed_power) specular_out("shininess " + format_number(n) + " above GL_SHININESS's 128");
  }
  // GL 1.x draws its own initial state (the viewer at infinity, one side lit) and any
  // exponent; its highlight is gated on N·L > 0 and has no N·L factor.
  Conventions drawn;
  drawn.viewer_at_infinity = drawn.one_sided = drawn.blinn_exponent_times_3 = true;
  undrawn_conventions_not_expressible(t, scene, drawn, "fixed-function lighting");
}

std::vector<std::string> OpenglBackend::write_job(const Scene& tessellated, const std::string& dir,
                                                  const std::string& stem) const {
  const GlJobFiles files = user_shaders_ ? gl_user_job_files(tessellated, settings().vertex_shader,
                                                             settings().fragment_shader, fault_.gl, stem)
                                        : gl_job_files(tessellated, mode_, fault_.gl, stem);
  const std::string base = (fs::absolute(dir) / stem).string();
  std::vector<std::string> written = {base + ".json", base + ".obj"};
  write_file_atomic(written[0], files.job);
  write_file_atomic(written[1], files.mesh);
  if (mode_ == GlMode::glsl && !user_shaders_) {
    written.push_back(base + ".vert");
    written.push_back(base + ".frag");
    write_file_atomic(written[2], files.vertex);
    write_file_atomic(written[3], files.fragment);
  }
  return written;
}

std::vector<BackendRun> OpenglBackend::render(const std::vector<Scene>& scenes, const std::string& work_dir_arg) const {
  // adsx-gl runs inside the work directory: every path it is given must not depend on our cwd.
  const std::string work_dir = fs::absolute(work_dir_arg).string();
  std::vector<BackendRun> runs(scenes.size());
  std::vector<std::string> jobs;
  std::vector<std::size_t> rendered;  // indices of the scenes with a job
  const std::string exe = helper();
  fs::create_directories(work_dir);
  for (std::size_t i = 0; i < scenes.size(); ++i) {
    if (!refuse_if_inexpressible(expressibility(scenes[i]), runs[i])) continue;
    if (exe.empty()) {
      runs[i].outcome = RunOutcome::renderer_missing;
      runs[i].message = "adsx-gl not found (this build has no OpenGL: install libegl-dev libgl-dev and rebuild)";
      continue;
    }
    const std::string dir = work_dir + "/" + std::to_string(i);
    fs::create_directories(dir);
    try {
      jobs.push_back(write_job(reference_scene(scenes[i]), dir, "scene").front());
      rendered.push_back(i);
    } catch (const InputError& e) {
      runs[i].outcome = RunOutcome::not_expressible;
      runs[i].message = e.what();
    }
  }
  if (jobs.empty()) return runs;
  GlRunOptions o;
  o.helper = exe;
  o.timeout_seconds = settings().timeout_seconds > 0.0 ? settings().timeout_seconds : 60.0;
  o.threads = settings().threads;
  o.fixed_function = mode_ == GlMode::fixed_function;
  if (fault_.context_refused) o.gl_major = 9;  // no driver offers OpenGL 9.5
  if (fault_.library_missing) {
    // A libEGL.so.1 the loader finds first and cannot load: what a broken install gives.
    write_file_atomic(work_dir + "/libEGL.so.1", "not a library\n");
    o.set_env.emplace_back("LD_LIBRARY_PATH", fs::absolute(work_dir).string());
  }
  const std::vector<GlJobRun> gl = run_gl_jobs(jobs, work_dir, o);
  for (std::size_t k = 0; k < rendered.size(); ++k) {
    BackendRun& run = runs[rendered[k]];
    run.outcome = gl[k].outcome;
    run.message = gl[k].message;
    run.phases = gl[k].seconds;
    run.log_paths = {gl[k].log_path};
    if (run.outcome != RunOutcome::ok) continue;
    run.image = gl[k].image;
    keep_rendered_terms(run.image, run.terms);
    for (const auto& [phase, s] : run.phases) run.seconds += phase == "context" ? 0.0 : s;
  }
  return runs;
}

}  // namespace

std::unique_ptr<Backend> make_opengl_backend(const BackendSettings& settings) {
  return std::make_unique<OpenglBackend>(settings);
}

}  // namespace adsx
