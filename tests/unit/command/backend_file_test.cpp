// Backend files (exporters/command/backend_file.h): the strict reader names every
// problem by its pointer; and the outcomes of a user's renderer, with fake renderers
// (executable scripts, run directly: adsx runs nothing through a shell).

#include "backends/registry.h"
#include "common/scratch.h"
#include "exporters/command/backend.h"
#include "exporters/command/backend_file.h"
#include "exporters/command/sandbox.h"
#include "image/image.h"
#include "json/strict.h"
#include "scene/load.h"

#include <gtest/gtest.h>

#include <algorithm>

#include <filesystem>
#include <fstream>

namespace adsx {
namespace {

namespace fs = std::filesystem;

std::string write(const std::string& dir, const std::string& name, const std::string& text) {
  fs::create_directories(dir);
  const std::string path = dir + "/" + name;
  std::ofstream(path) << text;
  return path;
}

std::string good_file() {
  return R"({ "adsx_backend": 1, "name": "mine", "command": ["./bin/tracer", "{scene}", "--size", "{width}x{height}", "{out}"],
             "input": "obj", "output": "png", "encoding": "linear", "terms": "combined", "isolate_terms": true,
             "tessellation": { "rings": 24, "sides": 12 }, "timeout_s": 5 })";
}

std::vector<std::string> problems_of(const std::string& text) {
  const std::string path = write(adsx::testing::scratch_path("files"), "b.json", text);
  try {
    create_backend(path);
  } catch (const JsonError& e) {
    return e.lines();
  } catch (const InputError& e) {
    return {e.what()};
  }
  return {};
}

bool has(const std::vector<std::string>& lines, const std::string& text) {
  for (const std::string& l : lines)
    if (l.find(text) != std::string::npos) return true;
  return false;
}

TEST(BackendFile, AGoodFileIsReadWithItsPathsResolved) {
  const std::string dir = adsx::testing::fresh_dir("good");
  const std::string path = write(dir, "mine.json", good_file());
  const CommandSpec spec = read_backend_file(path, [](const std::string&) { return false; });
  EXPECT_EQ(spec.name, "mine");
  EXPECT_EQ(spec.command.front(), (fs::path(dir) / "bin/tracer").lexically_normal().string()) << "against the file's folder";
  EXPECT_EQ(spec.command[3], "{width}x{height}") << "placeholders stay for each run";
  EXPECT_TRUE(spec.obj_input);
  EXPECT_FALSE(spec.srgb);
  EXPECT_TRUE(spec.isolate_terms);
  EXPECT_EQ(spec.tessellation.rings, 24);
  EXPECT_EQ(spec.timeout_seconds, 5.0);
  const std::unique_ptr<Backend> b = create_backend(path);
  EXPECT_EQ(b->spec(), "mine");
  EXPECT_TRUE(b->renders_tessellated());
}

