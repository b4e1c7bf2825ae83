// adsx init DIR: a new conformance project for a user's renderer, ready for `adsx suite`.
// Copies adsx's project template (templates/project: the suite file, two backend files,
// a README), two golden scenes and the textbook shaders into DIR; the renderer's backend
// file runs adsx's example tracer until the user names their own command. Built in a
// temporary folder beside DIR and renamed onto it, so DIR appears whole or not at all
// (an existing empty DIR gets the finished files moved in).
// --conventions PROFILE_OR_IDS: every scene of the project adopts them as its model
// (docs/model.md, "Conventions"); with the textbook profile the shaders are the book's
// chapter-7 ones (examples/shaders/chapter7), which follow it.
// Exit 0, or 3 when DIR exists and is not empty, adsx's data folder is missing or the
// conventions are not valid.

#include "cli/verbs.h"
#include "core/error.h"
#include "core/files.h"
#include "core/own_files.h"
#include "image/image.h"
#include "scene/load.h"

#include <unistd.h>

#include <filesystem>
#include <iostream>
#include <memory>
#include <regex>
#include <string>
#include <system_error>

namespace adsx::cli {

namespace {

namespace fs = std::filesystem;

// What the project holds besides the template: (from, under adsx's data folder; to).
struct Copied {
  const char* from;
  const char* to;
};
constexpr Copied copied[] = {
    {"golden/scenes/phong-positional.json", "golden/scenes/phong-positional.json"},
    {"golden/scenes/blinn-phong.json", "golden/scenes/blinn-phong.json"},
    {"golden/scenes/diagnostic-backlit-grazing.json", "golden/scenes/diagnostic-backlit-grazing.json"},
    {"golden/scenes/diagnostic-close-attenuated.json", "golden/scenes/diagnostic-close-attenuated.json"},
    {"golden/scenes/diagnostic-coarse-highlight.json", "golden/scenes/diagnostic-coarse-highlight.json"},
    {"golden/scenes/diagnostic-directional-45.json", "golden/scenes/diagnostic-directional-45.json"},
    {"golden/scenes/diagnostic-inside-tube.json", "golden/scenes/diagnostic-inside-tube.json"},
    {"golden/scenes/diagnostic-nonuniform-scale.json", "golden/scenes/diagnostic-nonuniform-scale.json"},
    {"golden/scenes/diagnostic-offcentre-wide.json", "golden/scenes/diagnostic-offcentre-wide.json"},
    {"golden/scenes/diagnostic-rotated-camera.json", "golden/scenes/diagnostic-rotated-camera.json"},
    {"golden/scenes/diagnostic-spot-small.json", "golden/scenes/diagnostic-spot-small.json"},
    {"examples/shaders/textbook.vert", "shaders/textbook.vert"},
    {"examples/shaders/phong.frag", "shaders/phong.frag"},
};
constexpr const char* tracer_placeholder = "@ADSX_TRACER@";

void copy_into(const fs::path& from, const fs::path& to) {
  std::error_code ec;
  fs::create_directories(to.parent_path(), ec);
  if (!ec) fs::copy_file(from, to, fs::copy_options::overwrite_existing, ec);
  if (ec) throw InputError(to.string() + ": cannot write: " + ec.message());
}

// The renderer's backend file with the example tracer's path filled in.
void fill_in_tracer(const fs::path& file, const std::string& tracer) {
  std::string text = read_text_file(file.string());
  const std::size_t at = text.find(tracer_placeholder);
  if (at == std::string::npos) return;
  text.replace(at, std::string(tracer_placeholder).size(), tracer);
  write_file_atomic(file.string(), text);
}

// The scene file with "conventions": value added after its "adsx" key, its layout kept;
// then read back as a scene, so a project never holds a scene adsx refuses.
void adopt_conventions(const fs::path& file, const nlohmann::json& value) {
  std::string text = read_text_file(file.string());
  static const std::regex adsx_key("\"adsx\"\\s*:\\s*1\\s*,");
  std::smatch m;
  if (!std::regex_search(text, m, adsx_key))
    throw InputError(file.string() + ": no \"adsx\": 1 to add \"conventions\" after");
  text.insert(static_cast<std::size_t>(m.position(0) + m.length(0)), "\n  \"conventions\": " + value.dump() + ",");
  write_file_atomic(file.string(), text);
  load_scene(file.string());
}

void check_target(const fs::path& dir) {
  std::error_code ec;
  if (!fs::exists(dir, ec)) return;
  if (!fs::is_directory(dir, ec)) throw InputError(dir.string() + ": exists and is not a folder");
  if (!fs::is_empty(dir, ec)) throw InputError(dir.string() + ": exists and is not empty (adsx init makes a new project)");
}

// Moves the finished project onto DIR: a rename of the whole folder when DIR is missing,
// else entry by entry into the empty DIR (which may be the user's current folder, so it
// must stay the same folder).
void move_into_place(const fs::path& staging, const fs::path& dir) {
  std::error_code ec;
  if (!fs::exists(dir, ec)) {
    fs::rename(staging, dir, ec);
  } else {
    for (const fs::directory_entry& entry : fs::directory_iterator(staging, ec)) {
      fs::rename(entry.path(), dir / entry.path().filename(), ec);
      if (ec) break;
    }
    if (!ec) fs::remove(staging, ec);
  }
  if (ec) throw InputError(dir.string() + ": cannot write: " + ec.message());
}

// The sample submissions' source: the example tracer as it is, and with the one mistake
// the sample wrong submission makes (the highlight not gated by N·L), so that the course
// holds no copy that could drift from the example.
constexpr const char* gated_line = "if (s.specular && (n_dot_l > 0.0 || bug(\"specular-not-gated\"))) {";
constexpr const char* ungated_line =
    "if (s.specular) {  // MISTAKE (specular-not-gated): the highlight is not gated by N.L > 0";

void write_sample_tracers(const fs::path& data, const fs::path& course) {
  const std::string tracer = read_text_file((data / "examples" / "tracer" / "tracer.cpp").string());
  const std::size_t at = tracer.find(gated_line);
  if (tracer.empty() || at == std::string::npos || tracer.find(gated_line, at + 1) != std::string::npos)
    throw std::runtime_error("adsx init --course: examples/tracer/tracer.cpp has no single specular gate to remove");
  write_file_atomic((course / "sample-solution" / "tracer.cpp").string(), tracer);
  std::string wrong = tracer;
  wrong.replace(at, std::string(gated_line).size(), ungated_line);
  write_file_atomic((course / "sample-wrong" / "tracer.cpp").string(), wrong);
}

// adsx init --course DIR: the course template (templates/course), the samples' tracer.cpp
// written from the example's: a course
// suite with its scenes, a sample solution, a sample wrong submission and Gradescope's
// bundle (docs/grading.md).
int run_init_course(const fs::path& dir, const std::string& data, const std::string& target,
                    const nlohmann::json& conventions) {
  const fs::path from = fs::path(data) / "templates" / "course";
  if (!fs::is_directory(from))
    throw InputError("adsx init --course: adsx's course template is not installed beside this program (looked in " +
                     from.string() + ")");
  const fs::path staging = dir.parent_path() / (".tmp-" + std::to_string(::getpid()) + "-" + dir.filename().string());
  std::error_code ec;
  fs::remove_all(staging, ec);
  try {
    fs::create_directories(dir.parent_path(), ec);
    fs::copy(from, staging, fs::copy_options::recursive, ec);
    if (ec) throw InputError(staging.string() + ": cannot write: " + ec.message());
    write_sample_tracers(data, staging);
    if (!conventions.is_null())
      for (const auto& scene : fs::directory_iterator(staging / "golden" / "scenes"))
        if (scene.path().extension() == ".json") adopt_conventions(scene.path(), conventions);
    move_into_place(staging, dir);
  } catch (...) {
    fs::remove_all(staging, ec);
    throw;
  }
  std::cout << "adsx init --course: made " << dir.string()
            << ": the course golden/suite.json (6 cases, points per term, visibility), sample-solution/, "
               "sample-wrong/, autograder/ (Gradescope's setup.sh, run_autograder, make-zip.sh); README.md says what each is\n"
            << "next: cd " << target << " && mkdir class && cp -r sample-solution sample-wrong class/ && adsx grade class/\n";
  return exit_ok;
}

int run_init(const std::string& target, const std::string& conventions_text, bool course) {
  nlohmann::json conventions;  // null: adsx's default conventions
  std::string adopted;         // their name, for the summary
  if (!conventions_text.empty()) {
    conventions = conventions_value(conventions_text, "--conventions");
    strict::Problems problems;
    Conventions c;
    read_conventions(conventions, "", problems, c);
    adopted = c.to_string();
  }
  fs::path dir = fs::absolute(target).lexically_normal();
  if (dir.filename().empty()) dir = dir.parent_path();  // "demo/" or "."
  check_target(dir);
  const std::string data = own_data_dir();
  if (course && !data.empty()) return run_init_course(dir, data, target, conventions);
  if (data.empty() || !fs::is_directory(fs::path(data) / "templates" / "project"))
    throw InputError("adsx init: adsx's project template is not installed beside this program (looked in " +
                     installed_data_dir() + ")");
  const std::string tracer = own_helper("adsx-tracer");
  const fs::path staging = dir.parent_path() / (".tmp-" + std::to_string(::getpid()) + "-" + dir.filename().string());
  std::error_code ec;
  fs::remove_all(staging, ec);
  try {
    fs::create_directories(dir.parent_path(), ec);
    fs::copy(fs::path(data) / "templates" / "project", staging, fs::copy_options::recursive, ec);
    if (ec) throw InputError(staging.string() + ": cannot write: " + ec.message());
    for (const Copied& c : copied) copy_into(fs::path(data) / c.from, staging / c.to);
    if (!conventions.is_null()) {
      for (const Copied& c : copied)
        if (fs::path(c.to).extension() == ".json") adopt_conventions(staging / c.to, conventions);
      // The book's own shaders follow the textbook profile; adsx's follow its default model.
      if (adopted == "textbook")
        copy_into(fs::path(data) / "examples/shaders/chapter7/phong.frag", staging / "shaders/phong.frag");
    }
    fill_in_tracer(staging / "backends" / "my-renderer.json", tracer.empty() ? "/path/to/your/renderer" : tracer);
    move_into_place(staging, dir);
  } catch (...) {
    fs::remove_all(staging, ec);
    throw;
  }
  std::cout << "adsx init: made " << dir.string() << ": 11 scenes (9 of them diagnostic: each shows some of the mistakes adsx names), the suite golden/suite.json, backends/my-renderer.json ("
            << (tracer.empty() ? "name your renderer's command in it" : "runs adsx's example tracer until you name your command")
            << "), backends/my-shaders.json (shaders/*.vert, *.frag)\n";
  if (!adopted.empty())
    std::cout << "every scene adopts the conventions " << conventions.dump() << " (" << adopted
              << (adopted == "textbook" ? "; shaders/phong.frag is the book's chapter-7 shader, which follows them"
                                        : "; shaders/phong.frag follows adsx's default model: make it follow them")
              << "; docs/model.md)\n";
  std::cout << "next: cd " << target << " && adsx suite\n";
  return exit_ok;
}

}  // namespace

void setup_init(CLI::App& app, int& result) {
  auto target = std::make_shared<std::string>();
  auto conventions = std::make_shared<std::string>();
  auto course = std::make_shared<bool>(false);
  auto* sub = app.add_subcommand("init", "Make a conformance project for your renderer in DIR (then: cd DIR && adsx suite)");
  sub->add_option("dir", *target, "The new project's folder (missing or empty)")->required();
  sub->add_option("--conventions", *conventions,
                  "The conventions every scene adopts as its model: a profile (" + convention_profile_names() +
                      ") or catalogue ids, comma-separated (" + convention_ids() + "); docs/model.md");
  sub->add_flag("--course", *course,
                "Make a course to grade a class with instead (adsx grade; Gradescope's bundle included: docs/grading.md)");
  sub->callback([target, conventions, course, &result] { result = run_init(*target, *conventions, *course); });
}

}  // namespace adsx::cli
