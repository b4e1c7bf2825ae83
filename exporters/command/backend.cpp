// A user's renderer as a backend (backend.h).

#include "exporters/command/backend.h"

#include "exporters/command/sandbox.h"

#include "core/error.h"
#include "core/files.h"
#include "core/own_files.h"
#include "exporters/common/format.h"
#include "exporters/common/mesh_obj.h"
#include "image/image.h"
#include "image/non_finite.h"
#include "json/strict.h"
#include "scene/write.h"

#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace adsx {

namespace {

// How a program that failed ended, in words its author knows: "killed by signal 11
// (SIGSEGV, Segmentation fault)". Inside bubblewrap the program's signal reaches adsx as
// bwrap's exit status 128 + the signal, so there such a status is read as the signal too.
std::string how_it_ended(const ProcessResult& p, bool sandboxed) {
  const bool via_bwrap = p.signal == 0 && sandboxed && p.exit_status > 128 && p.exit_status <= 128 + 64;
  const int sig = via_bwrap ? p.exit_status - 128 : p.signal;
  if (sig == 0) return "exited with status " + std::to_string(p.exit_status);
  std::string why;  // what the parenthesis says
  if (const char *abbrev = sigabbrev_np(sig), *description = sigdescr_np(sig); abbrev && description)
    why = std::string("SIG") + abbrev + ", " + description;
  if (via_bwrap) why += (why.empty() ? "" : "; ") + std::string("the sandbox exited 128 + ") + std::to_string(sig);
  return "killed by signal " + std::to_string(sig) + (why.empty() ? "" : " (" + why + ")");
}

namespace fs = std::filesystem;

// The renders of one scene: the scene itself, then each isolated term.
struct TermRun {
  Component term;  // combined: the scene as it is
  Scene scene;
};

// The refusal of docs/own-renderer.md ("Saying a scene is not expressible"): the first
// line of the log that starts with `adsx: not expressible:`; its rest (trimmed, at most
// 200 characters) is the reason. False when no line says so.
constexpr const char* refusal_prefix = "adsx: not expressible:";

bool refusal(const std::string& log_path, std::string& reason) {
  std::ifstream in(log_path);
  const std::size_t n = std::char_traits<char>::length(refusal_prefix);
  for (std::string line; std::getline(in, line);) {
    if (line.compare(0, n, refusal_prefix) != 0) continue;
    std::size_t b = n, e = line.size();
    while (b < e && std::isspace(static_cast<unsigned char>(line[b]))) ++b;
    while (e > b && std::isspace(static_cast<unsigned char>(line[e - 1]))) --e;
    reason = line.substr(b, e - b);
    if (reason.size() > 200) reason = reason.substr(0, 200) + "...";
    if (reason.empty()) reason = "(it gave no reason)";
    return true;
  }
  return false;
}

std::string replace_all(std::string text, const std::string& from, const std::string& to) {
  for (std::size_t at = text.find(from); at != std::string::npos; at = text.find(from, at + to.size()))
    text.replace(at, from.size(), to);
  return text;
}

const char* extension(const std::string& output) {
  return output == "tiff" ? "tif" : output.c_str();
}

class CommandBackend final : public Backend {
 public:
  CommandBackend(CommandSpec spec, const BackendSettings& settings) : Backend(settings), spec_(std::move(spec)) {
    if (!settings.mode.empty()) throw InputError(spec_.name + ": a backend file has no modes");
    if (!settings.fault.empty()) throw InputError(spec_.name + ": a backend file has no faults");
    refuse_shaders(settings, spec_.name);
    // adsx grade: a combined-only renderer is run once more per term, so each is graded.
    if (settings.isolate_terms && !spec_.canonical_terms) spec_.isolate_terms = true;
    if (sandboxed()) find_bwrap();  // missing: an error now, never a run without it
  }

