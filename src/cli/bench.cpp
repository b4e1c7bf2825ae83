// adsx bench accuracy SCENE: what accuracy costs in time (docs/accuracy.md). Sweeps the
// reference renderer's accuracy knobs and times the peers, each against a 256-spp
// ground truth, and writes results.csv, results.json, report.md and one plot per knob
// into --out. Exit 0 when the study ran (skipped peers are notes), 3 for bad input.

#include "backends/registry.h"
#include "accuracy/accuracy.h"
#include "cli/verbs.h"
#include "core/error.h"
#include "scene/load.h"

#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

namespace adsx::cli {

namespace {

struct BenchArgs {
  std::string scene;
  std::string out = "bench-accuracy";
  std::string peers = "all";
  std::string knobs;
  std::string plot_prefix;
  int size = 512;  // both sides, unless --width or --height says otherwise
  AccuracyOptions options;
};

std::vector<std::string> split_list(const std::string& list) {
  std::vector<std::string> items;
  std::stringstream in(list);
  std::string item;
  while (std::getline(in, item, ','))
    if (!item.empty()) items.push_back(item);
  return items;
}

// "all" (every backend of the registry), "none", or backend names.
std::vector<std::string> parse_peers(const std::string& list) {
  std::vector<std::string> peers;
  for (const std::string& peer : split_list(list)) {
    if (peer == "none") continue;
    if (peer == "all") return backend_names();
    if (!is_backend_spec(peer) || peer.find(':') != std::string::npos)
      throw InputError("--peers: expected all, none or backend names (" + backend_name_list() + "), got '" + peer + "'");
    peers.push_back(peer);
  }
  return peers;
}

int run_bench_accuracy(BenchArgs args) {
  args.options.peers = parse_peers(args.peers);
  args.options.knobs = split_list(args.knobs);
  args.options.scratch_directory = args.out + "/scratch";
  const Scene scene = load_scene(args.scene);
  const AccuracyReport report = run_accuracy_study(scene, args.options);
  const std::vector<std::string> pngs =
      write_accuracy_outputs(report, args.out, args.plot_prefix);
  std::cout << "bench accuracy: " << report.points.size() << " points on " << scene.name << " ("
            << report.width << "x" << report.height << "), " << pngs.size() << " plots in "
            << args.out << "\n";
  for (const std::string& note : report.notes) std::cout << "  note: " << note << "\n";
  return exit_ok;
}

}  // namespace

void setup_bench(CLI::App& app, int& result) {
  auto args = std::make_shared<BenchArgs>();
  auto* bench = app.add_subcommand("bench", "Measure what accuracy costs in time");
  bench->require_subcommand(1);
  auto* accuracy = bench->add_subcommand(
      "accuracy", "Sweep the accuracy knobs against a high-accuracy ground truth");
  AccuracyOptions& o = args->options;
  accuracy->add_option("scene", args->scene, "Scene file (JSON)")->required();
  accuracy->add_option("--out", args->out, "Output directory")->capture_default_str();
  accuracy->add_option("--repeats", o.repeats, "Timed renders per point")->capture_default_str();
  accuracy->add_option("--peer-repeats", o.peer_repeats, "Timed runs per peer point")
      ->capture_default_str();
  accuracy->add_option("--peers", args->peers, "Backends to time: all, none, or names (" + backend_name_list() + ")")
      ->capture_default_str();
  accuracy->add_option("--knobs", args->knobs, "Knobs to sweep (default all): samples,"
                       "tessellation,solver,solver-isolated,precision,specular-model,gouraud");
  // 512² by default: at 128² a peer's start-up is nearly all of its time.
  accuracy->add_option("--size", args->size, "Image width and height (0: the scene's)")
      ->capture_default_str();
  accuracy->add_option("--width", o.width, "Image width, instead of --size (0: the scene's)");
  accuracy->add_option("--height", o.height, "Image height, instead of --size (0: the scene's)");
  accuracy->add_option("--threads", o.threads, "Reference threads (0: all)")->capture_default_str();
  accuracy->add_option("--ground-truth-spp", o.ground_truth_spp, "Ground-truth samples per pixel")
      ->capture_default_str();
  accuracy->add_option("--knob-spp", o.knob_spp, "Samples per pixel of the non-sampling knobs")
      ->capture_default_str();
  accuracy->add_option("--plot-prefix", args->plot_prefix,
                       "Path prefix of the plots as report.md links them");
  accuracy->callback([args, accuracy, &result] {
    if (accuracy->count("--width") == 0) args->options.width = args->size;
    if (accuracy->count("--height") == 0) args->options.height = args->size;
    result = run_bench_accuracy(*args);
  });
}

}  // namespace adsx::cli
