// adsx run --backend BACKEND SCENE -o OUT.exr [--timeout S] [--threads N] [--shaders VERT FRAG]
// [--reference] [--sandbox]: renders one scene with one backend of the registry into the canonical
// image (docs/exporters.md), and writes OUT.exr.json next to it (backend, version,
// outcome, the terms rendered). Prints "<scene>: <backend>: <outcome>: <message>", then one line per term the backend
// cannot express, with why. Exit 0 when some term was rendered; 3 when no term of the
// scene is expressible or the renderer refused the user's input (a shader that does not
// compile); 4 for every other outcome (renderer missing, timeout, crash, no output, bad
// output).
// With several scenes and --out-dir DIR, each goes to DIR/<name>.exr; a backend that
// takes whole batches (Blender) renders them all in one process. The exit code is then
// the worst of the scenes'. The backend's own files stay in <first output>.<backend>/.
// --reference also writes OUT.reference.exr, the reference's render of the scene this
// backend is compared with (the tessellated one for opengl, Blender, an "obj" backend file).

#include "backends/registry.h"
#include "cli/verbs.h"
#include "compare/compare.h"
#include "diagnosis/diagnose.h"
#include "core/error.h"
#include "image/image.h"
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
  double timeout_seconds = 0.0;  // 0: the backend's default
  int threads = 0;               // 0: the backend's default
  std::vector<std::string> shaders;  // VERT FRAG: a user's GLSL (the opengl backend)
  bool with_reference = false;       // also write OUT.reference.exr
  std::string diagnose;              // with --reference: compare under these tolerances, diagnose a failure
  bool sandbox = false;              // a backend file's renderer under bubblewrap
  ExrCompression compression = ExrCompression::rle;  // of the canonical EXRs written
};

using Job = std::pair<Scene, std::string>;  // a scene and its output EXR

// OUT.exr -> OUT.reference.exr
std::string reference_path(const std::string& output) {
  const std::filesystem::path p(output);
  return (p.parent_path() / (p.stem().string() + ".reference" + p.extension().string())).string();
}

// The exit code's order of outcomes: ok < the input's fault (nothing expressible, a
// user's shader that does not compile) < the renderer's failures.
int severity(RunOutcome outcome) {
  if (outcome == RunOutcome::ok) return 0;
  return outcome == RunOutcome::not_expressible || outcome == RunOutcome::invalid_input ? 1 : 2;
}

// OUT.reference.exr: the reference's render of what this backend is compared with (the
// very mesh, for a backend that draws the tessellated scene), for `adsx compare`.
Image write_reference(const Backend& backend, const Job& job, ExrCompression compression) {
  const std::unique_ptr<Backend> reference = create_backend("reference", BackendSettings{}, "--reference");
  const std::string path = reference_path(job.second);
  const BackendRun run = reference->render({backend.reference_scene(job.first)}, "").front();  // it writes no files
  if (run.outcome != RunOutcome::ok) throw ExternalError(job.first.name + ": reference: " + run.message);
  write_exr(run.image, path, compression);
  std::cout << job.first.name << ": reference: " << path << " (" << backend.compared_with() << ")\n";
  return run.image;
}

// --diagnose: the comparison's verdict, and for a failure the diagnosis line
// (docs/mistakes.md), on the scene the reference rendered for the backend.
void print_diagnosis(const Backend& backend, const Job& job, const Image& reference, const Image& image,
                     const std::string& tolerance_name) {
  const ToleranceSet tolerances = load_tolerances(tolerance_name);
  CompareOptions options;
  options.components = components_to_compare({}, image);
  const ComparisonResult r = compare_images(reference, image, tolerances, options);
  std::cout << job.first.name << ": compared with the reference under " << tolerances.name << ": "
            << verdict_name(r.verdict) << "\n";
  if (r.verdict != Verdict::fail) return;
  DiagnoseOptions diagnosis;
  diagnosis.components = options.components;
  diagnosis.telling_scenes = load_diagnostic_scenes(own_scene_dir());
  std::cout << job.first.name << ": "
            << diagnose(backend.reference_scene(job.first), reference, image, tolerances, diagnosis).line << "\n";
}

