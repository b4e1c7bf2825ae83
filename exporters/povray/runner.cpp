// POV-Ray runner and output normaliser (runner.h).

#include "exporters/povray/runner.h"

#include "core/error.h"
#include "core/files.h"
#include "exporters/common/format.h"

#include <stdlib.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace adsx {
namespace {

namespace fs = std::filesystem;

std::string quote_for_log(const std::vector<std::string>& argv) {
  std::string line;
  for (const std::string& a : argv) line += (line.empty() ? "" : " ") + a;
  return line;
}

std::string read_version(const std::string& exe, const std::string& scratch,
                         const ProcessOptions& base) {
  ProcessOptions options = base;
  options.log_path = scratch + "/version.txt";
  options.timeout_seconds = 30.0;  // `--version` takes milliseconds; only a hang hits this
  run_process({exe, "--version"}, options);
  std::ifstream in(options.log_path);
  std::string line, first;
  while (std::getline(in, line)) {
    if (first.empty() && !line.empty()) first = line;
    // The warning about a missing user povray.conf may come first.
    if (line.rfind("POV-Ray", 0) == 0) return line;
  }
  return first;
}

}  // namespace

std::string povray_version(const std::string& executable, const std::string& path_list) {
  const std::string exe = find_executable(executable, path_list);
  if (exe.empty()) return "";
  std::string scratch = (fs::temp_directory_path() / "adsx-povray-version-XXXXXX").string();
  if (!mkdtemp(scratch.data())) return "";
  ProcessOptions process;
  process.working_directory = scratch;
  write_file_atomic(scratch + "/empty.ini", "");
  process.set_env = {{"HOME", scratch}, {"POVINI", scratch + "/empty.ini"}};
  std::string version = read_version(exe, scratch, process);
  std::error_code ec;
  fs::remove_all(scratch, ec);
  return version.rfind("POV-Ray", 0) == 0 ? version : "";
}

std::string povray_log_error(const std::string& log_text) {
  // "File 'scene.pov' line 33: Parse Error: ..."; "Possible Parse Error" is a warning.
  std::istringstream lines(log_text);
  std::string line;
  while (std::getline(lines, line))
    if (line.find("Parse Error:") != std::string::npos &&
        line.find("Possible Parse Error") == std::string::npos)
      return line;
  return "";
}

namespace {

void fail(PovrayRunResult& result, RunOutcome outcome, const std::string& message) {
  result.outcome = outcome;
  result.message = message;
}

// One render; false (with the result filled in) when it did not produce an image.
bool render_term(PovrayTerm term, const std::string& exe, const std::string& scratch,
                 double deadline_seconds, ProcessOptions options, PovrayRunResult& result,
                 Image& image) {
  const std::string name = to_string(term);
  const std::string out = scratch + "/" + name + ".exr";
  std::error_code ignored;
  fs::remove(out, ignored);
  const std::vector<std::string> argv = {exe,
                                         scratch + "/scene.ini",
                                         "+I" + scratch + "/scene.pov",
                                         "+O" + out,
                                         "Declare=ADSX_TERM=" + std::to_string(static_cast<int>(term)),
                                         "-D",
                                         "-P"};
  options.log_path = scratch + "/" + name + ".log";
  // The time limit is for the whole run; 1 ms is the least a render is given.
  options.timeout_seconds =
      deadline_seconds > 0.0 ? std::max(deadline_seconds - result.seconds, 1e-3) : 0.0;
  result.command_lines.push_back(quote_for_log(argv));
  result.log_paths.push_back(options.log_path);
  const ProcessResult p = run_process(argv, options);
  result.seconds += p.seconds;
  const std::string where = " (" + name + " render, log " + options.log_path + ")";
  if (p.timed_out) {
    fail(result, RunOutcome::timeout, "povray timed out after " + format_number(p.seconds) + " s" + where);
    return false;
  }
  if (p.signal != 0 || p.exit_status != 0) {
    fail(result, RunOutcome::crash,
         p.signal != 0 ? "povray killed by signal " + std::to_string(p.signal) + where
                       : "povray exited with status " + std::to_string(p.exit_status) + where);
    return false;
  }
  // POV-Ray 3.7 now and then reports a parse error, renders what it parsed anyway and
  // exits 0 (seen once in CI, under load); the log decides.
  if (const std::string error = povray_log_error(read_text_file(options.log_path)); !error.empty()) {
    fail(result, RunOutcome::crash, "povray exited 0 after an error: " + error + where);
    return false;
  }
  if (!fs::exists(out)) {
    fail(result, RunOutcome::no_output, "povray wrote no image " + out + where);
    return false;
  }
  try {
    image = read_image(out);
  } catch (const InputError& e) {
    fail(result, RunOutcome::bad_output, std::string("unreadable povray output: ") + e.what());
    return false;
  }
  return true;
}

void copy_rgb(const Image& from, Image& to, const std::string& prefix) {
  const int r = from.channel_index("R"), g = from.channel_index("G"), b = from.channel_index("B");
  const int tr = to.channel_index(prefix + "R"), tg = to.channel_index(prefix + "G"),
            tb = to.channel_index(prefix + "B");
  for (int y = 0; y < to.height; ++y)
    for (int x = 0; x < to.width; ++x) {
      to.at(x, y, tr) = from.at(x, y, r);
      to.at(x, y, tg) = from.at(x, y, g);
      to.at(x, y, tb) = from.at(x, y, b);
    }
}

}  // namespace

