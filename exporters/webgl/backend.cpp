// The WebGL backend (backend.h): expressibility, the page, the browser's run.

#include "exporters/webgl/backend.h"

#include "core/error.h"
#include "core/files.h"
#include "exporters/command/backend.h"
#include "exporters/command/sandbox.h"
#include "exporters/common/mesh_obj.h"
#include "exporters/opengl/gl_job.h"
#include "exporters/opengl/runner.h"
#include "exporters/webgl/page.h"
#include "exporters/webgl/runner.h"
#include "exporters/webgl/shaders.h"
#include "exporters/webgl/textbook.h"
#include "json/strict.h"
#include "scene/write.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <mutex>

namespace adsx {

namespace {

namespace fs = std::filesystem;

// Uniform space: a light takes 9 vectors; SwiftShader's fragment stage has 4096
// (MAX_FRAGMENT_UNIFORM_VECTORS), so the opengl backend's 64 lights fit.
constexpr int max_lights = 64;

struct Fault {
  GlFaults gl;
  bool context_refused = false;
  std::string page;  // page.js's own: "page_exception", "hang"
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
  else if (name == "page_exception" || name == "hang") f.page = name;
  else
    throw InputError("webgl: unknown fault '" + name + "' (expected half_pixel, fov_horizontal, no_renormalise, "
                     "phong_blinn_vector, shader_syntax_error, context_refused, page_exception or hang)");
  return f;
}

RunOutcome outcome_from_name(const std::string& name) {
  for (RunOutcome o : {RunOutcome::ok, RunOutcome::renderer_missing, RunOutcome::timeout, RunOutcome::crash,
                       RunOutcome::no_output, RunOutcome::bad_output, RunOutcome::invalid_input})
    if (name == to_string(o)) return o;
  return RunOutcome::bad_output;
}

// One line: a shader's info log has one line per problem.
std::string one_line(std::string s) {
  for (std::size_t at = 0; (at = s.find('\n', at)) != std::string::npos;) s.replace(at, 1, "; ");
  return s;
}

// "chromium ended (status 1, signal 0) before the page gave its results: <why>".
std::string browser_end(const ChromiumRun& run) {
  const ProcessResult& p = run.process;
  const std::string why = !run.problem.empty() ? run.problem : last_log_line(run.log_path);
  if (p.exit_status == 127) return "chromium could not be started: " + why;
  return "chromium ended (status " + std::to_string(p.exit_status) + ", signal " + std::to_string(p.signal) +
         ") before the page gave its results: " + why;
}

// The renderer line of a run's results, or "" without them.
std::string renderer_line(const ChromiumRun& run) {
  try {
    return run.delivered ? read_page_results(run.results).renderer : "";
  } catch (const ExternalError&) {
    return "";
  }
}

std::string joined(const std::vector<std::string>& argv) {
  std::string line;
  for (const std::string& a : argv) line += (line.empty() ? "" : " ") + a;
  return line;
}

class WebglBackend final : public Backend {
 public:
  explicit WebglBackend(const BackendSettings& settings) : Backend(settings), fault_(fault_from_name(settings.fault)) {
    if (!settings.mode.empty()) throw InputError("webgl: unknown mode '" + settings.mode + "' (it has none)");
    user_shaders_ = !settings.vertex_shader.empty() || !settings.fragment_shader.empty();
    if (user_shaders_ && (settings.vertex_shader.empty() || settings.fragment_shader.empty()))
      throw InputError("webgl: user shaders need both a vertex and a fragment shader");
    if (user_shaders_ && !settings.page.empty())
      throw InputError("webgl: a backend file gives shaders or a page, not both");
    if (settings.sandbox && !settings.page.empty()) find_bwrap();  // missing: an error now, never a run without it
    if (settings.shader_uniforms == "webgl-textbook") webgl_textbook_ = true;
    else if (!settings.shader_uniforms.empty() && settings.shader_uniforms != "desktop")
      throw InputError("webgl: unknown uniform convention '" + settings.shader_uniforms + "'");
  }

  std::string name() const override { return settings().name.empty() ? "webgl" : settings().name; }
  std::string renderer_name() const override { return "WebGL 2 (Chromium, SwiftShader)"; }
  bool renders_tessellated() const override { return true; }
  Scene reference_scene(const Scene& scene) const override {
    return tessellated_scene(scene, default_mesh_tessellation);
  }
  std::string compared_with() const override {
    return tessellated_comparison(default_mesh_tessellation, "SwiftShader's JIT follows the CPU");
  }
  Batching batching() const override { return Batching::whole_batch; }
  bool reproducible_across_machines() const override { return false; }
  std::string version() const override;
  std::string machine_details() const override { return gl_cpu_features(); }