TEST(BackendFile, EveryProblemIsNamedByItsPointer) {
  std::string text = good_file();
  text.replace(text.find("\"timeout_s\""), 11, "\"timeout\"");
  EXPECT_TRUE(has(problems_of(text), "/timeout: unknown key (did you mean \"timeout_s\"?)"));
  EXPECT_TRUE(has(problems_of(R"({ "adsx_backend": 1, "name": "a", "name": "b", "command": ["x"] })"), "/name: duplicate key"));
  EXPECT_TRUE(has(problems_of(R"({ "adsx_backend": 1, "name": "a" })"), "/command: required key is missing"));
  EXPECT_TRUE(has(problems_of(R"({ "adsx_backend": 1, "name": "a", "command": ["x", "{scenee}"] })"),
                  "/command/1: unknown placeholder \"{scenee}\" (did you mean \"{scene}\"?)"));
  EXPECT_TRUE(has(problems_of(R"({ "adsx_backend": 1, "name": "a", "command": [] })"), "/command: must name the program"));
  EXPECT_TRUE(has(problems_of(R"({ "adsx_backend": 1, "name": "a", "command": ["x"], "output": "jpeg" })"), "/output: must be one of"));
  EXPECT_TRUE(has(problems_of(R"({ "adsx_backend": 1, "name": "a", "command": ["x"], "encoding": "srgb" })"),
                  "/encoding: only an 8-bit output"));
  EXPECT_TRUE(has(problems_of(R"({ "adsx_backend": 1, "name": "a", "command": ["x"], "output": "png", "terms": "canonical" })"),
                  "/terms: adsx's term channels need an EXR"));
  EXPECT_TRUE(has(problems_of(R"({ "adsx_backend": 1, "name": "a/b", "command": ["x"] })"), "/name: must match"));
  EXPECT_TRUE(has(problems_of(R"({ "adsx_backend": 1, "name": "povray", "command": ["x"] })"), "built-in backend's name"));
  EXPECT_TRUE(has(problems_of(R"({ "adsx_backend": 2, "name": "a", "command": ["x"] })"), "/adsx_backend: must be an integer in [1, 1]"));
  EXPECT_TRUE(has(problems_of(R"({ "adsx_backend": 1, "name": "a", "backend": "opengl",
                                  "shaders": { "vertex": "nope.vert", "fragment": "nope.frag" } })"),
                  "/shaders/vertex: no such file"));
  EXPECT_TRUE(has(problems_of("{ not json"), "not valid JSON"));
  EXPECT_TRUE(has(problems_of(""), "is empty"));
  // Several problems: every one is reported, each on its own line.
  EXPECT_GE(problems_of(R"({ "adsx_backend": 1, "name": "a/b", "command": ["x"], "output": "gif", "colour": 1 })").size(), 3u);
}

// A fake renderer: an executable script; `body` runs with $1 = the scene, $2 = the output.
std::string fake(const std::string& name, const std::string& body, const std::string& output = "png",
                 const std::string& extra = "") {
  const std::string dir = adsx::testing::fresh_dir("fake-" + name);
  const std::string script = write(dir, "render", "#!/bin/sh\n" + body + "\n");
  fs::permissions(script, fs::perms::owner_all);
  return write(dir, name + ".json",
               R"({ "adsx_backend": 1, "name": ")" + name + R"(", "command": ["./render", "{scene}", "{out}"],
                    "output": ")" + output + "\", \"timeout_s\": 2" + extra + " }");
}

BackendRun run_fake(const std::string& file, const Scene& scene) {
  return create_backend(file)->render({scene}, adsx::testing::fresh_dir("work-" + fs::path(file).stem().string())).at(0);
}

Scene small_scene() {
  Scene s = load_scene(std::string(ADSX_SOURCE_DIR) + "/golden/scenes/blinn-phong.json");
  s.image.width = 8;
  s.image.height = 6;
  return s;
}

