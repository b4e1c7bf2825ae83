// One submission: copied, built, run on every graded case, scored (grade.h).

#include "grade/grade.h"

#include "backends/registry.h"
#include "core/error.h"
#include "core/stopwatch.h"
#include "exporters/command/backend_file.h"
#include "exporters/command/sandbox.h"
#include "exporters/common/format.h"
#include "exporters/common/process.h"
#include "image/image.h"
#include "json/strict.h"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <sstream>

namespace adsx {

namespace fs = std::filesystem;

namespace {

// A submission is source and a few files; a folder beyond this is not one (and must
// not fill the disk with copies).
constexpr std::uintmax_t max_submission_bytes = std::uintmax_t{256} << 20;

// Copies `from` to `to` (emptied first), symbolic links as links; "" or why not.
std::string copy_submission(const std::string& from, const std::string& to) {
  std::error_code ec;
  std::uintmax_t bytes = 0;
  for (auto it = fs::recursive_directory_iterator(from, fs::directory_options::none, ec);
       !ec && it != fs::recursive_directory_iterator(); it.increment(ec))
    if (it->is_regular_file(ec) && !it->is_symlink(ec)) bytes += it->file_size(ec);
  if (ec) return "cannot read the submission's folder: " + ec.message();
  if (bytes > max_submission_bytes)
    return "the submission holds " + format_bytes(bytes) + ", more than " + format_bytes(max_submission_bytes);
  fs::remove_all(to, ec);
  fs::create_directories(to, ec);
  fs::copy(from, to, fs::copy_options::recursive | fs::copy_options::copy_symlinks, ec);
  return ec ? "cannot copy the submission: " + ec.message() : "";
}

// The last `n` non-empty lines of a log, for a student to read.
std::string log_tail(const std::string& path, std::size_t n) {
  std::istringstream in(read_text_file(path));
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);)
    if (!line.empty()) lines.push_back(line);
  std::string tail;
  for (std::size_t i = lines.size() > n ? lines.size() - n : 0; i < lines.size(); ++i) tail += lines[i] + "\n";
  return tail;
}

// The line of a build's output a student should read first: the first that says
// "error" (a compiler's), else the last one.
std::string first_error_line(const std::string& log) {
  std::istringstream in(read_text_file(log));
  for (std::string line; std::getline(in, line);)
    if (line.find("error") != std::string::npos || line.find("Error") != std::string::npos)
      return line.size() > 200 ? line.substr(0, 200) : line;
  return last_log_line(log);
}

// Runs the course's build command in the submission's copy; "" or why it failed.
std::string build(const Course& course, const std::string& work, const std::string& log, bool sandbox) {
  std::vector<std::string> argv = course.build_command;
  const bool relative = argv[0].find('/') != std::string::npos;
  argv[0] = relative ? (fs::path(work) / argv[0]).lexically_normal().string()
                     : find_executable(argv[0], sandbox ? sandbox_path_list() : "");
  if (argv[0].empty() || !fs::exists(argv[0]))
    return "the build command's program " + course.build_command[0] + " is not there";
  if (sandbox) argv = sandboxed_command(argv, SandboxView{work, {}, adsx_own_files()});
  ProcessOptions options;
  options.working_directory = work;
  options.log_path = log;
  options.timeout_seconds = course.build_timeout_seconds;
  options.limits = default_command_limits();
  const ProcessResult r = run_process(argv, options);
  if (r.succeeded()) return "";
  std::string what = "the build (" + course.build_command[0] + ") ";
  if (r.timed_out) return what + "timed out after " + format_number(course.build_timeout_seconds) + " s";
  if (!r.limit.empty()) return what + r.limit;
  if (r.signal) return what + "was killed by signal " + std::to_string(r.signal);
  return what + "exited with status " + std::to_string(r.exit_status) + ": " + first_error_line(log);
}

// The backend file a shaders course writes into the submission's copy.
std::string write_shaders_backend(const Course& course, const std::string& work) {
  nlohmann::json file = {{"adsx_backend", 1}, {"name", "submission"}, {"backend", "opengl"}};
  file["shaders"]["fragment"] = course.fragment_shader;
  if (!course.vertex_shader.empty()) file["shaders"]["vertex"] = course.vertex_shader;
  const std::string path = (fs::path(work) / ".adsx-backend.json").string();
  write_file_atomic(path, file.dump(2) + "\n");
  return path;
}