  std::string name() const override { return spec_.name; }
  std::string renderer_name() const override {
    return "outside renderer (backend file " + fs::path(spec_.file).filename().string() + ")";
  }
  bool renders_tessellated() const override { return spec_.obj_input; }
  Scene reference_scene(const Scene& scene) const override {
    return spec_.obj_input ? tessellated_scene(scene, spec_.tessellation) : scene;
  }
  std::vector<AccuracyVariant> accuracy_variants(const Scene&) const override { return {}; }

  // What it is: the backend file's and the program's contents, hashed.
  std::string version() const override {
    const std::string program = spec_.command.empty() ? "" : spec_.command.front();
    std::string v = spec_.name + ": backend file " + strict::fnv1a_hex(read_text_file(spec_.file));
    if (fs::is_regular_file(program)) v += ", " + fs::path(program).filename().string() + " " + strict::fnv1a_hex(read_text_file(program));
    return v;
  }

  TermSupport expressibility(const Scene&) const override {
    TermSupport t;
    if (!spec_.isolate_terms && !spec_.canonical_terms) {
      const Expressibility x = Expressibility::not_expressible(
          "the renderer writes its combined image only (\"isolate_terms\": true renders each term)");
      t[Component::ambient] = t[Component::diffuse] = t[Component::specular] = x;
    }
    return t;
  }

  std::vector<std::string> export_scene(const Scene& scene, const std::string& dir) const override {
    const std::string base = (fs::absolute(dir) / scene.name).string();
    std::vector<std::string> written = {base + ".json"};
    write_file_atomic(written[0], write_scene_json(scene));
    if (spec_.obj_input) {
      written.push_back(base + ".obj");
      write_file_atomic(written[1], write_mesh_obj(reference_scene(scene), {}, "in world space").text);
    }
    std::string line;
    for (const std::string& a : argv(scene, written[0], spec_.obj_input ? written[1] : "", base + "." + extension(spec_.output)))
      line += (line.empty() ? "" : " ") + a;
    written.push_back(base + ".command.txt");
    write_file_atomic(written.back(), line + "\n");
    return written;
  }

  std::vector<BackendRun> render(const std::vector<Scene>& scenes, const std::string& work_dir_arg) const override {
    // The renderer runs in a scratch directory: the paths it is given must not depend on our cwd.
    const std::string work_dir = fs::absolute(work_dir_arg).string();
    std::vector<BackendRun> runs;
    for (std::size_t i = 0; i < scenes.size(); ++i)
      runs.push_back(render_scene(scenes[i], scenes.size() == 1 ? work_dir : work_dir + "/" + std::to_string(i)));
    return runs;
  }

 private:
  std::vector<std::string> argv(const Scene& scene, const std::string& scene_path, const std::string& mesh_path,
                                const std::string& out_path) const {
    std::vector<std::string> out;
    for (std::string a : spec_.command) {
      a = replace_all(a, "{scene}", scene_path);
      a = replace_all(a, "{mesh}", mesh_path);
      a = replace_all(a, "{out}", out_path);
      a = replace_all(a, "{width}", std::to_string(scene.image.width));
      a = replace_all(a, "{height}", std::to_string(scene.image.height));
      a = replace_all(a, "{name}", scene.name);
      out.push_back(a);
    }
    return out;
  }

  // What one run of the command gave: an image, a refusal (the scene is not
  // expressible for it, with its reason) or a failure (the result says which).
  enum class Ran { image, refused, failed };
  BackendRun render_scene(const Scene& scene, const std::string& dir) const;
  Ran run_once(const TermRun& run, const std::string& dir, BackendRun& result, Image& image,
               std::string& refused_because, int& strays) const;
  Image canonical(const Scene& scene, const std::vector<TermRun>& plan, const std::vector<Image>& images,
                  const std::vector<bool>& drawn, BackendRun& result) const;

  bool sandboxed() const { return spec_.sandbox || settings().sandbox; }
  std::vector<std::string> in_sandbox(const std::vector<std::string>& args, const std::string& dir) const;

