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
#include <thread>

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

// "Persistence of Vision(tm) Ray Tracer Version 3.7.0.10.unofficial (g++ @" in a
// render's log → "POV-Ray 3.7.0.10.unofficial", the line `povray --version` prints;
// "" when the log has no such line.
std::string version_from_log(const std::string& log_text) {
  const std::string banner = "Ray Tracer Version ";
  const std::size_t at = log_text.find(banner);
  if (at == std::string::npos) return "";
  std::istringstream rest(log_text.substr(at + banner.size()));
  std::string version;
  rest >> version;
  return version.empty() ? "" : "POV-Ray " + version;
}

// Every "Trace Time: ... (0.030 seconds)" of a log, in order (one per frame).
std::vector<double> trace_times(const std::string& log_text) {
  std::vector<double> times;
  std::istringstream lines(log_text);
  std::string line;
  while (std::getline(lines, line)) {
    if (line.find("Trace Time:") == std::string::npos) continue;
    const std::size_t open = line.rfind('(');
    double seconds = -1.0;
    if (open != std::string::npos) std::istringstream(line.substr(open + 1)) >> seconds;
    times.push_back(seconds);
  }
  return times;
}

// " (diffuse render, frame 3 of 4, log <path>)".
std::string frame_place(const std::vector<PovrayTerm>& terms, int k, int n, const std::string& log) {
  return std::string(" (") + to_string(terms[k]) + " render, frame " + std::to_string(k + 1) +
         " of " + std::to_string(n) + ", log " + log + ")";
}

// What POV-Ray 3.7 logs when its render thread did not start in time (render_frames).
constexpr const char* worker_startup_timeout = "Timed out waiting for worker thread startup";

// One POV-Ray process of a run: frames first … last (0-based) of the scene's terms.
struct FrameGroup {
  int first = 0, last = 0;
  std::vector<std::string> argv;
  ProcessOptions options;
  ProcessResult process;
  std::string log;
};

// The outcome of one group: true when it ended well and wrote all its frames, else the
// result holds the outcome and names the first frame it did not write.
template <class FrameFile>
bool frames_written(const FrameGroup& run, const std::vector<PovrayTerm>& terms, int n,
                    const FrameFile& frame_file, PovrayRunResult& result) {
  int missing = run.first;  // the first frame of the group without an image
  while (missing <= run.last && fs::exists(frame_file(missing))) ++missing;
  const ProcessResult& p = run.process;
  const std::string where = frame_place(terms, std::min(missing, run.last), n, run.options.log_path) + p.strays_note();
  if (p.timed_out) {
    fail(result, RunOutcome::timeout, "povray timed out after " + format_number(p.seconds) + " s" + where);
    return false;
  }
  if (p.signal != 0 || p.exit_status != 0) {
    fail(result, RunOutcome::crash,
         (p.signal != 0 ? "povray killed by signal " + std::to_string(p.signal)
                        : "povray exited with status " + std::to_string(p.exit_status)) +
             where);
    return false;
  }
  // POV-Ray 3.7 now and then reports a parse error, renders what it parsed anyway and
  // exits 0 (seen once in CI, under load); the log decides.
  if (const std::string error = povray_log_error(run.log); !error.empty()) {
    fail(result, RunOutcome::crash, "povray exited 0 after an error: " + error + where);
    return false;
  }
  if (missing <= run.last) {
    fail(result, RunOutcome::no_output, "povray wrote no image " + frame_file(missing) + where);
    return false;
  }
  return true;
}