  TermSupport expressibility(const Scene& scene) const override {
    TermSupport t;
    if (!settings().page.empty()) return t;  // a user's page draws what it draws
    undrawn_light_types_not_expressible(t, scene, {LightType::directional, LightType::positional, LightType::spot},
                                        "WebGL");
    if (scene.effects.shadows)
      lit_terms_not_expressible(t, scene, "shadows need visibility rays, and a rasteriser has none");
    const int lights = static_cast<int>(scene.lights.size());
    if (lights > max_lights)
      lit_terms_not_expressible(t, scene, std::to_string(lights) + " lights: this backend's shaders take at most " +
                                              std::to_string(max_lights));
    if (user_shaders_) gl_user_shader_limits(scene, t);
    return t;
  }

  std::vector<std::string> export_scene(const Scene& scene, const std::string& dir) const override {
    const TermSupport t = expressibility(scene);
    if (!t.any()) throw InputError(scene.name + ": not expressible for " + spec() + ": " + t.first_problem().reason);
    const std::string path = (fs::absolute(dir) / (scene.name + ".html")).string();
    write_file_atomic(path, settings().page.empty() ? webgl_page({job(reference_scene(scene))}) : user_page_of({scene}));
    return {path};
  }

  std::vector<BackendRun> render(const std::vector<Scene>& scenes, const std::string& work_dir) const override;

 private:
  std::string user_page_of(const std::vector<Scene>& scenes) const;
  std::vector<BackendRun> render_user_page(const std::vector<Scene>& scenes, const std::string& work_dir,
                                           const std::string& exe) const;
  std::string browser() const {
    return find_executable(settings().executable.empty() ? "chromium" : settings().executable, settings().path_list);
  }
  PageJob job(const Scene& tessellated) const;
  void read_results(const ChromiumRun& run, const std::vector<std::size_t>& rendered,
                    const std::vector<Scene>& scenes, std::vector<BackendRun>& runs) const;

