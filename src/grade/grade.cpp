// A class: every submission graded, `jobs` at a time, then the class's files (grade.h).

#include "grade/grade.h"
#include "grade/pages.h"

#include "core/error.h"
#include "core/files.h"
#include "core/stopwatch.h"
#include "image/image.h"

#include <algorithm>
#include <atomic>
#include <filesystem>
#include <mutex>
#include <thread>

namespace adsx {

namespace fs = std::filesystem;

std::string submission_fingerprint(const SuiteFile& suite, const std::string& folder);  // submission.cpp

const char* submission_outcome_name(SubmissionOutcome o) {
  switch (o) {
    case SubmissionOutcome::graded: return "graded";
    case SubmissionOutcome::partly_graded: return "partly graded";
    case SubmissionOutcome::no_submission: return "no submission";
    case SubmissionOutcome::invalid_backend_file: return "invalid backend file";
    case SubmissionOutcome::build_failed: return "build failed";
    case SubmissionOutcome::error: return "error";
  }
  return "?";
}

std::vector<SuiteCase> graded_cases(const SuiteFile& suite) {
  if (!suite.is_course)
    throw InputError(suite.path + ": not a course: it has no \"course\" block (docs/grading.md; adsx init --course DIR makes one)");
  std::vector<SuiteCase> cases;
  for (const SuiteCase& c : suite.cases)
    if (c.graded) cases.push_back(c);
  if (cases.empty()) throw InputError(suite.path + ": the course grades no case");
  return cases;
}

std::vector<std::string> list_submissions(const std::string& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw InputError(dir + ": not a folder of submissions");
  std::vector<std::string> folders;
  for (const auto& entry : fs::directory_iterator(dir, ec))
    if (entry.is_directory(ec) && entry.path().filename().string().rfind('.', 0) != 0)
      folders.push_back(fs::absolute(entry.path()).lexically_normal().string());
  if (ec) throw InputError(dir + ": cannot be read: " + ec.message());
  if (folders.empty()) throw InputError(dir + ": holds no submission (one sub-folder per submission)");
  std::sort(folders.begin(), folders.end());
  return folders;
}

void write_submission_files(const SuiteFile& suite, const SubmissionResult& result, const std::string& dir) {
  fs::create_directories(dir);
  write_file_atomic(dir + "/results.json", gradescope_results_json(suite, result));
  write_file_atomic(dir + "/feedback.html", feedback_html(suite, result));
}

ClassResult grade_class(const SuiteFile& suite, const std::vector<std::string>& folders, const GradeOptions& options) {
  if (options.out_dir.empty()) throw InputError("grade: an output folder is required");
  if (options.jobs < 1) throw InputError("--jobs: expected at least 1, got " + std::to_string(options.jobs));
  const Clock::time_point start = Clock::now();
  const std::vector<SuiteCase> cases = graded_cases(suite);
  ClassResult result;
  result.course_title = suite.course.title;
  for (const SuiteCase& c : suite.cases)
    if (c.graded) result.cases.push_back(&c);
  result.submissions.resize(folders.size());
  auto references = std::make_shared<ReferenceCache>();
  std::mutex mutex;
  int done = 0;
  std::atomic<std::size_t> next{0};
  auto work = [&] {
    for (std::size_t i = next++; i < folders.size() && !interrupted(); i = next++) {
      const std::string id = fs::path(folders[i]).filename().string();
      const std::string dir = (fs::path(options.out_dir) / "submissions" / id).string();
      const std::string fingerprint = submission_fingerprint(suite, folders[i]);
      SubmissionResult r;
      r.resumed = options.resume && submission_from_json(dir + "/grade.json", fingerprint, r);
      if (!r.resumed) {
        r = grade_submission(suite, cases, id, folders[i], options, references);
        try {
          write_submission_files(suite, r, dir);
          write_file_atomic(dir + "/grade.json", submission_to_json(r, fingerprint));  // last: --resume trusts it
        } catch (const std::exception& e) {
          r.outcome = SubmissionOutcome::error;
          r.message = std::string("adsx could not write this submission's files: ") + e.what();
        }
      }
      std::lock_guard<std::mutex> lock(mutex);
      result.submissions[i] = std::move(r);
      ++done;
      if (options.on_submission) options.on_submission(result.submissions[i], done, static_cast<int>(folders.size()));
    }
  };
  std::vector<std::thread> threads;
  for (int j = 1; j < std::min<int>(options.jobs, static_cast<int>(folders.size())); ++j) threads.emplace_back(work);
  work();
  for (std::thread& t : threads) t.join();
  result.seconds = seconds_since(start);
  write_file_atomic(options.out_dir + "/gradebook.csv", gradebook_csv(result));
  write_file_atomic(options.out_dir + "/index.html", class_overview_html(result));
  return result;
}

}  // namespace adsx
