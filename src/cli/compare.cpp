// adsx compare A.exr B.exr: per-component comparison of two canonical images
// (docs/comparing.md). Prints the table; writes JSON, JUnit, HTML and difference images
// on request. Exit 0 pass or warn, 1 fail, 3 bad input (thrown as InputError).

#include "cli/verbs.h"
#include "scene/load.h"
#include "suite/diagnose.h"
#include "diagnosis/diagnose.h"
#include "compare/compare.h"
#include "compare/report.h"
#include "core/error.h"
#include "image/image.h"

#include <filesystem>
#include <future>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

namespace adsx::cli {

namespace {

struct CompareArgs {
  std::string file_a, file_b;
  std::string tolerances = "exact";
  std::string json, junit, html, diff_dir;
  std::string scene;
  std::string scene_file;  // for the highlight check (suite/diagnose.h)
  std::string backend_a = "A", backend_b = "B";
  std::vector<std::string> components;
  int list_limit = 20;
  bool quiet = false;
  std::string encoding = "srgb";  // of B when it is an 8-bit picture
};

// The command line that reproduces this comparison, rebuilt from the parsed options.
std::string reproduce(const CompareArgs& a) {
  std::string cmd = "adsx compare " + a.file_a + " " + a.file_b + " --tolerances " + a.tolerances;
  if (a.encoding != "srgb") cmd += " --encoding " + a.encoding;
  if (!a.scene.empty()) cmd += " --scene " + a.scene;
  if (!a.scene_file.empty()) cmd += " --scene-file " + a.scene_file;
  if (a.backend_a != "A" || a.backend_b != "B") cmd += " --backends " + a.backend_a + "," + a.backend_b;
  for (const std::string& c : a.components) cmd += " --component " + c;
  if (!a.json.empty()) cmd += " --json " + a.json;
  if (!a.junit.empty()) cmd += " --junit " + a.junit;
  if (!a.html.empty()) cmd += " --html " + a.html;
  if (!a.diff_dir.empty()) cmd += " --diff-dir " + a.diff_dir;
  return cmd;
}

int run_compare(const CompareArgs& args) {
  const ToleranceSet tolerances = load_tolerances(args.tolerances);
  CompareOptions options;
  options.name_a = args.file_a;
  options.name_b = args.file_b;
  options.list_limit = args.list_limit;
  // Read both files at once (decompression dominates); a read error surfaces from get().
  auto reading_b = std::async(std::launch::async,
                              [&] { return read_comparable_image(args.file_b, args.encoding == "srgb"); });
  const Image a = read_image(args.file_a);
  const Image b = reading_b.get();
  std::vector<std::string> skipped;  // components B does not have (a backend left them out)
  options.components = components_to_compare(args.components, b, &skipped);
  ComparisonRecord record;
  record.scene = args.scene.empty() ? std::filesystem::path(args.file_b).stem().string() : args.scene;
  record.backend_a = args.backend_a;
  record.backend_b = args.backend_b;
  record.path_a = args.file_a;
  record.path_b = args.file_b;
  record.command = reproduce(args);
  record.result = compare_images(a, b, tolerances, options);
  for (const std::string& c : skipped)  // no alpha is noted by compare_images
    if (c != "coverage") record.result.notes.push_back(args.file_b + " has no " + c + " channels: not compared");
  Diagnosis diagnosed;
  Image named_render;  // the reference with the named mistake, for --html
  if (!args.scene_file.empty()) {
    const Scene scene = scene_b_drew(load_scene(args.scene_file), b, args.file_b);
    std::string why;
    if (!scene.effects.specular) {
      record.result.notes.push_back("highlight: not checked: the scene has no specular term");
    } else if (!highlight_check_applies(record.result, &why)) {
      record.result.notes.push_back("highlight: not checked: " + why);
    } else if (const HighlightCheck h = check_highlight(scene, a, b, record.result.attribution); h.present) {
      record.result.notes.push_back(h.line);
    }
    if (record.result.verdict == Verdict::fail) {
      DiagnoseOptions diagnosis;
      diagnosis.components = options.components;
      diagnosis.telling_scenes = load_diagnostic_scenes(own_scene_dir());
      diagnosed = diagnose(scene, a, b, tolerances, diagnosis);
      record.result.notes.push_back(diagnosed.line);
      record.diagnosis = diagnosed.line;
      record.diagnosis_json = diagnosis_to_json(diagnosed);
      if (diagnosed.outcome == DiagnosisOutcome::named) {
        named_render = render_hypothesis(scene, a, diagnosed.ranked.front());
        record.diagnosis_named = diagnosed.ranked.front().title;
      }
    }
  }
  if (!args.quiet) std::cout << format_table(record);
  if (!args.diff_dir.empty()) write_difference_images(a, b, record.result, args.diff_dir);
  if (!args.html.empty()) {
    const std::filesystem::path html(args.html);
    const std::filesystem::path images =
        html.parent_path() / (html.stem().string() + "_files");
    write_report_images(a, b, record, images.string(), "");
    if (!named_render.pixels.empty()) {
      ComparisonRecord with_mistake;
      with_mistake.result = record.result;
      write_report_images(named_render, b, with_mistake, images.string(), "mistake.");
      record.diagnosis_images = std::move(with_mistake.images);
    }
    write_file_atomic(args.html, report_html({record}, args.html, record.command));
  }
  if (!args.json.empty()) write_file_atomic(args.json, report_json({record}));
  if (!args.junit.empty()) write_file_atomic(args.junit, report_junit({record}));
  return record.result.verdict == Verdict::fail ? exit_comparison_failed : exit_ok;
}

}  // namespace

void setup_compare(CLI::App& app, int& result) {
  auto args = std::make_shared<CompareArgs>();
  auto backends = std::make_shared<std::string>();
  auto* sub = app.add_subcommand("compare", "Compare two canonical images per lighting component");
  sub->add_option("a", args->file_a, "First image (e.g. the reference), canonical EXR")->required();
  sub->add_option("b", args->file_b,
                  "Second image: a canonical EXR, or a renderer's picture (PNG, TIFF, PFM, HDR, RGB(A) EXR): "
                  "its RGB the combined term, its alpha the coverage")
      ->required();
  add_choice_option<std::string>(sub, "--encoding", args->encoding, {{"srgb", "srgb"}, {"linear", "linear"}},
                                 "B's transfer function when it is stored in 8 bits");
  sub->add_option("-t,--tolerances", args->tolerances,
                  "Preset (exact, float, half, mesh, cross) or tolerance JSON file")
      ->capture_default_str();
  sub->add_option("--json", args->json, "Write the JSON report here");
  sub->add_option("--junit", args->junit, "Write JUnit XML here");
  sub->add_option("--html", args->html, "Write an HTML report here (images next to it)");
  sub->add_option("--diff-dir", args->diff_dir, "Write per-component difference EXRs and heat maps");
  sub->add_option("--scene", args->scene, "Scene name for the reports (default: B's file name)");
  sub->add_option("--scene-file", args->scene_file,
                  "The scene A was rendered from: when B fails, also say which catalogued mistake explains it "
                  "(adsx diagnose) and which highlight form and exponent B's has");
  sub->add_option("--backends", *backends, "Names of the two sides, e.g. reference,povray");
  sub->add_option("--component", args->components,
                  "Compare only these components (repeatable; default: every component B has)");
  sub->add_option("--list", args->list_limit, "Coverage disagreements to list")->capture_default_str();
  sub->add_flag("-q,--quiet", args->quiet, "Do not print the table");
  sub->callback([args, backends, &result] {
    if (!backends->empty()) {
      const auto comma = backends->find(',');
      if (comma == std::string::npos)
        throw InputError("--backends: expected two names separated by a comma, got \"" + *backends + "\"");
      args->backend_a = backends->substr(0, comma);
      args->backend_b = backends->substr(comma + 1);
    }
    result = run_compare(*args);
  });
}

}  // namespace adsx::cli
