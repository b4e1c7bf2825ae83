// Headless Chromium's runs (runner.h).

#include "exporters/webgl/runner.h"

#include "core/error.h"
#include "core/files.h"
#include "exporters/webgl/devtools.h"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <thread>

namespace adsx {

namespace fs = std::filesystem;
using json = nlohmann::json;
using Clock = DevtoolsPipe::Clock;

namespace {

// Page errors kept per run: the first ones explain; the rest repeat them.
constexpr std::size_t max_page_errors = 5;

std::vector<std::string> browser_command(const ChromiumOptions& options, const std::string& profile_dir) {
  std::vector<std::string> c = {options.executable, "--headless", "--no-sandbox", "--use-angle=swiftshader",
                                "--enable-unsafe-swiftshader", "--user-data-dir=" + profile_dir,
                                "--no-first-run", "--disable-extensions", "--disable-background-networking",
                                "--disable-component-update", "--disable-sync", "--disable-dev-shm-usage",
                                "--remote-debugging-pipe",
                                // The page shows nothing: compositing it on SwiftShader cost ~1.3 s of
                                // CPU in the 25 golden scenes' launch.
                                "--disable-gpu-compositing",
                                // Headless Chromium still builds its omnibox popups, two WebUI
                                // renderers that cost ~2.5 s of CPU in the 25 golden scenes' launch.
                                "--disable-features=WebUIOmniboxPopup,WebUIOmniboxAimPopup"};
  if (options.disable_webgl) c.push_back("--disable-webgl");
  if (options.user_page) c.push_back("--allow-file-access-from-files");
  c.push_back("about:blank");
  return c;
}

// A pipe whose ends are numbered above the child's 3 and 4 (a dup2 onto its own number
// would keep O_CLOEXEC) and close on exec (no other child inherits them).
void high_pipe(int fds[2]) {
  int raw[2];
  if (pipe2(raw, O_CLOEXEC) != 0) throw ExternalError("cannot create a pipe for the browser");
  for (int k = 0; k < 2; ++k) {
    fds[k] = fcntl(raw[k], F_DUPFD_CLOEXEC, 10);
    close(raw[k]);
  }
  if (fds[0] >= 0 && fds[1] >= 0) return;
  for (int k = 0; k < 2; ++k)
    if (fds[k] >= 0) close(fds[k]);
  throw ExternalError("cannot create a pipe for the browser");
}

// A launched browser: its process, waited for on a thread of its own, and adsx's end of
// its DevTools pipe. Not movable (the thread holds it).
class Browser {
 public:
  // process_timeout 0: it runs until end().
  Browser(std::vector<std::string> command, const std::string& dir, double process_timeout)
      : command_line(std::move(command)), log_path(dir + "/chromium.log") {
    int to_browser[2], from_browser[2];
    high_pipe(to_browser);
    try {
      high_pipe(from_browser);
    } catch (const ExternalError&) {
      close(to_browser[0]);
      close(to_browser[1]);
      throw;
    }
    ProcessOptions process;
    process.working_directory = dir;
    process.log_path = log_path;
    process.timeout_seconds = process_timeout;
    // No display, no desktop bus: Chromium need look for neither.
    process.unset_env = {"DISPLAY", "WAYLAND_DISPLAY", "DBUS_SESSION_BUS_ADDRESS"};
    process.child_fds = {{3, to_browser[0]}, {4, from_browser[1]}};
    process.stop = &stop_;
    pipe_ = std::make_unique<DevtoolsPipe>(to_browser[1], from_browser[0], Clock::now(), nullptr);
    thread_ = std::thread([this, process] {
      try {
        process_ = run_process(this->command_line, process);
      } catch (const ExternalError& e) {
        spawn_error_ = e.what();
      }
      finished_ = true;
    });
  }
  ~Browser() { end(); }
  Browser(const Browser&) = delete;
  Browser& operator=(const Browser&) = delete;

  DevtoolsPipe& pipe() { return *pipe_; }
  const std::string& spawn_error() const { return spawn_error_; }

  // Asks it to close, closes the pipe (a browser still running sees end-of-file and
  // ends), gives it a moment, then ends its process group; returns how its process ended.
  const ProcessResult& end() {
    if (!pipe_) return process_;
    try {
      pipe_->send("Browser.close");
    } catch (const ExternalError&) {
      // it has gone already
    }
    pipe_.reset();
    for (int k = 0; k < 200 && !finished_; ++k) std::this_thread::sleep_for(std::chrono::milliseconds(10));
    stop_ = true;
    thread_.join();
    return process_;
  }

