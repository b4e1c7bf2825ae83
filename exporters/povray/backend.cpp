// The POV-Ray backend (backend.h): the Backend interface over writer.h and runner.h.

#include "exporters/povray/backend.h"

#include "core/error.h"
#include "exporters/povray/runner.h"
#include "exporters/povray/writer.h"

#include <filesystem>
#include <fstream>
#include <sstream>

namespace adsx {

namespace {

namespace fs = std::filesystem;

PovrayFault fault_from_name(const std::string& name) {
  if (name.empty()) return PovrayFault::none;
  if (name == "roughness_not_inverted") return PovrayFault::roughness_not_inverted;
  if (name == "fov_not_converted") return PovrayFault::fov_not_converted;
  if (name == "handedness_not_flipped") return PovrayFault::handedness_not_flipped;
  throw InputError("povray: unknown fault '" + name +
                   "' (expected roughness_not_inverted, fov_not_converted or handedness_not_flipped)");
}

class PovrayBackend final : public Backend {
 public:
  explicit PovrayBackend(const BackendSettings& settings) : Backend(settings) {
    refuse_shaders(settings, "povray");
    if (!settings.mode.empty() && settings.mode != "sturm")
      throw InputError("povray: unknown mode '" + settings.mode + "' (expected sturm, or none)");
    writer_.fault = fault_from_name(settings.fault);
    writer_.sturm = settings.mode == "sturm";
  }

  std::string name() const override { return "povray"; }
  std::string renderer_name() const override { return "POV-Ray"; }
  TermSupport expressibility(const Scene& scene) const override { return povray_expressibility(scene); }
  std::string version() const override { return povray_version(executable(), settings().path_list); }

  // 1 spp, anti-aliasing method 1 with n = 2 and 3, and Sturm's root finder at 1 spp.
  std::vector<AccuracyVariant> accuracy_variants(const Scene& base) const override {
    std::vector<AccuracyVariant> variants;
    for (int n : {1, 2, 3, 1}) {
      const bool sturm = variants.size() == 3;
      AccuracyVariant v;
      v.scene = base;
      v.scene.image.samples_per_pixel = n * n;
      v.scene.image.sample_pattern = n == 1 ? SamplePattern::grid : SamplePattern::grid_centre;
      v.samples_per_pixel = n == 1 ? 1 : n * n + 1;
      v.setting = (n == 1 ? std::string("1 spp")
                          : "AA1 n=" + std::to_string(n) + " (" + std::to_string(n * n + 1) + " samples)") +
                  (sturm ? " sturm" : "");
      v.mode = sturm ? "sturm" : "";
      v.is_default = n == 1 && !sturm;
      variants.push_back(std::move(v));
    }
    return variants;
  }

  std::vector<std::string> export_scene(const Scene& scene, const std::string& dir) const override {
    write_povray_files(write_povray(scene, writer_), dir, scene.name);
    return {dir + "/" + scene.name + ".pov", dir + "/" + scene.name + ".ini"};
  }

  std::vector<BackendRun> render(const std::vector<Scene>& scenes,
                                 const std::string& work_dir) const override {
    std::vector<BackendRun> runs;
    for (std::size_t i = 0; i < scenes.size(); ++i) {
      PovrayRunOptions o;
      o.scratch_directory = scenes.size() == 1 ? work_dir : work_dir + "/" + std::to_string(i);
      o.timeout_seconds = settings().timeout_seconds > 0.0 ? settings().timeout_seconds : 300.0;
      o.executable = executable();
      o.path_list = settings().path_list;
      o.writer = writer_;
      if (settings().processes > 0) o.processes = settings().processes;
      PovrayRunResult r = run_povray(scenes[i], "", o);
      BackendRun run;
      run.outcome = r.outcome;
      run.message = r.message;
      run.terms = r.terms;
      run.image = std::move(r.image);
      run.renderer_version = r.renderer_version;
      run.seconds = r.seconds;
      run.command_lines = r.command_lines;
      run.log_paths = r.log_paths;
      run.phases = r.trace_seconds;  // POV-Ray's trace time per term
      runs.push_back(std::move(run));
    }
    return runs;
  }

 private:
  std::string executable() const { return executable_or("povray"); }
  PovrayWriterOptions writer_;
};

}  // namespace

std::unique_ptr<Backend> make_povray_backend(const BackendSettings& settings) {
  return std::make_unique<PovrayBackend>(settings);
}

}  // namespace adsx