// "limits": the defaults when absent, each key read, MiB turned into bytes; wrong keys
// and values named by their pointers.
TEST(BackendFile, LimitsHaveDefaultsAndAreReadStrictly) {
  const std::string dir = adsx::testing::fresh_dir("limits");
  const auto read = [&](const std::string& extra) {
    const std::string path = write(dir, "l.json", R"({ "adsx_backend": 1, "name": "l", "command": ["/bin/true"])" + extra + "}");
    return read_backend_file(path, [](const std::string&) { return false; });
  };
  const CommandSpec plain = read("");
  EXPECT_EQ(plain.limits.memory_bytes, std::uint64_t{2} << 30);
  EXPECT_EQ(plain.limits.file_bytes, std::uint64_t{1} << 30);
  EXPECT_EQ(plain.limits.processes, 256);
  EXPECT_EQ(plain.limits.cpu_seconds, 600.0);
  EXPECT_FALSE(plain.sandbox);
  const CommandSpec set = read(R"(, "limits": {"memory_mib": 300, "cpu_s": 7, "processes": 9}, "sandbox": true)");
  EXPECT_EQ(set.limits.memory_bytes, std::uint64_t{300} << 20);
  EXPECT_EQ(set.limits.cpu_seconds, 7.0);
  EXPECT_EQ(set.limits.processes, 9);
  EXPECT_EQ(set.limits.file_bytes, std::uint64_t{1} << 30) << "a key left out keeps its default";
  EXPECT_TRUE(set.sandbox);
  const auto p = problems_of(R"({ "adsx_backend": 1, "name": "l", "command": ["/bin/true"],
                                  "limits": {"memory": 5, "processes": 0, "cpu_s": -1}, "sandbox": 1 })");
  EXPECT_TRUE(has(p, "/limits/memory")) << ::testing::PrintToString(p);
  EXPECT_TRUE(has(p, "/limits/processes")) << ::testing::PrintToString(p);
  EXPECT_TRUE(has(p, "/limits/cpu_s")) << ::testing::PrintToString(p);
  EXPECT_TRUE(has(p, "/sandbox")) << ::testing::PrintToString(p);
}

// ["python3", "render.py", "{scene}"]: an argument naming a file next to the backend
// file is resolved against its folder (the run's working directory is a scratch one);
// one naming no file there, an option, a placeholder stay as they are.
TEST(BackendFile, ABareArgumentNamingAFileBesideItIsResolved) {
  const std::string dir = adsx::testing::fresh_dir("bare");
  write(dir, "render.py", "print('hi')\n");
  const std::string path = write(dir, "b.json",
                                 R"({ "adsx_backend": 1, "name": "b", "command": ["python3", "render.py", "other.py", "-v", "{scene}"] })");
  const CommandSpec spec = read_backend_file(path, [](const std::string&) { return false; });
  EXPECT_EQ(spec.command[0], "python3") << "the program is looked up on PATH";
  EXPECT_EQ(spec.command[1], (fs::path(dir) / "render.py").lexically_normal().string());
  EXPECT_EQ(spec.command[2], "other.py") << "no such file beside it: left alone";
  EXPECT_EQ(spec.command[3], "-v");
  EXPECT_EQ(spec.command[4], "{scene}");
}

// The sandbox's view: a hidden folder beneath one the renderer sees (its own, /usr) is
// covered by a tmpfs, one elsewhere needs no mask; the scratch directory is the only
// writable bind. bwrap need not be installed for this (skipped when it is not).
TEST(Sandbox, HiddenFoldersBeneathShownOnesAreMasked) {
  if (find_executable("bwrap").empty()) GTEST_SKIP() << "bwrap (bubblewrap) is not installed";
  const std::string dir = adsx::testing::fresh_dir("view");
  for (const char* d : {"suite/golden/images", "suite/backends", "out/run", "elsewhere"}) fs::create_directories(dir + "/" + d);
  SandboxView view;
  view.scratch = dir + "/out/run";
  view.readable = {dir + "/suite"};
  view.hidden = {dir + "/suite/golden", dir + "/elsewhere", "/usr/share"};
  const std::vector<std::string> a = sandboxed_command({"/bin/true"}, view);
  const auto follows = [&](const std::string& flag, const std::string& path) {
    for (std::size_t i = 0; i + 1 < a.size(); ++i)
      if (a[i] == flag && a[i + 1] == path) return true;
    return false;
  };
  EXPECT_TRUE(follows("--tmpfs", dir + "/suite/golden")) << "beneath the renderer's folder";
  EXPECT_TRUE(follows("--tmpfs", "/usr/share")) << "beneath /usr (an installed adsx's data)";
  EXPECT_FALSE(follows("--tmpfs", dir + "/elsewhere")) << "not visible anyway: no mask";
  EXPECT_TRUE(follows("--ro-bind", dir + "/suite"));
  EXPECT_TRUE(follows("--bind", dir + "/out/run"));
  int writable = 0;
  for (const std::string& x : a) writable += x == "--bind";
  EXPECT_EQ(writable, 1) << "only the scratch directory is writable";
  EXPECT_EQ(a.back(), "/bin/true");
  EXPECT_EQ(nearest_golden_folder(dir + "/suite/backends"), "") << "no golden/suite.json yet";
  write(dir + "/suite/golden", "suite.json", "{}");
  EXPECT_EQ(nearest_golden_folder(dir + "/suite/backends"), (fs::path(dir) / "suite/golden").string());
}

