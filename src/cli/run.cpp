// adsx run --backend BACKEND SCENE -o OUT.exr [--timeout S]: renders one scene with one
// backend into the canonical image (docs/exporters.md). Prints one line
// "<scene>: <backend>: <outcome>: <message>". Exit 0 when ok; 3 when the scene is not
// expressible for the backend; 4 for every other outcome (renderer missing, timeout,
// crash, no output, bad output). One row per backend in `run_backends`.
// With several scenes and --out-dir DIR, each goes to DIR/<name>.exr; Blender renders
// them all in one process. The exit code is then the worst of the scenes'.

#include "cli/verbs.h"
#include "core/error.h"
#include "exporters/blender/runner.h"
#include "exporters/common/process.h"
#include "exporters/povray/runner.h"
#include "render/renderer.h"
#include "scene/load.h"

#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace adsx::cli {

namespace {

struct RunVerbOptions {
  std::string backend;
  std::vector<std::string> scenes;
  std::string output;   // one scene
  std::string out_dir;  // several scenes
  double timeout_seconds = 600.0;
};

struct BackendResult {
  RunOutcome outcome = RunOutcome::ok;
  std::string message;
};

using Job = std::pair<Scene, std::string>;  // a scene and its output EXR

std::vector<BackendResult> run_reference(const std::vector<Job>& jobs, const RunVerbOptions&) {
  std::vector<BackendResult> results;
  for (const auto& [scene, output] : jobs) {
    RenderStats stats;
    write_exr(render(scene, {}, &stats), output);
    results.push_back(
        {RunOutcome::ok, "reference render in " + std::to_string(stats.seconds_total) + " s"});
  }
  return results;
}

// The scratch directory (scene.pov, scene.ini, term EXRs and logs) is kept next to the
// output, so a failed run can be inspected and repeated by hand.
std::vector<BackendResult> run_povray_backend(const std::vector<Job>& jobs,
                                              const RunVerbOptions& opt) {
  std::vector<BackendResult> results;
  for (const auto& [scene, output] : jobs) {
    PovrayRunOptions o;
    o.scratch_directory = output + ".povray";
    o.timeout_seconds = opt.timeout_seconds;
    const PovrayRunResult r = run_povray(scene, output, o);
    std::string message = r.message;
    if (!r.renderer_version.empty()) message += " [" + r.renderer_version + "]";
    results.push_back({r.outcome, message});
  }
  return results;
}

// All scenes in one Blender process (start-up ~1.3 s is paid once); Blender's own files
// stay in <first output>.blender/ for inspection.
std::vector<BackendResult> run_blender_backend(const std::vector<Job>& jobs,
                                               const RunVerbOptions& opt) {
  std::vector<Scene> scenes;
  for (const auto& job : jobs) scenes.push_back(job.first);
  const BlenderOptions options;
  BlenderRunOptions run;
  run.timeout_seconds = opt.timeout_seconds;
  run.work_dir = jobs.front().second + ".blender";
  const std::vector<BlenderResult> rendered = render_with_blender(scenes, options, run);
  std::vector<BackendResult> results;
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    write_blender_result(rendered[i], options, jobs[i].second);
    std::string message = rendered[i].message;
    if (!rendered[i].blender_version.empty()) message += " [" + rendered[i].blender_version + "]";
    results.push_back({rendered[i].outcome, message});
  }
  return results;
}

struct RunBackend {
  const char* name;
  std::vector<BackendResult> (*run)(const std::vector<Job>& jobs, const RunVerbOptions& opt);
};

const RunBackend run_backends[] = {
    {"reference", run_reference},
    {"povray", run_povray_backend},
    {"blender", run_blender_backend},
};

int run(const RunVerbOptions& opt) {
  const RunBackend* backend = nullptr;
  std::string names;
  for (const RunBackend& b : run_backends) {
    names += (names.empty() ? "" : ", ") + std::string(b.name);
    if (opt.backend == b.name) backend = &b;
  }
  if (!backend) throw InputError("--backend " + opt.backend + ": expected one of " + names);
  if (!(opt.timeout_seconds > 0.0)) throw InputError("--timeout: must be > 0 seconds");
  if (opt.scenes.size() > 1 && opt.out_dir.empty())
    throw InputError("run: several scenes need --out-dir DIR");
  if (opt.out_dir.empty() == opt.output.empty())
    throw InputError("run: give either -o OUT.exr (one scene) or --out-dir DIR");
  std::vector<Job> jobs;
  for (const std::string& path : opt.scenes) {
    Scene scene = load_scene(path);
    const std::string output =
        opt.output.empty() ? (std::filesystem::path(opt.out_dir) / (scene.name + ".exr")).string()
                           : opt.output;
    jobs.emplace_back(std::move(scene), output);
  }
  if (!opt.out_dir.empty()) std::filesystem::create_directories(opt.out_dir);
  const std::vector<BackendResult> results = backend->run(jobs, opt);
  // Every scene's line first, then the exit code of the worst outcome.
  std::string worst_line;
  RunOutcome worst = RunOutcome::ok;
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    const BackendResult& r = results[i];
    const std::string line = jobs[i].first.name + ": " + backend->name + ": " +
                             to_string(r.outcome) + ": " + r.message;
    if (r.outcome == RunOutcome::ok) {
      std::cout << line << "\n";
    } else if (jobs.size() > 1) {
      std::cerr << line << "\n";
    }
    if (r.outcome != RunOutcome::ok &&
        (worst == RunOutcome::ok || worst == RunOutcome::not_expressible)) {
      worst = r.outcome;
      worst_line = line;
    }
  }
  if (worst == RunOutcome::ok) return exit_ok;
  if (jobs.size() > 1) worst_line = "run: some scenes failed; worst: " + worst_line;
  if (worst == RunOutcome::not_expressible) throw InputError(worst_line);
  throw ExternalError(worst_line);
}

}  // namespace

void setup_run(CLI::App& app, int& result) {
  auto opt = std::make_shared<RunVerbOptions>();
  auto* sub = app.add_subcommand("run", "Render a scene with one backend into the canonical image");
  sub->add_option("--backend", opt->backend, "Backend: reference, povray, blender")->required();
  sub->add_option("scenes", opt->scenes, "Scene files (JSON)")->required();
  sub->add_option("-o,--output", opt->output, "Canonical EXR to write (one scene)");
  sub->add_option("--out-dir", opt->out_dir, "Directory for <name>.exr per scene (several scenes)");
  sub->add_option("--timeout", opt->timeout_seconds, "Time limit for an external renderer, seconds")
      ->capture_default_str();
  sub->callback([opt, &result] { result = run(*opt); });
}

}  // namespace adsx::cli
