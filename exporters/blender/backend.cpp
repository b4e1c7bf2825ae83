// The Blender backend (backend.h): the Backend interface over blender.h and runner.h.

#include "exporters/blender/backend.h"

#include "core/error.h"
#include "exporters/blender/blender.h"
#include "exporters/blender/runner.h"
#include "image/image.h"

#include <filesystem>

namespace adsx {

namespace {

BlenderFault fault_from_name(const std::string& name) {
  static const std::pair<const char*, BlenderFault> faults[] = {
      {"wrong_axes", BlenderFault::wrong_axes},
      {"horizontal_fov", BlenderFault::horizontal_fov},
      {"default_sampling", BlenderFault::default_sampling},
      {"denoise", BlenderFault::denoise},
      {"python_error", BlenderFault::python_error},
      {"crash_process", BlenderFault::crash_process},
      {"plain_power", BlenderFault::plain_power},
      {"rotated_camera", BlenderFault::rotated_camera},
  };
  if (name.empty()) return BlenderFault::none;
  std::string names;
  for (const auto& [n, f] : faults) {
    if (name == n) return f;
    names += (names.empty() ? "" : ", ") + std::string(n);
  }
  throw InputError("blender: unknown fault '" + name + "' (expected one of " + names + ")");
}

class BlenderBackend final : public Backend {
 public:
  explicit BlenderBackend(const BackendSettings& settings) : Backend(settings) {
    refuse_shaders(settings, "blender");
    if (settings.mode == "physical") options_.mode = BlenderMode::physical;
    else if (!settings.mode.empty())
      throw InputError("blender: unknown mode '" + settings.mode + "' (expected physical, or none)");
    options_.fault = fault_from_name(settings.fault);
    options_.threads = settings.threads > 0 ? settings.threads : 1;
  }

  std::string name() const override { return "blender"; }
  std::string renderer_name() const override { return "Blender"; }
  bool renders_tessellated() const override { return true; }
  Scene reference_scene(const Scene& scene) const override { return tessellated_scene(scene, options_); }
  Batching batching() const override { return Batching::whole_batch; }
  std::string version() const override { return blender_version(executable()); }

  std::string compared_with() const override { return tessellated_comparison(options_.default_tessellation); }

  TermSupport expressibility(const Scene& scene) const override {
    TermSupport support = TermSupport::all(blender_expressibility(scene, options_));
    undrawn_light_types_not_expressible(support, scene,
                                        {LightType::directional, LightType::positional, LightType::spot}, "Blender");
    if (scene.interpolation == Interpolation::gouraud)
      lit_terms_not_expressible(support, scene,
                                "Gouraud shading (lighting at the vertices, interpolated): Cycles shades every "
                                "sample at its interpolated normal");
    // The written exponent is model_shininess; no other convention has a form in Cycles here.
    Conventions drawn;
    drawn.blinn_exponent_times_3 = true;
    undrawn_conventions_not_expressible(support, scene, drawn, "Blender");
    if (options_.mode == BlenderMode::physical && scene.effects.ambient &&
        support.renders(Component::ambient)) {
      const Expressibility none = Expressibility::not_expressible(
          "physical mode renders no ambient term (world light is 0/1 noise at 1 spp)");
      support[Component::ambient] = none;
      support[Component::combined] = none;
    }
    return support;
  }

  std::vector<std::string> export_scene(const Scene& scene, const std::string& dir) const override {
    const TermSupport support = expressibility(scene);
    if (!support.any()) throw InputError(scene.name + ": not expressible for blender: " + support.first_problem().reason);
    const std::string base = (std::filesystem::absolute(dir) / scene.name).string();
    write_file_atomic(base + ".py", blender_script_for_scene(scene, options_, base + ".blender.exr"));
    return {base + ".py"};
  }

  std::vector<BackendRun> render(const std::vector<Scene>& scenes,
                                 const std::string& work_dir) const override {
    BlenderRunOptions run;
    run.executable = executable();
    run.timeout_seconds = settings().timeout_seconds > 0.0 ? settings().timeout_seconds : 120.0;
    run.work_dir = work_dir;
    std::vector<BlenderResult> results = render_with_blender(scenes, options_, run);
    std::vector<BackendRun> runs;
    for (std::size_t i = 0; i < scenes.size(); ++i) {
      BackendRun r;
      r.terms = expressibility(scenes[i]);
      if (i >= results.size()) {
        r.outcome = RunOutcome::crash;
        r.message = "blender: no result for this scene";
        runs.push_back(std::move(r));
        continue;
      }
      BlenderResult& b = results[i];
      r.outcome = b.outcome;
      r.message = b.message;
      r.renderer_version = b.blender_version;
      if (b.outcome == RunOutcome::ok) {
        r.image = std::move(b.image);
        keep_rendered_terms(r.image, r.terms);
      }
      runs.push_back(std::move(r));
    }
    return runs;
  }

 private:
  std::string executable() const { return executable_or("blender"); }
  BlenderOptions options_;
};

}  // namespace

std::unique_ptr<Backend> make_blender_backend(const BackendSettings& settings) {
  return std::make_unique<BlenderBackend>(settings);
}

}  // namespace adsx