TEST(Sandbox, HidesFilesBeneathTheSystemButNeverTheRenderersOwnFolder) {
  if (find_executable("bwrap").empty()) GTEST_SKIP() << "bwrap (bubblewrap) is not installed";
  const std::string dir = adsx::testing::fresh_dir("sandbox-files");
  for (const char* d : {"data/examples/tracer", "out/run"}) fs::create_directories(dir + "/" + d);
  SandboxView view;
  view.scratch = dir + "/out/run";
  view.readable = {dir + "/data/examples/tracer"};
  // adsx's data folder holds the renderer's own folder: masking it would hide the
  // renderer; /bin/sh is a file beneath /usr (through /bin): an empty file takes its place.
  view.hidden = {dir + "/data", "/usr/bin/sh", dir + "/data/examples"};
  const std::vector<std::string> a = sandboxed_command({"/bin/true"}, view);
  const auto follows = [&](const std::string& flag, const std::string& path) {
    for (std::size_t i = 0; i + 1 < a.size(); ++i)
      if (a[i] == flag && a[i + 1] == path) return true;
    return false;
  };
  EXPECT_FALSE(follows("--tmpfs", dir + "/data"));
  EXPECT_FALSE(follows("--tmpfs", dir + "/data/examples"));
  const auto null_bind = std::find(a.begin(), a.end(), "/dev/null");
  ASSERT_NE(null_bind, a.end()) << "the hidden file was not replaced";
  EXPECT_EQ(*(null_bind - 1), "--ro-bind");
  EXPECT_EQ(*(null_bind + 1), fs::weakly_canonical("/usr/bin/sh").string());
}

TEST(CommandBackend, EveryFailureIsANamedOutcomeInOneLine) {
  const Scene scene = small_scene();
  // A correct 8x6 PNG to copy, and a 4x4 one.
  const std::string images = adsx::testing::fresh_dir("images");
  Image right(8, 6, {"R", "G", "B", "A"}), wrong(4, 4, {"R", "G", "B", "A"});
  write_png_preview(right, images + "/right.png");
  write_png_preview(wrong, images + "/wrong.png");
  struct Case {
    const char* name;
    std::string body;
    RunOutcome outcome;
    const char* words;
  };
  const std::vector<Case> cases = {
      {"exits", "echo 'cannot open scene' >&2; exit 3", RunOutcome::crash, "exited with status 3"},
      {"signal", "kill -SEGV $$", RunOutcome::crash, "killed by signal 11 (SIGSEGV, Segmentation fault)"},
      {"hangs", "sleep 30", RunOutcome::timeout, "timed out after 2 s"},
      {"silent", "exit 0", RunOutcome::no_output, "wrote no"},
      {"empty", ": > \"$2\"", RunOutcome::bad_output, "wrote an empty"},
      {"garbage", "echo junk > \"$2\"", RunOutcome::bad_output, "not a PNG, TIFF, PFM, HDR or OpenEXR file"},
      {"wrong_size", "cp " + images + "/wrong.png \"$2\"", RunOutcome::bad_output, "4x4, the scene is 8x6"},
      {"right", "cp " + images + "/right.png \"$2\"", RunOutcome::ok, ""},
  };
  for (const Case& c : cases) {
    const BackendRun r = run_fake(fake(c.name, c.body), scene);
    EXPECT_EQ(r.outcome, c.outcome) << c.name << ": " << r.message;
    EXPECT_NE(r.message.find(c.words), std::string::npos) << c.name << ": " << r.message;
    EXPECT_EQ(r.message.find('\n'), std::string::npos) << c.name;
  }
  const BackendRun exits = run_fake(fake("exits2", "echo 'cannot open scene' >&2; exit 3"), scene);
  EXPECT_NE(exits.message.find("cannot open scene"), std::string::npos) << "the last line of its output";
  // A missing program.
  const std::string missing = write(adsx::testing::fresh_dir("missing"), "missing.json",
                                    R"({ "adsx_backend": 1, "name": "missing", "command": ["./no-such-renderer", "{out}"] })");
  EXPECT_EQ(run_fake(missing, scene).outcome, RunOutcome::renderer_missing);
}

