#pragma once
// The conformance suite (docs/suite.md): golden/suite.json lists cases (one golden scene
// each), the backends each case compares with the reference, the tolerance set of every
// backend and what outcome is expected. run_suite() renders, compares and judges every
// case x backend ("unit"). Conventions:
//   - Every tolerance number in suite.json carries a "reason"; a bare number, a missing
//     reason or an unknown key throws InputError naming the file and the JSON pointer.
//   - Scene paths in suite.json are relative to the suite file's directory.
//   - Backends: "reference" (a second reference render, one thread, against the first:
//     the determinism check, tolerance `exact` unless the case says otherwise),
//     "povray" (the scene vs its reference render), "blender" (the tessellated scene vs
//     the reference render of that same tessellated scene).
//   - A unit's outcome never throws: crashes, timeouts and missing renderers are
//     recorded on the unit. Only a broken suite file or scene throws (InputError).
//   - Results are in case order (sorted by name), backends in the order reference,
//     povray, blender, whatever order the threads finish in.

#include "compare/report.h"
#include "compare/tolerances.h"
#include "scene/scene.h"

#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace adsx {

enum class SuiteBackend { reference, povray, blender };
const char* suite_backend_name(SuiteBackend backend);  // "reference", "povray", "blender"
// Throws InputError naming `context` when `name` is not a backend.
SuiteBackend suite_backend_from_name(const std::string& name, const std::string& context);

enum class ExpectedKind { pass, not_expressible, known_disagreement };
const char* expected_kind_name(ExpectedKind kind);  // "pass", "not expressible", "known disagreement"

struct Expectation {
  ExpectedKind kind = ExpectedKind::pass;
  std::string reason;  // why not expressible / the explanation of the disagreement
  // known disagreement: the components expected to fail; the others must pass.
  std::vector<Component> components;
};

struct BackendCase {
  SuiteBackend backend = SuiteBackend::reference;
  std::string tolerance_name;  // the named set it uses, or "<case>/<backend>" when inline
  ToleranceSet tolerances;
  Expectation expected;
};

struct SuiteCase {
  std::string name;        // the scene's file stem, e.g. "blinn-phong"
  std::string scene_path;  // absolute or relative to the working directory
  std::vector<BackendCase> backends;  // in the order reference, povray, blender
  const BackendCase* find(SuiteBackend backend) const;
};

struct SuiteFile {
  std::string path;
  std::vector<SuiteCase> cases;  // sorted by name
};

// Parses suite.json text; `file` names it in messages and locates the scenes.
SuiteFile parse_suite(const std::string& json_text, const std::string& file);
SuiteFile load_suite(const std::string& path);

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
  run_failed,        // timeout, crash, no output, bad output, or an exception
};
const char* unit_status_name(UnitStatus status);

struct UnitResult {
  std::string case_name;
  SuiteBackend backend = SuiteBackend::reference;
  Expectation expected;
  UnitStatus status = UnitStatus::run_failed;
  std::string outcome;   // the backend's RunOutcome text, e.g. "ok", "crash"
  std::string message;   // one line: why, for anything but a clean comparison
  std::optional<ComparisonRecord> record;  // when compared
  double seconds = 0.0;  // backend render + comparison, wall clock
  bool skipped = false;  // renderer missing and not required
  bool meets = false;    // the outcome meets the expectation
  std::string judgement; // one line: why it meets or does not
};

// Decides skipped/meets/judgement of a unit from status, record and expected.
// `require_renderers`: a missing renderer fails instead of skipping.
void judge_unit(UnitResult& unit, bool require_renderers);

struct SuiteRunOptions {
  std::vector<SuiteBackend> backends{SuiteBackend::reference, SuiteBackend::povray,
                                     SuiteBackend::blender};
  int jobs = 2;                 // POV-Ray runs at once
  std::string out_dir;          // required: images, logs, scratch
  bool require_renderers = false;
  bool write_images = true;     // EXRs and report thumbnails under out_dir/images
  std::string povray_executable = "povray";
  std::string blender_executable = "blender";
  double povray_timeout_seconds = 300.0;
  double blender_timeout_seconds = 120.0;  // per job
  // Negative controls (tests only): edits the scene a backend renders, after loading,
  // before expressibility; the reference side is never edited.
  std::function<void(const std::string& case_name, SuiteBackend, Scene&)> edit_backend_scene;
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
