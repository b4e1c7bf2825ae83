// adsx export --to BACKEND SCENE -o DIR: writes the files a backend would run to render
// the scene, without running it (docs/exporters.md). Any backend of the registry.

#include "backends/registry.h"
#include "cli/verbs.h"
#include "core/error.h"
#include "scene/load.h"

#include <filesystem>
#include <iostream>
#include <memory>
#include <string>

namespace adsx::cli {

namespace {

struct ExportVerbOptions {
  std::string target;
  std::string scene;
  std::string out_dir;
};

void run(const ExportVerbOptions& opt) {
  const std::unique_ptr<Backend> backend = create_backend(opt.target, {}, "--to");
  const Scene scene = load_scene(opt.scene);
  std::error_code ec;
  std::filesystem::create_directories(opt.out_dir, ec);
  if (ec) throw InputError(opt.out_dir + ": cannot create directory: " + ec.message());
  std::string files;
  for (const std::string& f : backend->export_scene(scene, opt.out_dir)) files += (files.empty() ? "" : ", ") + f;
  std::cout << scene.name << ": wrote " << files << "\n";
  const TermSupport terms = backend->expressibility(scene);
  for (Component c : terms.absent())
    std::cout << scene.name << ": " << component_name(c) << " not expressible, left out: " << terms[c].reason << "\n";
}

}  // namespace

void setup_export(CLI::App& app, int& result) {
  auto opt = std::make_shared<ExportVerbOptions>();
  auto* sub = app.add_subcommand("export", "Write a scene for an external renderer");
  sub->add_option("--to", opt->target, "Backend: " + backend_name_list() + " (name:mode for a mode)")->required();
  sub->add_option("scene", opt->scene, "Scene file (JSON)")->required();
  sub->add_option("-o,--out-dir", opt->out_dir, "Output directory (created if missing)")->required();
  sub->callback([opt, &result] {
    run(*opt);
    result = exit_ok;
  });
}

}  // namespace adsx::cli
