#include "exporters/common/process.h"

#include "core/error.h"

#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <thread>

#include <fcntl.h>
#include <spawn.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

namespace adsx {

const char* to_string(RunOutcome outcome) {
  switch (outcome) {
    case RunOutcome::ok: return "ok";
    case RunOutcome::not_expressible: return "not expressible";
    case RunOutcome::renderer_missing: return "renderer missing";
    case RunOutcome::timeout: return "timeout";
    case RunOutcome::crash: return "crash";
    case RunOutcome::no_output: return "no output";
    case RunOutcome::invalid_input: return "invalid input";
    case RunOutcome::bad_output: return "bad output";
  }
  return "?";
}

std::string find_executable(const std::string& name, const std::string& path_list) {
  if (name.find('/') != std::string::npos) return access(name.c_str(), X_OK) == 0 ? name : "";
  std::string paths = path_list;
  if (paths.empty()) {
    const char* env = std::getenv("PATH");
    paths = env ? env : "";
  }
  std::size_t start = 0;
  while (start <= paths.size()) {
    const std::size_t end = std::min(paths.find(':', start), paths.size());
    const std::string dir = paths.substr(start, end - start);
    start = end + 1;
    if (dir.empty()) continue;
    const std::string candidate = dir + "/" + name;
    struct stat info {};
    if (stat(candidate.c_str(), &info) == 0 && S_ISREG(info.st_mode) &&
        access(candidate.c_str(), X_OK) == 0)
      return candidate;
  }
  return "";
}

namespace {

// The child's set-up as posix_spawn actions: its own process group, the working
// directory, stdin from /dev/null, stdout and stderr to the log (or /dev/null).
// posix_spawn starts the child without copying this process's page tables (glibc
// clones with CLONE_VM | CLONE_VFORK), which fork does: with the suite's images in
// memory that copy, and its undoing at exec, cost more than many a render.
struct SpawnSetup {
  posix_spawn_file_actions_t actions;
  posix_spawnattr_t attributes;
  SpawnSetup(const ProcessOptions& options, int log_fd) {
    posix_spawn_file_actions_init(&actions);
    posix_spawnattr_init(&attributes);
    posix_spawnattr_setflags(&attributes, POSIX_SPAWN_SETPGROUP);
    posix_spawnattr_setpgroup(&attributes, 0);
    if (!options.working_directory.empty())
      posix_spawn_file_actions_addchdir_np(&actions, options.working_directory.c_str());
    posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
    if (log_fd >= 0) {
      posix_spawn_file_actions_adddup2(&actions, log_fd, 1);  // dup2 drops O_CLOEXEC
      posix_spawn_file_actions_adddup2(&actions, log_fd, 2);
    } else {
      posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
      posix_spawn_file_actions_adddup2(&actions, 1, 2);
    }
  }
  ~SpawnSetup() {
    posix_spawn_file_actions_destroy(&actions);
    posix_spawnattr_destroy(&attributes);
  }
  SpawnSetup(const SpawnSetup&) = delete;
  SpawnSetup& operator=(const SpawnSetup&) = delete;
};

}  // namespace

ProcessResult run_process(const std::vector<std::string>& argv, const ProcessOptions& options) {
  if (argv.empty()) throw ExternalError("run_process: empty command");
  int log_fd = -1;
  if (!options.log_path.empty()) {
    log_fd = open(options.log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (log_fd < 0)
      throw ExternalError("cannot create log file " + options.log_path + ": " + std::strerror(errno));
  }
  // The child's environment: this process's, with the overrides.
  std::vector<std::string> env_strings;
  for (char** e = environ; *e; ++e) {
    std::string entry = *e;
    const std::string key = entry.substr(0, entry.find('='));
    bool drop = false;
    for (const std::string& u : options.unset_env) drop = drop || key == u;
    for (const auto& kv : options.set_env) drop = drop || key == kv.first;
    if (!drop) env_strings.push_back(entry);
  }
  for (const auto& kv : options.set_env) env_strings.push_back(kv.first + "=" + kv.second);
  std::vector<char*> env_pointers;
  for (std::string& s : env_strings) env_pointers.push_back(s.data());
  env_pointers.push_back(nullptr);

  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);

  const auto start = std::chrono::steady_clock::now();
  pid_t pid = -1;
  int spawn_error = 0;
  {
    const SpawnSetup setup(options, log_fd);
    spawn_error = posix_spawn(&pid, args[0], &setup.actions, &setup.attributes, args.data(),
                              env_pointers.data());
  }
  if (log_fd >= 0) close(log_fd);
  if (spawn_error == ENOENT || spawn_error == EACCES || spawn_error == ENOEXEC ||
      spawn_error == ENOTDIR) {
    // The child could not change directory or exec (glibc reports both here): a failed
    // run with the statuses a shell gives, 127 for a missing program, else 126.
    ProcessResult failed;
    failed.exit_status = access(args[0], X_OK) != 0 ? 127 : 126;
    return failed;
  }
  if (spawn_error != 0)  // no child at all (no memory, no processes left)
    throw ExternalError(std::string("cannot start ") + argv[0] + ": " + std::strerror(spawn_error));
  setpgid(pid, pid);  // the group exists before any kill (harmless if the child did it)

  ProcessResult result;
  int status = 0;
  for (;;) {
    const pid_t done = waitpid(pid, &status, WNOHANG);
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (done == pid) {
      result.seconds = elapsed;
      break;
    }
    if (done < 0 && errno != EINTR) throw ExternalError("waitpid failed for " + argv[0]);
    if (options.timeout_seconds > 0.0 && elapsed >= options.timeout_seconds) {
      kill(-pid, SIGKILL);
      waitpid(pid, &status, 0);
      result.timed_out = true;
      result.seconds = elapsed;
      return result;
    }
    // Polling interval: short against any useful timeout (>= 0.01 s), long enough
    // not to burn a core.
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  if (WIFEXITED(status)) result.exit_status = WEXITSTATUS(status);
  if (WIFSIGNALED(status)) result.signal = WTERMSIG(status);
  return result;
}

}  // namespace adsx
