#pragma once
// The accuracy/time study (docs/accuracy.md): what each knob that trades accuracy for
// time costs, measured on one scene against a high-accuracy ground truth of the same
// scene (analytic tori, robust solver, double, ground_truth_spp samples on the n×n
// grid). Conventions:
// - Times are wall-clock seconds of whole renders (reference: render(); peers: the
//   whole external run), repeated `repeats` times; the median and the spread are kept.
//   Timing is never asserted anywhere: the machine may be shared.
// - Errors come from compare_images (compare/compare.h): per component (ambient,
//   diffuse, specular, combined, coverage) and pixel class (all, interior, edge), RMS
//   and maximum of |a − b| in linear values, ground truth as image A.
// - The scene's image size is replaced by width×height (0 keeps the scene's) and its
//   sample pattern by the grid; every other knob starts from the scene as written.
// - Peers that are missing or cannot express the scene are skipped with a note; they
//   never make the sweep fail. Bad options throw InputError.

#include "scene/scene.h"

#include <cmath>
#include <string>
#include <vector>

namespace adsx {

struct AccuracyOptions {
  int width = 512;   // 0: the scene's (at 128² a peer's start-up is nearly all its time)
  int height = 512;  // 0: the scene's
  int repeats = 5;       // timed renders per point, >= 1
  int peer_repeats = 3;  // timed runs per peer point (an external run costs seconds)
  int threads = 0;       // reference renderer threads; 0: one per hardware thread
  int ground_truth_spp = 256;  // a perfect square
  // Samples per pixel of every knob except the samples-per-pixel sweep itself, so that
  // the knob's error stands above the sampling error (that floor is reported too).
  int knob_spp = 16;
  std::vector<std::string> knobs;  // empty: all of accuracy_knob_names()
  std::vector<std::string> peers;  // backend names of the registry (backends/registry.h)
  std::string scratch_directory;   // required when peers are run
};

// samples, tessellation, solver, solver-isolated, precision, specular-model, gouraud.
const std::vector<std::string>& accuracy_knob_names();

struct TimingStats {
  double median_s = 0.0;
  double min_s = 0.0;
  double max_s = 0.0;
  int runs = 0;
};
// Median (mean of the middle two for an even count), minimum, maximum. Empty: zeros.
TimingStats timing_stats(std::vector<double> seconds);

struct ErrorRow {
  std::string component;    // ambient, diffuse, specular, combined, coverage
  std::string pixel_class;  // all, interior, edge
  long pixels = 0;
  double rms = 0.0;
  double max = 0.0;  // 0 for an empty class
};

struct AccuracyPoint {
  std::string knob;       // e.g. "samples", "povray"
  std::string setting;    // e.g. "16 spp", "64x32"
  int samples_per_pixel = 1;  // camera samples per pixel of this render
  std::string reference = "ground_truth";  // what the errors are measured against
  TimingStats time;
  std::vector<ErrorRow> errors;
  std::string note;  // e.g. what a peer's time includes
  // The renderer's own time of the image, median over the runs, when it reports one
  // (the reference: the render itself; POV-Ray: its trace time summed over the term
  // renders; the GL child: its phases without the context creation; Blender: its share
  // of a batch); NaN when not known. time.median_s − render_s is the start-up a process
  // per image pays (startup_s()).
  double render_s = NAN;
  bool default_setting = false;  // what adsx (or the peer) does unless told otherwise
  bool table_only = false;  // shown in report.md's tables, not plotted (per-term times, second references)
  const ErrorRow* find(const std::string& component, const std::string& pixel_class) const;
  double startup_s() const { return time.median_s - render_s; }  // NaN when render_s is
};

struct AccuracyReport {
  std::string scene_name;
  int width = 0, height = 0;
  int threads = 0;
  int repeats = 0;
  int ground_truth_spp = 0;
  int knob_spp = 0;
  TimingStats ground_truth_time;
  std::vector<AccuracyPoint> points;
  std::vector<std::string> notes;  // skipped peers, matching rules, what is not measured
};

// The whole study on one scene: the knobs of options.knobs, then the peers.
AccuracyReport run_accuracy_study(const Scene& scene, const AccuracyOptions& options);

// The scene every measurement starts from: size and sample pattern replaced (see top).
Scene accuracy_base_scene(const Scene& scene, const AccuracyOptions& options);

// The Pareto front of one knob's points on (median time, combined RMS over all
// pixels), one flag per point of report.points (false for other knobs).
std::vector<bool> knob_pareto_front(const AccuracyReport& report, const std::string& knob);

// Distinct knob names of the report's points, in order of first appearance.
std::vector<std::string> report_knobs(const AccuracyReport& report);

// Outputs. CSV: a header line, then one line per point × error row, columns
//   knob,setting,spp,reference,median_s,min_s,max_s,runs,component,class,pixels,rms,max,pareto,
//   startup_s,render_s (empty when the renderer reports no time of its own)
// JSON: {"scene":…, …, "points":[{…, "errors":[…]}], "notes":[…]}.
std::string accuracy_csv(const AccuracyReport& report);
std::string accuracy_json(const AccuracyReport& report);
// A gnuplot script drawing one knob from the CSV: log-log combined RMS (all, interior,
// edge) against median time, points labelled with their setting, the front joined.
std::string accuracy_gnuplot_script(const AccuracyReport& report, const std::string& knob,
                                    const std::string& csv_path, const std::string& png_path);
// Markdown tables and the Pareto summary of every knob, for docs/accuracy.md.
std::string accuracy_markdown(const AccuracyReport& report, const std::string& plot_prefix);

// Writes results.csv, results.json, report.md and, per knob, <knob>.gp and (when gnuplot
// is on PATH) <knob>.png into `directory` (created if missing). Returns the PNGs written.
// Throws InputError when the directory cannot be written.
std::vector<std::string> write_accuracy_outputs(const AccuracyReport& report,
                                                const std::string& directory,
                                                const std::string& plot_prefix = "");

}  // namespace adsx
