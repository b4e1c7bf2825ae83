// Running the suite: reference renders in this thread, POV-Ray in up to `jobs` worker
// threads, Blender in one batch on its own thread; each unit is compared as soon as
// both of its images exist (docs/suite.md, "How a run proceeds").

#include "suite/suite.h"
#include "core/stopwatch.h"

#include "compare/compare.h"
#include "core/error.h"
#include "exporters/blender/blender.h"
#include "exporters/blender/runner.h"
#include "exporters/povray/runner.h"
#include "image/image.h"
#include "render/renderer.h"
#include "scene/load.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <filesystem>
#include <future>
#include <mutex>
#include <thread>

namespace adsx {

namespace {

// One case x backend to run, with everything its thread needs.
struct Unit {
  const SuiteCase* suite_case = nullptr;
  const BackendCase* backend_case = nullptr;
  Scene backend_scene;                       // what the backend renders (maybe edited)
  std::shared_future<Image> reference;       // what it is compared with
  std::string dir;                           // out_dir/units/<case>.<backend>
};

// Reference renders of each case, made once: the scene and its tessellated copy.
struct ReferenceJob {
  Scene scene;
  std::promise<Image> promise;
};

class Runner {
 public:
  Runner(const std::vector<SuiteCase>& cases, const SuiteRunOptions& options)
      : cases_(cases), options_(options) {}

  SuiteResult run();

 private:
  void plan();
  std::shared_future<Image> reference_of(const Scene& scene);
  void finish(std::size_t index, UnitResult unit, const Image* backend_image, Clock::time_point start);
  void run_reference_unit(std::size_t index);
  void run_povray_unit(std::size_t index);
  void run_blender_batch(std::vector<std::size_t> indices);