// The placeholders reach the command as argv words: no shell, so a scene path with
// spaces or quotes arrives intact.
TEST(CommandBackend, PlaceholdersAreArgvWordsWithoutAShell) {
  Scene scene = small_scene();
  const std::string dir = adsx::testing::fresh_dir("argv");
  const std::string script = write(dir, "render", "#!/bin/sh\nprintf '%s\\n' \"$@\" > \"$PWD/args.txt\"\nexit 1\n");
  fs::permissions(script, fs::perms::owner_all);
  const std::string file = write(dir, "argv.json",
                                 R"({ "adsx_backend": 1, "name": "argv", "command": ["./render", "{width}", "{height}", "{name}", "a b;echo x", "{out}"] })");
  const std::string work = adsx::testing::fresh_dir("argv work");
  create_backend(file)->render({scene}, work);
  std::ifstream in(work + "/args.txt");
  std::vector<std::string> words;
  for (std::string w; std::getline(in, w);) words.push_back(w);
  ASSERT_EQ(words.size(), 5u);
  EXPECT_EQ(words[0], "8");
  EXPECT_EQ(words[1], "6");
  EXPECT_EQ(words[2], "blinn-phong");
  EXPECT_EQ(words[3], "a b;echo x");
  EXPECT_EQ(words[4], work + "/out.exr");
}

// The refusal protocol (docs/own-renderer.md, "Saying a scene is not expressible"):
// tests/unit/command/data/refusing_renderer.py prints `adsx: not expressible: <reason>`.
std::string refuser(const std::string& name, const std::string& mode, bool isolate = false) {
  return write(adsx::testing::fresh_dir("refuser-" + name), name + ".json",
               R"({ "adsx_backend": 1, "name": ")" + name + R"(", "command": ["python3", ")" +
                   std::string(ADSX_SOURCE_DIR) + R"(/tests/unit/command/data/refusing_renderer.py", ")" + mode +
                   R"(", "{scene}", "{out}"], "output": "pfm", "isolate_terms": )" + (isolate ? "true" : "false") +
                   ", \"timeout_s\": 20 }");
}

