#pragma once
// The conformance suite (docs/suite.md): golden/suite.json lists cases (one golden scene
// each), the backends each case compares with the reference, the tolerance set of every
// backend and what outcome is expected. run_suite() renders, compares and judges every
// case x backend ("unit"). Conventions:
//   - Every tolerance number in suite.json carries a "reason"; a bare number, a missing
//     reason or an unknown key throws InputError naming the file and the JSON pointer.
//   - Scene paths in suite.json are relative to the suite file's directory.
//   - Backends are specs of the registry (backends/registry.h): "name" or "name:mode".
//     Each unit compares the backend's image with the reference render of the scene, or
//     of reference_scene(scene) for a backend that renders the tessellated scene. The
//     reference backend itself is a second render with one thread against the first
//     (the determinism check). Nothing here names a backend.
//   - Only the terms a backend can render are compared; the others are reported as not
//     expressible, and suite.json says which terms of a case it expects to be absent.
//   - A unit's outcome never throws: crashes, timeouts and missing renderers are
//     recorded on the unit. Only a broken suite file or scene throws (InputError).
//   - Results are in case order (sorted by name), backends in registry order then by
//     mode, whatever order the threads finish in.

#include "compare/report.h"
#include "compare/tolerances.h"
#include "suite/course.h"
#include "diagnosis/diagnose.h"
#include "exporters/common/backend.h"
#include "scene/scene.h"

#include <functional>
#include <future>
#include <map>
#include <mutex>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace adsx {

enum class ExpectedKind { pass, not_expressible, known_disagreement };
const char* expected_kind_name(ExpectedKind kind);  // "pass", "not expressible", "known disagreement"

struct Expectation {
  ExpectedKind kind = ExpectedKind::pass;
  std::string reason;  // why not expressible / the explanation of the disagreement
  // known disagreement: the components expected to fail; the others must pass.
  std::vector<Component> components;
  // Terms the backend is expected not to express, with why ("terms_not_expressible"):
  // the others must be rendered, and these must be absent.
  std::vector<std::pair<Component, std::string>> absent_terms;
  // known disagreement: the catalogue ids the diagnosis must name ("diagnosis"; docs/
  // mistakes.md), sorted; "term-gains" for the correct model with a term scaled.
  std::vector<std::string> diagnosis;
};

struct BackendCase {
  std::string backend;         // a registry spec, e.g. "povray", "opengl:fixed-function", or a backend file's name
  std::string file;            // the backend file (absolute) when suite.json names one, else ""
  std::string tolerance_name;  // the named set it uses, or "<case>/<backend>" when inline
  ToleranceSet tolerances;
  Expectation expected;
};

struct SuiteCase {
  std::string name;        // the scene's file stem, e.g. "blinn-phong"
  std::string scene_path;  // absolute or relative to the working directory
  std::vector<BackendCase> backends;  // in registry order, then by mode; may be empty in a course
  bool graded = false;     // a course's case that is graded (course.h)
  CaseGrading grading;     // its points, visibility and tolerances, when graded
  const BackendCase* find(const std::string& backend) const;
};

struct SuiteFile {
  std::string path;
  std::vector<SuiteCase> cases;  // sorted by name
  bool is_course = false;        // it has a "course" block (docs/grading.md)
  Course course;                 // when is_course
};

// Parses suite.json text; `file` names it in messages and locates the scenes.
SuiteFile parse_suite(const std::string& json_text, const std::string& file);
SuiteFile load_suite(const std::string& path);

// Which suite file a verb uses, from its --suite option (suite_file.cpp):
//   ""         the nearest golden/suite.json in `cwd` or a folder above it, as git finds
//              its repository (a user's project, never adsx's own by surprise);
//   "builtin"  adsx's own suite (core/own_files.h: the source tree or PREFIX/share/adsx);
//   else       that file.
// InputError when there is none, saying how to make or name one.
struct SuiteLocation {
  std::string path;  // absolute, lexically normal
  std::string how;   // "the nearest golden/suite.json", "builtin" or "--suite"
  // "suite: <path> (<how>)", the first line of a verb that reads it.
  std::string line() const { return "suite: " + path + " (" + how + ")"; }
};
// `cwd` "" is the process's current folder.
SuiteLocation locate_suite(const std::string& option, const std::string& cwd = "");

// Cases whose name matches the glob (`*`, `?`, `[...]` as in fnmatch); "" keeps all.
std::vector<SuiteCase> filter_cases(const std::vector<SuiteCase>& cases, const std::string& glob);
// Shard k of n (1-based): the cases with index mod n == k - 1 in name order. Throws
// InputError unless 1 <= k <= n.
std::vector<SuiteCase> shard_cases(const std::vector<SuiteCase>& cases, int k, int n);
// "K/N" → {k, n}; throws InputError naming --shard.
std::pair<int, int> parse_shard(const std::string& text);

