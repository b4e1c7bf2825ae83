// The reference backend (reference_backend.h).

#include "backends/reference_backend.h"

#include "core/error.h"
#include "core/stopwatch.h"
#include "render/renderer.h"

#include <filesystem>

namespace adsx {

namespace {

class ReferenceBackend final : public Backend {
 public:
  explicit ReferenceBackend(const BackendSettings& settings) : Backend(settings) {
    refuse_shaders(settings, "reference");
    if (!settings.mode.empty()) throw InputError("reference: unknown mode '" + settings.mode + "' (it has none)");
    if (!settings.fault.empty()) throw InputError("reference: unknown fault '" + settings.fault + "' (it has none)");
  }

  std::string name() const override { return "reference"; }
  std::string label() const override {
    const int t = settings().threads;
    return t == 0 ? "reference" : "reference (" + std::to_string(t) + (t == 1 ? " thread)" : " threads)");
  }
  std::string renderer_name() const override { return "adsx reference"; }
  std::string version() const override { return std::string("adsx ") + ADSX_VERSION; }
  std::string compared_with() const override { return "reference render of the scene, bit for bit"; }
  std::vector<AccuracyVariant> accuracy_variants(const Scene&) const override { return {}; }
  TermSupport expressibility(const Scene&) const override { return TermSupport::all(Expressibility::exactly()); }

  // The reference needs nothing but the scene file itself.
  std::vector<std::string> export_scene(const Scene& scene, const std::string& dir) const override {
    if (scene.source_path.empty()) throw InputError(scene.name + ": the reference exports its scene file, and this scene has none");
    const std::string to = (std::filesystem::path(dir) / (scene.name + ".json")).string();
    std::error_code ec;
    std::filesystem::copy_file(scene.source_path, to, std::filesystem::copy_options::overwrite_existing, ec);
    if (ec) throw InputError(to + ": cannot write: " + ec.message());
    return {to};
  }

  std::vector<BackendRun> render(const std::vector<Scene>& scenes, const std::string&) const override {
    std::vector<BackendRun> runs;
    for (const Scene& scene : scenes) {
      BackendRun run;
      run.terms = expressibility(scene);
      run.renderer_version = version();
      try {
        RenderOptions options;
        options.threads = settings().threads;
        RenderStats stats;
        run.image = adsx::render(scene, options, &stats);  // the free function, not this
        run.seconds = stats.seconds_total;
        run.message = "reference render in " + std::to_string(stats.seconds_total) + " s";
      } catch (const std::exception& e) {
        run.outcome = RunOutcome::crash;
        run.message = e.what();
      }
      runs.push_back(std::move(run));
    }
    return runs;
  }
};

}  // namespace

std::unique_ptr<Backend> make_reference_backend(const BackendSettings& settings) {
  return std::make_unique<ReferenceBackend>(settings);
}

}  // namespace adsx
