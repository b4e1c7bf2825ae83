#pragma once
// The golden-image store (docs/golden.md). Conventions:
//   - Layout: <images_dir>/<case>/<backend file stem>.exr (single-part float32 EXR,
//     ZIP; the stem is the spec with ':' as '-', backend.h) and
//     <images_dir>/<case>/provenance.json with one entry per stored backend spec.
//   - What a golden is compared with: a fresh reference render of the scene, or of
//     reference_scene(scene) for a backend that renders the tessellated scene, under the
//     case's tolerance set; identical bits pass at once. Only the terms present in the
//     golden are compared; outcomes are judged against suite.json (judge_unit).
//   - A backend that delivers half data (POV-Ray): goldens are stored as float32 (the
//     values are exact) and provenance lists the channels that held half data, so check
//     compares them with the half-ULP rules of the tolerance set, as the suite does.
//   - Stale: the scene file's content hash (or, with rerender, the renderer's version
//     or its fresh image) differs from what the golden was made from. A backend whose
//     bits depend on the CPU (reproducible_across_machines false) is stale only when its
//     fresh image fails the case's tolerance against the golden.
//   - update writes every file to a hidden temporary name in the same directory and
//     renames it into place, so a killed update leaves the previous golden intact.
//     It refuses (InputError) when the environment variable CI is set.
//   - Bad provenance or an unreadable golden is reported on its entry; only a broken
//     suite or scene file throws (InputError).

#include "core/files.h"
#include "suite/suite.h"

#include <functional>
#include <string>
#include <vector>

namespace adsx {

// One backend's record in provenance.json (docs/golden.md lists the keys).
struct GoldenProvenance {
  std::string renderer;           // Backend::renderer_name(), e.g. "POV-Ray"
  std::string renderer_version;   // exact, e.g. "POV-Ray 3.7.0.10", "Blender 3.4.1"
  std::string exporter_version;   // the adsx version that wrote the scene for it
  std::string command;            // the command line that made the golden
  std::string adsx_commit;        // `git rev-parse HEAD` at update time, or "unknown"
  std::string oiio_version;       // OpenImageIO of adsx's plugin (users' pictures; writes no golden)
  std::string openexr_version;    // OpenEXR, which wrote the EXR
  std::string platform;           // uname: system, release, machine
  std::string date;               // UTC, ISO 8601
  std::string scene_hash;         // Scene::content_hash of the scene file
  std::string compared_with;      // what check renders to compare it with
  std::vector<std::string> half_channels;  // channels that held half data
  std::string renderer_details;   // Backend::machine_details(); empty for most backends
};

std::string golden_image_path(const std::string& images_dir, const std::string& case_name,
                              const std::string& backend);
std::string golden_provenance_path(const std::string& images_dir, const std::string& case_name);

// provenance.json ⇄ entries by backend name. Reading throws InputError naming the file
// and key; a missing file reads as no entries.
std::vector<std::pair<std::string, GoldenProvenance>> read_provenance(const std::string& path);
std::string provenance_json(const std::string& case_name,
                            const std::vector<std::pair<std::string, GoldenProvenance>>& entries);

enum class GoldenStatus {
  pass,
  fail,             // the comparison does not meet the expectation, or a broken golden
  stale,            // made from another scene, renderer version or exporter output
  missing,          // the backend renders this case but there is no golden
  not_expressible,  // expected not expressible and no golden: nothing to check
};
const char* golden_status_name(GoldenStatus status);  // "pass", "FAIL", "STALE", ...

struct GoldenCheckEntry {
  std::string case_name;
  std::string backend;  // spec
  GoldenStatus status = GoldenStatus::fail;
  std::string message;  // one line: why
};

struct GoldenCheckOptions {
  std::string images_dir;  // required
  std::vector<std::string> backends;  // specs; empty: every backend the cases name
  // Also re-render every selected backend (run_suite) and report goldens whose renderer
  // version or image changed. Needs scratch_dir.
  bool rerender = false;
  std::string scratch_dir;
  bool require_renderers = false;
};

struct GoldenCheckResult {
  std::vector<GoldenCheckEntry> entries;  // case order, then the case's backend order
  bool passed() const;  // every entry pass or not_expressible
  std::vector<const GoldenCheckEntry*> with_status(GoldenStatus status) const;
};

GoldenCheckResult check_goldens(const std::vector<SuiteCase>& cases, const GoldenCheckOptions& options);

struct GoldenUpdateOptions {
  std::string images_dir;   // required
  std::string scratch_dir;  // required: run_suite's output directory
  std::vector<std::string> backends;  // specs; empty: every backend the cases name
  bool only_failing = false;  // only what check_goldens does not pass
  bool require_renderers = false;
  std::string command;      // recorded in provenance
  std::string git_dir;      // where `git rev-parse HEAD` runs; "" → commit "unknown"
  // Tests only: called after a file is written under its temporary name, before the
  // rename (a crash injected here must leave the old golden intact).
  BeforeRename before_rename;
};

struct GoldenUpdateResult {
  std::vector<std::string> changed;      // files written (new or different), in order
  std::vector<std::string> unchanged;    // goldens whose image was already identical
  std::vector<std::string> not_updated;  // "<case> <backend>: why" (failing, missing renderer)
  std::string diff_stat;                 // `git diff --stat`-style summary of `changed`
  bool ok() const { return not_updated_failures == 0; }
  int not_updated_failures = 0;          // not_updated entries that are failures, not skips
};

// Throws InputError when CI is set, before touching anything.
GoldenUpdateResult update_goldens(const std::vector<SuiteCase>& cases, const GoldenUpdateOptions& options);

// True when both images have the same size, channel names and pixel bits.
bool images_identical(const Image& a, const Image& b);

// The backend specs named by the cases (a backend file by its path), in registry order,
// each once: what suite_backends creates.
std::vector<std::string> case_backends(const std::vector<SuiteCase>& cases);

}  // namespace adsx