  Fault fault_;
  bool user_shaders_ = false;
  bool webgl_textbook_ = false;  // the user's shaders use the WebGL textbook's names (textbook.h)
  mutable std::mutex version_mutex_;
  mutable std::string renderer_;  // the page's renderer line, from the last launch
};

PageJob WebglBackend::job(const Scene& tessellated) const {
  if (user_shaders_) {
    const std::string vertex = settings().vertex_shader, fragment = settings().fragment_shader;
    const GlJobFiles files = gl_user_job_files(tessellated, vertex, fragment, fault_.gl, "scene");
    PageJob j = page_job(files, read_text_file(vertex), read_text_file(fragment));
    if (webgl_textbook_) j.job = webgl_textbook_job(j.job);
    return j;
  }
  const GlJobFiles files = gl_job_files(tessellated, GlMode::glsl, fault_.gl, "scene");
  const GlslOptions options = gl_glsl_options(tessellated, fault_.gl);
  PageJob j = page_job(files, webgl_vertex_shader(options), webgl_fragment_shader(options));
  j.job.insert(j.job.size() - 1, ",\"triangle_attributes\":true");
  if (!fault_.page.empty()) j.job.insert(j.job.size() - 1, ",\"fault\":\"" + fault_.page + "\"");
  return j;
}

// "Chromium 156…; ANGLE (Google, Vulkan 1.3.0 (SwiftShader Device …)); WebGL 2.0 …":
// the renderer string needs a launch, so it comes from the last batch, else from a probe.
std::string WebglBackend::version() const {
  const std::string exe = browser();
  const std::string chromium = chromium_version(exe);
  if (chromium.empty()) return "";
  std::lock_guard<std::mutex> lock(version_mutex_);
  if (renderer_.empty()) {
    std::string dir = (fs::temp_directory_path() / "adsx-webgl-version-XXXXXX").string();
    if (!mkdtemp(dir.data())) return chromium;
    write_file_atomic(dir + "/probe.html", webgl_page({}));
    ChromiumOptions o;
    o.executable = exe;
    o.timeout_seconds = 60.0;
    const ChromiumRun run = run_chromium(dir + "/probe.html", dir, o);
    renderer_ = renderer_line(run);
    std::error_code ec;
    fs::remove_all(dir, ec);
  }
  std::string v = renderer_.empty() ? chromium : chromium + "; " + renderer_.substr(0, renderer_.find("; Mozilla"));
  if (user_shaders_)
    for (const std::string& path : {settings().vertex_shader, settings().fragment_shader})
      v += "; " + fs::path(path).filename().string() + " " + strict::fnv1a_hex(read_text_file(path));
  return v;
}

std::vector<BackendRun> WebglBackend::render(const std::vector<Scene>& scenes, const std::string& work_dir_arg) const {
  const std::string work_dir = fs::absolute(work_dir_arg).string();
  std::vector<BackendRun> runs(scenes.size());
  std::vector<PageJob> jobs;
  std::vector<std::size_t> rendered;  // indices of the scenes on the page
  const std::string exe = browser();
  fs::create_directories(work_dir);
  if (!settings().page.empty() && !exe.empty()) return render_user_page(scenes, work_dir, exe);
  for (std::size_t i = 0; i < scenes.size(); ++i) {
    if (!refuse_if_inexpressible(expressibility(scenes[i]), runs[i])) continue;
    if (exe.empty()) {
      runs[i].outcome = RunOutcome::renderer_missing;
      runs[i].message = "chromium not found on PATH (tools/setup.sh installs it)";
      continue;
    }
    try {
      jobs.push_back(job(reference_scene(scenes[i])));
      rendered.push_back(i);
    } catch (const InputError& e) {
      runs[i].outcome = RunOutcome::not_expressible;
      runs[i].message = e.what();
    }
  }
  if (jobs.empty()) return runs;
  const std::string page = work_dir + "/page.html";
  write_file_atomic(page, webgl_page(jobs));
  ChromiumOptions o;
  o.executable = exe;
  const double per_scene = settings().timeout_seconds > 0.0 ? settings().timeout_seconds : 60.0;
  o.timeout_seconds = per_scene * static_cast<double>(jobs.size() + 1);  // the launch gets one scene's time
  o.disable_webgl = fault_.context_refused;
  const ChromiumRun run = run_chromium(page, work_dir, o);
  {
    std::lock_guard<std::mutex> lock(version_mutex_);
    if (renderer_.empty()) renderer_ = renderer_line(run);
  }
  read_results(run, rendered, scenes, runs);
  return runs;
}

// Each scene's result on the page; without results, every scene takes the browser's end.
void WebglBackend::read_results(const ChromiumRun& run, const std::vector<std::size_t>& rendered,
                                const std::vector<Scene>& scenes, std::vector<BackendRun>& runs) const {
  PageResults page;
  std::string failure;  // why there are no results
  RunOutcome failed = RunOutcome::crash;
  try {
    if (run.delivered) page = read_page_results(run.results);
  } catch (const ExternalError& e) {
    failure = e.what();
    failed = RunOutcome::bad_output;
  }
  if (failure.empty() && page.results.size() != rendered.size()) {
    failed = run.delivered ? RunOutcome::bad_output : run.timed_out ? RunOutcome::timeout : RunOutcome::crash;
    failure = run.delivered ? "bad output: the page gave " + std::to_string(page.results.size()) + " results for " +
                                  std::to_string(rendered.size()) + " scenes"
              : run.timed_out ? "chromium timed out after " + std::to_string(std::lround(run.process.seconds)) +
                                    " s: the page gave no results"
                              : browser_end(run);
    if (!run.page_errors.empty()) failure += "; the page: " + run.page_errors.front();
  }
  const std::string note = " (log " + run.log_path + ")" + run.process.strays_note();
  for (std::size_t k = 0; k < rendered.size(); ++k) {
    BackendRun& r = runs[rendered[k]];
    const Scene& scene = scenes[rendered[k]];
    r.log_paths = {run.log_path};
    r.command_lines = {joined(run.command_line)};
    if (!failure.empty()) {
      r.outcome = failed;
      r.message = one_line(failure) + note;
      continue;
    }
    const PageResult& result = page.results[k];
    r.outcome = outcome_from_name(result.outcome);
    r.message = one_line(result.message);
    if (r.outcome != RunOutcome::ok && !run.page_errors.empty()) r.message += "; the page: " + one_line(run.page_errors.front());
    r.phases = result.seconds;
    r.phases.emplace_back("launch", run.process.seconds / static_cast<double>(rendered.size()));
    for (const auto& [phase, s] : r.phases) r.seconds += s;
    if (r.outcome != RunOutcome::ok) continue;
    std::vector<float> targets;
    try {
      targets = unpack_targets(result.packed, scene.image.width, scene.image.height);
    } catch (const ExternalError& e) {
      r.outcome = RunOutcome::bad_output;
      r.message = e.what();
      continue;
    }
    bool finite = true;
    for (std::size_t i = 0; finite && i < targets.size(); ++i) finite = std::isfinite(targets[i]);
    if (!finite) {
      r.outcome = RunOutcome::bad_output;
      r.message = "bad output: the page's pixels are not 4 targets of finite floats";
      continue;
    }
    r.image = gl_targets_image(targets.data(), scene.image.width, scene.image.height);
    keep_rendered_terms(r.image, r.terms);
  }
}

constexpr Component isolated_terms[3] = {Component::ambient, Component::diffuse, Component::specular};

// The user's page with four calls per scene: the scene, then each term alone.
std::string WebglBackend::user_page_of(const std::vector<Scene>& scenes) const {
  std::vector<std::string> calls;
  for (const Scene& scene : scenes) {
    const Scene tessellated = reference_scene(scene);
    for (int k = 0; k < 4; ++k) {
      const Scene s = k == 0 ? tessellated : isolated_term_scene(tessellated, isolated_terms[k - 1]);
      calls.push_back("{\"scene\":" + write_scene_json(s) + ",\"mesh\":" + mesh_json(write_mesh_obj(s).text).dump() + "}");
    }
  }
  return user_page(read_text_file(settings().page), fs::path(settings().page).parent_path().string(), calls);
}

// A user's page (page.h, user_page): four calls per scene — the scene as it is (combined,
// and A), then each term alone on an isolated copy (exporters/command/backend.h) — whose
// combined images become the canonical image's terms.
std::vector<BackendRun> WebglBackend::render_user_page(const std::vector<Scene>& scenes, const std::string& work_dir,
                                                       const std::string& exe) const {
  const std::string page = work_dir + "/page.html";
  write_file_atomic(page, user_page_of(scenes));
  ChromiumOptions o;
  o.executable = exe;
  o.timeout_seconds = (settings().timeout_seconds > 0.0 ? settings().timeout_seconds : 60.0) *
                      static_cast<double>(scenes.size() + 1);
  o.user_page = true;
  if (settings().sandbox) {
    // The page's scripts are the user's: the browser sees the system, the page's folder
    // and the work directory only (a page could read any file:// otherwise).
    const std::string folder = fs::path(settings().page).parent_path().string();
    const SandboxView view = renderer_view(work_dir, {folder}, folder, settings().sandbox_hidden);
    o.wrap = [view](const std::vector<std::string>& command) { return sandboxed_command(command, view); };
  }
  const ChromiumRun run = run_chromium(page, work_dir, o);
  // Each scene's four calls read as if they were one job's four targets.
  std::vector<Scene> per_call;
  std::vector<std::size_t> indices;
  for (std::size_t i = 0; i < scenes.size(); ++i)
    for (int k = 0; k < 4; ++k) {
      per_call.push_back(scenes[i]);
      indices.push_back(indices.size());
    }
  std::vector<BackendRun> call_runs(per_call.size());
  read_results(run, indices, per_call, call_runs);
  std::vector<BackendRun> runs(scenes.size());
  for (std::size_t i = 0; i < scenes.size(); ++i) {
    BackendRun& r = runs[i];
    r = std::move(call_runs[4 * i]);
    for (int k = 1; k < 4 && r.outcome == RunOutcome::ok; ++k) {
      const BackendRun& term = call_runs[4 * i + k];
      if (term.outcome != RunOutcome::ok) {
        r.outcome = term.outcome;
        r.message = std::string(component_name(isolated_terms[k - 1])) + " alone: " + term.message;
        continue;
      }
      const std::string prefix = std::string(component_name(isolated_terms[k - 1])) + ".";
      for (const char* c : {"R", "G", "B"})
        for (int y = 0; y < r.image.height; ++y)
          for (int x = 0; x < r.image.width; ++x)
            r.image.at(x, y, r.image.channel_index(prefix + c)) = term.image.at(x, y, term.image.channel_index(c));
      r.seconds += term.seconds;
    }
  }
  return runs;
}

}  // namespace

std::unique_ptr<Backend> make_webgl_backend(const BackendSettings& settings) {
  return std::make_unique<WebglBackend>(settings);
}

}  // namespace adsx
