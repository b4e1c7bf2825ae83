// The DevTools session of the webgl runner (runner.h) against a stand-in browser
// (fake_chromium.py), so that each way a browser can fail is met without Chromium: the
// results come back as the file the page "downloaded"; a browser that exits, never
// answers, answers garbage or a protocol error ends as a problem named in one line,
// within the time limit, and leaves no process behind; pages share one launch until one
// fails.

#include "exporters/webgl/runner.h"

#include "common/scratch.h"
#include "core/files.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <thread>
#include <vector>

namespace adsx {
namespace {

std::string fake_browser(const std::string& dir, const std::string& mode) {
  const std::string path = dir + "/chromium-" + mode;
  std::ofstream(path) << "#!/bin/sh\nexec python3 " << ADSX_FAKE_CHROMIUM << " " << mode << " \"$@\"\n";
  std::system(("chmod +x " + path).c_str());
  return path;
}

ChromiumRun run_fake(const std::string& mode, double timeout_seconds = 5.0, bool own_browser = false) {
  const std::string dir = testing::fresh_dir("fake-" + mode);
  ChromiumOptions o;
  o.executable = fake_browser(dir, mode);
  o.timeout_seconds = timeout_seconds;
  o.own_browser = own_browser;
  return run_chromium(dir + "/page.html", dir, o);
}

std::size_t lines_of(const std::string& path) {
  std::ifstream in(path);
  std::size_t n = 0;
  for (std::string line; std::getline(in, line);) ++n;
  return n;
}

TEST(WebglRunner, ResultsComeBackAsThePagesDownload) {
  ::setenv("RESULTS_BYTES", "ADSX the results", 1);
  const ChromiumRun run = run_fake("deliver");
  EXPECT_TRUE(run.delivered) << run.problem;
  EXPECT_EQ(run.results, "ADSX the results");
  EXPECT_EQ(run.problem, "");
  ASSERT_EQ(run.page_errors.size(), 1u);
  EXPECT_EQ(run.page_errors[0], "uncaught TypeError: x is not a function") << "the first line, not the stack";
  EXPECT_NE(std::find(run.command_line.begin(), run.command_line.end(), "--remote-debugging-pipe"), run.command_line.end());
  const ChromiumRun own = run_fake("deliver", 5.0, true);
  EXPECT_EQ(own.results, "ADSX the results") << own.problem;
  EXPECT_EQ(own.process.exit_status, 0) << "a launch of its own: Browser.close ended it";
}

// Pages share a launch; a page that fails ends its browser, and the next page gets a new one.
TEST(WebglRunner, PagesShareALaunchUntilOneFails) {
  ::setenv("RESULTS_BYTES", "ADSX shared", 1);
  const std::string dir = testing::fresh_dir("fake-shared");
  const std::string launches = dir + "/launches";
  ::setenv("FAKE_LAUNCHES", launches.c_str(), 1);
  ChromiumOptions o;
  o.executable = fake_browser(dir, "error-first");
  o.timeout_seconds = 5.0;
  std::vector<ChromiumRun> runs;
  for (int k = 0; k < 4; ++k) {
    const std::string work = dir + "/page" + std::to_string(k);
    std::filesystem::create_directories(work);
    runs.push_back(run_chromium(work + "/page.html", work, o));
  }
  ::unsetenv("FAKE_LAUNCHES");
  EXPECT_NE(runs[0].problem.find("Cannot navigate"), std::string::npos) << runs[0].problem;
  EXPECT_EQ(runs[0].process.exit_status, 0) << "the failed page's browser was ended (Browser.close)";
  for (int k = 1; k < 4; ++k) EXPECT_EQ(runs[k].results, "ADSX shared") << k << ": " << runs[k].problem;
  EXPECT_EQ(lines_of(launches), 2u) << "one launch for the failed page, one for the three after it";
  EXPECT_EQ(runs[3].log_path, dir + "/page3/chromium.log");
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

// A page's time limit runs from when the shared browser is its own: one that waits for
// another page longer than its own limit still gets its whole limit.
TEST(WebglRunner, APageWaitingForTheBrowserKeepsItsWholeLimit) {
  ::setenv("RESULTS_BYTES", "ADSX waited", 1);
  const std::string dir = testing::fresh_dir("fake-waiting");
  ChromiumOptions o;
  o.executable = fake_browser(dir, "slow-first");
  std::vector<ChromiumRun> runs(2);
  std::vector<std::thread> pages;
  for (int k = 0; k < 2; ++k) {
    const std::string work = dir + "/page" + std::to_string(k);
    std::filesystem::create_directories(work);
    pages.emplace_back([&, k, work] {
      if (k == 1) std::this_thread::sleep_for(std::chrono::milliseconds(300));  // the first has the browser
      ChromiumOptions mine = o;
      mine.timeout_seconds = k == 0 ? 10.0 : 1.0;
      runs[k] = run_chromium(work + "/page.html", work, mine);
    });
  }
  for (std::thread& t : pages) t.join();
  EXPECT_EQ(runs[0].results, "ADSX waited") << runs[0].problem;
  EXPECT_EQ(runs[1].results, "ADSX waited") << "waited ~1.2 s for the browser with a 1 s limit: " << runs[1].problem;
}

// The shared browser's end (runner.h): ProcessOptions::stop, set by another thread,
// ends the child at once, named as stopped, not as a timeout or a success.
TEST(ProcessStop, AnotherThreadEndsTheChildAtOnce) {
  std::atomic<bool> stop{false};
  ProcessOptions o;
  o.stop = &stop;
  std::thread stopper([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    stop = true;
  });
  const auto start = std::chrono::steady_clock::now();
  const ProcessResult r = run_process({find_executable("sleep"), "30"}, o);
  stopper.join();
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 5.0);
  EXPECT_TRUE(r.stopped);
  EXPECT_FALSE(r.timed_out);
  EXPECT_FALSE(r.succeeded());
}

}  // namespace
}  // namespace adsx