int run(const RunVerbOptions& opt) {
  if (opt.timeout_seconds < 0.0) throw InputError("--timeout: must be > 0 seconds");
  if (opt.threads < 0) throw InputError("--threads: must be >= 0");
  BackendSettings settings;
  settings.timeout_seconds = opt.timeout_seconds;
  settings.threads = opt.threads;
  settings.sandbox = opt.sandbox;
  // The output folder: where --reference writes and earlier runs left their images.
  // (absolute first: "out.exr" has an empty parent, which absolute() refuses)
  if (!opt.output.empty() || !opt.out_dir.empty())
    settings.sandbox_hidden.push_back(opt.out_dir.empty() ? std::filesystem::absolute(opt.output).parent_path().string()
                                                          : std::filesystem::absolute(opt.out_dir).string());
  if (!opt.shaders.empty()) {
    if (opt.shaders.size() != 2) throw InputError("--shaders: expected VERT FRAG, two files");
    for (const std::string& f : opt.shaders)
      if (!std::filesystem::is_regular_file(f)) throw InputError("--shaders: " + f + ": no such file");
    settings.vertex_shader = std::filesystem::absolute(opt.shaders[0]).string();
    settings.fragment_shader = std::filesystem::absolute(opt.shaders[1]).string();
  }
  const std::unique_ptr<Backend> backend = create_backend(opt.backend, settings, "--backend");
  if (opt.scenes.size() > 1 && opt.out_dir.empty())
    throw InputError("run: several scenes need --out-dir DIR");
  if (opt.out_dir.empty() == opt.output.empty())
    throw InputError("run: give either -o OUT.exr (one scene) or --out-dir DIR");
  std::vector<Job> jobs;
  std::vector<Scene> scenes;
  for (const std::string& path : opt.scenes) {
    Scene scene = load_scene(path);
    const std::string output =
        opt.output.empty() ? (std::filesystem::path(opt.out_dir) / (scene.name + ".exr")).string()
                           : opt.output;
    scenes.push_back(scene);
    jobs.emplace_back(std::move(scene), output);
  }
  if (!opt.out_dir.empty()) std::filesystem::create_directories(opt.out_dir);
  const std::string work_dir = jobs.front().second + "." + backend_file_stem(backend->spec());
  const std::vector<BackendRun> runs = backend->render(scenes, work_dir);
  // Every scene's lines first, then the exit code of the worst outcome.
  std::string worst_line;
  RunOutcome worst = RunOutcome::ok;
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    const BackendRun& r = runs[i];
    const std::string& name = jobs[i].first.name;
    std::string line = name + ": " + backend->spec() + ": " + to_string(r.outcome) + ": " + r.message;
    if (r.outcome == RunOutcome::ok && !r.renderer_version.empty()) line += " [" + r.renderer_version + "]";
    if (r.outcome == RunOutcome::ok) {
      Image image = r.image;  // with the meshes it drew, for adsx diagnose --scene-file
      if (backend->renders_tessellated()) image.tessellation = tessellation_key(backend->reference_scene(jobs[i].first));
      write_exr(image, jobs[i].second, opt.compression);
      std::cout << line << "\n";
      for (Component c : r.terms.absent())
        std::cout << name << ": " << backend->spec() << ": " << component_name(c)
                  << " not expressible, left out: " << r.terms[c].reason << "\n";
    } else if (jobs.size() > 1) {
      std::cerr << line << "\n";
    }
    write_file_atomic(jobs[i].second + ".json", backend_run_json(*backend, jobs[i].first, r));
    if (opt.with_reference && r.outcome == RunOutcome::ok) {
      const Image reference = write_reference(*backend, jobs[i], opt.compression);
      if (!opt.diagnose.empty()) print_diagnosis(*backend, jobs[i], reference, r.image, opt.diagnose);
    }
    if (severity(r.outcome) > severity(worst)) {
      worst = r.outcome;
      worst_line = line;
    }
  }
  if (worst == RunOutcome::ok) return exit_ok;
  if (jobs.size() > 1) worst_line = "run: some scenes failed; worst: " + worst_line;
  if (severity(worst) == 1) throw InputError(worst_line);
  throw ExternalError(worst_line);
}

}  // namespace

void setup_run(CLI::App& app, int& result) {
  auto opt = std::make_shared<RunVerbOptions>();
  auto* sub = app.add_subcommand("run", "Render a scene with one backend into the canonical image");
  sub->add_option("--backend", opt->backend, "Backend: " + backend_name_list() + " (name:mode for a mode)")
      ->required();
  sub->add_option("scenes", opt->scenes, "Scene files (JSON)")->required();
  sub->add_option("-o,--output", opt->output, "Canonical EXR to write (one scene)");
  sub->add_option("--out-dir", opt->out_dir, "Directory for <name>.exr per scene (several scenes)");
  add_compression_option(sub, opt->compression);
  sub->add_option("--timeout", opt->timeout_seconds,
                  "Time limit for an external renderer, seconds (default: the backend's own)");
  sub->add_option("--threads", opt->threads, "Threads the renderer may use (default: the backend's own)");
  sub->add_option("--shaders", opt->shaders, "VERT FRAG: your GLSL in the textbook's conventions (opengl; docs/own-renderer.md)")
      ->expected(2)
      ->allow_extra_args(false);  // a vector option would otherwise swallow the scenes after it
  sub->add_flag("--reference", opt->with_reference,
                "Also write OUT.reference.exr: the reference's render of what this backend is compared with");
  auto* diagnose = sub->add_option("--diagnose", opt->diagnose,
                                   "With --reference: compare under these tolerances (a preset or a file) and, when "
                                   "the image fails, say which catalogued mistake explains it (docs/mistakes.md)");
  diagnose->needs(sub->get_option("--reference"));
  sub->add_flag("--sandbox", opt->sandbox,
                "Run a backend file's renderer under bubblewrap: no network, only its own folders and scratch directory (docs/security.md)");
  sub->callback([opt, &result] { result = run(*opt); });
}

}  // namespace adsx::cli
