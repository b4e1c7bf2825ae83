// Running the suite: the reference renders (the images every unit is compared with) in
// this thread; backends that take one scene at a time in up to `jobs` worker threads
// (this thread joins them when its renders are done); each backend that takes a whole
// batch in one thread of its own. Each unit is compared as soon as both of its images
// exist (docs/suite.md, "How a run proceeds").

#include "suite/suite.h"
#include "core/stopwatch.h"

#include "backends/registry.h"
#include "compare/compare.h"
#include "core/error.h"
#include "image/image.h"
#include "render/renderer.h"
#include "scene/load.h"
#include "suite/diagnose.h"
#include "diagnosis/diagnose.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <filesystem>
#include <future>
#include <map>
#include <mutex>
#include <thread>

namespace adsx {

namespace {

// Reference renders of each case, made once per distinct scene (the scene as written,
// its tessellated copy), and the EXR of each, written once.
struct ReferenceJob {
  Scene scene;
  std::promise<Image> promise;
  std::shared_future<Image> image;  // the promise's, for every unit compared with it
  bool owned = true;   // rendered by this run (else another run of the cache renders it)
  SharedFiles files;   // its EXR and thumbnails: written by the first unit, linked by the rest
};

// One case x backend to run, with everything its thread needs.
struct Unit {
  const SuiteCase* suite_case = nullptr;
  const BackendCase* backend_case = nullptr;
  std::shared_ptr<const Backend> backend;
  Scene backend_scene;                       // what the backend renders (maybe edited)
  Scene compared_scene;                      // what the reference renders for it
  ReferenceJob* reference = nullptr;         // what it is compared with
  std::string dir;                           // out_dir/units/<case>.<backend>
};

// The suite's unit images are working files: zip at zlib level 1 (readers see plain
// zip), faster to write than the goldens' zip at a few per cent more bytes.
constexpr ExrCompression unit_image_compression = ExrCompression::zip_fast;

class Runner {
 public:
  Runner(const std::vector<SuiteCase>& cases, const SuiteRunOptions& options)
      : cases_(cases), options_(options) {}

  SuiteResult run();

 private:
  void plan();
  void claim_reference(ReferenceJob& job, const std::string& key);
  void finish(std::size_t index, UnitResult unit, const BackendRun* run, Clock::time_point start);
  void run_units(const std::vector<std::size_t>& indices);
  void work_queue(const std::vector<std::size_t>& queue, std::atomic<std::size_t>& next);

