#pragma once
// Running headless Chromium on a page (docs/exporters.md, "WebGL"). Conventions:
// - One browser per adsx process (and command line) serves every page (a batch of
//   scenes) that is not sandboxed, one page at a time: a launch costs ~2.5 s of CPU
//   before it draws anything. `chromium --headless --remote-debugging-pipe about:blank`
//   in its own process group (exporters/common/process.h), stdout and stderr into a log,
//   a fresh profile in a temporary directory, never the user's; ended at exit, or as
//   soon as a page fails (a browser in an unknown state serves no other page), and
//   launched anew for the next. A page's log (WORK/chromium.log) is a copy of the
//   browser's so far. A sandboxed page, or `own_browser`, gets a launch of its own with
//   its profile in the work directory and a process time limit.
// - adsx drives it over the pipe (devtools.h): each page in a browser context of its
//   own (nothing of one page's storage seen by the next), downloads allowed into
//   WORK/downloads, the page loaded, a wait for the page's one download
//   ("adsx-results.bin", page.js) within the page's time limit (counted from when the
//   browser is the page's, not while it serves another), the context disposed.
//   Megabytes of floats come back as a file the browser writes (0.2 s for 35 MB), never
//   through the protocol or a DOM dump (both ~1.5–2.5 MB/s).
// - The page's uncaught exceptions, failed loads and console errors are kept, the first
//   few of each, to explain a page that gave nothing back.
// - WebGL runs on SwiftShader (ANGLE's Vulkan on the CPU): --use-angle=swiftshader
//   --enable-unsafe-swiftshader (the opt-in Chromium asks for software WebGL).
// - A user's page in a sandboxed run (--sandbox, adsx grade) runs inside bubblewrap
//   (`wrap`): it sees the system, its own folder and the work directory, nothing else.
// - `disable_webgl` launches with --disable-webgl, the browser a locked-down install
//   gives (a test's refused context).
// - Nothing throws for a failing browser: the run says what happened.

#include "exporters/common/process.h"

#include <functional>
#include <string>
#include <vector>

namespace adsx {

struct ChromiumRun {
  ProcessResult process;
  bool timed_out = false;   // the page gave nothing back within the time limit
  std::string results;      // the bytes of the page's "adsx-results.bin"; "" when it gave none
  bool delivered = false;   // it did
  std::string problem;      // why it did not: the DevTools session's failure, or ""
  std::vector<std::string> page_errors;  // "uncaught TypeError: …", "failed to load file:///…/x.js"
  std::string log_path;  // the browser's stdout and stderr
  std::vector<std::string> command_line;
};

struct ChromiumOptions {
  std::string executable;  // absolute (find_executable)
  double timeout_seconds = 60.0;
  bool disable_webgl = false;
  // A user's page: its scripts may load files beside it (--allow-file-access-from-files;
  // ES modules from file:// need it).
  bool user_page = false;
  // The browser's command as it is run: bwrap in front of it for an untrusted page
  // (exporters/command/sandbox.h); the DevTools pipe's descriptors pass through. Unset:
  // run as it is.
  std::function<std::vector<std::string>(const std::vector<std::string>&)> wrap;
  // A launch of its own rather than the process's shared browser (a test of launches).
  bool own_browser = false;
};

// Loads `page` (an absolute path) in a headless browser, with `work_dir` for its
// downloads and log, and waits for its results. `process` says how a browser that
// failed the page ended; `process.seconds` is the page's wall time, a launch included.
ChromiumRun run_chromium(const std::string& page, const std::string& work_dir, const ChromiumOptions& options);

// "Chromium 156.0.8078.159 built on Debian …" (`--version`), or "" when it cannot run.
std::string chromium_version(const std::string& executable);

}  // namespace adsx
