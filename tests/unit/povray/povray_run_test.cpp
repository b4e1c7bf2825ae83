// Running POV-Ray: the outcome classes of the runner and the canonical image it makes.
// Skipped when povray is not on PATH, unless ADSX_REQUIRE_RENDERERS=1 (then they fail).

#include "common/renderers.h"
#include "common/scratch.h"
#include "exporters/common/process.h"
#include "exporters/povray/runner.h"
#include "image/image.h"
#include "povray_test_util.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <string>

namespace adsx {
namespace {

namespace fs = std::filesystem;

#define ADSX_NEED_POVRAY() ADSX_NEED_RENDERER(!find_executable("povray").empty(), "povray not found on PATH", "")

std::string scratch(const std::string& name) {
  const std::string p = adsx::testing::scratch_path(name);
  fs::remove_all(p);
  return p;
}

PovrayRunOptions options_in(const std::string& name) {
  PovrayRunOptions o;
  o.scratch_directory = scratch(name);
  o.timeout_seconds = 60.0;
  return o;
}

// A fake renderer: a shell script in its own directory, to reach the failure classes
// POV-Ray itself does not produce on demand.
std::string fake_renderer(const std::string& name, const std::string& body) {
  const std::string dir = scratch("bin_" + name);
  fs::create_directories(dir);
  const std::string path = dir + "/povray";
  std::ofstream(path) << "#!/bin/sh\n" << body << "\n";
  fs::permissions(path, fs::perms::owner_all);
  return path;
}

TEST(PovrayRun, SmallSceneIsOkAndCanonical) {
  ADSX_NEED_POVRAY();
  const Scene scene = test::scene_from_json(test::basic_scene_json(48, 32));
  const PovrayRunResult r = run_povray(scene, "", options_in("ok"));
  ASSERT_EQ(r.outcome, RunOutcome::ok) << r.message;
  EXPECT_EQ(r.renderer_version.rfind("POV-Ray 3.7", 0), 0u) << r.renderer_version;
  // Combined and three terms as frames, one process each by default.
  EXPECT_EQ(r.command_lines.size(), 4u);
  EXPECT_EQ(r.log_paths.size(), 4u);
  ASSERT_EQ(r.trace_seconds.size(), 4u);
  EXPECT_EQ(r.trace_seconds[0].first, "combined");
  EXPECT_EQ(r.trace_seconds[3].first, "specular");
  for (const auto& [term, seconds] : r.trace_seconds) EXPECT_GE(seconds, 0.0) << term;
  ASSERT_EQ(r.image.width, 48);
  ASSERT_EQ(r.image.height, 32);
  for (const std::string& c : canonical_channels()) EXPECT_TRUE(r.image.has_channel(c)) << c;
  const int a = r.image.channel_index("A");
  int covered = 0;
  for (int y = 0; y < 32; ++y)
    for (int x = 0; x < 48; ++x) {
      const float cov = r.image.at(x, y, a);
      EXPECT_TRUE(cov == 0.0f || cov == 1.0f);  // one sample per pixel
      covered += cov == 1.0f;
      if (cov == 0.0f) {
        EXPECT_EQ(r.image.at(x, y, r.image.channel_index("R")), 0.0f);
      }
    }
  EXPECT_GT(covered, 100);
  EXPECT_LT(covered, 48 * 32);
}

// The frames of a run, split over 1, 2 or 4 processes, are the terms rendered one
// process each, pixel for pixel, each in its place: a frame given the wrong term, or a
// frame that differs, fails.
TEST(PovrayRun, FramesEqualTermsRenderedAlone) {
  ADSX_NEED_POVRAY();
  const Scene scene = test::scene_from_json(test::basic_scene_json(40, 24));
  const std::string dir = scratch("alone");
  fs::create_directories(dir);
  write_povray_files(write_povray(scene), dir, "scene");
  std::ofstream(dir + "/empty.ini").flush();
  Image alone[4];
  for (int term = 0; term < 4; ++term) {
    const std::string out = dir + "/alone" + std::to_string(term) + ".exr";
    ProcessOptions p;
    p.working_directory = dir;
    p.log_path = dir + "/alone.log";
    p.set_env = {{"HOME", dir}, {"POVINI", dir + "/empty.ini"}};
    const ProcessResult pr =
        run_process({find_executable("povray"), dir + "/scene.ini", "+I" + dir + "/scene.pov",
                     "+O" + out, "Declare=ADSX_TERM=" + std::to_string(term), "-D", "-P"},
                    p);
    ASSERT_TRUE(pr.succeeded()) << term;
    alone[term] = read_image(out);
  }
  const Image expected = povray_canonical_image(alone, 40, 24);
  for (int processes : {1, 2, 4}) {
    PovrayRunOptions o = options_in("frames" + std::to_string(processes));
    o.processes = processes;
    const PovrayRunResult r = run_povray(scene, "", o);
    ASSERT_EQ(r.outcome, RunOutcome::ok) << r.message;
    EXPECT_EQ(r.command_lines.size(), static_cast<std::size_t>(processes));
    ASSERT_EQ(expected.channels, r.image.channels);
    ASSERT_EQ(expected.pixels.size(), r.image.pixels.size());
    int lit = 0, differ = 0;
    for (std::size_t i = 0; i < expected.pixels.size(); ++i) {
      differ += expected.pixels[i] != r.image.pixels[i];
      lit += expected.pixels[i] > 0.0f;
    }
    EXPECT_EQ(differ, 0) << processes << " process(es)";
    EXPECT_GT(lit, 500);  // the comparison saw real pixels
  }
}

TEST(PovrayRun, TinyTimeoutIsTimeout) {
  ADSX_NEED_POVRAY();
  const Scene scene = test::scene_from_json(test::basic_scene_json(256, 256));
  PovrayRunOptions o = options_in("timeout");
  o.timeout_seconds = 0.01;
  const PovrayRunResult r = run_povray(scene, "", o);
  EXPECT_EQ(r.outcome, RunOutcome::timeout) << r.message;
  EXPECT_LT(r.seconds, 5.0);  // killed, not waited for
}

TEST(PovrayRun, MissingBinaryIsRendererMissing) {
  const Scene scene = test::scene_from_json(test::basic_scene_json(8, 8));
  PovrayRunOptions o = options_in("missing");
  o.path_list = "/nonexistent-adsx-dir";
  const PovrayRunResult r = run_povray(scene, "", o);
  EXPECT_EQ(r.outcome, RunOutcome::renderer_missing);
  EXPECT_NE(r.message.find("not found"), std::string::npos);
}

TEST(PovrayRun, NotExpressibleRunsNothing) {
  std::string json = test::basic_scene_json(8, 8);
  json.replace(json.find("\"height\": 8"), 11, R"("height": 8, "samples_per_pixel": 4)");
  const PovrayRunResult r = run_povray(test::scene_from_json(json), "", options_in("nx"));
  EXPECT_EQ(r.outcome, RunOutcome::not_expressible);
  EXPECT_TRUE(r.command_lines.empty());
}

TEST(PovrayRun, SceneErrorIsCrash) {
  ADSX_NEED_POVRAY();
  // A term the .pov does not define hits its #error: POV-Ray exits non-zero.
  const Scene scene = test::scene_from_json(test::basic_scene_json(8, 8));
  const std::string dir = scratch("sdl_error");
  fs::create_directories(dir);
  write_povray_files(write_povray(scene), dir, "scene");
  ProcessOptions p;
  p.working_directory = dir;
  p.log_path = dir + "/log.txt";
  p.set_env = {{"HOME", dir}};
  const ProcessResult pr = run_process({find_executable("povray"), dir + "/scene.ini",
                                        "Declare=ADSX_TERM=7", "+O" + dir + "/x.exr", "-D"}, p);
  // The log always reports the error. POV-Ray 3.7 nearly always exits 1 as well, but
  // now and then exits 0 with an image of what it parsed, so the runner reads the log.
  std::ifstream log(p.log_path);
  const std::string text((std::istreambuf_iterator<char>(log)), std::istreambuf_iterator<char>());
  const std::string error = povray_log_error(text);
  EXPECT_NE(error.find("#error directive"), std::string::npos) << text;
  if (pr.succeeded()) std::printf("povray exited 0 after the #error this time\n");
}

TEST(PovrayRun, ParseErrorsInTheLogAreErrorsAndWarningsAreNot) {
  EXPECT_EQ(povray_log_error("a\nFile 'scene.pov' line 33: Parse Error: Parse halted by #error directive\nb"),
            "File 'scene.pov' line 33: Parse Error: Parse halted by #error directive");
  EXPECT_EQ(povray_log_error("File 'x.pov' line 2: Possible Parse Error: Suspicious identifier\n"), "");
  EXPECT_EQ(povray_log_error("POV-Ray finished\n"), "");
}

TEST(PovrayRun, FailureClassesFromFakeRenderers) {
  const Scene scene = test::scene_from_json(test::basic_scene_json(8, 8));
  struct Case {
    const char* name;
    std::string body;
    RunOutcome want;
  };
  const Case cases[] = {
      {"exit1", "echo POV-Ray 3.7 fake; exit 1", RunOutcome::crash},
      {"signal", "[ \"$1\" = --version ] && exit 0; kill -SEGV $$", RunOutcome::crash},
      {"silent", "exit 0", RunOutcome::no_output},
      // POV-Ray's rare failure: a parse error in the log, exit 0 and an image anyway.
      {"parse_error_exit0",
       "echo \"File 'scene.pov' line 3: Parse Error: Expected 'object', '}' found instead\"; "
       "for a in \"$@\"; do case $a in +O*) echo junk > \"${a#+O}\";; esac; done; exit 0",
       RunOutcome::crash},
      // Every frame's file (render1.exr ... render4.exr), each of junk.
      {"garbage",
       "for a in \"$@\"; do case $a in +O*) o=\"${a#+O}\"; for k in 1 2 3 4; do "
       "echo junk > \"${o%.exr}$k.exr\"; done;; esac; done",
       RunOutcome::bad_output},
      // The first frames written, the last missing: no output, naming that frame.
      {"frames_missing",
       "for a in \"$@\"; do case $a in +O*) o=\"${a#+O}\"; for k in 1 2 3; do "
       "echo junk > \"${o%.exr}$k.exr\"; done;; esac; done",
       RunOutcome::no_output},
  };
  for (const Case& c : cases) {
    PovrayRunOptions o = options_in(std::string("fake_") + c.name);
    o.executable = fake_renderer(c.name, c.body);
    const PovrayRunResult r = run_povray(scene, "", o);
    EXPECT_EQ(r.outcome, c.want) << c.name << ": " << r.message;
    if (std::string(c.name) == "frames_missing") {
      EXPECT_NE(r.message.find("render4.exr (specular render, frame 4 of 4"), std::string::npos)
          << r.message;
    }
  }
}

// POV-Ray's "Timed out waiting for worker thread startup" (its start-up on a loaded
// machine) is run again, twice at most; any other failure is not.
TEST(PovrayRun, WorkerStartupTimeoutIsRetriedTwice) {
  const Scene scene = test::scene_from_json(test::basic_scene_json(8, 8));
  for (const bool startup : {true, false}) {
    const std::string name = startup ? "startup" : "other";
    const std::string calls = scratch("calls_" + name);
    PovrayRunOptions o = options_in("retry_" + name);
    o.processes = 1;
    o.executable = fake_renderer(
        "retry_" + name, "[ \"$1\" = --version ] && exit 0; echo call >> " + calls + "; echo '" +
                             (startup ? "Timed out waiting for worker thread startup" : "Some other error") +
                             "'; exit 1");
    const PovrayRunResult r = run_povray(scene, "", o);
    EXPECT_EQ(r.outcome, RunOutcome::crash) << r.message;
    std::ifstream in(calls);
    int n = 0;
    for (std::string line; std::getline(in, line);) n += line == "call";
    EXPECT_EQ(n, startup ? 3 : 1) << name;
  }
}

TEST(PovrayCanonical, WrongSizeOrChannelsIsRejected) {
  Image renders[4];
  renders[0] = Image(4, 4, {"R", "G", "B", "A"});
  EXPECT_THROW(povray_canonical_image(renders, 4, 5), ExternalError);
  renders[0] = Image(4, 4, {"R", "G", "B"});
  EXPECT_THROW(povray_canonical_image(renders, 4, 4), ExternalError);
  renders[0] = Image(4, 4, {"R", "G", "B", "A"});
  renders[0].at(1, 2, 0) = 0.5f;
  renders[0].at(1, 2, 3) = 1.0f;
  renders[2] = Image(4, 4, {"R", "G", "B", "A"});
  renders[2].at(1, 2, 3) = 1.0f;
  renders[2].at(1, 2, 1) = 0.25f;
  const Image out = povray_canonical_image(renders, 4, 4);
  EXPECT_EQ(out.at(1, 2, out.channel_index("R")), 0.5f);
  EXPECT_EQ(out.at(1, 2, out.channel_index("diffuse.G")), 0.25f);
  EXPECT_EQ(out.at(1, 2, out.channel_index("ambient.G")), 0.0f);  // not rendered: 0
  renders[2].at(0, 0, 3) = 1.0f;  // coverage disagrees with the combined render
  EXPECT_THROW(povray_canonical_image(renders, 4, 4), ExternalError);
}

}  // namespace
}  // namespace adsx
