// Headless Chromium's runs (runner.h).

#include "exporters/webgl/runner.h"

#include "core/files.h"

#include <cstdlib>
#include <filesystem>

namespace adsx {

namespace fs = std::filesystem;

ChromiumRun run_chromium(const std::string& page, const std::string& work_dir, const ChromiumOptions& options) {
  ChromiumRun run;
  const std::string dom_path = work_dir + "/dom.html";
  fs::remove(dom_path);
  // The shell only splits stdout (the DOM) from stderr (the log) and then is Chromium.
  run.command_line = {"/bin/sh", "-c", "exec \"$@\" >dom.html", "sh", options.executable, "--headless",
                      "--no-sandbox", "--use-angle=swiftshader", "--enable-unsafe-swiftshader",
                      "--user-data-dir=" + work_dir + "/profile", "--no-first-run", "--disable-extensions",
                      "--disable-background-networking", "--disable-component-update", "--disable-sync",
                      "--disable-dev-shm-usage"};
  if (options.disable_webgl) run.command_line.push_back("--disable-webgl");
  if (options.user_page) {
    run.command_line.push_back("--allow-file-access-from-files");
    run.command_line.push_back("--virtual-time-budget=" + std::to_string(static_cast<long>(options.timeout_seconds * 1000)));
  }
  run.command_line.push_back("--dump-dom");
  run.command_line.push_back("file://" + page);
  ProcessOptions process;
  process.working_directory = work_dir;
  run.log_path = work_dir + "/chromium.log";
  process.log_path = run.log_path;
  process.timeout_seconds = options.timeout_seconds;
  // No display, no desktop bus: Chromium need look for neither.
  process.unset_env = {"DISPLAY", "WAYLAND_DISPLAY", "DBUS_SESSION_BUS_ADDRESS"};
  run.process = run_process(run.command_line, process);
  if (fs::exists(dom_path)) run.dom = read_text_file(dom_path);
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
