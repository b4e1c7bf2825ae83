#pragma once
// Running headless Chromium on a page (docs/exporters.md, "WebGL"). Conventions:
// - One launch per page (a batch of scenes): `chromium --headless --dump-dom file://…`,
//   its stdout (the DOM after load) into dom.html and its stderr into the log, in its
//   own process group with a time limit; a fresh profile in the work directory, never
//   the user's.
// - WebGL runs on SwiftShader (ANGLE's Vulkan on the CPU): --use-angle=swiftshader
//   --enable-unsafe-swiftshader (the opt-in Chromium asks for software WebGL).
// - `disable_webgl` launches with --disable-webgl, the browser a locked-down install
//   gives (a test's refused context).

#include "exporters/common/process.h"

#include <string>
#include <vector>

namespace adsx {

struct ChromiumRun {
  ProcessResult process;
  std::string dom;       // "" when the browser printed nothing
  std::string log_path;  // its stderr
  std::vector<std::string> command_line;
};

struct ChromiumOptions {
  std::string executable;  // absolute (find_executable)
  double timeout_seconds = 60.0;
  bool disable_webgl = false;
  // A user's page: its scripts may load files beside it and finish after the load event
  // (--allow-file-access-from-files, --virtual-time-budget: the DOM is dumped once the
  // page's promises and timers are done).
  bool user_page = false;
};

// Loads `page` (an absolute path) in a fresh headless browser inside `work_dir`.
ChromiumRun run_chromium(const std::string& page, const std::string& work_dir, const ChromiumOptions& options);

// "Chromium 156.0.8078.159 built on Debian …" (`--version`), or "" when it cannot run.
std::string chromium_version(const std::string& executable);

}  // namespace adsx
