#pragma once
// Running an external renderer (povray, blender) as a child process, and the one list
// of outcomes every backend run ends in (docs/architecture.md). Conventions:
// - The child runs in its own process group; on timeout the whole group gets SIGKILL,
//   so helper processes the renderer started die with it.
// - stdout and stderr are merged into one log file (the caller names it).
// - Nothing here throws for a failing child: the result says what happened. Only an
//   impossible set-up (cannot create the log file, no process can be started) throws ExternalError.
// Shared by the POV-Ray and Blender runners: extend, do not change.

#include <string>
#include <utility>
#include <vector>

namespace adsx {

enum class RunOutcome {
  ok,
  not_expressible,   // the scene cannot be written exactly for this renderer
  renderer_missing,  // the executable is not on PATH
  timeout,           // killed after the time limit
  crash,             // killed by a signal, non-zero exit status, or a fatal error in its log
  no_output,         // exited 0 but an expected image is missing
  bad_output,        // an image is unreadable or has the wrong size or channels
  invalid_input,     // the renderer refused what the user gave it (a user's shader that does not compile)
};

// "ok", "not expressible", "renderer missing", "timeout", "crash", "no output",
// "bad output", "invalid input".
const char* to_string(RunOutcome outcome);

// The absolute path of `name` found on `path_list` (a PATH-style list; "" uses the
// PATH of this process), or "" when it is not there or not executable.
std::string find_executable(const std::string& name, const std::string& path_list = "");

struct ProcessOptions {
  std::string working_directory;  // "" keeps the current one
  std::string log_path;           // stdout+stderr go here; "" discards them
  double timeout_seconds = 0.0;   // <= 0: no limit
  std::vector<std::pair<std::string, std::string>> set_env;  // overrides
  std::vector<std::string> unset_env;
};

struct ProcessResult {
  bool timed_out = false;
  int exit_status = -1;   // when it exited normally
  int signal = 0;         // the signal that ended it, 0 if none
  double seconds = 0.0;   // wall clock
  bool succeeded() const { return !timed_out && signal == 0 && exit_status == 0; }
};

// Runs argv[0] (an absolute path, see find_executable) with argv, waits at most
// timeout_seconds. Throws ExternalError only when the child cannot be set up.
ProcessResult run_process(const std::vector<std::string>& argv, const ProcessOptions& options);

}  // namespace adsx
