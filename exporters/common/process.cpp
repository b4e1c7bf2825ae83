#include "exporters/common/process.h"

#include "core/error.h"
#include "core/files.h"
#include "exporters/common/format.h"

#include <atomic>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <set>
#include <sstream>
#include <thread>

#include <dirent.h>
#include <fcntl.h>
#include <poll.h>
#include <sys/prctl.h>
#include <sys/resource.h>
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
    case RunOutcome::limit: return "limit";
  }
  return "?";
}

std::string user_cache_directory(const std::string& what) {
  std::error_code ec;
  const std::filesystem::path temp = std::filesystem::temp_directory_path(ec);
  if (ec) return "";
  return (temp / ("adsx-" + what + "-" + std::to_string(::geteuid()))).string();
}

bool private_directory(const std::string& dir) {
  if (dir.empty()) return false;
  ::mkdir(dir.c_str(), 0700);
  struct stat st {};
  return ::lstat(dir.c_str(), &st) == 0 && S_ISDIR(st.st_mode) && st.st_uid == ::geteuid() &&
         (st.st_mode & 077) == 0;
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

std::string format_bytes(std::uint64_t bytes) {
  const char* units[] = {"bytes", "KiB", "MiB", "GiB", "TiB"};
  int u = 0;
  double v = static_cast<double>(bytes);
  while (u < 4 && v >= 1024.0 && static_cast<std::uint64_t>(v) % 1024 == 0) {
    v /= 1024.0;
    ++u;
  }
  std::ostringstream out;
  out << static_cast<std::uint64_t>(v) << " " << units[u];
  return out.str();
}

std::string ProcessResult::strays_note() const {
  if (strays_killed == 0) return "";
  return " (" + std::to_string(strays_killed) + " stray process" + (strays_killed == 1 ? "" : "es") +
         " killed after it)";
}

std::string last_log_line(const std::string& log_path) {
  std::ifstream in(log_path, std::ios::binary);
  if (!in) return "";
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  const std::streamoff from = std::max<std::streamoff>(0, size - 64 * 1024);  // enough for any useful line
  in.seekg(from);
  std::string tail(static_cast<std::size_t>(size - from), '\0');
  in.read(tail.data(), static_cast<std::streamsize>(tail.size()));
  std::istringstream lines(tail);
  std::string line, last;
  while (std::getline(lines, line))
    if (!line.empty() && line.find_first_not_of(" \t\r") != std::string::npos) last = line;
  return last.size() > 200 ? last.substr(0, 200) + "..." : last;
}

namespace {

// The children run_process has started and not yet reaped: a stray is a child of adsx
// (re-parented to it, the subreaper) that is not one of these.
std::mutex children_mutex;
std::set<pid_t> running_children;
std::atomic<unsigned> run_counter{0};
// Runs between their spawn and their last sweep: a stray that carries no marker (it
// cleared its environment) is killed by the last run to end, when no other can own it.
std::atomic<int> active_runs{0};

void become_subreaper() {
  static std::once_flag once;
  std::call_once(once, [] { prctl(PR_SET_CHILD_SUBREAPER, 1); });
}

struct ProcEntry {
  pid_t pid = 0, ppid = 0, pgrp = 0;
  char state = '?';
};

bool read_proc_stat(pid_t pid, ProcEntry& e) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  std::string text;
  if (!std::getline(in, text)) return false;
  const std::size_t close = text.rfind(')');  // the command name may hold spaces and ')'
  if (close == std::string::npos) return false;
  std::istringstream rest(text.substr(close + 2));
  e.pid = pid;
  rest >> e.state >> e.ppid >> e.pgrp;
  return static_cast<bool>(rest);
}

// Whether a process's environment holds `marker` (ADSX_RUN=...): the run that started it.
bool has_marker(pid_t pid, const std::string& marker) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/environ", std::ios::binary);
  for (std::string entry; std::getline(in, entry, '\0');)
    if (entry == marker) return true;
  return false;
}