// The scene's terms as frames (the .pov's ADSX_TERM_BY_FRAME): frame k (from 1) renders
// terms[k − 1] into render<k>.exr, and a single term is a plain render into render.exr.
// The frames are split into `processes` contiguous groups, each one POV-Ray process
// (+KFI1 +KFFn with the subset +SFa +EFb), run side by side: POV-Ray spends most of a
// frame (about 0.25 s) waiting on its own polling, not computing, so processes side by
// side finish in little more than the time of one. A frame's output is byte-identical
// to the term rendered alone. False (with the result filled in) when a frame did not
// produce an image; the message names the first such frame and its log.
bool render_frames(const std::vector<PovrayTerm>& terms, const std::string& exe,
                   const std::string& scratch, double timeout_seconds, int processes,
                   const ProcessOptions& base, PovrayRunResult& result, Image renders[4]) {
  const int n = static_cast<int>(terms.size());
  const std::string stem = scratch + "/render";
  auto frame_file = [&](int k) {
    return n == 1 ? stem + ".exr" : stem + std::to_string(k + 1) + ".exr";
  };
  std::error_code ignored;
  for (int k = 0; k < n; ++k) fs::remove(frame_file(k), ignored);

  const int groups = std::clamp(processes, 1, n);
  std::vector<FrameGroup> runs(groups);
  for (int g = 0; g < groups; ++g) {
    FrameGroup& run = runs[g];
    run.first = g * n / groups;
    run.last = (g + 1) * n / groups - 1;
    run.argv = {exe, scratch + "/scene.ini", "+I" + scratch + "/scene.pov", "+O" + stem + ".exr"};
    if (n == 1) {
      run.argv.push_back("Declare=ADSX_TERM=" + std::to_string(static_cast<int>(terms[0])));
    } else {
      run.argv.insert(run.argv.end(), {"Declare=ADSX_TERM_BY_FRAME=1", "+KFI1",
                                       "+KFF" + std::to_string(n), "+SF" + std::to_string(run.first + 1),
                                       "+EF" + std::to_string(run.last + 1)});
    }
    run.argv.insert(run.argv.end(), {"-D", "-P"});
    run.options = base;
    run.options.log_path =
        scratch + (groups == 1 ? "/render.log" : "/render-" + std::to_string(g + 1) + ".log");
    run.options.timeout_seconds = timeout_seconds;
    result.command_lines.push_back(quote_for_log(run.argv));
    result.log_paths.push_back(run.options.log_path);
  }
  {
    std::vector<std::thread> threads;
    for (FrameGroup& run : runs)
      threads.emplace_back([&run] { run.process = run_process(run.argv, run.options); });
    for (std::thread& t : threads) t.join();
  }
  for (FrameGroup& run : runs) {
    run.log = read_text_file(run.options.log_path);
    // POV-Ray 3.7 gives up when its render thread has not started within its own
    // limit, which a loaded machine can exceed: "Timed out waiting for worker thread
    // startup", exit 1, nothing rendered. That is its start-up, not the scene: run the
    // group again, up to twice, within the same time limit.
    for (int retry = 0; retry < 2 && !run.process.succeeded() && !run.process.timed_out &&
                        run.log.find(worker_startup_timeout) != std::string::npos;
         ++retry) {
      run.options.timeout_seconds =
          timeout_seconds > 0.0 ? std::max(timeout_seconds - run.process.seconds, 1e-3) : 0.0;
      const double before = run.process.seconds;
      run.process = run_process(run.argv, run.options);
      run.process.seconds += before;
      run.log = read_text_file(run.options.log_path);
    }
    result.seconds = std::max(result.seconds, run.process.seconds);
    if (result.renderer_version.empty()) result.renderer_version = version_from_log(run.log);
    const std::vector<double> times = trace_times(run.log);
    for (int k = run.first; k <= run.last && k - run.first < static_cast<int>(times.size()); ++k)
      result.trace_seconds.emplace_back(to_string(terms[k]), times[k - run.first]);
  }
  for (const FrameGroup& run : runs)
    if (!frames_written(run, terms, n, frame_file, result)) return false;
  for (int k = 0; k < n; ++k) {
    try {
      renders[static_cast<int>(terms[k])] = read_image(frame_file(k));
    } catch (const InputError& e) {
      const FrameGroup& run = runs[k * groups / n];
      fail(result, RunOutcome::bad_output, std::string("unreadable povray output: ") + e.what() +
                                               frame_place(terms, k, n, run.options.log_path));
      return false;
    }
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

  std::vector<PovrayTerm> terms;
  for (int term = 0; term < 4; ++term)
    if (files.has_term[term]) terms.push_back(static_cast<PovrayTerm>(term));
  Image renders[4];
  const bool rendered = render_frames(terms, exe, scratch, options.timeout_seconds,
                                      options.processes, process, result, renders);
  // The render's log names the version; `povray --version` only when it does not.
  if (result.renderer_version.empty()) result.renderer_version = read_version(exe, scratch, process);
  if (!rendered) return result;
  try {
    result.image = povray_canonical_image(renders, scene.image.width, scene.image.height, files.terms);
  } catch (const ExternalError& e) {
    fail(result, RunOutcome::bad_output, e.what());
    return result;
  }
  if (!output_exr.empty()) write_exr(result.image, output_exr);
  result.message = std::to_string(terms.size()) + " povray frame(s) in " +
                   format_number(std::round(result.seconds * 1000.0) / 1000.0) + " s";
  return result;
}

}  // namespace adsx