  const std::vector<std::string> command_line;
  const std::string log_path;  // its stdout and stderr

 private:
  std::unique_ptr<DevtoolsPipe> pipe_;
  std::atomic<bool> stop_{false}, finished_{false};
  ProcessResult process_;
  std::string spawn_error_;
  std::thread thread_;
};

// What a page's events say: its downloads, its errors, its crash. Events of other pages
// (another session or target of the same browser) are not its own.
struct PageEvents {
  std::string downloads;
  std::vector<std::string>& errors;
  std::string target, session;
  std::map<std::string, std::string> names;  // download guid → the page's file name
  std::string results_path;                  // "adsx-results.bin" once it is complete
  std::string crash;

  void note_error(const std::string& e) {
    if (errors.size() < max_page_errors) errors.push_back(e);
  }
  void operator()(const json& event) {
    if (event.contains("sessionId") && event.value("sessionId", "") != session) return;
    const std::string method = event.value("method", "");
    const json params = event.value("params", json::object());
    if (method == "Browser.downloadWillBegin") {
      names[params.value("guid", "")] = params.value("suggestedFilename", "");
    } else if (method == "Browser.downloadProgress" && params.value("state", "") == "completed") {
      const std::string guid = params.value("guid", "");
      // The browser may give the name an extension of its own ("adsx-results.bin.txt").
      if (names[guid].rfind("adsx-results", 0) == 0) results_path = params.value("filePath", downloads + "/" + guid);
    } else if (method == "Runtime.exceptionThrown") {
      const json details = params.value("exceptionDetails", json::object());
      const json exception = details.value("exception", json::object());
      const std::string text = exception.value("description", details.value("text", "exception"));
      note_error("uncaught " + text.substr(0, text.find('\n')));  // not its stack
    } else if (method == "Log.entryAdded") {
      const json entry = params.value("entry", json::object());
      if (entry.value("level", "") == "error")
        note_error(entry.value("text", "") + (entry.contains("url") ? " " + entry.value("url", "") : ""));
    } else if (method == "Inspector.targetCrashed" ||
               (method == "Target.targetCrashed" && params.value("targetId", "") == target)) {
      crash = "the page's renderer process crashed";
    }
  }
};

// One page in a browser context of its own (no cookies, storage or downloads shared
// with another page of the same browser): downloads allowed, the page loaded, then a
// wait for its results; the context is disposed. Throws ExternalError (devtools.h).
void drive(DevtoolsPipe& pipe, PageEvents& events, const std::string& page) {
  const std::string context = pipe.call("Target.createBrowserContext").value("browserContextId", "");
  pipe.call("Browser.setDownloadBehavior", {{"behavior", "allowAndName"},
                                            {"browserContextId", context},
                                            {"downloadPath", events.downloads},
                                            {"eventsEnabled", true}});
  events.target = pipe.call("Target.createTarget", {{"url", "about:blank"}, {"browserContextId", context}})
                      .value("targetId", "");
  events.session =
      pipe.call("Target.attachToTarget", {{"targetId", events.target}, {"flatten", true}}).value("sessionId", "");
  for (const char* domain : {"Runtime.enable", "Log.enable", "Inspector.enable"})
    pipe.call(domain, json::object(), events.session);
  const json navigated = pipe.call("Page.navigate", {{"url", "file://" + page}}, events.session);
  if (navigated.contains("errorText"))
    throw ExternalError("the browser could not load " + page + ": " + navigated.value("errorText", ""));
  pipe.wait_until([&] { return !events.results_path.empty() || !events.crash.empty(); }, "waiting for the page's results");
  if (!events.crash.empty()) throw ExternalError(events.crash);
  pipe.call("Target.disposeBrowserContext", {{"browserContextId", context}});
}

// Serves one page; says in `run` what went wrong.
void serve(Browser& browser, PageEvents& events, const std::string& page, Clock::time_point deadline,
           ChromiumRun& run) {
  DevtoolsPipe& pipe = browser.pipe();
  pipe.set_deadline(deadline);
  pipe.set_handler(std::ref(events));
  try {
    drive(pipe, events, page);
  } catch (const ExternalError& e) {
    run.problem = e.what();
    run.timed_out = pipe.timed_out();
  }
  pipe.set_handler(nullptr);
}

// The browsers shared by the pages of this process, one per command line; each serves
// one page at a time, and one that failed a page is ended and launched anew for the next.
struct SharedBrowser {
  std::mutex serving;
  std::unique_ptr<Browser> browser;
  std::string dir;  // its profile and log, removed with it