// adsx's own children: its threads' task/*/children lists (a re-parented orphan is the
// child of the subreaper), without reading all of /proc.
std::vector<pid_t> own_children() {
  std::vector<pid_t> out;
  DIR* dir = opendir("/proc/self/task");
  if (!dir) return out;
  while (const dirent* d = readdir(dir)) {
    if (d->d_name[0] == '.') continue;
    std::ifstream in(std::string("/proc/self/task/") + d->d_name + "/children");
    for (pid_t c; in >> c;) out.push_back(c);
  }
  closedir(dir);
  return out;
}

// Kills and reaps the strays: children of adsx that run_process did not start (orphans
// re-parented to the subreaper). Those of the run with `marker` (its environment) or in
// its process group `pgid`, or every one when no other run could own them (this is the
// only active run; marker "": all). Repeats while killing one re-parents its own children to adsx. Returns how many
// it killed.
int end_strays(const std::string& marker, pid_t pgid = 0) {
  int killed = 0;
  for (int round = 0; round < 200; ++round) {
    bool any = false;
    for (const pid_t child : own_children()) {
      ProcEntry e;
      if (!read_proc_stat(child, e)) continue;
      std::unique_lock<std::mutex> lock(children_mutex);
      if (running_children.count(child)) continue;
      const bool mine = marker.empty() || active_runs.load() == 1 || e.state == 'Z' || e.pgrp == pgid ||
                        has_marker(child, marker);
      lock.unlock();
      if (!mine) continue;
      any = true;
      if (e.state != 'Z') {
        kill(child, SIGKILL);
        ++killed;
      }
      waitpid(child, nullptr, WNOHANG);
    }
    if (!any) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return killed;
}

// Waits up to 500 ms for the run's strays to end by themselves (a sandbox's inner
// process finishing after the outer one returned), reaping those that do: only
// processes that would outlive the run are counted as strays.
void let_strays_settle(const std::string& marker, pid_t pgid) {
  for (int k = 0; k < 250; ++k) {
    bool alive = false;
    for (const pid_t child : own_children()) {
      ProcEntry e;
      if (!read_proc_stat(child, e)) continue;
      {
        const std::lock_guard<std::mutex> lock(children_mutex);
        if (running_children.count(child)) continue;
      }
      if (e.state == 'Z') waitpid(child, nullptr, WNOHANG);
      else alive = alive || e.pgrp == pgid || has_marker(child, marker);
    }
    if (!alive) return;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
}

// The processes of a run's tree: the child and its descendants, as /proc's
// task/*/children lists them, at most `cap` of them.
std::vector<pid_t> process_tree(pid_t root, std::size_t cap) {
  std::vector<pid_t> tree = {root};
  for (std::size_t i = 0; i < tree.size() && tree.size() <= cap; ++i) {
    const std::string tasks = "/proc/" + std::to_string(tree[i]) + "/task";
    DIR* dir = opendir(tasks.c_str());
    if (!dir) continue;
    while (const dirent* d = readdir(dir)) {
      if (d->d_name[0] == '.') continue;
      std::ifstream in(tasks + "/" + d->d_name + "/children");
      for (pid_t c; in >> c;) tree.push_back(c);
    }
    closedir(dir);
  }
  return tree;
}

std::uint64_t resident_bytes(const std::vector<pid_t>& tree) {
  static const std::uint64_t page = static_cast<std::uint64_t>(sysconf(_SC_PAGESIZE));
  std::uint64_t total = 0;
  for (pid_t p : tree) {
    std::ifstream in("/proc/" + std::to_string(p) + "/statm");
    std::uint64_t size = 0, resident = 0;
    if (in >> size >> resident) total += resident * page;
  }
  return total;
}

// The limit a tree exceeds now (memory, processes), "" when none.
std::string watched_limit(pid_t pid, const ProcessLimits& limits) {
  if (!limits.memory_bytes && !limits.processes) return "";
  const std::size_t cap = limits.processes ? static_cast<std::size_t>(limits.processes) + 1 : 4096;
  std::vector<pid_t> tree = process_tree(pid, cap);
  // Orphans re-parented to adsx (a fork bomb's exited parents) count too: any stray
  // while this run is going may be its (counting another run's is on the safe side).
  for (pid_t stray : own_children()) {
    {
      const std::lock_guard<std::mutex> lock(children_mutex);
      if (running_children.count(stray)) continue;
    }
    for (pid_t q : process_tree(stray, cap)) tree.push_back(q);
    if (tree.size() > cap) break;
  }
  if (limits.processes && tree.size() > static_cast<std::size_t>(limits.processes))
    return "exceeded " + std::to_string(limits.processes) + " processes";
  if (limits.memory_bytes && resident_bytes(tree) > limits.memory_bytes)
    return "exceeded " + format_bytes(limits.memory_bytes) + " of memory";
  return "";
}

// prlimit(1) in front of argv: the limits are in place before the program's first
// instruction (posix_spawn cannot set them, and prlimit(2) after the spawn would race).
std::vector<std::string> with_rlimits(const std::vector<std::string>& argv, const ProcessLimits& l) {
  std::vector<std::string> out;
  // No RLIMIT_NPROC: it counts every process of the user (a desktop's would stop the
  // renderer from starting) and root is exempt; the process tree is counted instead.
  if (l.cpu_seconds <= 0.0 && !l.file_bytes && !l.open_files) return argv;
  const std::string prlimit = find_executable("prlimit", "/usr/bin:/bin:/usr/sbin:/sbin");
  if (prlimit.empty()) throw ExternalError("limits on a renderer need prlimit (Debian package util-linux)");
  out.push_back(prlimit);
  if (l.cpu_seconds > 0.0) {
    const long s = static_cast<long>(std::ceil(l.cpu_seconds));
    out.push_back("--cpu=" + std::to_string(s) + ":" + std::to_string(s + 1));  // SIGXCPU first: it names the cause
  }
  if (l.file_bytes) out.push_back("--fsize=" + std::to_string(l.file_bytes));
  if (l.open_files) out.push_back("--nofile=" + std::to_string(l.open_files));
  out.push_back("--");
  out.insert(out.end(), argv.begin(), argv.end());
  return out;
}

// The child's set-up as posix_spawn actions: its own process group, the working
// directory, stdin from /dev/null, stdout and stderr to the pipe (or /dev/null), the
// signal mask and the interrupt signals' dispositions reset (adsx blocks them, see
// end_children_on_interrupt).
// posix_spawn starts the child without copying this process's page tables (glibc
// clones with CLONE_VM | CLONE_VFORK), which fork does: with the suite's images in
// memory that copy, and its undoing at exec, cost more than many a render.
// ProcessOptions::child_fds, closed in adsx once the child has them (or never will).
struct HandedFds {
  const std::vector<std::pair<int, int>>& fds;
  bool closed = false;
  void close_now() {
    if (closed) return;
    for (const auto& f : fds) close(f.second);
    closed = true;
  }
  ~HandedFds() { close_now(); }
};

struct SpawnSetup {
  posix_spawn_file_actions_t actions;
  posix_spawnattr_t attributes;
  SpawnSetup(const ProcessOptions& options, int out_fd) {
    posix_spawn_file_actions_init(&actions);
    posix_spawnattr_init(&attributes);
    posix_spawnattr_setflags(&attributes, POSIX_SPAWN_SETPGROUP | POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETSIGDEF);
    posix_spawnattr_setpgroup(&attributes, 0);
    sigset_t none, defaults;
    sigemptyset(&none);
    posix_spawnattr_setsigmask(&attributes, &none);
    sigemptyset(&defaults);
    for (int s : {SIGINT, SIGTERM, SIGHUP, SIGPIPE, SIGXFSZ}) sigaddset(&defaults, s);
    posix_spawnattr_setsigdefault(&attributes, &defaults);
    if (!options.working_directory.empty())
      posix_spawn_file_actions_addchdir_np(&actions, options.working_directory.c_str());
    posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
    if (out_fd >= 0) {
      posix_spawn_file_actions_adddup2(&actions, out_fd, 1);  // dup2 drops O_CLOEXEC
      posix_spawn_file_actions_adddup2(&actions, out_fd, 2);
    } else {
      posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
      posix_spawn_file_actions_adddup2(&actions, 1, 2);
    }
    for (const auto& [child_fd, own_fd] : options.child_fds) posix_spawn_file_actions_adddup2(&actions, own_fd, child_fd);
  }
  ~SpawnSetup() {
    posix_spawn_file_actions_destroy(&actions);
    posix_spawnattr_destroy(&attributes);
  }
  SpawnSetup(const SpawnSetup&) = delete;
  SpawnSetup& operator=(const SpawnSetup&) = delete;
};

// The log as the child's output arrives: the first `head` bytes straight to the file,
// the last `tail` bytes in memory, written after a line counting what was dropped.
class BoundedLog {
 public:
  BoundedLog(int fd, std::size_t head, std::size_t tail) : fd_(fd), head_(head), tail_(tail) {}
  void add(const char* data, std::size_t n) {
    const std::size_t to_head = std::min(n, head_ - std::min(head_, written_));
    write_all(data, to_head);
    written_ += to_head;
    for (std::size_t i = to_head; i < n; ++i) {
      ring_.push_back(data[i]);
      if (ring_.size() > tail_) {
        ring_.pop_front();
        ++dropped_;
      }
    }
  }
  std::uint64_t finish() {
    if (dropped_) {
      const std::string note = "\n[adsx: " + std::to_string(dropped_) + " bytes of output dropped here]\n";
      write_all(note.data(), note.size());
    }
    const std::string rest(ring_.begin(), ring_.end());
    write_all(rest.data(), rest.size());
    return dropped_;
  }

 private:
  void write_all(const char* data, std::size_t n) {
    while (fd_ >= 0 && n > 0) {
      const ssize_t w = write(fd_, data, n);
      if (w <= 0 && errno != EINTR) return;  // a full disk: the log is only evidence
      if (w > 0) data += w, n -= static_cast<std::size_t>(w);
    }
  }
  int fd_;
  std::size_t head_, tail_, written_ = 0;
  std::deque<char> ring_;
  std::uint64_t dropped_ = 0;
};

// Reads what the pipe holds now (at most 16 MiB a call, so the clock is looked at).
// False at end of file.
bool drain(int fd, BoundedLog& log) {
  char buffer[64 * 1024];
  for (int k = 0; k < 256; ++k) {
    const ssize_t n = read(fd, buffer, sizeof buffer);
    if (n > 0) {
      log.add(buffer, static_cast<std::size_t>(n));
      continue;
    }
    if (n == 0) return false;
    return errno == EAGAIN || errno == EINTR;
  }
  return true;
}

// The environment of the child: this process's, with the overrides and the run's marker.
std::vector<std::string> child_environment(const ProcessOptions& options, const std::string& marker) {
  std::vector<std::string> env_strings;
  for (char** e = environ; *e; ++e) {
    std::string entry = *e;
    const std::string key = entry.substr(0, entry.find('='));
    bool drop = key == "ADSX_RUN";
    for (const std::string& u : options.unset_env) drop = drop || key == u;
    for (const auto& kv : options.set_env) drop = drop || key == kv.first;
    if (!drop) env_strings.push_back(entry);
  }
  for (const auto& kv : options.set_env) env_strings.push_back(kv.first + "=" + kv.second);
  env_strings.push_back(marker);
  return env_strings;
}

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// The cause a limit set by prlimit gives: the signal it sent, or a file at the size limit.
std::string rlimit_cause(const ProcessResult& r, const ProcessLimits& l, const std::string& dir, double cpu) {
  if (l.cpu_seconds > 0.0 && (r.signal == SIGXCPU || (r.signal == SIGKILL && cpu >= l.cpu_seconds)))
    return "exceeded " + format_number(l.cpu_seconds) + " s of CPU time";
  if (!l.file_bytes) return "";
  bool at_limit = r.signal == SIGXFSZ;
  std::error_code ec;
  if (!at_limit && r.exit_status != 0 && !dir.empty())
    for (const auto& f : std::filesystem::recursive_directory_iterator(dir, ec))
      if (f.is_regular_file(ec) && f.file_size(ec) >= l.file_bytes) at_limit = true;
  return at_limit ? "exceeded the file size limit of " + format_bytes(l.file_bytes) : "";
}

}  // namespace

ProcessResult run_process(const std::vector<std::string>& argv_in, const ProcessOptions& options) {
  HandedFds handed{options.child_fds};  // closed in adsx on every way out
  if (argv_in.empty()) throw ExternalError("run_process: empty command");
  become_subreaper();
  if (access(argv_in[0].c_str(), X_OK) != 0) {  // the statuses a shell gives
    ProcessResult failed;
    failed.exit_status = access(argv_in[0].c_str(), F_OK) != 0 ? 127 : 126;
    return failed;
  }
  const std::vector<std::string> argv = with_rlimits(argv_in, options.limits);
  int log_fd = -1;
  if (!options.log_path.empty()) {
    log_fd = open(options.log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (log_fd < 0)
      throw ExternalError("cannot create log file " + options.log_path + ": " + std::strerror(errno));
  }
  int pipe_fds[2] = {-1, -1};
  if (log_fd >= 0 && pipe2(pipe_fds, O_CLOEXEC) != 0) {
    close(log_fd);
    throw ExternalError(std::string("cannot create a pipe: ") + std::strerror(errno));
  }
  const std::string marker = "ADSX_RUN=" + std::to_string(getpid()) + "." + std::to_string(run_counter++);
  std::vector<std::string> env_strings = child_environment(options, marker);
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
    const SpawnSetup setup(options, pipe_fds[1]);
    // Spawned and registered under the lock: end_strays never takes it for a stray.
    const std::lock_guard<std::mutex> lock(children_mutex);
    spawn_error = interrupted() ? EINTR
                              : posix_spawn(&pid, args[0], &setup.actions, &setup.attributes, args.data(),
                                            env_pointers.data());
    if (spawn_error == 0) running_children.insert(pid);
  }
  if (spawn_error == 0) ++active_runs;
  if (pipe_fds[1] >= 0) close(pipe_fds[1]);
  handed.close_now();
  if (spawn_error == ENOENT || spawn_error == EACCES || spawn_error == ENOEXEC || spawn_error == ENOTDIR) {
    // The child could not change directory or exec (glibc reports both here).
    if (log_fd >= 0) close(log_fd), close(pipe_fds[0]);
    ProcessResult failed;
    failed.exit_status = access(args[0], X_OK) != 0 ? 127 : 126;
    return failed;
  }
  if (spawn_error != 0) {  // no child at all (no memory, no processes left)
    if (log_fd >= 0) close(log_fd), close(pipe_fds[0]);
    throw ExternalError(std::string("cannot start ") + argv[0] + ": " + std::strerror(spawn_error));
  }
  setpgid(pid, pid);  // the group exists before any kill (harmless if the child did it)
  if (pipe_fds[0] >= 0) fcntl(pipe_fds[0], F_SETFL, O_NONBLOCK);
  BoundedLog log(log_fd, options.log_head_bytes, options.log_tail_bytes);
  bool pipe_open = pipe_fds[0] >= 0;

  ProcessResult result;
  auto next_watch = start;
  for (;;) {
    // Wait for output or 2 ms: short against any useful timeout, long enough not to burn a core.
    if (pipe_open) {
      pollfd p{pipe_fds[0], POLLIN, 0};
      if (poll(&p, 1, 2) > 0) pipe_open = drain(pipe_fds[0], log);
    } else {
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    siginfo_t info{};
    if (waitid(P_PID, static_cast<id_t>(pid), &info, WEXITED | WNOHANG | WNOWAIT) == 0 && info.si_pid == pid) break;
    const double elapsed = seconds_since(start);
    if (options.timeout_seconds > 0.0 && elapsed >= options.timeout_seconds) {
      result.timed_out = true;
      break;
    }
    if (options.stop && options.stop->load()) {
      result.stopped = true;
      break;
    }
    if (std::chrono::steady_clock::now() >= next_watch) {  // /proc costs: every 10 ms
      next_watch = std::chrono::steady_clock::now() + std::chrono::milliseconds(10);
      result.limit = watched_limit(pid, options.limits);
      if (!result.limit.empty()) break;
    }
  }
  // The child has exited (not reaped: its pid still names the group) or is to be ended.
  const bool ended_by_adsx = result.timed_out || result.stopped || !result.limit.empty();
  if (!ended_by_adsx) let_strays_settle(marker, pid);
  result.strays_killed = end_strays(marker, pid);  // escaped or left behind: the run is over
  kill(-pid, SIGKILL);
  int status = 0;
  rusage usage{};
  while (wait4(pid, &status, 0, &usage) < 0 && errno == EINTR) {
  }
  result.seconds = seconds_since(start);
  {
    const std::lock_guard<std::mutex> lock(children_mutex);
    running_children.erase(pid);
  }
  result.strays_killed += end_strays(marker, pid);
  --active_runs;
  if (pipe_fds[0] >= 0) {
    drain(pipe_fds[0], log);  // what the killed processes left in the pipe
    close(pipe_fds[0]);
    result.log_bytes_dropped = log.finish();
    close(log_fd);
  }
  if (ended_by_adsx) {
    if (result.timed_out || result.stopped) result.limit.clear();
    return result;
  }
  if (WIFEXITED(status)) result.exit_status = WEXITSTATUS(status);
  if (WIFSIGNALED(status)) result.signal = WTERMSIG(status);
  const double cpu = static_cast<double>(usage.ru_utime.tv_sec + usage.ru_stime.tv_sec) +
                     1e-6 * static_cast<double>(usage.ru_utime.tv_usec + usage.ru_stime.tv_usec);
  result.limit = rlimit_cause(result, options.limits, options.working_directory, cpu);
  return result;
}

namespace {

// The thread that waits for SIGINT, SIGTERM, SIGHUP: ends every child and stray, then adsx.
void interrupt_waiter(sigset_t signals) {
  int sig = 0;
  while (sigwait(&signals, &sig) != 0) {
  }
  int ended = 0;
  {
    const std::lock_guard<std::mutex> lock(children_mutex);
    // Under the lock, before any kill: no child starts after it (run_process checks it
    // there) and no result of a killed renderer is written (core/files.h).
    mark_interrupted();
    for (pid_t p : running_children) {
      kill(-p, SIGKILL);
      kill(p, SIGKILL);
      ++ended;
    }
    running_children.clear();
  }
  ended += end_strays("");
  std::fprintf(stderr, "adsx: interrupted by signal %d: ended %d renderer process(es); no report written\n", sig,
               ended);
  std::_Exit(128 + sig);
}

}  // namespace

void end_children_on_interrupt() {
  become_subreaper();
  sigset_t signals;
  sigemptyset(&signals);
  for (int s : {SIGINT, SIGTERM, SIGHUP}) sigaddset(&signals, s);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);
  std::thread(interrupt_waiter, signals).detach();
}

}  // namespace adsx
