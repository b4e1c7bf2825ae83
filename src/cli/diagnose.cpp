// adsx diagnose A B --scene-file SCENE: which catalogued mistake explains B
// (docs/mistakes.md, docs/comparing.md "Diagnosis"). adsx mistakes: the catalogue.
// Prints the diagnosis line and the ranked hypotheses; --json writes them. Exit 0 when B
// matches A, 1 when it does not (whatever the diagnosis), 3 bad input.

#include "cli/verbs.h"
#include "compare/compare.h"
#include "core/error.h"
#include "diagnosis/diagnose.h"
#include "diagnosis/variant.h"
#include "image/image.h"
#include "scene/load.h"

#include <cstdio>
#include <filesystem>
#include <future>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

namespace adsx::cli {

namespace {

struct DiagnoseArgs {
  std::string file_a, file_b, scene_file;
  std::string tolerances = "exact";
  std::string json;
  std::string encoding = "srgb";
  std::vector<std::string> components;
  int top = 8;
};

int run_diagnose(const DiagnoseArgs& args) {
  const ToleranceSet tolerances = load_tolerances(args.tolerances);
  auto reading_b =
      std::async(std::launch::async, [&] { return read_comparable_image(args.file_b, args.encoding == "srgb"); });
  const Image a = read_image(args.file_a);
  const Image b = reading_b.get();
  const Scene written = load_scene(args.scene_file);
  DiagnoseOptions options;
  options.components = components_to_compare(args.components, b);
  options.telling_scenes = load_diagnostic_scenes(own_scene_dir());
  const Scene scene = scene_b_drew(written, b, args.file_b);
  const Diagnosis d = diagnose(scene, a, b, tolerances, options);
  std::cout << d.line << "\n";
  int shown = 0;
  for (const Hypothesis& h : d.ranked) {
    if (shown++ >= args.top) break;
    std::printf("  %-44s %9.2e  %s\n", h.id.c_str(), h.residual, h.explains ? "explains B" : h.failing.c_str());
  }
  if (!d.invisible.empty()) {
    std::string ids;
    for (const std::string& id : d.invisible) ids += (ids.empty() ? "" : ", ") + id;
    std::cout << "  not visible on this scene: " << ids << "\n";
  }
  std::printf("  (%zu hypotheses in %.2f s)\n", d.ranked.size(), d.seconds);
  if (!args.json.empty()) write_file_atomic(args.json, diagnosis_to_json(d) + "\n");
  return d.outcome == DiagnosisOutcome::none ? exit_ok : exit_comparison_failed;
}

struct TableArgs {
  std::vector<std::string> scenes;
  std::string images;
  std::string tolerances = "mesh";  // a float renderer's: 1e-4 + 1e-4·|ref|
  bool eight_bit = false;           // judge each render as an 8-bit renderer's pictures
};

// Per mistake and scene: how much the mistake changes the combined image (mean |Δ|), and
// what the diagnosis says of a B rendered with it (the self-test of the catalogue);
// then the pairs of mistakes no scene tells apart.
void print_table(const TableArgs& args) {
  const ToleranceSet tolerances = load_tolerances(args.tolerances);
  const ToleranceSet eight_bit = args.eight_bit ? tolerances : tolerance_preset("exact");  // 1 code value
  std::vector<Scene> scenes;
  for (const std::string& path : args.scenes) scenes.push_back(load_scene(path));
  if (!args.images.empty()) std::filesystem::create_directories(args.images);
  const std::vector<Mistake>& all = mistake_catalogue();
  // renders[m][s]: the scene drawn with the mistake (empty when it does not apply).
  std::vector<std::vector<Image>> renders(all.size(), std::vector<Image>(scenes.size()));
  std::vector<Image> references;
  std::printf("| mistake |");
  for (const Scene& s : scenes) std::printf(" %s |", s.name.c_str());
  std::printf(" shows best on |\n|---|");
  for (std::size_t s = 0; s < scenes.size(); ++s) std::printf("---|");
  std::printf("---|\n");
  std::vector<std::unique_ptr<VariantRenderer>> renderers;
  for (const Scene& s : scenes) {
    renderers.push_back(std::make_unique<VariantRenderer>(s));
    references.push_back(renderers.back()->render(std::vector<const Mistake*>{}));
  }
  for (std::size_t m = 0; m < all.size(); ++m) {
    std::printf("| `%s` |", all[m].id);
    double best = 0.0;
    std::size_t best_scene = 0;
    for (std::size_t s = 0; s < scenes.size(); ++s) {
      // A scene's own conventions are no mistakes there.
      if (!all[m].not_applicable(scenes[s]).empty() || scenes[s].conventions.has(all[m].id)) {
        std::printf(" — |");
        continue;
      }
      renders[m][s] = renderers[s]->render({&all[m]});
      const double change = mean_abs_difference(references[s], renders[m][s]);
      // An 8-bit writer's mistake is seen in an 8-bit picture, judged in code values.
      // A mistake that a float render cannot show is judged as the 8-bit picture it is.
      const bool picture = args.eight_bit || (all[m].not_shown_by && all[m].not_shown_by(renders[m][s]));
      DiagnoseOptions options;
      if (picture && !args.eight_bit) options.components = {Component::combined, Component::coverage};
      const Diagnosis d =
          diagnose(scenes[s], references[s], picture ? as_srgb8_picture(renders[m][s], args.eight_bit) : renders[m][s],
                   picture ? eight_bit : tolerances, options);
      const char* word = d.outcome == DiagnosisOutcome::none        ? "·"
                         : d.outcome == DiagnosisOutcome::ambiguous ? "ambiguous"
                         : d.outcome == DiagnosisOutcome::unexplained ? "unexplained"
                         : d.ranked.front().id == all[m].id         ? "named"
                                                                    : "WRONG";
      std::printf(" %s %.3f |", word, change);
      if (change > best) best = change, best_scene = s;
    }
    if (best > 0.0 && !args.images.empty()) {
      const std::string png = args.images + "/" + all[m].id + ".png";
      write_png_preview(renders[m][best_scene], png);
      std::printf(" %s ![](%s) |\n", scenes[best_scene].name.c_str(), png.c_str());
    } else {
      std::printf(" %s |\n", best > 0.0 ? scenes[best_scene].name.c_str() : "none");
    }
  }
  std::printf("\nPairs no scene tells apart (every scene either draws both alike or neither):\n");
  int alike = 0;
  for (std::size_t x = 0; x < all.size(); ++x)
    for (std::size_t y = x + 1; y < all.size(); ++y) {
      bool told = false, shown = false;
      for (std::size_t s = 0; s < scenes.size() && !told; ++s) {
        const Image& ix = renders[x][s].pixels.empty() ? references[s] : renders[x][s];
        const Image& iy = renders[y][s].pixels.empty() ? references[s] : renders[y][s];
        shown = shown || &ix != &references[s] || &iy != &references[s];
        CompareOptions o;
        told = compare_images(ix, iy, tolerances, o).verdict == Verdict::fail;
      }
      if (!told && shown) std::printf("- `%s` and `%s`\n", all[x].id, all[y].id), ++alike;
    }
  if (alike == 0) std::printf("- none\n");
}

}  // namespace

void setup_diagnose(CLI::App& app, int& result) {
  auto args = std::make_shared<DiagnoseArgs>();
  auto* sub = app.add_subcommand("diagnose", "Name the catalogued mistake that explains B (docs/mistakes.md)");
  sub->add_option("a", args->file_a, "The reference's render of the scene, canonical EXR")->required();
  sub->add_option("b", args->file_b, "The renderer's image: a canonical EXR or a picture (PNG, TIFF, PFM, HDR)")
      ->required();
  sub->add_option("--scene-file", args->scene_file,
                  "The scene as written (when B drew a mesh, the meshes adsx run recorded in B are used)")
      ->required();
  sub->add_option("-t,--tolerances", args->tolerances, "B's tolerances: a preset or a tolerance JSON file")
      ->capture_default_str();
  add_choice_option<std::string>(sub, "--encoding", args->encoding, {{"srgb", "srgb"}, {"linear", "linear"}},
                                 "B's transfer function when it is stored in 8 bits");
  sub->add_option("--component", args->components, "Judge only these components (default: every one B has)");
  sub->add_option("--json", args->json, "Write the ranked hypotheses as JSON here");
  sub->add_option("--top", args->top, "Hypotheses to list")->capture_default_str();
  sub->callback([args, &result] { result = run_diagnose(*args); });

  auto* list = app.add_subcommand("mistakes", "List the catalogue of mistakes adsx can render and name");
  auto table = std::make_shared<TableArgs>();
  list->add_option("--table", table->scenes,
                   "Scene files: print the markdown table of which scene exposes each mistake, and whether the "
                   "diagnosis names it there (docs/mistakes.md)");
  list->add_option("--images", table->images, "With --table: write a thumbnail per mistake on its best scene here");
  list->add_option("--tolerances", table->tolerances, "With --table: the renderer's tolerances (a preset or a file)")
      ->capture_default_str();
  list->add_flag("--eight-bit", table->eight_bit,
                 "With --table: judge each render as the 8-bit sRGB pictures of a renderer that writes its terms apart");
  list->callback([table, &result] {
    if (!table->scenes.empty()) {
      print_table(*table);
    } else {
      if (!table->images.empty() || table->eight_bit) throw InputError("--images and --eight-bit go with --table");
      for (const Mistake& m : mistake_catalogue()) std::printf("%-34s %s\n", m.id, m.title);
    }
    result = exit_ok;
  });
}

}  // namespace adsx::cli