// How one unit ended, before it is judged against its expectation.
enum class UnitStatus {
  compared,          // the backend rendered and the images were compared
  not_expressible,   // the backend said it cannot render the scene exactly
  renderer_missing,  // the executable was not found
  run_failed,        // timeout, crash, no output, bad output, limit, or an exception
};
const char* unit_status_name(UnitStatus status);

struct UnitResult {
  std::string case_name;
  std::string backend;   // the spec
  Expectation expected;
  UnitStatus status = UnitStatus::run_failed;
  std::string outcome;   // the backend's RunOutcome text, e.g. "ok", "crash"
  std::string message;   // one line: why, for anything but a clean comparison
  std::optional<ComparisonRecord> record;  // when compared
  TermSupport terms;     // what the backend said it can render
  std::vector<std::string> half_channels;  // channels the backend delivered as half data
  // A failing unit's diagnosis (diagnosis/diagnose.h): its line, what it named (sorted
  // ids; "term-gains" for term gains; empty unless one hypothesis was named), its JSON.
  std::string diagnosis_line;
  std::vector<std::string> diagnosed;
  std::string diagnosis_json;
  double seconds = 0.0;  // backend render + comparison, wall clock
  bool skipped = false;  // renderer missing and not required
  bool meets = false;    // the outcome meets the expectation
  std::string judgement; // one line: why it meets or does not
};

// A failing unit's diagnosis (diagnosis/diagnose.h: which catalogued mistake explains
// `image`), recorded in the unit (diagnosis_line, diagnosed, diagnosis_json); nothing
// for a unit whose comparison (unit.record) does not fail. `compared_scene` is what the
// reference rendered for it; `telling` the suite's diagnostic scenes.
Diagnosis diagnose_unit(const Scene& compared_scene, const Image& reference, const Image& image,
                        const ToleranceSet& tolerances, const std::vector<Component>& components,
                        const std::vector<std::pair<std::string, Scene>>& telling, UnitResult& unit);

// Decides skipped/meets/judgement of a unit from status, record and expected.
// `require_renderers`: a missing renderer fails instead of skipping.
void judge_unit(UnitResult& unit, bool require_renderers);

// The suite's backends: each spec created through the registry with one thread, as the
// suite runs units side by side. Throws InputError for an unknown spec.
// `base`: --sandbox and the folders a sandboxed renderer must not see.
std::vector<std::shared_ptr<const Backend>> suite_backends(const std::vector<std::string>& specs,
                                                           const BackendSettings& base = {});
// Every registered backend, as suite_backends.
std::vector<std::string> all_backend_specs();

// Reference renders shared between suite runs (adsx grade: each scene rendered once for
// the whole class). The first run that needs a scene renders it; the others wait for it.
struct ReferenceCache {
  std::mutex mutex;
  std::map<std::string, std::shared_future<Image>> images;  // by scene file and tessellation_key
};

struct SuiteRunOptions {
  // Only the cases' entries for these run (matched by spec); see suite_backends.
  std::vector<std::shared_ptr<const Backend>> backends;
  int jobs = 2;                 // per-scene backend units (e.g. POV-Ray runs) at once
  std::string out_dir;          // required: images, logs, scratch
  bool require_renderers = false;
  bool write_images = true;     // EXRs and report thumbnails under out_dir/images
  // Negative controls (tests only): edits the scene a backend renders, after loading,
  // before expressibility; the reference side is never edited.
  std::function<void(const std::string& case_name, const std::string& backend, Scene&)> edit_backend_scene;
  // Shared reference renders; null: this run's own.
  std::shared_ptr<ReferenceCache> references;
  // Called once per unit as it finishes (from any thread, serialised): progress lines.
  std::function<void(const UnitResult&, int done, int total)> on_unit;
};

struct SuiteResult {
  std::vector<UnitResult> units;
  double seconds = 0.0;
  int met() const;
  int skipped() const;
  bool all_met() const;
  bool all_skipped() const;  // every unit skipped for a missing renderer (and there is one)
};

SuiteResult run_suite(const std::vector<SuiteCase>& cases, const SuiteRunOptions& options);

// "[3/24] blinn-phong povray PASS 0.9 s  ambient=pass diffuse=pass ..." (no newline).
std::string progress_line(const UnitResult& unit, int done, int total);

// Writes out_dir/results.json, junit.xml and index.html; `command` is the command line.
void write_suite_reports(const SuiteResult& result, const std::string& out_dir,
                         const std::string& command);
std::string suite_results_json(const SuiteResult& result, const std::string& command);
std::string suite_junit(const SuiteResult& result);
// The compare module's page for every comparison, with the scene x backend x component
// matrix inserted at the top.
std::string suite_html(const SuiteResult& result, const std::string& html_path,
                       const std::string& command);

}  // namespace adsx
