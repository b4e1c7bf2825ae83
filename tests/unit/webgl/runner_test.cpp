// The DevTools session of the webgl runner (runner.h) against a stand-in browser
// (fake_chromium.py), so that each way a browser can fail is met without Chromium: the
// results come back as the file the page "downloaded"; a browser that exits, never
// answers, answers garbage or a protocol error ends as a problem named in one line,
// within the time limit, and leaves no process behind.

#include "exporters/webgl/runner.h"

#include "common/scratch.h"
#include "core/files.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <fstream>

namespace adsx {
namespace {

std::string fake_browser(const std::string& dir, const std::string& mode) {
  const std::string path = dir + "/chromium-" + mode;
  std::ofstream(path) << "#!/bin/sh\nexec python3 " << ADSX_FAKE_CHROMIUM << " " << mode << " \"$@\"\n";
  std::system(("chmod +x " + path).c_str());
  return path;
}

ChromiumRun run_fake(const std::string& mode, double timeout_seconds = 5.0) {
  const std::string dir = testing::fresh_dir("fake-" + mode);
  ChromiumOptions o;
  o.executable = fake_browser(dir, mode);
  o.timeout_seconds = timeout_seconds;
  return run_chromium(dir + "/page.html", dir, o);
}

TEST(WebglRunner, ResultsComeBackAsThePagesDownload) {
  ::setenv("RESULTS_BYTES", "ADSX the results", 1);
  const ChromiumRun run = run_fake("deliver");
  EXPECT_TRUE(run.delivered) << run.problem;
  EXPECT_EQ(run.results, "ADSX the results");
  EXPECT_EQ(run.problem, "");
  ASSERT_EQ(run.page_errors.size(), 1u);
  EXPECT_EQ(run.page_errors[0], "uncaught TypeError: x is not a function") << "the first line, not the stack";
  EXPECT_EQ(run.process.exit_status, 0) << "Browser.close ended it";
  EXPECT_NE(std::find(run.command_line.begin(), run.command_line.end(), "--remote-debugging-pipe"), run.command_line.end());
}

TEST(WebglRunner, ABrowserThatFailsIsAProblemInOneLine) {
  struct Case {
    const char* mode;
    const char* problem;
  };
  for (const Case& c : {Case{"exit", "the browser closed its pipe"}, Case{"garbage", "not a JSON object"},
                        Case{"error", "Page.navigate: Cannot navigate to invalid URL"}}) {
    const ChromiumRun run = run_fake(c.mode);
    EXPECT_FALSE(run.delivered) << c.mode;
    EXPECT_FALSE(run.timed_out) << c.mode;
    EXPECT_NE(run.problem.find(c.problem), std::string::npos) << c.mode << ": " << run.problem;
    EXPECT_EQ(run.problem.find('\n'), std::string::npos) << c.mode;
  }
  EXPECT_EQ(last_log_line(run_fake("exit").log_path), "fake chromium: cannot open display") << "its last words are in the log";
}

TEST(WebglRunner, ABrowserThatNeverAnswersTimesOutOnTime) {
  const auto start = std::chrono::steady_clock::now();
  const ChromiumRun run = run_fake("silent", 1.0);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_TRUE(run.timed_out) << run.problem;
  EXPECT_FALSE(run.delivered);
  EXPECT_NE(run.problem.find("no answer before the time limit"), std::string::npos) << run.problem;
  // The session gives up at 1 s; the closed pipe then ends the stand-in (it reads EOF).
  EXPECT_LT(seconds, 5.0);
}

}  // namespace
}  // namespace adsx
