// adsx diagnose A B --scene-file SCENE: which catalogued mistake explains B
// (docs/mistakes.md, docs/comparing.md "Diagnosis"). adsx mistakes: the catalogue.
// Prints the diagnosis line and the ranked hypotheses; --json writes them. Exit 0 when B
// matches A, 1 when it does not (whatever the diagnosis), 3 bad input.

#include "cli/verbs.h"
#include "compare/compare.h"
#include "core/error.h"
#include "diagnosis/diagnose.h"
#include "image/image.h"
#include "scene/load.h"

#include <cstdio>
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
  if (scene.image.width != a.width || scene.image.height != a.height)
    throw InputError(args.scene_file + ": renders " + std::to_string(scene.image.width) + "x" +
                     std::to_string(scene.image.height) + ", but " + args.file_a + " is " + std::to_string(a.width) +
                     "x" + std::to_string(a.height));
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
  list->callback([&result] {
    for (const Mistake& m : mistake_catalogue()) std::printf("%-34s %s\n", m.id, m.title);
    result = exit_ok;
  });
}

}  // namespace adsx::cli
