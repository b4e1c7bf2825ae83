// The peers of the accuracy study: every backend of the registry with accuracy variants
// (backend.h: POV-Ray's anti-aliasing and root finder, one setting for the others), each
// timed over whole runs and compared with the same ground truth as the reference knobs.
// A backend that renders the tessellated scene is compared with the reference's render
// of that mesh (its knob) and with the analytic ground truth (<name>-vs-analytic); one
// that renders whole batches is also timed on a batch (setting "batched"). Phases a
// backend reports per term (POV-Ray's own trace time) become <name>-term points.

#include "backends/registry.h"
#include "accuracy/accuracy_internal.h"
#include "core/error.h"
#include "core/stopwatch.h"
#include "render/renderer.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <utility>

namespace adsx::bench_detail {

namespace {

bool wanted(const AccuracyOptions& options, const std::string& peer) {
  return std::find(options.peers.begin(), options.peers.end(), peer) != options.peers.end();
}

// One variant's runs: the median time, the last run (its image) and per-term phases.
struct Measured {
  std::vector<double> seconds;
  std::vector<double> own_seconds;  // per run: the renderer's phases but its context (a batch's mean)
  std::map<std::string, std::vector<double>> phases;
  BackendRun last;
};

// The renderer's own time of a run's image: its phases summed (POV-Ray's trace time of
// each term render; the GL child's read, compile, draw and read-back), without the GL
// context's creation, which a process pays once. NaN when it reports none.
double own_seconds(const BackendRun& run) {
  if (run.phases.empty()) return NAN;
  double sum = 0.0;
  for (const auto& [phase, s] : run.phases) sum += phase == "context" ? 0.0 : s;
  return sum;
}

// Renders `copies` copies of the scene per run, `repeats` times; false (with a note)
// when a run is not ok.
bool measure(const Backend& backend, const Scene& scene, int copies, int repeats,
             const std::string& work_dir, const std::string& label, Measured& m, AccuracyReport& report) {
  for (int r = 0; r < repeats; ++r) {
    const auto start = Clock::now();
    std::vector<BackendRun> runs =
        backend.render(std::vector<Scene>(static_cast<std::size_t>(copies), scene), work_dir + "-" + std::to_string(r));
    m.seconds.push_back(seconds_since(start) / copies);
    for (const BackendRun& run : runs)
      if (run.outcome != RunOutcome::ok) {
        report.notes.push_back(label + ": skipped, " + to_string(run.outcome) + ": " + run.message);
        return false;
      }
    for (const auto& [term, s] : runs.front().phases) m.phases[term].push_back(s);
    double own = 0.0;  // a batch's mean, as its wall time is shared out
    for (const BackendRun& run : runs) own += own_seconds(run) / static_cast<double>(runs.size());
    m.own_seconds.push_back(own);
    m.last = std::move(runs.front());
  }
  return true;
}

std::vector<Component> rendered_components(const TermSupport& terms) {
  std::vector<Component> out;
  for (Component c : all_components())
    if (terms.renders(c)) out.push_back(c);
  return out;
}

AccuracyPoint point(const std::string& knob, const AccuracyVariant& v, const Measured& m,
                    const Image& truth, const std::string& reference, const std::string& note) {
  AccuracyPoint p;
  p.knob = knob;
  p.setting = v.setting;
  p.samples_per_pixel = v.samples_per_pixel;
  p.reference = reference;
  p.time = timing_stats(m.seconds);
  if (!m.own_seconds.empty() && !std::isnan(m.own_seconds.front()))
    p.render_s = timing_stats(m.own_seconds).median_s;
  p.errors = error_rows(truth, m.last.image, rendered_components(m.last.terms));
  p.note = note + "; " + m.last.renderer_version;
  p.default_setting = v.is_default;
  return p;
}

void run_peer(const BackendEntry& entry, const Scene& base, const Image& truth,
              const AccuracyOptions& options, AccuracyReport& report) {
  const std::unique_ptr<Backend> probe = create_backend(entry.name);
  const std::vector<AccuracyVariant> variants = probe->accuracy_variants(base);
  if (variants.empty()) return;
  if (probe->version().empty()) {
    report.notes.push_back(std::string(entry.name) + ": skipped, renderer not found");
    return;
  }
  const std::string name = entry.name;
  for (const AccuracyVariant& v : variants) {
    BackendSettings settings;
    settings.mode = v.mode;
    // One process per scene (POV-Ray's terms as frames of one run, not four runs side by
    // side): the renderer's own times then add up within the run's wall time.
    settings.processes = 1;
    const std::unique_ptr<Backend> backend = create_backend(name, settings);
    const std::string label = name + " " + v.setting;
    if (!backend->expressibility(v.scene).any()) {
      report.notes.push_back(label + ": skipped, not expressible: " +
                             backend->expressibility(v.scene).first_problem().reason);
      continue;
    }
    const std::string dir = options.scratch_directory + "/" + backend_file_stem(backend->spec()) + "-" +
                            std::to_string(&v - variants.data());
    Measured m;
    if (!measure(*backend, v.scene, 1, options.peer_repeats, dir, label, m, report)) continue;
    const std::string per_process = "one run per scene, wall clock";
    if (!backend->renders_tessellated()) {
      report.points.push_back(point(name, v, m, truth, "ground_truth", per_process));
    } else {
      // The mesh it rendered, by the reference at the ground truth's sampling.
      RenderOptions truth_options;
      truth_options.threads = options.threads;
      truth_options.samples_per_pixel = options.ground_truth_spp;
      const Image mesh_truth = render(backend->reference_scene(v.scene), truth_options);
      std::string mesh = "mesh_ground_truth";
      for (const TorusObject& o : backend->reference_scene(v.scene).objects)
        if (o.tessellation) mesh += " " + std::to_string(o.tessellation->rings) + "x" + std::to_string(o.tessellation->sides);
      AccuracyVariant shown = v;
      shown.setting = v.is_default ? "per process" : v.setting;
      report.points.push_back(point(name, shown, m, mesh_truth, mesh, per_process));
      AccuracyPoint analytic = point(name + "-vs-analytic", shown, m, truth, "ground_truth", per_process);
      analytic.table_only = true;
      report.points.push_back(analytic);
      if (backend->batching() == Batching::whole_batch && v.is_default) {
        const int copies = std::max(3, options.peer_repeats);
        Measured batched;
        if (!measure(*backend, v.scene, copies, 1, dir + "-batch", name + " batched", batched, report))
          continue;
        const std::string note = std::to_string(copies) + " scenes in one run, wall clock / scenes";
        AccuracyVariant b = shown;
        b.setting = "batched";
        b.is_default = false;
        AccuracyPoint batch_point = point(name, b, batched, mesh_truth, mesh, note);
        // A renderer without a time of its own (Blender): each scene after the first of a
        // batch costs (copies · per-scene share − one run) / (copies − 1), its render;
        // the rest of one run per scene is its start-up.
        const double one_run = timing_stats(m.seconds).median_s;
        const double marginal = (copies * batch_point.time.median_s - one_run) / (copies - 1);
        if (std::isnan(batch_point.render_s) && marginal > 0.0) {
          batch_point.render_s = std::min(marginal, batch_point.time.median_s);
          for (AccuracyPoint& earlier : report.points)
            if (earlier.knob.rfind(name, 0) == 0 && earlier.setting == shown.setting && std::isnan(earlier.render_s))
              earlier.render_s = batch_point.render_s;
        }
        report.points.push_back(batch_point);
        AccuracyPoint b_analytic = point(name + "-vs-analytic", b, batched, truth, "ground_truth", note);
        b_analytic.render_s = batch_point.render_s;
        b_analytic.table_only = true;
        report.points.push_back(b_analytic);
      }
    }
    // The renderer's own time of each term render.
    for (const auto& [term, times] : m.phases) {
      Component c;
      try {
        c = component_from_name(term, "phase");
      } catch (const InputError&) {
        continue;  // not one term's render
      }
      AccuracyVariant t = v;
      t.setting = v.setting + " " + term;
      t.is_default = false;
      AccuracyPoint p = point(name + "-term", t, m, truth, "ground_truth", "");
      p.time = timing_stats(times);
      p.render_s = NAN;  // the time is the renderer's own already: nothing to split
      p.errors = error_rows(truth, m.last.image, {c});
      p.note = backend->renderer_name() + "'s own time of the " + term + " render (its log)";
      p.table_only = true;
      report.points.push_back(std::move(p));
    }
  }
}

}  // namespace

void run_peers(const Scene& base, const Image& truth, const AccuracyOptions& options,
               AccuracyReport& report) {
  if (!options.peers.empty() && options.scratch_directory.empty())
    throw InputError("bench accuracy: peers need a scratch directory");
  for (const BackendEntry& entry : backend_registry())
    if (wanted(options, entry.name)) run_peer(entry, base, truth, options, report);
}

}  // namespace adsx::bench_detail