  const std::vector<SuiteCase>& cases_;
  const SuiteRunOptions& options_;
  std::vector<Unit> units_;
  std::vector<std::unique_ptr<ReferenceJob>> references_;
  SuiteResult result_;
  std::mutex mutex_;
  int done_ = 0;
};

bool selected(const SuiteRunOptions& options, SuiteBackend backend) {
  return std::find(options.backends.begin(), options.backends.end(), backend) != options.backends.end();
}

BlenderOptions blender_options() { return BlenderOptions{}; }  // shader-node mode, 96x48

std::shared_future<Image> Runner::reference_of(const Scene& scene) {
  auto job = std::make_unique<ReferenceJob>();
  job->scene = scene;
  std::shared_future<Image> future = job->promise.get_future().share();
  references_.push_back(std::move(job));
  return future;
}

void Runner::plan() {
  for (const SuiteCase& c : cases_) {
    const Scene scene = load_scene(c.scene_path);  // a broken golden scene stops the suite
    std::shared_future<Image> plain, tessellated;
    for (const BackendCase& b : c.backends) {
      if (!selected(options_, b.backend)) continue;
      Unit unit;
      unit.suite_case = &c;
      unit.backend_case = &b;
      unit.backend_scene = scene;
      if (options_.edit_backend_scene) options_.edit_backend_scene(c.name, b.backend, unit.backend_scene);
      unit.dir = (std::filesystem::path(options_.out_dir) / "units" /
                  (c.name + "." + suite_backend_name(b.backend))).string();
      if (b.backend == SuiteBackend::blender) {
        if (!tessellated.valid()) tessellated = reference_of(tessellated_scene(scene, blender_options()));
        unit.reference = tessellated;
      } else {
        if (!plain.valid()) plain = reference_of(scene);
        unit.reference = plain;
      }
      units_.push_back(std::move(unit));
    }
  }
  result_.units.resize(units_.size());
}

// Compares (when there is an image), judges, records and reports one unit.
void Runner::finish(std::size_t index, UnitResult unit, const Image* backend_image,
                    Clock::time_point start) {
  const Unit& u = units_[index];
  unit.case_name = u.suite_case->name;
  unit.backend = u.backend_case->backend;
  unit.expected = u.backend_case->expected;
  if (backend_image) {
    try {
      const Image reference = u.reference.get();
      const std::string backend = suite_backend_name(unit.backend);
      CompareOptions compare;
      compare.name_a = "reference";
      compare.name_b = backend;
      ComparisonRecord record;
      record.scene = unit.case_name;
      record.backend_a = unit.backend == SuiteBackend::blender ? "reference (tessellated)" : "reference";
      record.backend_b = unit.backend == SuiteBackend::reference ? "reference (1 thread)" : backend;
      record.result = compare_images(reference, *backend_image, u.backend_case->tolerances, compare);
      if (options_.write_images) {
        std::filesystem::create_directories(u.dir);
        record.path_a = u.dir + "/reference.exr";
        record.path_b = u.dir + "/" + backend + ".exr";
        write_exr(reference, record.path_a);
        write_exr(*backend_image, record.path_b);
        const std::string tolerances = u.dir + "/tolerances.json";
        write_file_atomic(tolerances, tolerances_to_json(u.backend_case->tolerances));
        record.command = "adsx compare " + record.path_a + " " + record.path_b + " --tolerances " +
                         tolerances + " --scene " + unit.case_name + " --backends reference," + backend;
        write_report_images(reference, *backend_image, record, u.dir, "");
      }
      unit.record = std::move(record);
      unit.status = UnitStatus::compared;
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

void Runner::run_reference_unit(std::size_t index) {
  const Clock::time_point start = Clock::now();
  UnitResult unit;
  Image image;
  try {
    RenderOptions one_thread;
    one_thread.threads = 1;  // against the multi-threaded reference: determinism
    image = render(units_[index].backend_scene, one_thread);
    unit.outcome = "ok";
  } catch (const std::exception& e) {
    unit.status = UnitStatus::run_failed;
    unit.outcome = "crash";
    unit.message = e.what();
    finish(index, std::move(unit), nullptr, start);
    return;
  }
  finish(index, std::move(unit), &image, start);
}

UnitStatus status_of(RunOutcome outcome) {
  switch (outcome) {
    case RunOutcome::ok: return UnitStatus::compared;
    case RunOutcome::not_expressible: return UnitStatus::not_expressible;
    case RunOutcome::renderer_missing: return UnitStatus::renderer_missing;
    default: return UnitStatus::run_failed;
  }
}

void Runner::run_povray_unit(std::size_t index) {
  const Clock::time_point start = Clock::now();
  const Unit& u = units_[index];
  UnitResult unit;
  try {
    PovrayRunOptions run;
    run.scratch_directory = u.dir + "/povray";
    run.timeout_seconds = options_.povray_timeout_seconds;
    run.executable = options_.povray_executable;
    PovrayRunResult povray = run_povray(u.backend_scene, "", run);
    unit.outcome = to_string(povray.outcome);
    unit.status = status_of(povray.outcome);
    unit.message = povray.message;
    if (unit.status == UnitStatus::compared) {
      finish(index, std::move(unit), &povray.image, start);
      return;
    }
  } catch (const std::exception& e) {
    unit.status = UnitStatus::run_failed;
    unit.outcome = "crash";
    unit.message = e.what();
  }
  finish(index, std::move(unit), nullptr, start);
}

void Runner::run_blender_batch(std::vector<std::size_t> indices) {
  const Clock::time_point start = Clock::now();
  std::vector<std::size_t> expressible;
  std::vector<Scene> scenes;
  for (std::size_t index : indices) {
    Expressibility x;
    try {
      x = blender_expressibility(units_[index].backend_scene, blender_options());
    } catch (const std::exception& e) {
      x = Expressibility::not_expressible(std::string("cannot be written for Blender: ") + e.what());
    }
    if (x.exact()) {
      expressible.push_back(index);
      scenes.push_back(units_[index].backend_scene);
      continue;
    }
    UnitResult unit;
    unit.status = UnitStatus::not_expressible;
    unit.outcome = to_string(RunOutcome::not_expressible);
    unit.message = x.reason;
    finish(index, std::move(unit), nullptr, start);
  }
  if (scenes.empty()) return;
  std::vector<BlenderResult> results;
  std::string failure;
  try {
    BlenderRunOptions run;
    run.executable = options_.blender_executable;
    run.timeout_seconds = options_.blender_timeout_seconds;
    run.work_dir = options_.out_dir + "/blender";
    results = render_with_blender(scenes, blender_options(), run);
  } catch (const std::exception& e) {
    failure = e.what();
  }
  for (std::size_t i = 0; i < expressible.size(); ++i) {
    UnitResult unit;
    if (i >= results.size()) {
      unit.status = UnitStatus::run_failed;
      unit.outcome = "crash";
      unit.message = failure.empty() ? "blender: no result for this scene" : failure;
      finish(expressible[i], std::move(unit), nullptr, start);
      continue;
    }
    unit.outcome = to_string(results[i].outcome);
    unit.status = status_of(results[i].outcome);
    unit.message = results[i].message;
    // The batch's wall time is shared; each unit reports it from the batch start.
    const bool ok = unit.status == UnitStatus::compared;
    finish(expressible[i], std::move(unit), ok ? &results[i].image : nullptr, start);
  }
}

SuiteResult Runner::run() {
  const Clock::time_point start = Clock::now();
  plan();
  std::vector<std::size_t> povray, blender, reference;
  for (std::size_t i = 0; i < units_.size(); ++i) {
    switch (units_[i].backend_case->backend) {
      case SuiteBackend::reference: reference.push_back(i); break;
      case SuiteBackend::povray: povray.push_back(i); break;
      case SuiteBackend::blender: blender.push_back(i); break;
    }
  }
  std::vector<std::thread> threads;
  if (!blender.empty()) threads.emplace_back([this, blender] {
      try {
        run_blender_batch(blender);
      } catch (...) {  // the sweep after join() reports every unit this left unfinished
      }
    });
  std::atomic<std::size_t> next{0};
  const int workers = std::min<int>(std::max(1, options_.jobs), static_cast<int>(povray.size()));
  for (int w = 0; w < workers; ++w)
    threads.emplace_back([this, &povray, &next] {
      for (std::size_t i = next++; i < povray.size(); i = next++) {
        try {
          run_povray_unit(povray[i]);
        } catch (...) {  // reported by the sweep after join()
        }
      }
    });
  // Reference renders here, in case order, while the external renderers run.
  for (auto& job : references_) {
    try {
      job->promise.set_value(render(job->scene));
    } catch (...) {
      job->promise.set_exception(std::current_exception());
    }
  }
  for (std::size_t index : reference) run_reference_unit(index);
  for (std::thread& t : threads) t.join();
  // A unit that never finished (a bug, not a backend failure) must still fail visibly.
  for (std::size_t i = 0; i < units_.size(); ++i)
    if (result_.units[i].case_name.empty()) {
      UnitResult unit;
      unit.status = UnitStatus::run_failed;
      unit.outcome = "crash";
      unit.message = "the suite lost this unit (internal error)";
      finish(i, std::move(unit), nullptr, start);
    }
  result_.seconds = seconds_since(start);
  return std::move(result_);
}

}  // namespace

const char* unit_status_name(UnitStatus status) {
  switch (status) {
    case UnitStatus::compared: return "compared";
    case UnitStatus::not_expressible: return "not expressible";
    case UnitStatus::renderer_missing: return "renderer missing";
    case UnitStatus::run_failed: return "run failed";
  }
  return "?";
}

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
  std::vector<Component> failing;
  std::string failing_names;
  for (const ComponentResult& c : unit.record->result.components)
    if (c.verdict == Verdict::fail) {
      failing.push_back(c.component);
      failing_names += std::string(failing_names.empty() ? "" : ", ") + component_name(c.component) +
                       " (" + c.reason + ")";
    }
  if (expected.kind == ExpectedKind::pass) {
    unit.meets = failing.empty();
    unit.judgement = unit.meets ? "pass" : "fails: " + failing_names;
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
  if (unit.meets) unit.judgement = "known disagreement, as expected: " + failing_names;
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
