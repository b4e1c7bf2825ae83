#pragma once
// Running Blender on scenes (docs/exporters.md, "Blender"). One Blender process renders
// a whole batch: the driver reads a JSON manifest of jobs and writes a status file per
// job. A Python exception fails only its job; a hard crash (signal, abort) ends the
// process, and the jobs after the one that crashed are rerun in a new process. Every
// scene ends with one RunOutcome (exporters/common/process.h), never an exception.
// Conventions: work_dir holds everything a run writes (driver, manifests, Blender's
// EXRs, status files, logs), one subdirectory per scene index; paths are made absolute
// before they reach Blender. Each Blender process has its own TMPDIR (TMP, TEMP) in
// work_dir, removed when the process ends, however it ends. The timeout is per job: a
// batch of k jobs may run for k·timeout_seconds plus one start-up.
// Bytecode: Blender writes none for its Python modules and compiles them at every start
// (~0.4 s of its ~1.1 s). With a bytecode_cache, Blender runs with
// --python-use-system-env and PYTHONPYCACHEPREFIX set to it (every other PYTHON*
// variable unset, the user site off), and the driver compiles what it loaded into it for
// the next start. The cache is used only when it is a directory of this user's alone.

#include "exporters/blender/blender.h"
#include "exporters/common/process.h"
#include "image/image.h"
#include "scene/scene.h"

#include <string>
#include <vector>

namespace adsx {

// <temporary directory>/adsx-blender-bytecode-<uid>: a folder of this user's, kept
// between runs, never under $HOME.
std::string default_blender_bytecode_cache();

struct BlenderRunOptions {
  std::string executable = "blender";  // a name looked up on PATH, or a path
  double timeout_seconds = 120.0;      // per job
  std::string work_dir;                // required; created if absent
  std::string bytecode_cache = default_blender_bytecode_cache();  // "" for none
};

struct BlenderResult {
  RunOutcome outcome = RunOutcome::ok;
  std::string message;          // why, for anything but ok (one line)
  Expressibility expressibility;
  Scene rendered_scene;         // the tessellated scene Blender rendered
  Image image;                  // canonical image, when ok
  std::string blender_version;  // first line of `blender --version`
  int process_index = -1;       // which Blender process of the batch rendered it
};

// One scene and how to render it; a batch may mix modes and faults.
struct BlenderRequest {
  Scene scene;
  BlenderOptions options;
};

// Renders every request in as few Blender processes as crashes allow; results are in
// the order of the requests.
std::vector<BlenderResult> render_with_blender(const std::vector<BlenderRequest>& requests,
                                               const BlenderRunOptions& run);
std::vector<BlenderResult> render_with_blender(const std::vector<Scene>& scenes,
                                               const BlenderOptions& options,
                                               const BlenderRunOptions& run);

// First line of `<executable> --version` (e.g. "Blender 3.4.1"); "" when it cannot run.
std::string blender_version(const std::string& executable);

}  // namespace adsx