TEST(CommandBackend, ARefusalIsNotExpressibleWithTheProgramsReason) {
  const Scene scene = small_scene();
  // Refused (after noise on stderr, with exit status 1): not expressible, not a crash.
  const BackendRun refused = run_fake(refuser("refuses", "refuse"), scene);
  EXPECT_EQ(refused.outcome, RunOutcome::not_expressible) << refused.message;
  EXPECT_EQ(refused.message, "this renderer has no spot lights");
  EXPECT_FALSE(refused.image.width > 0) << "no image is read from a refused run";
  // Negative controls: another non-zero status is still a crash, also when a line
  // quotes the protocol somewhere other than at its start.
  const BackendRun failed = run_fake(refuser("fails", "fail"), scene);
  EXPECT_EQ(failed.outcome, RunOutcome::crash) << failed.message;
  EXPECT_NE(failed.message.find("exited with status 2"), std::string::npos) << failed.message;
  EXPECT_NE(failed.message.find("cannot parse the scene"), std::string::npos) << failed.message;
  const BackendRun quoting = run_fake(refuser("quotes", "fail-quoting"), scene);
  EXPECT_EQ(quoting.outcome, RunOutcome::crash) << quoting.message;
  // A program that draws the scene is ok (the same script, a mode that draws it).
  Scene dull = scene;
  for (Light& l : dull.lights) l.specular = Rgb(0.0);
  dull.effects = derive_effects(dull);
  const BackendRun drawn = run_fake(refuser("draws", "refuse-specular"), dull);
  EXPECT_EQ(drawn.outcome, RunOutcome::ok) << drawn.message;
  EXPECT_TRUE(drawn.terms.renders(Component::combined));
  // A non-finite value is bad output, counted and located in one line.
  const BackendRun nan = run_fake(refuser("nan", "nan"), scene);
  EXPECT_EQ(nan.outcome, RunOutcome::bad_output) << nan.message;
  EXPECT_NE(nan.message.find("out.pfm: 1 non-finite value (1 NaN) in 1 pixel within x 0..0, y 0..0, the first nan at "
                             "(0, 0) channel G"),
            std::string::npos)
      << nan.message;
  EXPECT_EQ(nan.message.find('\n'), std::string::npos);
}

// With isolate_terms, a refused term run leaves that term out with the reason; the
// others are still drawn and compared.
TEST(CommandBackend, ARefusedTermRunLeavesOnlyThatTermOut) {
  const Scene scene = small_scene();
  const BackendRun run = run_fake(refuser("no-highlights", "refuse-specular", true), scene);
  ASSERT_EQ(run.outcome, RunOutcome::ok) << run.message;
  EXPECT_TRUE(run.terms.renders(Component::ambient));
  EXPECT_TRUE(run.terms.renders(Component::diffuse));
  EXPECT_FALSE(run.terms.renders(Component::specular));
  EXPECT_FALSE(run.terms.renders(Component::combined)) << "the scene as it is has a highlight: refused too";
  EXPECT_EQ(run.terms[Component::specular].reason, "no-highlights (specular alone) says: this renderer draws no highlights");
  EXPECT_EQ(run.terms[Component::combined].reason, "no-highlights says: this renderer draws no highlights");
  EXPECT_TRUE(run.image.has_channel("ambient.R"));
  EXPECT_TRUE(run.image.has_channel("diffuse.G"));
  EXPECT_FALSE(run.image.has_channel("specular.R"));
  EXPECT_FALSE(run.image.has_channel("R"));
  // Every term refused: the whole scene is not expressible.
  const BackendRun all = run_fake(refuser("refuses-all", "refuse", true), scene);
  EXPECT_EQ(all.outcome, RunOutcome::not_expressible) << all.message;
  EXPECT_EQ(all.message, "this renderer has no spot lights");
}

TEST(CommandBackend, IsolatedScenesKeepOnlyTheirTerm) {
  const Scene s = load_scene(std::string(ADSX_SOURCE_DIR) + "/golden/scenes/two-lights-coloured.json");
  const Scene ambient = isolated_term_scene(s, Component::ambient);
  EXPECT_TRUE(ambient.effects.ambient);
  EXPECT_FALSE(ambient.effects.diffuse);
  EXPECT_FALSE(ambient.effects.specular);
  const Scene diffuse = isolated_term_scene(s, Component::diffuse);
  EXPECT_FALSE(diffuse.effects.ambient);
  EXPECT_TRUE(diffuse.effects.diffuse);
  EXPECT_FALSE(diffuse.effects.specular);
  EXPECT_EQ(diffuse.lights[0].diffuse, s.lights[0].diffuse);
  const Scene specular = isolated_term_scene(s, Component::specular);
  EXPECT_FALSE(specular.effects.ambient || specular.effects.diffuse);
  EXPECT_TRUE(specular.effects.specular);
}

}  // namespace
}  // namespace adsx