  const std::vector<SuiteCase>& cases_;
  const SuiteRunOptions& options_;
  std::vector<Unit> units_;
  std::vector<std::unique_ptr<ReferenceJob>> references_;
  std::vector<std::pair<std::string, Scene>> telling_;  // the suite's diagnostic scenes
  SuiteResult result_;
  std::mutex mutex_;
  int done_ = 0;
};

// The job's image: the cache's when another run has it (or is rendering it), else this
// run's promise, offered to the cache.
void Runner::claim_reference(ReferenceJob& job, const std::string& key) {
  if (!options_.references) {
    job.image = job.promise.get_future().share();
    return;
  }
  std::lock_guard<std::mutex> lock(options_.references->mutex);
  auto [it, inserted] = options_.references->images.try_emplace(key);
  if (inserted) it->second = job.promise.get_future().share();
  job.image = it->second;
  job.owned = inserted;
}

void Runner::plan() {
  if (!cases_.empty())
    telling_ = load_diagnostic_scenes(std::filesystem::path(cases_.front().scene_path).parent_path().string());
  for (const SuiteCase& c : cases_) {
    const Scene scene = load_scene(c.scene_path);  // a broken golden scene stops the suite
    std::map<std::string, ReferenceJob*> references;
    for (const BackendCase& b : c.backends) {
      auto backend = std::find_if(options_.backends.begin(), options_.backends.end(),
                                  [&](const auto& x) { return x->spec() == b.backend; });
      if (backend == options_.backends.end()) continue;
      Unit unit;
      unit.suite_case = &c;
      unit.backend_case = &b;
      unit.backend = *backend;
      unit.backend_scene = scene;
      if (options_.edit_backend_scene) options_.edit_backend_scene(c.name, b.backend, unit.backend_scene);
      unit.dir = (std::filesystem::path(options_.out_dir) / "units" /
                  (c.name + "." + backend_file_stem(b.backend))).string();
      const Scene compared = unit.backend->reference_scene(scene);
      unit.compared_scene = compared;
      ReferenceJob*& reference = references[tessellation_key(compared)];
      if (!reference) {
        auto job = std::make_unique<ReferenceJob>();
        job->scene = compared;
        claim_reference(*job, c.scene_path + "|" + tessellation_key(compared));
        reference = job.get();
        references_.push_back(std::move(job));
      }
      unit.reference = reference;
      units_.push_back(std::move(unit));
    }
  }
  result_.units.resize(units_.size());
}

// The names of the channels a backend delivered as half data.
std::vector<std::string> half_channel_names(const Image& image) {
  std::vector<std::string> names;
  for (std::size_t c = 0; c < image.channels.size() && c < image.from_half.size(); ++c)
    if (image.from_half[c]) names.push_back(image.channels[c]);
  return names;
}

// The components a comparison looks at: coverage and every term the backend rendered.
std::vector<Component> compared_components(const TermSupport& terms) {
  std::vector<Component> components;
  for (Component c : all_components())
    if (c == Component::coverage || terms.renders(c)) components.push_back(c);
  return components;
}

UnitStatus status_of(RunOutcome outcome) {
  switch (outcome) {
    case RunOutcome::ok: return UnitStatus::compared;
    case RunOutcome::not_expressible: return UnitStatus::not_expressible;
    case RunOutcome::renderer_missing: return UnitStatus::renderer_missing;
    default: return UnitStatus::run_failed;
  }
}

// When the highlight fails on interior pixels: which form and exponent B's has, if any
// explains it (suite/diagnose.h), as a note.
void diagnose(const Unit& u, const Image& reference, const Image& image, ComparisonResult& result) {
  if (!highlight_check_applies(result) || !u.compared_scene.effects.specular) return;
  const HighlightCheck h = check_highlight(u.compared_scene, reference, image, result.attribution);
  if (h.present) result.notes.push_back(h.line);
}

// The named hypothesis's render beside B in the report (ComparisonRecord::diagnosis_images).
void write_diagnosis_images(const Unit& u, const Image& reference, const Image& image, const Diagnosis& d,
                            ComparisonRecord& record) {
  record.diagnosis = d.line;
  record.diagnosis_json = diagnosis_to_json(d);
  if (d.outcome != DiagnosisOutcome::named) return;
  const Hypothesis& named = d.ranked.front();
  ComparisonRecord with_mistake;
  with_mistake.result = record.result;
  write_report_images(render_hypothesis(u.compared_scene, reference, named), image, with_mistake, u.dir, "mistake.");
  record.diagnosis_named = named.title;
  record.diagnosis_images = std::move(with_mistake.images);
}

// Compares (when the run is ok), judges, records and reports one unit.
void Runner::finish(std::size_t index, UnitResult unit, const BackendRun* run,
                    Clock::time_point start) {
  const Unit& u = units_[index];
  unit.case_name = u.suite_case->name;
  unit.backend = u.backend_case->backend;
  unit.expected = u.backend_case->expected;
  if (run) {
    unit.outcome = to_string(run->outcome);
    unit.status = status_of(run->outcome);
    unit.message = run->message;
    unit.terms = run->terms;
  }
  if (run && unit.status == UnitStatus::compared) {
    try {
      const Image& reference = u.reference->image.get();  // the shared render, not a copy
      const Image& image = run->image;
      const std::string file = backend_file_stem(unit.backend);
      CompareOptions compare;
      compare.name_a = "reference";
      compare.name_b = unit.backend;
      compare.components = compared_components(run->terms);
      ComparisonRecord record;
      record.scene = unit.case_name;
      record.backend_a = u.backend->renders_tessellated() ? "reference (tessellated)" : "reference";
      record.backend_b = u.backend->label();
      record.result = compare_images(reference, image, u.backend_case->tolerances, compare);
      diagnose(u, reference, image, record.result);
      unit.record = record;
      const Clock::time_point diagnosis_start = Clock::now();
      const Diagnosis diagnosis =
          diagnose_unit(u.compared_scene, reference, image, u.backend_case->tolerances, compare.components, telling_, unit);
      unit.diagnosis_seconds = seconds_since(diagnosis_start);
      unit.half_channels = half_channel_names(image);
      if (options_.write_images) {
        std::filesystem::create_directories(u.dir);
        record.path_a = u.dir + "/reference.exr";
        record.path_b = u.dir + "/" + file + ".exr";
        u.reference->files.make("reference.exr", record.path_a, [&](const std::string& path) {
          write_exr(reference, path, unit_image_compression);
        });
        write_exr(image, record.path_b, unit_image_compression);
        const std::string tolerances = u.dir + "/tolerances.json";
        write_file_atomic(tolerances, tolerances_to_json(u.backend_case->tolerances));
        record.command = "adsx compare " + record.path_a + " " + record.path_b + " --tolerances " +
                         tolerances + " --scene " + unit.case_name + " --backends reference," + unit.backend;
        write_report_images(reference, image, record, u.dir, "", &u.reference->files);
        if (diagnosis.outcome != DiagnosisOutcome::none) write_diagnosis_images(u, reference, image, diagnosis, record);
      }
      unit.record = std::move(record);
    } catch (const std::exception& e) {
      unit.status = UnitStatus::run_failed;
      unit.message = std::string("comparison failed: ") + e.what();
    }
  }
  unit.seconds = seconds_since(start);
  judge_unit(unit, options_.require_renderers);
  std::lock_guard<std::mutex> lock(mutex_);
  result_.units[index] = std::move(unit);
  ++done_;
  if (options_.on_unit) options_.on_unit(result_.units[index], done_, static_cast<int>(units_.size()));
}

// Renders the units' scenes in one call of their (one) backend, then finishes each.
void Runner::run_units(const std::vector<std::size_t>& indices) {
  const Clock::time_point start = Clock::now();
  const Backend& backend = *units_[indices.front()].backend;
  std::vector<Scene> scenes;
  for (std::size_t i : indices) scenes.push_back(units_[i].backend_scene);
  const std::string work_dir = indices.size() == 1
                                   ? units_[indices.front()].dir + "/" + backend_file_stem(backend.spec())
                                   : options_.out_dir + "/" + backend_file_stem(backend.spec());
  std::vector<BackendRun> runs;
  std::string failure;
  try {
    runs = backend.render(scenes, work_dir);
  } catch (const std::exception& e) {
    failure = e.what();
  }
  for (std::size_t k = 0; k < indices.size(); ++k) {
    if (k < runs.size()) {
      // A batch's wall time is shared; each unit reports it from the batch start.
      finish(indices[k], UnitResult{}, &runs[k], start);
      continue;
    }
    BackendRun lost;
    lost.outcome = RunOutcome::crash;
    lost.message = failure.empty() ? backend.spec() + ": no result for this scene" : failure;
    finish(indices[k], UnitResult{}, &lost, start);
  }
}

void Runner::work_queue(const std::vector<std::size_t>& queue, std::atomic<std::size_t>& next) {
  for (std::size_t i = next++; i < queue.size(); i = next++) {
    try {
      run_units({queue[i]});
    } catch (...) {  // reported by the sweep after join()
    }
  }
}

SuiteResult Runner::run() {
  const Clock::time_point start = Clock::now();
  plan();
  // Per backend, its units; whole-batch backends get a thread each, the rest a queue.
  std::vector<std::size_t> queue;
  std::map<const Backend*, std::vector<std::size_t>> batches;
  for (std::size_t i = 0; i < units_.size(); ++i) {
    if (units_[i].backend->batching() == Batching::whole_batch) batches[units_[i].backend.get()].push_back(i);
    else queue.push_back(i);
  }
  std::vector<std::thread> threads;
  for (const auto& [backend, indices] : batches)
    threads.emplace_back([this, indices = indices] {
      try {
        run_units(indices);
      } catch (...) {  // the sweep after join() reports every unit this left unfinished
      }
    });
  std::atomic<std::size_t> next{0};
  const int workers = std::min<int>(std::max(1, options_.jobs), static_cast<int>(queue.size()));
  for (int w = 0; w < workers; ++w) threads.emplace_back([this, &queue, &next] { work_queue(queue, next); });
  // Reference renders here, in case order, while the backends run; then help the queue.
  for (auto& job : references_) {
    if (!job->owned) continue;
    try {
      job->promise.set_value(render(job->scene));
    } catch (...) {
      job->promise.set_exception(std::current_exception());
    }
  }
  work_queue(queue, next);
  for (std::thread& t : threads) t.join();
  // A unit that never finished (a bug, not a backend failure) must still fail visibly.
  for (std::size_t i = 0; i < units_.size(); ++i)
    if (result_.units[i].case_name.empty()) {
      BackendRun lost;
      lost.outcome = RunOutcome::crash;
      lost.message = "the suite lost this unit (internal error)";
      finish(i, UnitResult{}, &lost, start);
    }
  result_.seconds = seconds_since(start);
  return std::move(result_);
}

}  // namespace

Diagnosis diagnose_unit(const Scene& compared_scene, const Image& reference, const Image& image,
                        const ToleranceSet& tolerances, const std::vector<Component>& components,
                        const std::vector<std::pair<std::string, Scene>>& telling, UnitResult& unit) {
  if (unit.record->result.verdict != Verdict::fail) return {};
  DiagnoseOptions options;
  options.components = components;
  options.telling_scenes = telling;
  const Diagnosis d = diagnose(compared_scene, reference, image, tolerances, options);
  unit.diagnosis_line = d.line;
  unit.diagnosis_json = diagnosis_to_json(d);
  if (d.outcome == DiagnosisOutcome::named && !d.ranked.empty()) {
    const Hypothesis& named = d.ranked.front();
    unit.diagnosed = named.mistakes.empty() ? std::vector<std::string>{"term-gains"} : named.mistakes;
    std::sort(unit.diagnosed.begin(), unit.diagnosed.end());
  }
  return d;
}

std::vector<std::shared_ptr<const Backend>> suite_backends(const std::vector<std::string>& specs,
                                                           const BackendSettings& base) {
  std::vector<std::shared_ptr<const Backend>> backends;
  BackendSettings settings = base;
  // The suite runs units side by side: each renders with one thread and one process
  // (POV-Ray: a scene's terms as frames of one run).
  settings.threads = 1;
  settings.processes = 1;
  for (const std::string& spec : specs) backends.push_back(create_backend(spec, settings, "--backends"));
  return backends;
}

std::vector<std::string> all_backend_specs() { return backend_names(); }

const char* unit_status_name(UnitStatus status) {
  switch (status) {
    case UnitStatus::compared: return "compared";
    case UnitStatus::not_expressible: return "not expressible";
    case UnitStatus::renderer_missing: return "renderer missing";
    case UnitStatus::run_failed: return "run failed";
  }
  return "?";
}

namespace {

// "" when the terms the backend left out are exactly those suite.json expects absent;
// else one line naming the first difference.
std::string absent_terms_mismatch(const UnitResult& unit) {
  const auto& expected = unit.expected.absent_terms;
  for (Component c : all_components()) {
    const auto listed = std::find_if(expected.begin(), expected.end(), [c](const auto& e) { return e.first == c; });
    const bool absent = !unit.terms.renders(c);
    if (absent && listed == expected.end())
      return std::string(component_name(c)) + " not expressible (" + unit.terms[c].reason +
             ") but suite.json does not list it in terms_not_expressible";
    if (!absent && listed != expected.end())
      return std::string(component_name(c)) + " was rendered, but suite.json expects it not expressible (" +
             listed->second + "): update suite.json";
  }
  return "";
}

}  // namespace

void judge_unit(UnitResult& unit, bool require_renderers) {
  unit.skipped = false;
  const Expectation& expected = unit.expected;
  switch (unit.status) {
    case UnitStatus::renderer_missing:
      unit.skipped = !require_renderers;
      unit.meets = !require_renderers;
      unit.judgement = require_renderers ? "renderer missing and ADSX_REQUIRE_RENDERERS=1"
                                         : "skipped: renderer missing";
      return;
    case UnitStatus::run_failed:
      unit.meets = false;
      unit.judgement = "run failed (" + unit.outcome + "): " + unit.message;
      return;
    case UnitStatus::not_expressible:
      unit.meets = expected.kind == ExpectedKind::not_expressible;
      unit.judgement = unit.meets ? "not expressible, as expected: " + unit.message
                                  : std::string("expected ") + expected_kind_name(expected.kind) +
                                        " but not expressible: " + unit.message;
      return;
    case UnitStatus::compared: break;
  }
  if (expected.kind == ExpectedKind::not_expressible) {
    unit.meets = false;
    unit.judgement = "expected not expressible (" + expected.reason + ") but the backend rendered it";
    return;
  }
  if (const std::string mismatch = absent_terms_mismatch(unit); !mismatch.empty()) {
    unit.meets = false;
    unit.judgement = mismatch;
    return;
  }
  std::vector<Component> failing;
  std::string failing_names;
  for (const ComponentResult& c : unit.record->result.components)
    if (c.verdict == Verdict::fail) {
      failing.push_back(c.component);
      failing_names += std::string(failing_names.empty() ? "" : ", ") + component_name(c.component) +
                       " (" + c.reason + ")";
    }
  std::string absent;  // "; combined not expressible, as expected"
  for (const auto& [c, reason] : expected.absent_terms)
    absent += std::string(absent.empty() ? "; " : ", ") + component_name(c);
  if (!absent.empty()) absent += " not expressible, as expected";
  // For a failure: what the attribution and the highlight check say of it.
  std::string diagnosis;
  if (!failing.empty()) {
    const ComparisonResult& r = unit.record->result;
    if (r.attribution.present) diagnosis += "; " + r.attribution.line();
    for (const std::string& note : r.notes)
      if (note.rfind("highlight:", 0) == 0) diagnosis += "; " + note;
    if (!unit.diagnosis_line.empty()) diagnosis += "; " + unit.diagnosis_line;
  }
  if (expected.kind == ExpectedKind::pass) {
    unit.meets = failing.empty();
    unit.judgement = (unit.meets ? "pass" : "fails: " + failing_names + diagnosis) + absent;
    return;
  }
  // Known disagreement: exactly the listed components may fail, and one must, so a
  // fixed disagreement shows up and its entry gets removed.
  bool unlisted = false, listed = false;
  for (Component c : failing) {
    const bool is_listed =
        std::find(expected.components.begin(), expected.components.end(), c) != expected.components.end();
    (is_listed ? listed : unlisted) = true;
  }
  unit.meets = listed && !unlisted;
  // The diagnosis it expects must be the one named.
  const bool diagnosed = expected.diagnosis.empty() || unit.diagnosed == expected.diagnosis;
  if (unit.meets && !diagnosed) {
    unit.meets = false;
    std::string ids;
    for (const std::string& id : expected.diagnosis) ids += (ids.empty() ? "" : ", ") + id;
    unit.judgement = "known disagreement, but the diagnosis does not name " + ids + ": " + unit.diagnosis_line;
    return;
  }
  if (unit.meets)
    unit.judgement = "known disagreement, as expected: " + failing_names + absent +
                     (unit.diagnosis_line.empty() ? "" : "; " + unit.diagnosis_line);
  else if (unlisted) unit.judgement = "fails beyond the known disagreement: " + failing_names;
  else unit.judgement = "known disagreement no longer seen (every listed component passes): update suite.json";
}

int SuiteResult::met() const {
  return static_cast<int>(std::count_if(units.begin(), units.end(), [](const UnitResult& u) { return u.meets; }));
}

int SuiteResult::skipped() const {
  return static_cast<int>(std::count_if(units.begin(), units.end(), [](const UnitResult& u) { return u.skipped; }));
}

bool SuiteResult::all_met() const { return met() == static_cast<int>(units.size()); }

bool SuiteResult::all_skipped() const {
  return !units.empty() && skipped() == static_cast<int>(units.size());
}

SuiteResult run_suite(const std::vector<SuiteCase>& cases, const SuiteRunOptions& options) {
  if (options.out_dir.empty()) throw InputError("suite: an output directory is required");
  std::filesystem::create_directories(options.out_dir);
  Runner runner(cases, options);
  return runner.run();
}

}  // namespace adsx
