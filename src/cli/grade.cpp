// adsx grade: a class of submissions against a course (docs/grading.md). Exit 0 when
// every submission was graded (whatever its score), 1 when adsx could not grade one
// (outcome "error"), 3 for a bad course or option, 4 when bubblewrap is missing.

#include "cli/verbs.h"
#include "core/error.h"
#include "exporters/command/sandbox.h"
#include "grade/grade.h"
#include "grade/pages.h"
#include "image/image.h"

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <sstream>
#include <memory>
#include <thread>

namespace adsx::cli {

namespace {

namespace fs = std::filesystem;

struct GradeArgs {
  std::string submissions;
  std::string suite;
  std::string out = "grade-out";
  int jobs = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  bool resume = false;
  bool no_sandbox = false;
  bool gradescope = false;
};

std::string progress(const SubmissionResult& r, int done, int total) {
  char seconds[32];
  std::snprintf(seconds, sizeof seconds, "%.1f s", r.seconds);
  std::ostringstream line;
  line << "[" << done << "/" << total << "] " << r.id << " " << r.points << "/" << r.max_points << " points, "
       << submission_outcome_name(r.outcome) << ", " << (r.resumed ? "kept from the last run" : seconds);
  if (!r.message.empty()) line << ": " << r.message;
  return line.str();
}

GradeOptions options_for(const GradeArgs& a, const SuiteLocation& where, const std::string& class_dir) {
  GradeOptions o;
  o.out_dir = fs::absolute(a.out).lexically_normal().string();
  o.jobs = a.jobs;
  o.resume = a.resume;
  o.sandbox = !a.no_sandbox;
  if (o.sandbox) find_bwrap();  // missing: one line naming the package, before anything runs
  o.hidden = {fs::path(where.path).parent_path().parent_path().string(), class_dir, o.out_dir};
  return o;
}

int grade_verb(const GradeArgs& a) {
  if (a.submissions.empty()) throw InputError("adsx grade: name the folder of submissions (one sub-folder each), or --gradescope");
  const SuiteLocation where = locate_suite(a.suite);
  std::cerr << where.line() << std::endl;
  const SuiteFile suite = load_suite(where.path);
  graded_cases(suite);  // not a course: say so before anything runs
  const std::string class_dir = fs::absolute(a.submissions).lexically_normal().string();
  const std::vector<std::string> folders = list_submissions(class_dir);
  GradeOptions o = options_for(a, where, class_dir);
  o.on_submission = [](const SubmissionResult& r, int done, int total) { std::cerr << progress(r, done, total) << std::endl; };
  const ClassResult result = grade_class(suite, folders, o);
  int errors = 0;
  for (const SubmissionResult& r : result.submissions) errors += r.outcome == SubmissionOutcome::error;
  std::cerr << "grade: " << result.submissions.size() << " submissions in " << result.seconds << " s"
            << (errors ? ", " + std::to_string(errors) + " that adsx could not grade" : "") << "; gradebook "
            << o.out_dir << "/gradebook.csv, overview " << o.out_dir << "/index.html" << std::endl;
  return errors ? exit_comparison_failed : exit_ok;
}

// Gradescope's container: /autograder/submission graded against the course in
// /autograder/source; results.json is written whatever happens (a partial one).
int gradescope_verb(GradeArgs a) {
  const char* env = std::getenv("ADSX_AUTOGRADER_ROOT");
  const fs::path root = env && *env ? fs::path(env) : fs::path("/autograder");
  const std::string results = (root / "results" / "results.json").string();
  try {
    if (a.suite.empty()) a.suite = (root / "source" / "golden" / "suite.json").string();
    a.out = (root / "results" / "adsx").string();
    const SuiteLocation where = locate_suite(a.suite);
    const SuiteFile suite = load_suite(where.path);
    const std::vector<SuiteCase> cases = graded_cases(suite);
    const std::string submission = (root / "submission").string();
    if (!fs::is_directory(submission)) throw InputError(submission + ": no submission folder");
    GradeOptions o = options_for(a, where, submission);
    const SubmissionResult r = grade_submission(suite, cases, "submission", submission, o, std::make_shared<ReferenceCache>());
    const std::string dir = o.out_dir + "/submissions/submission";
    write_submission_files(suite, r, dir);
    write_file_atomic(dir + "/grade.json", submission_to_json(r, ""));
    write_file_atomic(results, gradescope_results_json(suite, r));
    std::cerr << progress(r, 1, 1) << "\ngrade: " << results << std::endl;
    return r.outcome == SubmissionOutcome::error ? exit_comparison_failed : exit_ok;
  } catch (const std::exception& e) {
    SubmissionResult failed;
    failed.outcome = SubmissionOutcome::error;
    failed.message = std::string("the autograder could not grade this submission: ") + e.what();
    SuiteFile none;
    none.course.title = "adsx";
    fs::create_directories(root / "results");
    write_file_atomic(results, gradescope_results_json(none, failed));
    throw;
  }
}

}  // namespace

void setup_grade(CLI::App& app, int& result) {
  auto args = std::make_shared<GradeArgs>();
  auto* sub = app.add_subcommand("grade", "Grade a class of submissions against a course (docs/grading.md)");
  sub->add_option("submissions", args->submissions, "The folder of submissions: one sub-folder per submission, named by its id");
  sub->add_option("--suite", args->suite, suite_option_help() + " (it must have a \"course\" block)");
  sub->add_option("--out", args->out, "Output folder: gradebook.csv, index.html, submissions/<id>/")->capture_default_str();
  sub->add_option("--jobs", args->jobs, "Submissions graded side by side")->capture_default_str();
  sub->add_flag("--resume", args->resume, "Keep each submission already graded whose files and course are unchanged");
  sub->add_flag("--no-sandbox", args->no_sandbox, "Run the submissions' programs without bubblewrap (they can then read the course's files)");
  sub->add_flag("--gradescope", args->gradescope,
                "Inside Gradescope's container: grade /autograder/submission, write /autograder/results/results.json "
                "(ADSX_AUTOGRADER_ROOT replaces /autograder)");
  sub->callback([args, &result] {
    if (args->jobs < 1) throw InputError("--jobs: expected at least 1, got " + std::to_string(args->jobs));
    if (args->gradescope && !args->submissions.empty())
      throw InputError("--gradescope grades /autograder/submission: name no folder of submissions with it");
    result = args->gradescope ? gradescope_verb(*args) : grade_verb(*args);
  });
}

}  // namespace adsx::cli
