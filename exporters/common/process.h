#pragma once
// Running an external renderer (povray, blender) as a child process, and the one list
// of outcomes every backend run ends in (docs/architecture.md). Conventions:
// - The child runs in its own process group. When it ends (exit, failure, timeout, a
//   limit) the whole group gets SIGKILL, and adsx, a child subreaper
//   (PR_SET_CHILD_SUBREAPER), kills and reaps every descendant that escaped to a group or
//   session of its own and was re-parented to it: no process outlives its run. The
//   result counts those stray processes.
// - stdout and stderr are merged into one pipe that adsx reads: the log file keeps the
//   first and the last log_head_bytes / log_tail_bytes, with a line saying how many bytes
//   were dropped between them (a renderer printing 300 MB cannot fill the disk or adsx's
//   memory).
// - Limits (ProcessLimits) are set through prlimit(1) before the program starts (CPU
//   time, file size, open files) and watched while it runs (resident memory and the
//   number of processes of its tree, every 10 ms: RLIMIT_NPROC counts all of a user's
//   processes and is not enforced for root).
// - Nothing here throws for a failing child: the result says what happened. Only an
//   impossible set-up (cannot create the log file, no process can be started) throws ExternalError.
// Shared by the POV-Ray and Blender runners: extend, do not change.

#include <atomic>
#include <cstdint>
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
  limit,             // killed for exceeding a limit of its run (memory, CPU time, file size, processes)
};

// "ok", "not expressible", "renderer missing", "timeout", "crash", "no output",
// "bad output", "invalid input", "limit".
const char* to_string(RunOutcome outcome);

// The absolute path of `name` found on `path_list` (a PATH-style list; "" uses the
// PATH of this process), or "" when it is not there or not executable.
std::string find_executable(const std::string& name, const std::string& path_list = "");

// A renderer's cache kept between runs (Blender's bytecode, Mesa's compiled shaders):
// <temporary directory>/adsx-<what>-<uid>, never under $HOME; "" without a temporary
// directory.
std::string user_cache_directory(const std::string& what);

// Whether `dir` is (or, absent, is now made) a directory only this user can write into.
// A renderer runs the code it finds in its cache: one that someone else can write is
// not to be used.
bool private_directory(const std::string& dir);

// What one run may use; 0 leaves a resource unlimited.
struct ProcessLimits {
  std::uint64_t memory_bytes = 0;  // resident memory of the process tree (polled)
  double cpu_seconds = 0.0;        // RLIMIT_CPU: SIGXCPU, then SIGKILL a second later
  std::uint64_t file_bytes = 0;    // RLIMIT_FSIZE: the largest file it may write
  int processes = 0;               // processes of its tree at once (polled)
  int open_files = 0;              // RLIMIT_NOFILE
  bool any() const { return memory_bytes || cpu_seconds > 0.0 || file_bytes || processes || open_files; }
};

// "2 GiB", "512 MiB", "64 KiB", "100 bytes".
std::string format_bytes(std::uint64_t bytes);

struct ProcessOptions {
  std::string working_directory;  // "" keeps the current one
  std::string log_path;           // stdout+stderr go here; "" discards them
  double timeout_seconds = 0.0;   // <= 0: no limit
  std::vector<std::pair<std::string, std::string>> set_env;  // overrides
  std::vector<std::string> unset_env;
  ProcessLimits limits;
  std::size_t log_head_bytes = std::size_t{1} << 20;  // the log keeps this much of the start
  std::size_t log_tail_bytes = std::size_t{1} << 20;  // and this much of the end
  // Descriptors handed to the child, {child's number, adsx's}: e.g. a DevTools pipe's
  // {3, r} and {4, w}. adsx's are closed once the child has started (or failed to), so
  // the other end sees end-of-file when the child ends; open them O_CLOEXEC, so no other
  // child inherits them.
  std::vector<std::pair<int, int>> child_fds;
  // Set by another thread to end the child now, as at a timeout (a browser that outlives
  // one page: exporters/webgl/runner.h). nullptr: only the child or its limits end it.
  const std::atomic<bool>* stop = nullptr;
};

struct ProcessResult {
  bool timed_out = false;
  bool stopped = false;   // ended through ProcessOptions::stop
  int exit_status = -1;   // when it exited normally
  int signal = 0;         // the signal that ended it, 0 if none
  double seconds = 0.0;   // wall clock
  std::string limit;      // the limit it exceeded, "exceeded 2 GiB of memory"; "" if none
  int strays_killed = 0;  // processes still running after it ended, killed
  std::uint64_t log_bytes_dropped = 0;
  bool succeeded() const { return !timed_out && !stopped && limit.empty() && signal == 0 && exit_status == 0; }
  // " (3 stray processes killed after it)" or "".
  std::string strays_note() const;
};

// The last non-empty line of a log (at most 200 characters), read from its end: never
// the whole file.
std::string last_log_line(const std::string& log_path);

// For main(): SIGINT, SIGTERM and SIGHUP to adsx kill every running child's process
// group and every stray descendant, then adsx exits 128+signal. Call before any thread
// starts (the signals are blocked in every thread and waited for by one of its own).
void end_children_on_interrupt();

// Runs argv[0] (an absolute path, see find_executable) with argv, waits at most
// timeout_seconds. Throws ExternalError only when the child cannot be set up.
ProcessResult run_process(const std::vector<std::string>& argv, const ProcessOptions& options);

}  // namespace adsx