  void discard() {
    browser.reset();
    std::error_code ec;
    if (!dir.empty()) fs::remove_all(dir, ec);
    dir.clear();
  }
  ~SharedBrowser() { discard(); }
};

SharedBrowser& shared_browser(const std::string& key) {
  // Ended at exit (static destruction), before process.cpp's own state, which was made first.
  static std::mutex mutex;
  static std::map<std::string, std::unique_ptr<SharedBrowser>> browsers;
  const std::lock_guard<std::mutex> lock(mutex);
  std::unique_ptr<SharedBrowser>& b = browsers[key];
  if (!b) b = std::make_unique<SharedBrowser>();
  return *b;
}

std::string joined_command(const std::vector<std::string>& command) {
  std::string s;
  for (const std::string& a : command) s += a + '\n';
  return s;
}

}  // namespace

ChromiumRun run_chromium(const std::string& page, const std::string& work_dir, const ChromiumOptions& options) {
  ChromiumRun run;
  PageEvents events{work_dir + "/downloads", run.page_errors, "", "", {}, "", ""};
  std::error_code ec;
  fs::remove_all(events.downloads, ec);
  fs::create_directories(events.downloads);
  // The page's time limit runs from when a browser is its own, not while it waits for one.
  auto start = Clock::now();
  const auto limit = std::chrono::milliseconds(static_cast<long long>(options.timeout_seconds * 1000.0));
  if (options.wrap || options.own_browser) {
    run.command_line = browser_command(options, work_dir + "/profile");
    if (options.wrap) run.command_line = options.wrap(run.command_line);
    // The session's own limit comes first; the process's is for a browser that ignores Browser.close.
    Browser browser(run.command_line, work_dir, options.timeout_seconds + 10.0);
    serve(browser, events, page, start + limit, run);
    run.process = browser.end();
    run.log_path = browser.log_path;
    if (!browser.spawn_error().empty()) run.problem = browser.spawn_error();
  } else {
    SharedBrowser& shared = shared_browser(joined_command(browser_command(options, "")));
    const std::lock_guard<std::mutex> lock(shared.serving);
    start = Clock::now();
    if (!shared.browser) {
      shared.dir = (fs::temp_directory_path() / "adsx-chromium-XXXXXX").string();
      if (!mkdtemp(shared.dir.data())) throw ExternalError("cannot create a directory for the browser's profile");
      shared.browser = std::make_unique<Browser>(browser_command(options, shared.dir + "/profile"), shared.dir, 0.0);
    }
    run.command_line = shared.browser->command_line;
    serve(*shared.browser, events, page, start + limit, run);
    if (!run.problem.empty()) {
      // A browser in a state adsx does not know serves no other page.
      run.process = shared.browser->end();
      if (!shared.browser->spawn_error().empty()) run.problem = shared.browser->spawn_error();
    }
    // This page's log: the browser's so far (it serves other pages too).
    run.log_path = work_dir + "/chromium.log";
    fs::copy_file(shared.browser->log_path, run.log_path, fs::copy_options::overwrite_existing, ec);
    if (!run.problem.empty()) shared.discard();
  }
  run.process.seconds = std::chrono::duration<double>(Clock::now() - start).count();
  if (!events.results_path.empty()) {
    run.results = read_text_file(events.results_path);
    run.delivered = true;
  }
  return run;
}

std::string chromium_version(const std::string& executable) {
  if (executable.empty()) return "";
  std::string dir = (fs::temp_directory_path() / "adsx-chromium-version-XXXXXX").string();
  if (!mkdtemp(dir.data())) return "";
  ProcessOptions process;
  process.log_path = dir + "/version.txt";
  process.timeout_seconds = 30.0;
  const ProcessResult p = run_process({executable, "--version"}, process);
  std::string line = last_log_line(process.log_path);
  std::error_code ec;
  fs::remove_all(dir, ec);
  return p.succeeded() ? line : "";
}

}  // namespace adsx