// What the submission must hold and does not ("" when it holds it).
std::string missing_files(const Course& course, const std::string& work) {
  std::vector<std::string> needed;
  if (course.shaders) {
    if (!course.vertex_shader.empty()) needed.push_back(course.vertex_shader);
    needed.push_back(course.fragment_shader);
  } else {
    needed.push_back(course.backend_file);
  }
  std::string missing;
  for (const std::string& f : needed)
    if (!fs::is_regular_file(fs::path(work) / f)) missing += (missing.empty() ? "" : ", ") + f;
  return missing.empty() ? "" : "the submission holds no " + missing + " (the course asks for it at the top of the folder)";
}

// "" when every file the backend file names lies in the submission's copy (or is a
// system program named bare, as "python3"); else which does not. adsx itself reads a
// shader, outside any sandbox: a submission naming adsx's own would pass as its own.
std::string outside_files(const std::string& file, const std::string& work) {
  const CommandSpec spec = read_backend_file(file, [](const std::string&) { return false; });
  const std::string root = fs::weakly_canonical(work).string() + "/";
  auto inside = [&](const std::string& p) { return fs::weakly_canonical(p).string().rfind(root, 0) == 0; };
  std::vector<std::string> named = {spec.vertex_shader, spec.fragment_shader, spec.page};
  if (!spec.command.empty() && spec.command[0].find('/') != std::string::npos) {  // bare: a system program
    const std::string folder = fs::path(spec.command[0]).parent_path().string();
    std::istringstream system(sandbox_path_list());
    bool on_path = false;
    for (std::string dir; std::getline(system, dir, ':');) on_path = on_path || dir == folder;
    if (!on_path) named.push_back(spec.command[0]);
  }
  for (const std::string& p : named)
    if (!p.empty() && !inside(p)) return p;
  return "";
}

// The graded cases with the submission as their one backend.
std::vector<SuiteCase> submission_cases(const std::vector<SuiteCase>& cases, const Backend& backend,
                                        const std::string& file) {
  std::vector<SuiteCase> out = cases;
  for (SuiteCase& c : out) {
    BackendCase b;
    b.backend = backend.spec();
    b.file = file;
    b.tolerance_name = c.grading.tolerance_name;
    b.tolerances = c.grading.tolerances;
    c.backends = {b};
  }
  return out;
}

// The combined component's report images, relative to `dir`.
CaseImages case_images(const UnitResult& unit, const std::string& dir) {
  CaseImages images;
  if (!unit.record) return images;
  auto rel = [&](const std::string& p) { return p.empty() ? p : fs::path(p).lexically_relative(dir).string(); };
  for (const ComponentImages& i : unit.record->images)
    if (i.component == Component::combined) images = {rel(i.a_png), rel(i.b_png), rel(i.diff_png), i.diff_scale, ""};
  for (const ComponentImages& i : unit.record->diagnosis_images)
    if (i.component == Component::combined) images.named_mistake = rel(i.a_png);
  return images;
}

// Messages name files as the student knows them: relative to their folder (the copy) or
// to their results' folder, not by adsx's absolute paths.
std::string student_paths(std::string text, const std::string& work, const std::string& dir) {
  for (const std::string& prefix : {work + "/", dir + "/"})
    for (std::size_t at = text.find(prefix); at != std::string::npos; at = text.find(prefix, at))
      text.erase(at, prefix.size());
  return text;
}

void use_student_paths(SubmissionResult& r, const std::string& work, const std::string& dir) {
  r.message = student_paths(r.message, work, dir);
  for (CaseScore& s : r.cases) {
    s.message = student_paths(s.message, work, dir);
    for (TermScore& t : s.terms) t.reason = student_paths(t.reason, work, dir);
  }
}

}  // namespace

