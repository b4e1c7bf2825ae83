// The peers of the accuracy study: POV-Ray (1 spp, anti-aliasing method 1 with n = 2, 3)
// and Blender's shader-node mode (one process per scene, and batched), each timed over
// whole external runs and compared with the same ground truth as the reference knobs.

#include "bench/accuracy_internal.h"
#include "core/error.h"
#include "core/stopwatch.h"
#include "exporters/blender/runner.h"
#include "exporters/common/process.h"
#include "exporters/povray/runner.h"
#include "render/renderer.h"

#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <utility>

namespace fs = std::filesystem;

namespace adsx::bench_detail {

namespace {


// "Trace Time:  0 hours  0 minutes  0 seconds (0.030 seconds)" → 0.030; -1 if absent.
double povray_trace_seconds(const std::string& log_path) {
  std::ifstream in(log_path);
  std::string line;
  while (std::getline(in, line)) {
    if (line.find("Trace Time:") == std::string::npos) continue;
    const std::size_t open = line.rfind('(');
    if (open == std::string::npos) return -1.0;
    std::istringstream number(line.substr(open + 1));
    double seconds = -1.0;
    number >> seconds;
    return number ? seconds : -1.0;
  }
  return -1.0;
}

std::string log_term(const std::string& log_path) { return fs::path(log_path).stem().string(); }

Component term_component(const std::string& term) {
  if (term == "ambient") return Component::ambient;
  if (term == "diffuse") return Component::diffuse;
  if (term == "specular") return Component::specular;
  return Component::combined;
}

bool wanted(const AccuracyOptions& options, const std::string& peer) {
  for (const std::string& p : options.peers)
    if (p == peer) return true;
  return false;
}

// One anti-aliasing setting: the whole run (all term renders) as the "povray" point, and
// each term's trace time from its log as a "povray-term" point of that component.
void povray_setting(const Scene& base, const Image& truth, const AccuracyOptions& options,
                    int n, bool sturm, AccuracyReport& report) {
  Scene scene = base;
  scene.image.samples_per_pixel = n * n;
  scene.image.sample_pattern = n == 1 ? SamplePattern::grid : SamplePattern::grid_centre;
  const std::string setting = (n == 1 ? std::string("1 spp") : "AA1 n=" + std::to_string(n) + " (" +
                                                     std::to_string(n * n + 1) + " samples)") +
                              (sturm ? " sturm" : "");
  std::vector<double> seconds;
  std::map<std::string, std::vector<double>> term_seconds;
  PovrayRunResult last;
  for (int r = 0; r < options.peer_repeats; ++r) {
    PovrayRunOptions run;
    run.scratch_directory = options.scratch_directory + "/povray-n" + std::to_string(n) +
                            (sturm ? "-sturm" : "");
    run.writer.sturm = sturm;
    last = run_povray(scene, "", run);
    if (last.outcome != RunOutcome::ok) {
      report.notes.push_back("povray " + setting + ": skipped, " + to_string(last.outcome) +
                             ": " + last.message);
      return;
    }
    seconds.push_back(last.seconds);
    for (const std::string& log : last.log_paths)
      term_seconds[log_term(log)].push_back(povray_trace_seconds(log));
  }
  AccuracyPoint whole;
  whole.knob = "povray";
  whole.setting = setting;
  whole.samples_per_pixel = n == 1 ? 1 : n * n + 1;
  whole.time = timing_stats(seconds);
  whole.errors = error_rows(truth, last.image, all_components());
  whole.note = std::to_string(last.log_paths.size()) +
               " povray processes (combined + terms), wall clock; " + last.renderer_version;
  whole.default_setting = n == 1 && !sturm;
  report.points.push_back(whole);
  for (const auto& [term, times] : term_seconds) {
    AccuracyPoint p = whole;
    p.knob = "povray-term";
    p.setting = setting + " " + term;
    p.time = timing_stats(times);
    const Component c = term_component(term);
    p.errors = error_rows(truth, last.image, {c});
    p.note = "POV-Ray's own Trace Time of the " + term + " render (its log)";
    p.default_setting = false;
    report.points.push_back(std::move(p));
  }
}

void run_povray_peer(const Scene& base, const Image& truth, const AccuracyOptions& options,
                     AccuracyReport& report) {
  if (find_executable("povray").empty()) {
    report.notes.push_back("povray: skipped, 'povray' not found on PATH");
    return;
  }
  for (int n : {1, 2, 3}) povray_setting(base, truth, options, n, false, report);
  // Sturm's root finder instead of POV-Ray's closed form (analytic tori only).
  povray_setting(base, truth, options, 1, true, report);
}

AccuracyPoint blender_point(const std::string& setting, const std::vector<double>& seconds,
                            const Image& reference_image, const std::string& reference,
                            const BlenderResult& result, const std::string& note) {
  AccuracyPoint p;
  p.knob = reference == "ground_truth" ? "blender-vs-analytic" : "blender";
  p.setting = setting;
  p.samples_per_pixel = 1;
  p.reference = reference;
  p.time = timing_stats(seconds);
  p.errors = error_rows(reference_image, result.image, all_components());
  p.note = note + "; " + result.blender_version;
  p.default_setting = setting == "per process";
  return p;
}

void run_blender_peer(const Scene& base, const Image& truth, const AccuracyOptions& options,
                      AccuracyReport& report) {
  if (find_executable("blender").empty()) {
    report.notes.push_back("blender: skipped, 'blender' not found on PATH");
    return;
  }
  Scene scene = base;
  scene.image.samples_per_pixel = 1;
  const BlenderOptions blender;  // shader-node mode, the default 96x48 tessellation
  const Expressibility x = blender_expressibility(scene, blender);
  if (!x.exact()) {
    report.notes.push_back("blender: skipped, not expressible: " + x.reason);
    return;
  }
  std::vector<double> per_process;
  std::vector<BlenderResult> results;
  for (int r = 0; r < options.peer_repeats; ++r) {
    BlenderRunOptions run;
    run.work_dir = options.scratch_directory + "/blender-process-" + std::to_string(r);
    const auto start = Clock::now();
    results = render_with_blender(std::vector<Scene>{scene}, blender, run);
    per_process.push_back(seconds_since(start));
    if (results.empty() || results[0].outcome != RunOutcome::ok) {
      report.notes.push_back("blender: skipped, " +
                             (results.empty() ? std::string("no result") : results[0].message));
      return;
    }
  }
  BlenderRunOptions batch_run;
  batch_run.work_dir = options.scratch_directory + "/blender-batch";
  const auto start = Clock::now();
  const std::vector<BlenderResult> batch = render_with_blender(
      std::vector<Scene>(static_cast<std::size_t>(options.peer_repeats), scene), blender,
      batch_run);
  const double batch_seconds = seconds_since(start);
  for (const BlenderResult& b : batch)
    if (b.outcome != RunOutcome::ok) {
      report.notes.push_back("blender batched: skipped, " + b.message);
      return;
    }

  // The mesh Blender rendered, by the reference at the ground truth's sampling.
  RenderOptions truth_options;
  truth_options.threads = options.threads;
  truth_options.samples_per_pixel = options.ground_truth_spp;
  const Image mesh_truth = render(results[0].rendered_scene, truth_options);
  const Tessellation t = blender.default_tessellation;
  const std::string mesh_reference =
      "mesh_ground_truth " + std::to_string(t.rings) + "x" + std::to_string(t.sides);
  const std::vector<double> batched(1, batch_seconds / static_cast<double>(batch.size()));
  const std::string batch_note = std::to_string(batch.size()) +
                                 " scenes in one Blender process, wall clock / scenes";
  for (const auto& [reference_image, reference] :
       {std::pair<const Image&, std::string>{mesh_truth, mesh_reference},
        std::pair<const Image&, std::string>{truth, "ground_truth"}}) {
    report.points.push_back(blender_point("per process", per_process, reference_image, reference,
                                          results[0], "one Blender process per scene, wall clock"));
    report.points.push_back(
        blender_point("batched", batched, reference_image, reference, batch[0], batch_note));
  }
}

}  // namespace

void run_peers(const Scene& base, const Image& truth, const AccuracyOptions& options,
               AccuracyReport& report) {
  if (!options.peers.empty() && options.scratch_directory.empty())
    throw InputError("bench accuracy: peers need a scratch directory");
  if (wanted(options, "povray")) run_povray_peer(base, truth, options, report);
  if (wanted(options, "blender")) run_blender_peer(base, truth, options, report);
}

}  // namespace adsx::bench_detail