Image povray_canonical_image(const Image renders[4], int width, int height,
                             const TermSupport& terms) {
  Image out(width, height, canonical_channels());
  const int ta = out.channel_index("A");
  bool have_coverage = false;
  for (int term = 0; term < 4; ++term) {
    const Image& r = renders[term];
    if (r.width == 0) continue;  // a term outside the effect set stays 0
    const std::string name = to_string(static_cast<PovrayTerm>(term));
    if (r.width != width || r.height != height)
      throw ExternalError("povray " + name + " render is " + std::to_string(r.width) + "x" +
                          std::to_string(r.height) + ", expected " + std::to_string(width) +
                          "x" + std::to_string(height));
    for (const char* c : {"R", "G", "B", "A"})
      if (!r.has_channel(c))
        throw ExternalError("povray " + name + " render has no channel " + c);
    const int a = r.channel_index("A");
    if (!have_coverage) {  // the first render's alpha is the coverage
      for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) out.at(x, y, ta) = r.at(x, y, a);
      have_coverage = true;
    } else {
      // Same geometry and samples in every render: the coverage must agree exactly.
      for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x)
          if (r.at(x, y, a) != out.at(x, y, ta))
            throw ExternalError("povray " + name + " render: coverage differs from the " +
                                "first render at pixel (" + std::to_string(x) + ", " +
                                std::to_string(y) + ")");
    }
    copy_rgb(r, out, term == 0 ? "" : name + ".");
  }
  if (!have_coverage) throw ExternalError("povray: no render to take the coverage from");
  // Every stored value is a half read back exactly; unused terms are exact zeros.
  out.from_half.assign(out.channels.size(), true);
  keep_rendered_terms(out, terms);
  return out;
}

PovrayRunResult run_povray(const Scene& scene, const std::string& output_exr,
                           const PovrayRunOptions& options) {
  PovrayRunResult result;
  result.terms = povray_expressibility(scene);
  if (!result.terms.any()) {
    fail(result, RunOutcome::not_expressible, result.terms.first_problem().reason);
    return result;
  }
  const std::string exe = find_executable(options.executable, options.path_list);
  if (exe.empty()) {
    fail(result, RunOutcome::renderer_missing, "'" + options.executable + "' not found on PATH");
    return result;
  }
  if (options.scratch_directory.empty()) throw InputError("povray: no scratch directory given");
  const std::string scratch = fs::absolute(options.scratch_directory).lexically_normal().string();
  std::error_code ec;
  fs::create_directories(scratch, ec);
  if (ec) throw InputError("cannot create scratch directory " + scratch + ": " + ec.message());

  const PovrayFiles files = write_povray(scene, options.writer);
  write_povray_files(files, scratch, "scene");
  write_file_atomic(scratch + "/empty.ini", "");
  ProcessOptions process;
  process.working_directory = scratch;
  process.set_env = {{"HOME", scratch}, {"POVINI", scratch + "/empty.ini"}};
  result.renderer_version = read_version(exe, scratch, process);

  Image renders[4];
  for (int term = 0; term < 4; ++term) {
    if (!files.has_term[term]) continue;
    if (!render_term(static_cast<PovrayTerm>(term), exe, scratch, options.timeout_seconds,
                     process, result, renders[term]))
      return result;
  }
  try {
    result.image = povray_canonical_image(renders, scene.image.width, scene.image.height, files.terms);
  } catch (const ExternalError& e) {
    fail(result, RunOutcome::bad_output, e.what());
    return result;
  }
  if (!output_exr.empty()) write_exr(result.image, output_exr);
  result.message = std::to_string(result.command_lines.size()) + " povray render(s) in " +
                   format_number(std::round(result.seconds * 1000.0) / 1000.0) + " s";
  return result;
}

}  // namespace adsx