// A fingerprint of the course file and every file of the submission (names, sizes,
// times): --resume keeps a submission's grade only while both are unchanged.
std::string submission_fingerprint(const SuiteFile& suite, const std::string& folder) {
  std::ostringstream list;
  list << strict::fnv1a_hex(read_text_file(suite.path)) << "\n";
  std::error_code ec;
  std::vector<std::string> entries;
  for (auto it = fs::recursive_directory_iterator(folder, ec); !ec && it != fs::recursive_directory_iterator();
       it.increment(ec)) {
    std::error_code e;
    const auto size = it->is_regular_file(e) ? it->file_size(e) : 0;
    const auto time = fs::last_write_time(it->path(), e).time_since_epoch().count();
    entries.push_back(fs::relative(it->path(), folder, e).string() + " " + std::to_string(size) + " " +
                      std::to_string(time));
  }
  std::sort(entries.begin(), entries.end());
  for (const std::string& e : entries) list << e << "\n";
  return strict::fnv1a_hex(list.str());
}

SubmissionResult grade_submission(const SuiteFile& suite, const std::vector<SuiteCase>& cases, const std::string& id,
                                  const std::string& folder, const GradeOptions& options,
                                  const std::shared_ptr<ReferenceCache>& references) {
  const Clock::time_point start = Clock::now();
  const Course& course = suite.course;
  SubmissionResult result;
  result.id = id;
  for (const SuiteCase& c : cases) result.max_points += c.grading.points.max();
  const std::string dir = (fs::path(options.out_dir) / "submissions" / id).string();
  const std::string work = (fs::path(options.out_dir) / "work" / id).string();
  auto ended = [&](SubmissionOutcome outcome, const std::string& message) {
    result.outcome = outcome;
    result.message = message;
    result.seconds = seconds_since(start);
    use_student_paths(result, work, dir);
    return result;
  };
  try {
    std::error_code ec;
    fs::remove_all(dir, ec);
    fs::create_directories(dir);
    if (std::string why = copy_submission(folder, work); !why.empty()) return ended(SubmissionOutcome::no_submission, why);
    if (std::string why = missing_files(course, work); !why.empty()) return ended(SubmissionOutcome::no_submission, why);
    if (!course.build_command.empty()) {
      const std::string log = dir + "/build.log";
      const Clock::time_point build_start = Clock::now();
      const std::string why = build(course, work, log, options.sandbox);
      result.build_seconds = seconds_since(build_start);
      if (!why.empty()) {
        result.build_log_tail = log_tail(log, 30);
        return ended(SubmissionOutcome::build_failed, why);
      }
    }
    const std::string file = course.shaders ? write_shaders_backend(course, work)
                                            : (fs::path(work) / course.backend_file).string();
    BackendSettings settings;
    settings.sandbox = options.sandbox;
    settings.sandbox_hidden = options.hidden;
    settings.isolate_terms = course.isolate_terms;
    settings.timeout_seconds = course.case_timeout_seconds;
    std::shared_ptr<const Backend> backend;
    try {
      if (const std::string outside = outside_files(file, work); !outside.empty())
        return ended(SubmissionOutcome::invalid_backend_file,
                     fs::path(file).filename().string() + " names " + outside +
                         ", outside the submission: a submission's files are its own");
      backend = suite_backends({file}, settings).front();
    } catch (const std::exception& e) {
      return ended(SubmissionOutcome::invalid_backend_file, e.what());
    }
    SuiteRunOptions run;
    run.backends = {backend};
    run.jobs = 1;
    run.out_dir = dir + "/cases";
    run.references = references;
    const std::vector<SuiteCase> mine = submission_cases(cases, *backend, file);
    const SuiteResult units = run_suite(mine, run);
    bool all_ran = true;
    for (std::size_t i = 0; i < mine.size(); ++i) {
      const UnitResult& unit = units.units.at(i);
      CaseScore s = score_case(mine[i], course.partial_credit, unit);
      if (s.visibility == Visibility::hidden) {
        // Nothing of a hidden case stays in the student's folder.
        fs::remove_all(fs::path(run.out_dir) / "units" / (mine[i].name + "." + backend_file_stem(backend->spec())), ec);
      } else {
        s.images = case_images(unit, dir);
      }
      all_ran = all_ran && (unit.status == UnitStatus::compared || unit.status == UnitStatus::not_expressible);
      result.points += s.points;
      result.cases.push_back(std::move(s));
    }
    return ended(all_ran ? SubmissionOutcome::graded : SubmissionOutcome::partly_graded,
                 all_ran ? "" : "some cases did not finish: their points are 0 (see each case)");
  } catch (const std::exception& e) {
    return ended(SubmissionOutcome::error, std::string("adsx could not grade this submission: ") + e.what());
  }
}

}  // namespace adsx
