#pragma once
// Grading a class against a course (docs/grading.md): each submission copied, built if
// the course asks, run sandboxed on every graded case with the reference renders shared
// by the whole class, compared, diagnosed and scored. Conventions:
//   - A submission is a folder; its name is its id. Grading never writes into it: it
//     runs from a copy under OUT/work/<id>/.
//   - Nothing a submission does stops the grading: every submission ends as a
//     SubmissionResult with an outcome and a message a student can act on. Only a bad
//     course (suite file, scene) or a bad command line throws (InputError).
//   - Scores are a pure function of the verdicts (score.h): the same images give the
//     same points on every run and for every --jobs.
//   - Hidden cases: the student's pages hold their points only, never their images or
//     numbers.

#include "grade/score.h"
#include "suite/suite.h"

#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace adsx {

// How a submission ended, the gradebook's "outcome" column.
enum class SubmissionOutcome { graded, partly_graded, no_submission, invalid_backend_file, build_failed, error };
const char* submission_outcome_name(SubmissionOutcome o);  // "graded", "partly graded", ...

struct SubmissionResult {
  std::string id;
  SubmissionOutcome outcome = SubmissionOutcome::error;
  std::string message;          // one line for the student: why, for anything but graded
  std::string build_log_tail;   // the last lines of a failed build's output
  double points = 0.0, max_points = 0.0;
  double seconds = 0.0;         // wall clock of this submission
  bool resumed = false;         // kept from an earlier run (--resume), not graded again
  std::vector<CaseScore> cases; // one per graded case, in case order
};

struct GradeOptions {
  std::string out_dir;           // required
  int jobs = 1;                  // submissions graded side by side
  bool resume = false;           // keep submissions whose grade.json matches course and files
  bool sandbox = true;           // submissions' programs under bubblewrap
  std::vector<std::string> hidden;  // folders no submission may see (the course, the class, out_dir)
  std::function<void(const SubmissionResult&, int done, int total)> on_submission;  // progress (serialised)
};

struct ClassResult {
  std::string course_title;
  std::vector<SubmissionResult> submissions;  // by id
  std::vector<const SuiteCase*> cases;        // the graded cases, in order
  double seconds = 0.0;
};

// The graded cases of a course suite, in case order; InputError unless it is a course
// with at least one graded case.
std::vector<SuiteCase> graded_cases(const SuiteFile& suite);

// The sub-folders of `dir` (not starting with "."), sorted: a class's submissions.
std::vector<std::string> list_submissions(const std::string& dir);

// Grades one submission folder under `id`. Never throws for what the submission does.
SubmissionResult grade_submission(const SuiteFile& suite, const std::vector<SuiteCase>& cases, const std::string& id,
                                  const std::string& folder, const GradeOptions& options,
                                  const std::shared_ptr<ReferenceCache>& references);

// Grades every submission of `submissions` (list_submissions), `jobs` at a time, and
// writes the class's files (gradebook.csv, index.html) into options.out_dir.
ClassResult grade_class(const SuiteFile& suite, const std::vector<std::string>& submission_folders,
                        const GradeOptions& options);

// The files of one submission: OUT/submissions/<id>/{grade.json, results.json, feedback.html}.
void write_submission_files(const SuiteFile& suite, const SubmissionResult& result, const std::string& dir);

// grade.json (everything the pages are made from) and back, for --resume.
std::string submission_to_json(const SubmissionResult& result, const std::string& fingerprint);
// The result stored in `path` when its fingerprint is `fingerprint`; false otherwise.
bool submission_from_json(const std::string& path, const std::string& fingerprint, SubmissionResult& result);

}  // namespace adsx
