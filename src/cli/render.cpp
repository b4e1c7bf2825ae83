// adsx render SCENE... : the reference renderer. One scene with -o OUT.exr, or many
// with --out-dir DIR (DIR/<name>.exr and DIR/<name>.png).

#include "cli/verbs.h"
#include "core/error.h"
#include "diagnosis/variant.h"
#include "render/renderer.h"
#include "scene/load.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace adsx::cli {

namespace {

struct RenderVerbOptions {
  std::vector<std::string> scenes;
  std::string output;
  std::string out_dir;
  std::string preview;
  int threads = 0;
  int spp = 0;
  bool stats = false;
  bool extra_channels = false;
  ExrCompression compression = ExrCompression::rle;
  Precision precision = Precision::float64;
  std::vector<std::string> mistakes;  // catalogue ids (docs/mistakes.md)
};

void print_stats(const Scene& scene, const RenderStats& s) {
  std::printf(
      "%s: effects %s%s%s, %d thread%s, %lld rays (%lld hits, %lld coherent, %lld shadow rays, "
      "%lld in empty tiles), "
      "setup %.3f s, intersect %.3f s, shade %.3f s, output %.3f s, total %.3f s, "
      "%.1f Mrays/s\n",
      scene.name.c_str(), s.effects.to_string().c_str(), s.coverage_only ? " (coverage only)" : "",
      scene.conventions.any() ? (", conventions " + scene.conventions.to_string()).c_str() : "",
      s.threads, s.threads == 1 ? "" : "s",
      static_cast<long long>(s.primary_rays), static_cast<long long>(s.hits),
      static_cast<long long>(s.coherent_solves), static_cast<long long>(s.shadow_rays),
      static_cast<long long>(s.rays_in_empty_tiles), s.seconds_setup, s.seconds_intersect,
      s.seconds_shade, s.seconds_output, s.seconds_total, s.rays_per_second() / 1e6);
}

// Refuses an output path that cannot be written before any rendering is done.
void check_output_path(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::is_directory(path, ec)) throw InputError(path + ": is a directory, expected a file");
  const fs::path dir = fs::path(path).parent_path();
  if (!dir.empty() && !fs::is_directory(dir, ec))
    throw InputError(path + ": directory " + dir.string() + " does not exist");
}

void render_one(const RenderVerbOptions& opt, const Scene& scene, const std::string& exr_path,
                const std::string& png_path) {
  RenderOptions ro;
  ro.threads = opt.threads;
  ro.samples_per_pixel = opt.spp;
  ro.extra_channels = opt.extra_channels;
  ro.precision = opt.precision;
  RenderStats stats;
  if (!opt.mistakes.empty()) {
    // The scene as a renderer with these mistakes draws it (diagnosis/variant.h).
    if (opt.stats || opt.spp != 0 || opt.extra_channels || opt.precision != Precision::float64)
      throw InputError("--mistake: renders the model with mistakes as it is; --stats, --spp, --extra-channels and "
                       "--precision do not apply");
    std::vector<const Mistake*> mistakes;
    for (const std::string& id : opt.mistakes) {
      const Mistake* m = find_mistake(id);
      if (!m) throw InputError("--mistake: unknown mistake '" + id + "'; expected one of " + mistake_ids());
      if (const std::string why = m->not_applicable(scene); !why.empty())
        throw InputError("--mistake " + id + ": cannot change " + scene.name + ": " + why);
      mistakes.push_back(m);
    }
    const Image image = VariantRenderer(scene).render(mistakes);
    write_exr(image, exr_path, opt.compression);
    if (!png_path.empty()) write_png_preview(image, png_path);
    return;
  }
  const Image image = render(scene, ro, &stats);
  write_exr(image, exr_path, opt.compression);
  if (!png_path.empty()) write_png_preview(image, png_path);
  if (opt.stats) print_stats(scene, stats);
}

void run(const RenderVerbOptions& opt) {
  if (opt.spp != 0) {
    const int n = static_cast<int>(std::lround(std::sqrt(static_cast<double>(opt.spp))));
    if (opt.spp < 1 || n * n != opt.spp)
      throw InputError("--spp " + std::to_string(opt.spp) + ": must be 1 or a square n*n");
  }
  if (opt.scenes.size() == 1 && opt.out_dir.empty()) {
    if (opt.output.empty()) throw InputError("render: give -o OUT.exr (or --out-dir DIR)");
    check_output_path(opt.output);
    if (!opt.preview.empty()) check_output_path(opt.preview);
    render_one(opt, load_scene(opt.scenes[0]), opt.output, opt.preview);
    return;
  }
  if (opt.out_dir.empty()) throw InputError("render: several scenes need --out-dir DIR");
  if (!opt.output.empty() || !opt.preview.empty())
    throw InputError("render: -o and --preview take one scene; use --out-dir for several");
  std::filesystem::create_directories(opt.out_dir);
  for (std::size_t i = 0; i < opt.scenes.size(); ++i) {
    const Scene scene = load_scene(opt.scenes[i]);
    const std::string base = (std::filesystem::path(opt.out_dir) / scene.name).string();
    std::cerr << "[" << i + 1 << "/" << opt.scenes.size() << "] " << scene.name << "\n";
    render_one(opt, scene, base + ".exr", base + ".png");
  }
}

}  // namespace

void setup_render(CLI::App& app, int& result) {
  auto opt = std::make_shared<RenderVerbOptions>();
  auto* sub = app.add_subcommand("render", "Render scenes with the reference renderer");
  sub->add_option("scenes", opt->scenes, "Scene files (JSON)")->required();
  sub->add_option("-o,--output", opt->output, "Output canonical EXR (one scene)");
  sub->add_option("--out-dir", opt->out_dir, "Output directory: <name>.exr and <name>.png per scene");
  sub->add_option("--preview", opt->preview, "Also write an sRGB PNG preview (one scene)");
  sub->add_option("--threads", opt->threads, "Threads (0: all cores)")->check(CLI::Range(0, 1024));
  sub->add_option("--spp", opt->spp, "Samples per pixel, 1 or n*n (overrides the scene)");
  sub->add_flag("--stats", opt->stats, "Print the effect set, rays, time per phase, rays/s");
  sub->add_flag("--extra-channels", opt->extra_channels, "Also write N.X/Y/Z, Z and id");
  add_compression_option(sub, opt->compression);
  add_choice_option<Precision>(sub, "--precision", opt->precision,
                               {{"double", Precision::float64}, {"float", Precision::float32}},
                               "Intersection arithmetic: double (the reference) or float (the accuracy study's knob)");
  sub->add_option("--mistake", opt->mistakes,
                  "Render the model with this catalogued mistake (repeatable; docs/mistakes.md, `adsx mistakes`)");
  sub->callback([opt, &result] {
    run(*opt);
    result = exit_ok;
  });
}

}  // namespace adsx::cli
