// Headless Chromium's runs (runner.h).

#include "exporters/webgl/runner.h"

#include "core/error.h"
#include "core/files.h"
#include "exporters/webgl/devtools.h"

#include <fcntl.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <map>
#include <thread>

namespace adsx {

namespace fs = std::filesystem;
using json = nlohmann::json;

namespace {

// Page errors kept per run: the first ones explain; the rest repeat them.
constexpr std::size_t max_page_errors = 5;

std::vector<std::string> browser_command(const ChromiumOptions& options, const std::string& work_dir) {
  std::vector<std::string> c = {options.executable, "--headless", "--no-sandbox", "--use-angle=swiftshader",
                                "--enable-unsafe-swiftshader", "--user-data-dir=" + work_dir + "/profile",
                                "--no-first-run", "--disable-extensions", "--disable-background-networking",
                                "--disable-component-update", "--disable-sync", "--disable-dev-shm-usage",
                                "--remote-debugging-pipe",
                                // The page shows nothing: compositing it on SwiftShader cost ~1.3 s of
                                // CPU in the 25 golden scenes' launch.
                                "--disable-gpu-compositing"};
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
  if (fds[0] < 0 || fds[1] < 0) throw ExternalError("cannot create a pipe for the browser");
}

// What the page's events say: its downloads, its errors, its crash.
struct PageEvents {
  std::string downloads;
  std::map<std::string, std::string> names;  // download guid → the page's file name
  std::string results_path;                  // "adsx-results.bin" once it is complete
  std::string crash;
  std::vector<std::string>& errors;

  void note_error(const std::string& e) {
    if (errors.size() < max_page_errors) errors.push_back(e);
  }
  void operator()(const json& event) {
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
    } else if (method == "Inspector.targetCrashed" || method == "Target.targetCrashed") {
      crash = "the page's renderer process crashed";
    }
  }
};

// The session: attach to the blank page, allow downloads, load the page, wait for its
// results. Throws ExternalError (devtools.h) for what goes wrong.
void drive(DevtoolsPipe& pipe, PageEvents& events, const std::string& page) {
  const json targets = pipe.call("Target.getTargets");
  std::string target;
  for (const json& t : targets.value("targetInfos", json::array()))
    if (t.value("type", "") == "page") target = t.value("targetId", "");
  if (target.empty()) target = pipe.call("Target.createTarget", {{"url", "about:blank"}}).value("targetId", "");
  const std::string session =
      pipe.call("Target.attachToTarget", {{"targetId", target}, {"flatten", true}}).value("sessionId", "");
  pipe.call("Browser.setDownloadBehavior",
            {{"behavior", "allowAndName"}, {"downloadPath", events.downloads}, {"eventsEnabled", true}});
  for (const char* domain : {"Runtime.enable", "Log.enable", "Inspector.enable"}) pipe.call(domain, json::object(), session);
  const json navigated = pipe.call("Page.navigate", {{"url", "file://" + page}}, session);
  if (navigated.contains("errorText"))
    throw ExternalError("the browser could not load " + page + ": " + navigated.value("errorText", ""));
  pipe.wait_until([&] { return !events.results_path.empty() || !events.crash.empty(); }, "waiting for the page's results");
  if (!events.crash.empty()) throw ExternalError(events.crash);
}

}  // namespace

ChromiumRun run_chromium(const std::string& page, const std::string& work_dir, const ChromiumOptions& options) {
  ChromiumRun run;
  run.command_line = browser_command(options, work_dir);
  if (options.wrap) run.command_line = options.wrap(run.command_line);
  PageEvents events{work_dir + "/downloads", {}, "", "", run.page_errors};
  std::error_code ec;
  fs::remove_all(events.downloads, ec);
  fs::create_directories(events.downloads);
  int to_browser[2], from_browser[2];
  high_pipe(to_browser);
  high_pipe(from_browser);
  ProcessOptions process;
  process.working_directory = work_dir;
  run.log_path = work_dir + "/chromium.log";
  process.log_path = run.log_path;
  // The session's own limit comes first; the process's is for a browser that ignores Browser.close.
  process.timeout_seconds = options.timeout_seconds + 10.0;
  // No display, no desktop bus: Chromium need look for neither.
  process.unset_env = {"DISPLAY", "WAYLAND_DISPLAY", "DBUS_SESSION_BUS_ADDRESS"};
  process.child_fds = {{3, to_browser[0]}, {4, from_browser[1]}};
  std::string spawn_error;
  std::thread browser([&] {
    try {
      run.process = run_process(run.command_line, process);
    } catch (const ExternalError& e) {
      spawn_error = e.what();
    }
  });
  {
    const auto deadline = DevtoolsPipe::Clock::now() +
                          std::chrono::milliseconds(static_cast<long long>(options.timeout_seconds * 1000.0));
    DevtoolsPipe pipe(to_browser[1], from_browser[0], deadline, std::ref(events));
    try {
      drive(pipe, events, page);
    } catch (const ExternalError& e) {
      run.problem = e.what();
      run.timed_out = pipe.timed_out();
    }
    try {
      pipe.send("Browser.close");
    } catch (const ExternalError&) {
      // it has gone already
    }
  }  // the pipe closes: a browser still running sees end-of-file and ends
  browser.join();
  if (!spawn_error.empty() && run.problem.empty()) run.problem = spawn_error;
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
