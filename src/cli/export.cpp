// adsx export --to BACKEND SCENE -o DIR: writes the files an external renderer needs to
// render the scene, without running it (docs/exporters.md). One row per backend in
// `export_targets`; a backend adds its row and its function, nothing else changes.

#include "cli/verbs.h"
#include "core/error.h"
#include "exporters/blender/blender.h"
#include "exporters/povray/writer.h"
#include "image/image.h"
#include "scene/load.h"

#include <filesystem>
#include <iostream>
#include <memory>
#include <string>

namespace adsx::cli {

namespace {

// Writes DIR/<scene name>.pov and .ini; returns what it wrote, for the user.
std::string export_povray(const Scene& scene, const std::string& dir) {
  write_povray_files(write_povray(scene), dir, scene.name);
  return dir + "/" + scene.name + ".pov, " + dir + "/" + scene.name + ".ini";
}

// Writes DIR/<scene name>.py: a self-contained script for
// `blender -b --factory-startup -noaudio --python-exit-code 1 -P <name>.py`, which renders
// DIR/<scene name>.blender.exr (Blender's multilayer EXR, before normalisation).
std::string export_blender(const Scene& scene, const std::string& dir) {
  const BlenderOptions options;
  const Expressibility e = blender_expressibility(scene, options);
  if (!e.exact()) throw InputError(scene.name + ": not expressible for blender: " + e.reason);
  const std::string base = (std::filesystem::absolute(dir) / scene.name).string();
  write_file_atomic(base + ".py", blender_script_for_scene(scene, options, base + ".blender.exr"));
  return base + ".py";
}

struct ExportTarget {
  const char* name;
  std::string (*write)(const Scene& scene, const std::string& dir);
};

const ExportTarget export_targets[] = {
    {"povray", export_povray},
    {"blender", export_blender},
};

struct ExportVerbOptions {
  std::string target;
  std::string scene;
  std::string out_dir;
};

void run(const ExportVerbOptions& opt) {
  const ExportTarget* target = nullptr;
  std::string names;
  for (const ExportTarget& t : export_targets) {
    names += (names.empty() ? "" : ", ") + std::string(t.name);
    if (opt.target == t.name) target = &t;
  }
  if (!target) throw InputError("--to " + opt.target + ": expected one of " + names);
  const Scene scene = load_scene(opt.scene);
  std::error_code ec;
  std::filesystem::create_directories(opt.out_dir, ec);
  if (ec) throw InputError(opt.out_dir + ": cannot create directory: " + ec.message());
  std::cout << scene.name << ": wrote " << target->write(scene, opt.out_dir) << "\n";
}

}  // namespace

void setup_export(CLI::App& app, int& result) {
  auto opt = std::make_shared<ExportVerbOptions>();
  auto* sub = app.add_subcommand("export", "Write a scene for an external renderer");
  sub->add_option("--to", opt->target, "Backend: povray, blender")->required();
  sub->add_option("scene", opt->scene, "Scene file (JSON)")->required();
  sub->add_option("-o,--out-dir", opt->out_dir, "Output directory (created if missing)")->required();
  sub->callback([opt, &result] {
    run(*opt);
    result = exit_ok;
  });
}

}  // namespace adsx::cli
