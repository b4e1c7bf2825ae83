#pragma once
// Running POV-Ray on a scene and normalising its output into one canonical image
// (docs/conventions.md, "Canonical image"). Conventions:
// - Everything happens in a scratch directory the caller names (created if missing):
//   scene.pov, scene.ini, the logs and one half EXR per term. The terms are frames of
//   an animation (render1.exr, render2.exr, ...; a single term is render.exr) split
//   over `processes` POV-Ray runs side by side (render-1.log, render-2.log; one run:
//   render.log): the start-up is paid once per run, and each frame is byte for byte
//   the term rendered alone.
// - POV-Ray runs isolated from user configuration: HOME is the scratch directory,
//   POVINI names an empty file there (so neither ~/.povray nor the system povray.ini
//   changes an option), the working directory is the scratch directory (POV-Ray's
//   I/O restrictions allow writing there), input and output are absolute paths, -D.
// - The whole process group is killed on timeout. The run never throws for a failed
//   render: the result carries the outcome and a one-line message.
// - The canonical image holds the half values as float32: R, G, B from the combined
//   render, A from its +UA alpha (coverage), the terms from the term renders. A term
//   POV-Ray cannot render exactly is not rendered and has no channels. POV-Ray's
//   EXR colours are premultiplied: with one sample per pixel coverage is 0 or 1, so
//   that changes nothing; with anti-aliasing they are averages over all samples
//   (background samples count as 0), which is what the canonical terms are too.

#include "exporters/common/process.h"
#include "exporters/povray/writer.h"
#include "image/image.h"
#include "scene/scene.h"

#include <string>
#include <utility>
#include <vector>

namespace adsx {

struct PovrayRunOptions {
  std::string scratch_directory;       // required
  double timeout_seconds = 600.0;      // for the whole run, all frames together
  std::string executable = "povray";   // a name looked up on PATH, or a path
  std::string path_list;               // PATH to search; "" = this process's PATH
  PovrayWriterOptions writer;          // faults, for negative-control tests only
  // The terms' frames are split over this many POV-Ray processes run side by side
  // (runner.cpp, render_frames: POV-Ray mostly waits on its own polling). 4: one per
  // term, the fastest here (docs/performance.md); 1: every term a frame of one run.
  int processes = 4;
};

struct PovrayRunResult {
  RunOutcome outcome = RunOutcome::ok;
  std::string message;           // one line: what happened, with the log to read
  std::string renderer_version;  // first line of `povray --version`, e.g. "POV-Ray 3.7.0.10"
  std::vector<std::string> command_lines;  // one per POV-Ray process, as run
  std::vector<std::string> log_paths;      // one per POV-Ray process
  double seconds = 0.0;          // wall clock of the run (its processes side by side)
  // POV-Ray's own trace time of each frame, by term name, in frame order.
  std::vector<std::pair<std::string, double>> trace_seconds;
  TermSupport terms;             // per component: what POV-Ray can render of the scene
  Image image;                   // the canonical image when outcome is ok: A and the
                                 // channels of every expressible term
};

// Runs every render the scene needs. When output_exr is not empty and the outcome is
// ok, also writes the canonical image there.
PovrayRunResult run_povray(const Scene& scene, const std::string& output_exr,
                           const PovrayRunOptions& options);

// The version line of `<executable> --version` (e.g. "POV-Ray 3.7.0.10"), run isolated
// from user configuration; "" when it is not found or prints no such line.
std::string povray_version(const std::string& executable, const std::string& path_list = "");

// The first line of a POV-Ray log that reports a fatal parse error, or "" (warnings
// such as "Possible Parse Error" do not count). Exposed for tests.
std::string povray_log_error(const std::string& log_text);

// Combines term renders (half EXRs already read) into the canonical image; exposed for
// tests. `renders` is indexed by PovrayTerm; a term whose image is empty (width 0) is
// zero, and the channels of a term `terms` cannot render are left out. A comes from the
// first render; the others must agree with it. Throws ExternalError for wrong sizes,
// channels or coverage.
Image povray_canonical_image(const Image renders[4], int width, int height,
                             const TermSupport& terms = {});

}  // namespace adsx
