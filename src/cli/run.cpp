// adsx run --backend BACKEND SCENE -o OUT.exr [--timeout S]: renders one scene with one
// backend into the canonical image (docs/exporters.md). Prints one line
// "<scene>: <backend>: <outcome>: <message>". Exit 0 when ok; 3 when the scene is not
// expressible for the backend; 4 for every other outcome (renderer missing, timeout,
// crash, no output, bad output). One row per backend in `run_backends`.

#include "cli/verbs.h"
#include "core/error.h"
#include "exporters/common/process.h"
#include "exporters/povray/runner.h"
#include "render/renderer.h"
#include "scene/load.h"

#include <iostream>
#include <memory>
#include <string>

namespace adsx::cli {

namespace {

struct RunVerbOptions {
  std::string backend;
  std::string scene;
  std::string output;
  double timeout_seconds = 600.0;
};

struct BackendResult {
  RunOutcome outcome = RunOutcome::ok;
  std::string message;
};

BackendResult run_reference(const Scene& scene, const RunVerbOptions& opt) {
  RenderStats stats;
  write_exr(render(scene, {}, &stats), opt.output);
  return {RunOutcome::ok, "reference render in " + std::to_string(stats.seconds_total) + " s"};
}

// The scratch directory (scene.pov, scene.ini, term EXRs and logs) is kept next to the
// output, so a failed run can be inspected and repeated by hand.
BackendResult run_povray_backend(const Scene& scene, const RunVerbOptions& opt) {
  PovrayRunOptions o;
  o.scratch_directory = opt.output + ".povray";
  o.timeout_seconds = opt.timeout_seconds;
  const PovrayRunResult r = run_povray(scene, opt.output, o);
  std::string message = r.message;
  if (!r.renderer_version.empty()) message += " [" + r.renderer_version + "]";
  return {r.outcome, message};
}

struct RunBackend {
  const char* name;
  BackendResult (*run)(const Scene& scene, const RunVerbOptions& opt);
};

// Add a backend here (e.g. {"blender", run_blender_backend}).
const RunBackend run_backends[] = {
    {"reference", run_reference},
    {"povray", run_povray_backend},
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
  const Scene scene = load_scene(opt.scene);
  const BackendResult r = backend->run(scene, opt);
  const std::string line =
      scene.name + ": " + backend->name + ": " + to_string(r.outcome) + ": " + r.message;
  if (r.outcome == RunOutcome::ok) {
    std::cout << line << "\n";
    return exit_ok;
  }
  if (r.outcome == RunOutcome::not_expressible) throw InputError(line);
  throw ExternalError(line);
}

}  // namespace

void setup_run(CLI::App& app, int& result) {
  auto opt = std::make_shared<RunVerbOptions>();
  auto* sub = app.add_subcommand("run", "Render a scene with one backend into the canonical image");
  sub->add_option("--backend", opt->backend, "Backend: reference, povray")->required();
  sub->add_option("scene", opt->scene, "Scene file (JSON)")->required();
  sub->add_option("-o,--output", opt->output, "Canonical EXR to write")->required();
  sub->add_option("--timeout", opt->timeout_seconds, "Time limit for an external renderer, seconds")
      ->capture_default_str();
  sub->callback([opt, &result] { result = run(*opt); });
}

}  // namespace adsx::cli