  CommandSpec spec_;
};

// The view of a sandboxed run: its scratch directory; the backend file's and the
// program's folders; hidden, the folders adsx was told of, the goldens of the suite the
// backend file lies in, and the folder of adsx's output (the scratch's parents).
std::vector<std::string> CommandBackend::in_sandbox(const std::vector<std::string>& args, const std::string& dir) const {
  const std::string folder = fs::path(spec_.file).parent_path().string();
  return sandboxed_command(
      args, renderer_view(dir, {folder, fs::path(args.front()).parent_path().string()}, folder, settings().sandbox_hidden));
}

void fail(BackendRun& r, RunOutcome outcome, const std::string& message) {
  r.outcome = outcome;
  r.message = message;
}

// One run of the command on one scene (copy) in `dir`: its image; or its refusal, with
// the reason it printed; or a failure, the result filled in.
CommandBackend::Ran CommandBackend::run_once(const TermRun& run, const std::string& dir, BackendRun& result,
                                             Image& image, std::string& refused_because, int& strays) const {
  fs::create_directories(dir);
  const std::string scene_path = dir + "/scene.json", mesh_path = dir + "/mesh.obj";
  const std::string out = dir + "/out." + extension(spec_.output), log = dir + "/log.txt";
  std::error_code gone;
  fs::remove(out, gone);  // a stale image of an earlier run must not pass for this one's
  write_file_atomic(scene_path, write_scene_json(run.scene));
  if (spec_.obj_input) write_file_atomic(mesh_path, write_mesh_obj(reference_scene(run.scene), {}, "in world space").text);
  std::vector<std::string> args = argv(run.scene, scene_path, spec_.obj_input ? mesh_path : "", out);
  const std::string program = args.front();
  args.front() = find_executable(program, sandboxed() ? sandbox_path_list() : settings().path_list);
  const std::string what = spec_.name + (run.term == Component::combined ? "" : std::string(" (") + component_name(run.term) + " alone)");
  if (args.front().empty()) {
    fail(result, RunOutcome::renderer_missing, what + ": '" + program + "' is not an executable file");
    return Ran::failed;
  }
  ProcessOptions process;
  process.working_directory = dir;
  process.log_path = log;
  process.timeout_seconds = settings().timeout_seconds > 0.0 ? settings().timeout_seconds : spec_.timeout_seconds;
  process.limits = spec_.limits;
  std::string line;
  for (const std::string& a : args) line += (line.empty() ? "" : " ") + a;
  result.command_lines.push_back(line);
  result.log_paths.push_back(log);
  const ProcessResult p = run_process(sandboxed() ? in_sandbox(args, dir) : args, process);
  result.seconds += p.seconds;
  strays += p.strays_killed;
  const std::string tail = last_log_line(log);
  const std::string where = " (log " + log + (tail.empty() ? "" : ": " + tail) + ")" + p.strays_note();
  if (!p.limit.empty()) {
    fail(result, RunOutcome::limit, what + " " + p.limit + where);
    return Ran::failed;
  }
  if (p.timed_out) {
    fail(result, RunOutcome::timeout, what + " timed out after " + format_number(process.timeout_seconds) + " s" + where);
    return Ran::failed;
  }
  // A refusal counts whatever the exit status (a signal after it too): the program has
  // said it cannot draw this scene, so its image, if any, is not looked at.
  if (refusal(log, refused_because)) return Ran::refused;
  if (p.signal != 0 || p.exit_status != 0) {
    fail(result, RunOutcome::crash, what + " " + how_it_ended(p, sandboxed()) + where);
    return Ran::failed;
  }
  std::error_code ec;
  if (fs::is_symlink(out, ec)) {  // it would make adsx read a file of its choosing
    fail(result, RunOutcome::bad_output, what + ": " + out + " is a symbolic link, not an image");
    return Ran::failed;
  }
  if (!fs::exists(out)) {
    fail(result, RunOutcome::no_output, what + " wrote no " + out + where);
    return Ran::failed;
  }
  if (fs::file_size(out, ec) == 0) {
    fail(result, RunOutcome::bad_output, what + " wrote an empty " + out);
    return Ran::failed;
  }
  try {
    bool stored_8bit = false;
    image = read_any_image(out, &stored_8bit);
    if (spec_.output == "png" && !stored_8bit) throw InputError(out + ": not an 8-bit image (the backend file says png)");
    if (image.width != run.scene.image.width || image.height != run.scene.image.height)
      throw InputError(out + ": " + std::to_string(image.width) + "x" + std::to_string(image.height) + ", the scene is " +
                       std::to_string(run.scene.image.width) + "x" + std::to_string(run.scene.image.height));
    if (const NonFinite bad = find_non_finite(image, image.channels); bad.any())
      throw InputError(out + ": " + bad.describe());
  } catch (const std::exception& e) {
    fail(result, RunOutcome::bad_output, what + ": " + e.what());
    return Ran::failed;
  }
  return Ran::image;
}

// The plan: the scene, then (isolate_terms) each term of its effect set alone.
std::vector<TermRun> term_plan(const Scene& scene, bool isolate) {
  std::vector<TermRun> plan = {{Component::combined, scene}};
  if (!isolate) return plan;
  const bool on[3] = {scene.effects.ambient, scene.effects.diffuse, scene.effects.specular};
  const Component terms[3] = {Component::ambient, Component::diffuse, Component::specular};
  for (int k = 0; k < 3; ++k)
    if (on[k]) plan.push_back({terms[k], isolated_term_scene(scene, terms[k])});
  return plan;
}

// What a refused run leaves out: the scene as it is (combined) is its combined term, and
// for a renderer that writes the canonical channels itself every term; an isolated run
// its term.
std::vector<Component> refused_components(const TermRun& run, bool canonical_terms) {
  if (run.term != Component::combined) return {run.term};
  if (canonical_terms) return {Component::ambient, Component::diffuse, Component::specular, Component::combined};
  return {Component::combined};
}

BackendRun CommandBackend::render_scene(const Scene& scene, const std::string& dir) const {
  BackendRun result;
  if (!refuse_if_inexpressible(expressibility(scene), result)) return result;
  result.renderer_version = version();
  const std::vector<TermRun> plan = term_plan(scene, spec_.isolate_terms);
  std::vector<Image> images(plan.size());
  std::vector<bool> drawn(plan.size(), false);
  std::string first_refusal;  // the reason of the first run refused
  int strays = 0;             // processes its runs left behind, killed
  for (std::size_t k = 0; k < plan.size(); ++k) {
    std::string because;
    const Ran ran = run_once(plan[k], plan.size() == 1 ? dir : dir + "/" + component_name(plan[k].term), result,
                             images[k], because, strays);
    if (ran == Ran::failed) return result;
    drawn[k] = ran == Ran::image;
    if (ran != Ran::refused) continue;
    const std::string what = spec_.name + (plan[k].term == Component::combined
                                               ? ""
                                               : std::string(" (") + component_name(plan[k].term) + " alone)");
    if (first_refusal.empty()) first_refusal = because;
    for (Component c : refused_components(plan[k], spec_.canonical_terms))
      result.terms[c] = Expressibility::not_expressible(what + " says: " + because);
  }
  // Every run refused, or those left draw no term: the scene is not expressible for it,
  // as for a built-in backend, whose message is the reason alone (callers name the
  // backend).
  if (std::find(drawn.begin(), drawn.end(), true) == drawn.end() || !result.terms.any()) {
    result.outcome = RunOutcome::not_expressible;
    result.message = first_refusal;
    return result;
  }
  try {
    result.image = canonical(scene, plan, images, drawn, result);
  } catch (const InputError& e) {
    fail(result, RunOutcome::bad_output, e.what());
    return result;
  }
  result.message = std::to_string(plan.size()) + " run(s) of " + spec_.name + " in " +
                   format_number(std::round(result.seconds * 1000.0) / 1000.0) + " s";
  if (strays > 0) result.message += " (" + std::to_string(strays) + " stray process(es) killed after it)";
  return result;
}

// Copies channels named `from` of `image` into the canonical channels `to`.
void copy_channels(const Image& image, const std::vector<std::string>& from, Image& out,
                   const std::vector<std::string>& to, const std::string& what) {
  for (std::size_t k = 0; k < from.size(); ++k) {
    const int c = image.channel_index(from[k]);
    if (c < 0) throw InputError(what + ": no channel " + from[k]);
    const int t = out.channel_index(to[k]);
    for (int y = 0; y < out.height; ++y)
      for (int x = 0; x < out.width; ++x) out.at(x, y, t) = image.at(x, y, c);
  }
}

Image CommandBackend::canonical(const Scene& scene, const std::vector<TermRun>& plan, const std::vector<Image>& images,
                                const std::vector<bool>& drawn, BackendRun& result) const {
  // The coverage comes from the scene as it is, or, when the renderer refused it, from
  // the first term it drew (the geometry is the same in every run).
  std::size_t first = 0;
  while (!drawn[first]) ++first;
  const Image& combined = images[first];
  Image out(scene.image.width, scene.image.height, canonical_channels());
  if (spec_.canonical_terms) {
    for (Component c : all_components()) {
      const std::vector<std::string>& names = component_channels(c);
      if (combined.has_channel(names.front())) copy_channels(combined, names, out, names, spec_.name);
      else if (c != Component::combined)
        result.terms[c] = Expressibility::not_expressible("the renderer's EXR has no " + names.front() + " channel");
    }
  } else {
    if (drawn[0]) copy_channels(combined, {"R", "G", "B"}, out, component_channels(Component::combined), spec_.name);
    if (combined.has_channel("A")) copy_channels(combined, {"A"}, out, {"A"}, spec_.name);
    for (std::size_t k = 1; k < plan.size(); ++k)
      if (drawn[k])
        copy_channels(images[k], {"R", "G", "B"}, out, component_channels(plan[k].term),
                    spec_.name + " (" + component_name(plan[k].term) + " alone)");
  }
  if (!combined.has_channel("A"))
    result.terms[Component::coverage] =
        Expressibility::not_expressible("the renderer's image has no alpha: coverage and edges are not judged");
  if (spec_.output == "png") out.quantisation = spec_.srgb ? "srgb8" : "linear8";
  keep_rendered_terms(out, result.terms);
  if (!result.terms.renders(Component::coverage)) {  // keep_rendered_terms keeps A: drop it
    std::vector<std::string> names;
    for (const std::string& n : out.channels)
      if (n != "A") names.push_back(n);
    Image without(out.width, out.height, names);
    for (int y = 0; y < out.height; ++y)
      for (int x = 0; x < out.width; ++x)
        for (std::size_t k = 0; k < names.size(); ++k)
          without.at(x, y, static_cast<int>(k)) = out.at(x, y, out.channel_index(names[k]));
    without.quantisation = out.quantisation;
    return without;
  }
  return out;
}

}  // namespace

Scene isolated_term_scene(const Scene& scene, Component term) {
  Scene s = scene;
  const Rgb zero(0.0);
  if (term != Component::ambient) {
    s.global_ambient = zero;
    for (Light& l : s.lights) l.ambient = zero;
  }
  for (Light& l : s.lights) {
    if (term != Component::diffuse) l.diffuse = zero;
    if (term != Component::specular) l.specular = zero;
  }
  s.effects = derive_effects(s);
  return s;
}

std::unique_ptr<Backend> make_command_backend(const CommandSpec& spec, const BackendSettings& settings) {
  return std::make_unique<CommandBackend>(spec, settings);
}

}  // namespace adsx
